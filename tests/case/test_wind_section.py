"""The [wind] section: its components must suit the Earth model; every bad entry is named."""

import pytest
import tomllib

from rvcomp.case import case_from_dict, paper_case_path
from rvcomp.case.fields import apply_values, nominal_value
from rvcomp.errors import CaseError

GEODETIC_ENTRY = {"latitude": "28.5 deg", "longitude": "-80.6 deg", "azimuth": "90 deg"}
ALONG = {"altitude": ["0 km", "10 km", "20 km"], "downrange": ["5 m/s", "30 m/s", "0 m/s"],
         "crossrange": ["0 m/s", "-5 kft/s", "0 m/s"]}
EAST_NORTH = {"altitude": ["0 km", "10 km"], "east": ["5 m/s", "30 m/s"],
              "north": ["0 m/s", "-5 m/s"]}


def case_data(wind, earth=None):
    data = tomllib.loads(paper_case_path().read_text())
    data["wind"] = wind
    if earth == "wgs84":
        data["entry"].update(GEODETIC_ENTRY)
    if earth is not None:
        data["targeting"] = {"earth": earth}
    return data


def refused(data):
    with pytest.raises(CaseError) as info:
        case_from_dict(data, source="case.toml")
    return info.value


def test_a_wind_is_read_in_si():
    wind = case_from_dict(case_data(ALONG)).wind
    assert wind.frame == "downrange-crossrange" and wind.altitude == (0.0, 1e4, 2e4)
    assert wind.second[1] == pytest.approx(-5 * 304.8)
    east = case_from_dict(case_data(EAST_NORTH, "wgs84")).wind
    assert east.components == ("east", "north") and east.first == (5.0, 30.0)


@pytest.mark.parametrize("earth", [None, "flat", "spherical"])
def test_east_and_north_on_a_flat_or_round_earth_are_refused(earth):
    exc = refused(case_data(EAST_NORTH, earth))
    assert exc.field == "wind.east" and "wgs84" in exc.allowed and "downrange" in exc.allowed


def test_downrange_and_crossrange_on_wgs84_are_refused():
    exc = refused(case_data(ALONG, "wgs84"))
    assert exc.field == "wind.downrange" and "east and north" in exc.allowed


@pytest.mark.parametrize("wind, field", [
    (dict(ALONG, altitude=["0 km", "20 km", "10 km"]), "wind.altitude[2]"),
    (dict(ALONG, altitude=["0 km", "10 m/s", "20 km"]), "wind.altitude[1]"),
    (dict(ALONG, downrange=["5 m/s", "30 m/s"]), "wind.downrange"),
    (dict(ALONG, crossrange=["0 m/s", "inf m/s", "0 m/s"]), "wind.crossrange[1]"),
    (dict(ALONG, crossrange=["0 m/s", "3 m", "0 m/s"]), "wind.crossrange[1]"),
    ({"altitude": ["0 km"], "downrange": ["5 m/s"]}, "wind.crossrange"),
    ({"downrange": ["5 m/s"], "crossrange": ["5 m/s"]}, "wind.altitude"),
    ({"altitude": [], "downrange": [], "crossrange": []}, "wind.altitude"),
    (dict(ALONG, east=["1 m/s"] * 3), "wind"),
    (dict(ALONG, gust=["1 m/s"] * 3), "wind.gust"),
    (dict(ALONG, altitude="10 km"), "wind.altitude"),
])
def test_bad_winds_are_refused_naming_the_field_and_row(wind, field):
    exc = refused(case_data(wind))
    assert exc.field == field, exc


def test_the_study_field_scales_the_profile():
    case = case_from_dict(case_data(ALONG))
    assert nominal_value(case, "wind.scale") == 1.0
    assert apply_values(case, {"wind.scale": 0.5}).wind.scale == 0.5
    with pytest.raises(CaseError) as info:
        apply_values(case, {"wind.scale": -1.0})
    assert info.value.field == "wind.scale"
    plain = case_from_dict(tomllib.loads(paper_case_path().read_text()))
    with pytest.raises(CaseError, match="no wind"):
        nominal_value(plain, "wind.scale")
