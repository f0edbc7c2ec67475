"""Every bad numeric field of a case file: named, echoed as written, bounded in the user's unit."""

import copy
import re

import pytest
import tomllib
from hypothesis import given, settings
from hypothesis import strategies as st

from rvcomp.case import (
    ENTRY_FIELDS,
    SIMULATION_FIELDS,
    VEHICLE_FIELDS,
    case_from_dict,
    paper_case_path,
)
from rvcomp.case.targeting import ROBUST_KEYS, TARGETING_KEYS
from rvcomp.errors import CaseError

PAPER = tomllib.loads(paper_case_path().read_text())

EXPONENTIAL = {"model": "exponential", "density": "1.2 kg/m**3", "scale_height": "7 km",
               "reference_altitude": "0 km", "density_scale": 1.0, "temperature": "240 K"}
GEODETIC = {"latitude": "28.5 deg", "longitude": "-80.6 deg", "azimuth": "90 deg"}
WIND = {"altitude": ["0 km", "20 km", "40 km"], "downrange": ["5 m/s", "10 m/s", "0 m/s"],
        "crossrange": ["0 m/s", "3 m/s", "0 m/s"]}
AERODYNAMICS = {"mach": [2, 5, 10, 20], "axial_force_coefficient": [0.12, 0.11, 0.1, 0.1],
                "normal_force_slope": ["1.8 / rad", "1.9 / rad", "1.9 / rad", "1.9 / rad"],
                "static_margin": ["0.2 ft", "0.2 ft", "0.2 ft", "0.2 ft"],
                "pitch_damping_sum": [0, 0, 0, 0]}
UNCERTAINTY = {"angle_of_attack": {"dist": "rayleigh", "scale": "3 deg"},
               "static_margin": {"dist": "normal", "std": "0.01 ft"},
               "misalignment_orientation": {"dist": "uniform", "low": "0 deg", "high": "360 deg"},
               "density_scale": {"dist": "lognormal", "sigma": 0.1}}

#: Every numeric key of a case file: field -> (a valid value, values outside what rvcomp
#: accepts). The ranges are those of the case-file documentation (docs/howto/case-files.md),
#: written here independently of the validators.
FIELDS = {
    "vehicle.mass": ("8.703 slug", ["-8.703 slug", "0 slug"]),
    "vehicle.roll_inertia": ("1.15 slug*ft**2", ["-1.15 slug*ft**2", "31 slug*ft**2"]),
    "vehicle.transverse_inertia": ("15 slug*ft**2", ["0 slug*ft**2"]),
    "vehicle.static_margin": ("0.2 ft", ["-0.2 ft"]),
    "vehicle.reference_area": ("1.767 ft**2", ["-1.767 ft**2"]),
    "vehicle.reference_diameter": ("1.5 ft", ["0 ft"]),
    "vehicle.axial_force_coefficient": (0.1, [-0.1]),
    "vehicle.normal_force_slope": ("1.9 / rad", ["-1.9 / rad", "0 / deg"]),
    "vehicle.pitch_damping_sum": ("-0.5 / rad", []),
    "entry.altitude": ("300 kft", ["-300 kft", "900 kft"]),
    "entry.speed": ("23 kft/s", ["-23 kft/s", "0 km/s"]),
    "entry.flight_path_angle": ("30 deg", ["0 deg", "91 deg", "-0.1 rad", "1.6 rad"]),
    "entry.roll_rate": ("2 rev/s", []),
    "entry.angle_of_attack": ("20 deg", ["95 deg", "-1 deg", "90 deg", "1.6 rad"]),
    "entry.misalignment_orientation": ("10 deg", []),
    "entry.pitch_rate": ("1 deg/s", []),
    "entry.precession_rate": ("1 deg/s", []),
    "entry.latitude": ("28.5 deg", ["90 deg", "-95 deg", "1.6 rad"]),
    "entry.longitude": ("-80.6 deg", ["400 deg", "-361 deg"]),
    "entry.azimuth": ("90 deg", ["-361 deg", "7 rad"]),
    "simulation.stop_altitude": ("100 kft", ["-4 kft", "400 kft", "300 kft"]),
    "simulation.rtol": (1e-10, [2.0, 0.0, -1e-10]),
    "simulation.atol": (1e-10, [1.0, -1.0]),
    "atmosphere.density": ("1.2 kg/m**3", ["-1.2 kg/m**3", "0 slug/ft**3"]),
    "atmosphere.scale_height": ("7 km", ["-7 km", "0 ft"]),
    "atmosphere.reference_altitude": ("1 km", []),
    "atmosphere.density_scale": (1.1, [-1.0, 0]),
    "targeting.earth_radius": ("6371 km", ["-6371 km", "0 km"]),
    "targeting.surface_gravity": ("9.8 m/s**2", ["-9.8 m/s**2"]),
    "targeting.target_downrange": ("150 km", []),
    "targeting.target_crossrange": ("1 km", []),
    "targeting.target_latitude": ("28.5 deg", ["95 deg", "-90 deg", "1.6 rad"]),
    "targeting.target_longitude": ("-79 deg", ["361 deg"]),
    "targeting.impact_altitude": ("10 ft", ["-10 ft"]),
    "targeting.residual_tolerance": ("1 cm", ["0 cm", "-1 cm"]),
    "targeting.robust.orientation_spread": ("30 deg", ["-30 deg"]),
    "targeting.robust.angle_of_attack_spread": ("1 deg", ["-1 deg"]),
    "targeting.robust.roll_rate_spread": ("0.1 rev/s", ["-0.1 rev/s"]),
    "wind.altitude[1]": ("20 km", ["0 km", "-5 km"]),
    "wind.downrange[1]": ("10 m/s", []),
    "wind.crossrange[2]": ("0 m/s", []),
    "aerodynamics.mach[1]": (5, [1.0, -3.0]),
    "aerodynamics.axial_force_coefficient[0]": (0.12, [-0.1]),
    "aerodynamics.normal_force_slope[2]": ("1.9 / rad", ["-1.9 / rad"]),
    "aerodynamics.static_margin[3]": ("0.2 ft", ["-0.2 ft", "0 in"]),
    "aerodynamics.pitch_damping_sum[1]": (0, []),
    "uncertainty.angle_of_attack.scale": ("3 deg", ["-3 deg", "0 deg"]),
    "uncertainty.static_margin.std": ("0.01 ft", ["-0.01 ft"]),
    "uncertainty.misalignment_orientation.high": ("360 deg", ["-10 deg"]),
    "uncertainty.density_scale.sigma": (0.1, [-0.1]),
}

