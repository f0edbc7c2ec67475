"""rvcomp.reports.studies: study fields shown by their role, in either unit system."""

import math

import pytest

from rvcomp.display import ENGLISH_UNITS, SI_UNITS
from rvcomp.reports.studies import field_role, field_to_display, format_field_value
from rvcomp.units import FOOT

SLUG = 14.59390293720636       # kg, by definition from the pound-force and g0


@pytest.mark.parametrize("name, value, english, si", [
    ("entry.altitude", 300e3 * FOOT, "300 kft", "91.44 km"),
    ("vehicle.static_margin", 0.2 * FOOT, "0.2 ft", "0.06096 m"),
    ("entry.speed", 23e3 * FOOT, "23 kft/s", "7.01 km/s"),
    ("vehicle.mass", 8.703 * SLUG, "8.703 slug", "127 kg"),
    ("entry.roll_rate", 4 * math.pi, "2 rev/s", "2 rev/s"),
    ("entry.angle_of_attack", math.radians(20), "20 deg", "20 deg"),
    ("vehicle.normal_force_slope", 1.9, "1.9 1/rad", "1.9 1/rad"),
    ("atmosphere.density_scale", 1.1, "1.1", "1.1"),
])
def test_a_study_field_in_each_system(name, value, english, si):
    assert format_field_value(name, value, ENGLISH_UNITS) == english
    assert format_field_value(name, value, SI_UNITS) == si


def test_an_altitude_is_an_altitude_and_other_lengths_are_lengths():
    assert field_role("entry.altitude") == "altitude"
    assert field_role("vehicle.reference_diameter") == "length"
    assert field_role("wind.scale") is None
    assert field_to_display("entry.altitude", 91440.0, ENGLISH_UNITS) == pytest.approx(300.0)
