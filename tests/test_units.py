import math

import pytest

from rvcomp.errors import CaseError
from rvcomp.units import display_unit, parse_quantity


@pytest.mark.parametrize("text, kind, expected", [
    ("23 kft/s", "speed", 7010.4),
    ("8.703 slug", "mass", 8.703 * 14.593902937),
    ("300 kft", "length", 91440.0),
    ("1.767 ft**2", "area", 1.767 * 0.09290304),
    ("15 slug*ft**2", "inertia", 15 * 14.593902937 * 0.09290304),
    ("2 rev/s", "angular_rate", 4 * math.pi),
    ("2 rps", "angular_rate", 4 * math.pi),
    ("120 rpm", "angular_rate", 4 * math.pi),
    ("720 deg/s", "angular_rate", 4 * math.pi),
    ("20 deg", "angle", math.radians(20)),
    ("1.9 / rad", "per_angle", 1.9),
    (1.9, "per_angle", 1.9),
    (0.1, "dimensionless", 0.1),
])
def test_parse_quantity_to_si(text, kind, expected):
    assert parse_quantity(text, kind, "f") == pytest.approx(expected, rel=1e-9)


@pytest.mark.parametrize("value, kind, fragment", [
    ("3 m", "speed", "wrong dimension"),
    ("2 Hz", "angular_rate", "ambiguous"),
    (5, "mass", "bare number"),
    ("abc", "mass", "not a quantity"),
    ("nan kg", "mass", "finite"),
    ("inf m", "length", "finite"),
    ("", "length", "expected a length"),
    ([1], "length", "expected a length"),
    (True, "dimensionless", "plain number"),
    ("3 m", "angle", "wrong dimension"),
])
def test_parse_quantity_rejects_with_field_and_value(value, kind, fragment):
    with pytest.raises(CaseError) as info:
        parse_quantity(value, kind, "entry.field", source="x.toml")
    message = str(info.value)
    assert "entry.field" in message and fragment in message and message.startswith("x.toml")


def test_display_unit_keeps_the_users_unit():
    assert display_unit("23 kft/s") == "kft/s"
    assert display_unit(0.1) is None
