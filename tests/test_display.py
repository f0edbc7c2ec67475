"""The display layer: unit systems, roles and number formatting (rvcomp.display)."""

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from rvcomp import display, paper_case
from rvcomp.case import loads_case, paper_case_path
from rvcomp.errors import CaseError
from rvcomp.units import FOOT


def test_the_paper_case_is_shown_in_english_units_and_si_on_request():
    case = paper_case()
    assert display.case_unit_system(case) == "english"
    assert display.display_units(case).unit("altitude") == "kft"
    assert display.display_units(case, "si").unit("altitude") == "km"
    assert display.display_units(case, "english").unit("velocity") == "ft/s"


def test_a_case_written_in_si_is_shown_in_si():
    text = paper_case_path().read_text().replace('"300 kft"', '"91.44 km"')
    case = loads_case(text)
    assert display.case_unit_system(case) == "si"
    assert display.display_units(case).unit("length") == "m"


def test_an_unknown_unit_system_names_the_option_and_the_choices():
    with pytest.raises(CaseError, match=r'--units = "imperial".*case, si, english'):
        display.display_units(paper_case(), "imperial")


def test_english_conversions_use_the_international_foot():
    u = display.ENGLISH_UNITS
    assert u.convert(FOOT, "length") == pytest.approx(1.0, rel=1e-15)
    assert u.convert(1000 * FOOT, "altitude") == pytest.approx(1.0, rel=1e-15)
    assert display.SI_UNITS.convert(2 * math.pi, "angular_rate") == pytest.approx(1.0, rel=1e-15)


def test_rounding_residue_is_zero_without_a_sign():
    u = display.ENGLISH_UNITS
    assert display.format_quantity(-3.29e-20, "length", u, signed=True) == "0 ft"
    assert display.format_quantity(-0.0, "velocity", u, signed=True) == "0 ft/s"
    assert display.format_quantity(1e-9, "length", u, scale=1e4) == "0 ft"
    assert display.format_quantity(-18.43 * FOOT, "length", u, signed=True) == "-18.43 ft"
    assert display.format_quantity(18.43 * FOOT, "length", u, signed=True) == "+18.43 ft"


def test_a_large_length_is_shown_in_the_larger_unit():
    assert display.format_quantity(5.012e5 * FOOT, "length", display.ENGLISH_UNITS) == "501.2 kft"
    assert display.format_quantity(1.5e5, "length", display.SI_UNITS) == "150 km"
    assert display.format_quantity(9999.0, "length", display.SI_UNITS) == "9999 m"


@given(st.floats(allow_nan=False, allow_infinity=False, min_value=-1e30, max_value=1e30),
       st.integers(1, 8), st.booleans())
def test_a_formatted_number_is_never_a_signed_zero_and_reads_back(value, digits, signed):
    text = display.format_number(value, digits, signed)
    assert text not in ("-0", "+0")
    # %g rounds to `digits` significant digits: half a unit in the last place at most.
    assert abs(float(text) - value) <= 0.5 * abs(value) * 10.0 ** (1 - digits) + 1e-300
    assert text.startswith("+") == (signed and float(text) > 0)


@given(st.floats(-100.0, 100.0))
def test_an_axis_orientation_is_one_half_turn_whatever_direction_is_given(angle):
    a = display.axis_orientation_deg(angle)
    assert -90.0 < a <= 90.0
    b = display.axis_orientation_deg(angle + math.pi)
    assert b == pytest.approx(a, abs=1e-9) or abs(a - b) == pytest.approx(180.0, abs=1e-9)


def test_table_columns_are_aligned_to_the_widest_cell():
    text = display.format_table(["cycle", "v"], [["1", "-2.605 ft/s"], ["12", "0 ft/s"]])
    lines = text.splitlines()
    assert len({len(line) for line in lines}) == 1
    with pytest.raises(ValueError, match="2 columns"):
        display.format_table(["a", "b"], [["1"]])


def test_a_table_aligns_names_left_and_numbers_right():
    rows = [["speed", "+0.001619", "ft/(ft/s)"], ["roll_rate", "-3.273", "ft"]]
    text = display.format_table(["parameter", "downrange", "unit"], rows, align="lrl")
    assert text.splitlines() == ["  parameter  downrange  unit",
                                 "  speed      +0.001619  ft/(ft/s)",
                                 "  roll_rate     -3.273  ft"]
    with pytest.raises(ValueError, match="align"):
        display.format_table(["a", "b"], [["1", "2"]], align="l")
