"""Case setters take SI floats, strings with units and pint quantities, checked as a case file."""

import math

import pytest

from rvcomp.case import ENTRY_FIELDS, SIMULATION_FIELDS, VEHICLE_FIELDS, paper_case
from rvcomp.errors import CaseError
from rvcomp.units import FOOT, registry

#: Quantities written three ways, with their SI values computed by hand (1 rev = 2π rad,
#: 1 ft = 0.3048 m, 1 slug = 1 lbf s²/ft = 0.45359237 kg × 9.80665 m/s² / 0.3048 m).
SLUG = 0.45359237 * 9.80665 / FOOT
CHANGES = [
    ("with_entry", "roll_rate", "1 rev/s", 2 * math.pi),
    ("with_entry", "speed", "23 kft/s", 23_000 * FOOT),
    ("with_entry", "angle_of_attack", "5 deg", math.radians(5)),
    ("with_entry", "altitude", "250 kft", 250_000 * FOOT),
    ("with_entry", "misalignment_orientation", "-30 deg", math.radians(-30)),
    ("with_vehicle", "mass", "9 slug", 9 * SLUG),
    ("with_vehicle", "static_margin", "3 in", 0.0762),
    ("with_vehicle", "transverse_inertia", "14 slug*ft**2", 14 * SLUG * FOOT**2),
    ("with_vehicle", "normal_force_slope", "0.033 / deg", 0.033 * 180 / math.pi),
    ("with_vehicle", "axial_force_coefficient", 0.12, 0.12),
    ("with_simulation", "stop_altitude", "120 kft", 120_000 * FOOT),
    ("with_simulation", "rtol", 1e-9, 1e-9),
]


@pytest.mark.parametrize("setter, key, text, si", CHANGES)
def test_a_setter_reads_a_string_a_quantity_and_an_si_float_alike(setter, key, text, si):
    case = paper_case()
    section = setter.removeprefix("with_")
    from_text = getattr(getattr(case, setter)(**{key: text}), section)
    from_si = getattr(getattr(case, setter)(**{key: si}), section)
    assert getattr(from_text, key) == pytest.approx(si, rel=1e-12)
    assert getattr(from_si, key) == si
    if isinstance(text, str):
        quantity = registry().Quantity(text)
        from_pint = getattr(getattr(case, setter)(**{key: quantity}), section)
        assert getattr(from_pint, key) == pytest.approx(si, rel=1e-12)


def test_a_string_setter_keeps_the_unit_for_display():
    case = paper_case().with_entry(speed="7 km/s")
    assert case.units["entry.speed"] == "km/s"


#: Bad values per setter field, and the text the message must carry (field and value as given).
BAD = [
    ("with_entry", "roll_rate", "1 m/s"),
    ("with_entry", "roll_rate", "2 Hz"),
    ("with_entry", "angle_of_attack", "95 deg"),
    ("with_entry", "angle_of_attack", 1.7),
    ("with_entry", "flight_path_angle", "0 deg"),
    ("with_entry", "speed", "-23 kft/s"),
    ("with_entry", "altitude", "900 kft"),
    ("with_vehicle", "mass", "-8.703 slug"),
    ("with_vehicle", "roll_inertia", "31 slug*ft**2"),
    ("with_vehicle", "static_margin", -0.06),
    ("with_simulation", "stop_altitude", "400 kft"),
    ("with_simulation", "rtol", 2.0),
]


@pytest.mark.parametrize("setter, key, value", BAD)
def test_a_bad_setter_value_is_named_and_echoed(setter, key, value):
    with pytest.raises(CaseError) as info:
        getattr(paper_case(), setter)(**{key: value})
    field = f"{setter.removeprefix('with_')}.{key}"
    echoed = f'"{value}"' if isinstance(value, str) else repr(value)
    assert str(info.value).startswith(f"{field} = {echoed}: "), str(info.value)


def test_setter_bounds_are_in_the_users_units():
    with pytest.raises(CaseError, match=r"below the entry altitude \(300 kft\)"):
        paper_case().with_simulation(stop_altitude="400 kft")
    with pytest.raises(CaseError, match=r"in \[0, 90\) deg \(1\.7 rad is 97\.4028 deg\)"):
        paper_case().with_entry(angle_of_attack=1.7)
    with pytest.raises(CaseError, match=r"twice the transverse inertia \(30 slug\*ft\*\*2\)"):
        paper_case().with_vehicle(roll_inertia="31 slug*ft**2")


@pytest.mark.parametrize("setter, fields", [("with_entry", ENTRY_FIELDS),
                                            ("with_vehicle", VEHICLE_FIELDS),
                                            ("with_simulation", SIMULATION_FIELDS)])
def test_every_quantity_field_of_a_setter_refuses_a_wrong_dimension_naming_it(setter, fields):
    for key in fields:
        with pytest.raises(CaseError) as info:
            getattr(paper_case(), setter)(**{key: "3 kg/s"})
        assert str(info.value).startswith(f'{setter.removeprefix("with_")}.{key} = "3 kg/s": ')


def test_an_unknown_setter_field_is_a_case_error_naming_the_allowed_ones():
    with pytest.raises(CaseError, match="entry.rollrate.*allowed fields are.*roll_rate"):
        paper_case().with_entry(rollrate="1 rev/s")


def test_non_quantity_options_pass_through():
    case = paper_case().with_simulation(output_points=11, formulation="euler")
    assert case.simulation.output_points == 11 and case.simulation.formulation == "euler"
    assert paper_case().with_entry(motion="symmetric-coning").entry.motion == "symmetric-coning"
