"""Geodetic entry and target keys, and the wgs84 [targeting] keys: parsed, and refused clearly."""

import math

import pytest
import tomllib

from rvcomp.case import case_from_dict, paper_case_path
from rvcomp.errors import CaseError

GEODETIC_ENTRY = {"latitude": "28.5 deg", "longitude": "-80.6 deg", "azimuth": "90 deg"}


def case_data(entry=GEODETIC_ENTRY, targeting=None):
    data = tomllib.loads(paper_case_path().read_text())
    data["entry"].update(entry)
    if targeting is not None:
        data["targeting"] = targeting
    return data


def refused(data):
    with pytest.raises(CaseError) as info:
        case_from_dict(data, source="case.toml")
    return info.value


def test_a_wgs84_case_reads_its_geodetic_keys_in_si():
    case = case_from_dict(case_data(targeting={
        "earth": "wgs84", "gravity": "point", "earth_rotation": False,
        "target_latitude": "28.49 deg", "target_longitude": "-79 deg"}))
    e = case.entry
    assert (e.latitude, e.longitude, e.azimuth) == pytest.approx(
        (math.radians(28.5), math.radians(-80.6), math.radians(90.0)), rel=1e-15)
    s = case.sections["targeting"]
    assert s.earth.model == "wgs84" and s.earth.gravity == "point" and s.earth.rotation is False
    assert s.target_geodetic == pytest.approx((math.radians(28.49), math.radians(-79.0)))
    assert case.earth_model == "wgs84"
    defaults = case_from_dict(case_data(targeting={"earth": "wgs84"})).sections["targeting"]
    assert defaults.earth.gravity == "j2" and defaults.earth.rotation is True
    assert defaults.target_geodetic is None


@pytest.mark.parametrize("key", ["latitude", "longitude", "azimuth"])
def test_geodetic_entry_keys_are_required_with_wgs84(key):
    entry = {k: v for k, v in GEODETIC_ENTRY.items() if k != key}
    exc = refused(case_data(entry, {"earth": "wgs84"}))
    assert exc.field == f"entry.{key}" and "required" in exc.allowed and exc.source == "case.toml"


@pytest.mark.parametrize("targeting", [None, {"earth": "flat"}, {"earth": "spherical"}])
def test_geodetic_entry_keys_are_refused_without_wgs84(targeting):
    exc = refused(case_data({"latitude": "10 deg"}, targeting))
    assert exc.field == "entry.latitude" and "wgs84" in exc.allowed


@pytest.mark.parametrize("value", ["90 deg", "90.5 deg", "-91 deg", "100 deg", "1.6 rad"])
def test_a_latitude_over_90_deg_is_refused(value):
    exc = refused(case_data(dict(GEODETIC_ENTRY, latitude=value), {"earth": "wgs84"}))
    assert exc.field == "entry.latitude" and "in (-90, 90) deg" in exc.allowed
    assert exc.value == value


@pytest.mark.parametrize("key, value", [("longitude", "400 deg"), ("azimuth", "-361 deg"),
                                        ("latitude", "28 m"), ("azimuth", 90)])
def test_bad_geodetic_values_are_refused_naming_the_key(key, value):
    exc = refused(case_data(dict(GEODETIC_ENTRY, **{key: value}), {"earth": "wgs84"}))
    assert exc.field == f"entry.{key}"


@pytest.mark.parametrize("targeting, field", [
    ({"earth": "wgs84", "target_latitude": "95 deg", "target_longitude": "0 deg"},
     "targeting.target_latitude"),
    ({"earth": "wgs84", "target_latitude": "10 deg"}, "targeting.target_longitude"),
    ({"earth": "wgs84", "target_downrange": "150 km", "target_crossrange": "0 km"},
     "targeting.target_downrange"),
    ({"earth": "wgs84", "earth_radius": "6378 km"}, "targeting.earth_radius"),
    ({"earth": "wgs84", "surface_gravity": "9.8 m/s**2"}, "targeting.surface_gravity"),
    ({"earth": "wgs84", "gravity": "j4"}, "targeting.gravity"),
    ({"earth": "wgs84", "earth_rotation": "yes"}, "targeting.earth_rotation"),
    ({"earth": "flat", "gravity": "j2"}, "targeting.gravity"),
    ({"earth": "spherical", "earth_rotation": False}, "targeting.earth_rotation"),
    ({"earth": "flat", "target_latitude": "10 deg", "target_longitude": "0 deg"},
     "targeting.target_latitude"),
    ({"earth": "oblate"}, "targeting.earth"),
])
def test_bad_targeting_keys_are_refused_naming_the_key(targeting, field):
    entry = GEODETIC_ENTRY if targeting.get("earth") == "wgs84" else {}
    exc = refused(case_data(entry, targeting))
    assert exc.field == field, exc