#: A quantity of a dimension no field has.
WRONG_DIMENSION = "3 kg/s"

#: The case-file keys that are not numeric quantities.
NOT_NUMERIC = {"targeting.earth", "targeting.gravity", "targeting.earth_rotation",
               "targeting.vary", "targeting.flight_path_angle_bounds", "targeting.heading_bounds",
               "targeting.speed_bounds", "targeting.robust", "targeting.robust.distribution",
               "targeting.robust.samples", "targeting.robust.validation_samples",
               "targeting.robust.seed"}


def test_the_table_lists_every_numeric_key_of_the_case_file():
    keys = {*(f"vehicle.{k}" for k in VEHICLE_FIELDS), *(f"entry.{k}" for k in ENTRY_FIELDS),
            *(f"simulation.{k}" for k in SIMULATION_FIELDS),
            *(f"targeting.{k}" for k in TARGETING_KEYS),
            *(f"targeting.robust.{k}" for k in ROBUST_KEYS)}
    listed = {re.sub(r"\[\d+\]$", "", f) for f in FIELDS}
    assert keys - NOT_NUMERIC <= listed


def case_data(field: str, value) -> dict:
    """The paper case with the sections ``field`` needs, and ``field`` set to ``value``."""
    data = copy.deepcopy(PAPER)
    section = field.split(".")[0]
    if field.startswith("atmosphere."):
        data["atmosphere"] = dict(EXPONENTIAL)
    if field in ("entry.latitude", "entry.longitude", "entry.azimuth") or "target_l" in field:
        data["entry"].update(GEODETIC)
        data["targeting"] = {"earth": "wgs84", "target_latitude": "28.5 deg",
                             "target_longitude": "-79 deg"}
    elif section == "targeting":
        data["targeting"] = {"target_downrange": "150 km", "target_crossrange": "0 km"}
    if field in ("entry.pitch_rate", "entry.precession_rate"):
        data["entry"].update(motion="rates", pitch_rate="0 deg/s", precession_rate="0 deg/s")
    for name, default in (("wind", WIND), ("aerodynamics", AERODYNAMICS),
                          ("uncertainty", UNCERTAINTY)):
        if section == name:
            data[name] = copy.deepcopy(default)
    *path, last = field.split(".")
    table = data
    for key in path:
        table = table.setdefault(key, {})
    index = re.fullmatch(r"(\w+)\[(\d+)\]", last)
    if index:
        table[index[1]][int(index[2])] = value
    else:
        table[last] = value
    return data


def refused(field: str, value) -> CaseError:
    with pytest.raises(CaseError) as info:
        case_from_dict(case_data(field, value), source="bad.toml")
    return info.value


