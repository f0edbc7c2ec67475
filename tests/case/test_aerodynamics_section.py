"""The [aerodynamics] section: Mach tables read in SI, every bad entry refused with its row."""

import math

import numpy as np
import pytest
import tomllib

from rvcomp.case import case_from_dict, paper_case_path
from rvcomp.case.aerodynamics import MachTables
from rvcomp.case.fields import STUDY_FIELDS, apply_values, nominal_value
from rvcomp.errors import CaseError
from rvcomp.units import FOOT

TABLES = {"mach": [2, 3, 5, 8, 12, 16, 20, 25, 30],
          "axial_force_coefficient": [0.16, 0.145, 0.13, 0.118, 0.11, 0.105, 0.102, 0.1, 0.1],
          "normal_force_slope": [1.62, 1.68, 1.75, 1.81, 1.86, 1.88, 1.9, 1.9, 1.9],
          "static_margin": ["0.14 ft", "0.15 ft", "0.165 ft", "0.18 ft", "0.19 ft", "0.195 ft",
                            "0.2 ft", "0.2 ft", "0.2 ft"],
          "pitch_damping_sum": ["-0.2 / rad"] * 9}


def case_data(tables=None, atmosphere=None):
    data = tomllib.loads(paper_case_path().read_text())
    data["aerodynamics"] = dict(TABLES if tables is None else tables)
    if atmosphere is not None:
        data["atmosphere"] = atmosphere
    return data


def refused(data):
    with pytest.raises(CaseError) as info:
        case_from_dict(data, source="case.toml")
    return info.value


def test_tables_are_read_in_si_with_units_or_plain_numbers():
    tables = case_from_dict(case_data()).aerodynamics
    assert tables.mach == tuple(float(m) for m in TABLES["mach"])
    assert tables.columns == ("axial_force_coefficient", "normal_force_slope", "static_margin",
                              "pitch_damping_sum")
    np.testing.assert_allclose(tables.values[2], np.array([0.14, 0.15, 0.165, 0.18, 0.19,
                                                           0.195, 0.2, 0.2, 0.2]) * FOOT)
    degrees = case_from_dict(case_data(dict(TABLES, normal_force_slope=["0.0331 / deg"] * 9)))
    assert degrees.aerodynamics.values[1][0] == pytest.approx(0.0331 * 180 / math.pi)
    assert tables.scales == (1.0,) * 4 and len(tables.slopes) == 4


@pytest.mark.parametrize("change, field, words", [
    ({"mach": [2, 3, 3, 8, 12, 16, 20, 25, 30]}, "aerodynamics.mach[2]", "increasing"),
    ({"mach": [2, 3, 5, 4, 12, 16, 20, 25, 30]}, "aerodynamics.mach[3]", "row 4 of 9"),
    ({"mach": [-1, 3, 5, 8, 12, 16, 20, 25, 30]}, "aerodynamics.mach[0]", ">= 0"),
    ({"mach": [2]}, "aerodynamics.mach", "2 to"),
    ({"mach": "2, 3"}, "aerodynamics.mach", "array"),
    ({"static_margin": ["0.14 ft"] * 8}, "aerodynamics.static_margin", "one per Mach"),
    ({"static_margin": ["0.14 ft"] * 4 + ["-0.1 ft"] + ["0.2 ft"] * 4},
     "aerodynamics.static_margin[4]", "mach = 12"),
    ({"static_margin": ["0.14 ft"] * 4 + ["0.1 kg"] + ["0.2 ft"] * 4},
     "aerodynamics.static_margin[4]", "length"),
    ({"normal_force_slope": [1.6] * 8 + [0.0]}, "aerodynamics.normal_force_slope[8]",
     "positive"),
    ({"axial_force_coefficient": [0.1] * 8 + [-0.01]},
     "aerodynamics.axial_force_coefficient[8]", ">= 0"),
    ({"axial_force_coefficient": [0.1] * 8 + ["nan"]},
     "aerodynamics.axial_force_coefficient[8]", ""),
    ({"lift_slope": [1.0] * 9}, "aerodynamics.lift_slope", "unknown key"),
])
def test_bad_tables_are_refused_naming_the_field_and_row(change, field, words):
    exc = refused(case_data(dict(TABLES, **change)))
    assert exc.field == field and words in exc.allowed and exc.source == "case.toml", exc


def test_the_value_is_shown_as_written():
    exc = refused(case_data(dict(TABLES, static_margin=["0.14 ft"] * 8 + ["-2 in"])))
    assert exc.value == "-2 in"


def test_a_section_needs_mach_and_a_coefficient():
    assert refused(case_data({"static_margin": ["0.2 ft"] * 2})).field == "aerodynamics.mach"
    assert refused(case_data({"mach": [2, 30]})).field == "aerodynamics"


def test_the_exponential_atmosphere_needs_a_temperature_for_tables():
    exponential = {"model": "exponential", "density": "1.2 kg/m**3", "scale_height": "7 km"}
    exc = refused(case_data(atmosphere=exponential))
    assert exc.field == "atmosphere.temperature"
    case = case_from_dict(case_data(atmosphere=dict(exponential, temperature="240 K")))
    assert case.atmosphere.temperature_k == 240.0
    assert refused(case_data(atmosphere=dict(exponential, temperature="-300 degC"))).field \
        == "atmosphere.temperature"
    us76 = refused(case_data(atmosphere={"model": "us76", "temperature": "240 K"}))
    assert us76.field == "atmosphere.temperature"


def test_study_fields_scale_a_column_and_refuse_the_replaced_constant():
    case = case_from_dict(case_data())
    assert "aerodynamics.static_margin_scale" in STUDY_FIELDS
    assert nominal_value(case, "aerodynamics.static_margin_scale") == 1.0
    scaled = apply_values(case, {"aerodynamics.static_margin_scale": 1.1})
    assert scaled.aerodynamics.scale_of("static_margin") == 1.1
    assert scaled.aerodynamics.coefficients_at(30.0)["static_margin"] == pytest.approx(
        1.1 * 0.2 * FOOT)
    assert case.aerodynamics.scale_of("static_margin") == 1.0  # the nominal is untouched
    with pytest.raises(CaseError, match="static_margin_scale"):
        apply_values(case, {"vehicle.static_margin": 0.07})
    with pytest.raises(CaseError) as info:
        apply_values(case, {"aerodynamics.static_margin_scale": -1.0})
    assert info.value.field == "aerodynamics.static_margin_scale"
    partial = case_from_dict(case_data({"mach": [2, 30], "static_margin": ["0.2 ft"] * 2}))
    with pytest.raises(CaseError, match="no such column"):
        apply_values(partial, {"aerodynamics.normal_force_slope_scale": 1.1})


def test_tables_are_hashable_values():
    a = MachTables((2, 30), ("static_margin",), ((0.06, 0.06),))
    b = MachTables((2.0, 30.0), ("static_margin",), ((0.06, 0.06),))
    assert a == b and hash(a) == hash(b) and a.with_scale("static_margin", 2.0) != a