@pytest.mark.parametrize("field", sorted(FIELDS))
def test_the_base_case_of_each_field_is_valid(field):
    # So that the error the other tests provoke comes from the field they spoil.
    case_from_dict(case_data(field, FIELDS[field][0]))


def _bad_values():
    for field, (nominal, outside) in sorted(FIELDS.items()):
        unit = nominal.split(" ", 1)[1] if isinstance(nominal, str) else ""
        for value in [*outside, WRONG_DIMENSION, f"inf {unit}".strip()]:
            yield pytest.param(field, value, id=f"{field}={value}")


@pytest.mark.parametrize("field, value", list(_bad_values()))
def test_a_bad_value_is_named_and_echoed_as_written(field, value):
    exc = refused(field, value)
    message = str(exc)
    assert exc.field == field
    echoed = f'"{value}"' if isinstance(value, str) else repr(value)
    assert message.startswith(f"bad.toml: {field} = {echoed}: "), message


_SI = re.compile(r"\d\.\d{7,}")  # the rounding noise of a converted SI value


@pytest.mark.parametrize("field, value", [p for p in _bad_values()
                                          if p.values[1] != WRONG_DIMENSION])
def test_no_converted_number_or_radian_bound_in_a_message(field, value):
    message = str(refused(field, value))
    assert not _SI.search(message), message
    assert not re.search(r"[\])] rad\b", message), message


@pytest.mark.parametrize("field, value, bound", [
    ("simulation.stop_altitude", "400 kft", "below the entry altitude (300 kft)"),
    ("simulation.stop_altitude", "100 km", "below the entry altitude (91.44 km)"),
    ("entry.altitude", "900 kft", "covers 0 kft to 656.168 kft"),
    ("entry.altitude", "90 kft", 'stop_altitude = "100 kft": must be below the entry altitude '
     "(90 kft)"),
    ("vehicle.transverse_inertia", "0.5 slug*ft**2", "roll_inertia = \"1.15 slug*ft**2\": must "
     "be less than twice the transverse inertia (1 slug*ft**2)"),
    ("vehicle.roll_inertia", "31 slug*ft**2", "twice the transverse inertia (30 slug*ft**2)"),
    ("entry.angle_of_attack", "95 deg", "must be in [0, 90) deg"),
    ("entry.angle_of_attack", "1.6 rad", "must be in [0, 90) deg (1.6 rad is 91.6732 deg)"),
    ("entry.flight_path_angle", "91 deg", "must be in (0, 90] deg below the horizontal"),
    ("entry.latitude", "95 deg", "must be in (-90, 90) deg"),
    ("entry.longitude", "400 deg", "must be in [-360, 360] deg"),
    ("targeting.target_latitude", "1.6 rad", "must be in (-90, 90) deg (1.6 rad is"),
    ("simulation.stop_altitude", "-4 kft", "must be a finite altitude >= 0 kft"),
    ("simulation.rtol", 2.0, "must be in (0, 1)"),
    ("targeting.impact_altitude", "-10 ft", "must be an altitude >= 0 ft"),
    ("wind.altitude[1]", "-5 km", 'increasing in altitude: "-5 km" follows "0 km"'),
])
def test_bounds_are_shown_in_the_unit_the_user_wrote(field, value, bound):
    assert bound in str(refused(field, value))


@settings(max_examples=40, deadline=None)
@given(field=st.sampled_from(["vehicle.mass", "vehicle.static_margin", "vehicle.reference_area",
                              "entry.speed", "atmosphere.scale_height",
                              "targeting.residual_tolerance"]),
       magnitude=st.floats(min_value=1e-9, max_value=1e12, allow_nan=False))
def test_any_negative_value_of_a_positive_field_is_echoed_as_written(field, magnitude):
    unit = FIELDS[field][0].split(" ", 1)[1]
    value = f"-{magnitude!r} {unit}"
    assert str(refused(field, value)).startswith(f'bad.toml: {field} = "{value}": ')


@pytest.mark.parametrize("section, table, fragment", [
    ("wind", {"altitude": ["0 km"], "east": ["1 m/s"], "downrange": ["1 m/s"]},
     "wind = ['downrange', 'east']: give either"),
    ("aerodynamics", {"mach": [2, 5]}, 'aerodynamics = "(no coefficient column)"'),
])
def test_an_error_about_a_whole_section_says_what_in_it_is_wrong(section, table, fragment):
    data = copy.deepcopy(PAPER)
    data[section] = table
    with pytest.raises(CaseError) as info:
        case_from_dict(data, source="bad.toml")
    assert fragment in str(info.value)
