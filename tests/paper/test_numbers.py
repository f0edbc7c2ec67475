"""PaperNumber: the difference, the relative difference and the paper's display units."""

import math

import pytest

from rvcomp import paper
from rvcomp.display import ENGLISH_UNITS, SI_UNITS
from rvcomp.paper import PaperNumber


def test_difference_and_relative_difference():
    n = PaperNumber("V̄−", paper=-2.0, rvcomp=-1.5, unit="m/s", display_unit="ft/s")
    assert n.difference == 0.5
    assert n.relative_difference == 0.25
    assert math.isnan(PaperNumber("zero", 0.0, 1.0, "", "").relative_difference)


def test_display_converts_si_to_the_papers_unit():
    # 1 ft = 0.3048 m exactly; 1 kft = 304.8 m; π rad = 180 deg.
    assert PaperNumber("v", 0.0, 0.0, "m/s", "ft/s").display(0.3048) == pytest.approx(1.0,
                                                                                    rel=1e-12)
    assert PaperNumber("h", 0.0, 0.0, "m", "kft").display(3048.0) == pytest.approx(10.0,
                                                                                 rel=1e-12)
    assert PaperNumber("a", 0.0, 0.0, "rad", "deg").display(math.pi) == pytest.approx(180.0,
                                                                                    rel=1e-12)
    assert PaperNumber("K", 0.0, 0.0, "", "").display(1.68) == 1.68


def test_to_dict_holds_both_values_and_the_differences():
    data = PaperNumber("b", 2.0e-4, 2.1e-4, "", "", "note").to_dict()
    assert data == {"name": "b", "paper": 2.0e-4, "rvcomp": 2.1e-4, "unit": "",
                    "difference": pytest.approx(1e-5), "relative_difference": pytest.approx(0.05),
                    "note": "note"}


def test_significant_keeps_the_digits_it_is_given():
    assert paper.significant(-2.60 * 0.3048, 3) == "-0.792"
    assert paper.significant(13 * 0.3048, 2) == "4.0"      # trailing zero kept
    assert paper.significant(43 * 0.3048, 2) == "13"
    assert paper.significant(2.05e-4, 3) == "0.000205"
    assert paper.significant(-0.0, 3) == "0"


def test_paper_text_is_the_converted_print_only_in_another_unit():
    v = PaperNumber("v", -2.60 * 0.3048, 0.0, "m/s", "ft/s", role="velocity")
    assert v.paper_text(ENGLISH_UNITS) is None and not v.is_converted()
    assert v.paper_text(SI_UNITS) == "-0.792" and v.shown_unit(SI_UNITS) == "m/s"
    assert v.shown(v.paper) == pytest.approx(-2.60, rel=1e-12)
    h = PaperNumber("h", 264 * 304.8, 0.0, "m", "kft", role="altitude")
    assert h.paper_text(SI_UNITS) == "80.5"
    k = PaperNumber("K", 1.68, 1.676, "", "")
    assert k.paper_text(SI_UNITS) is None and k.shown(1.68, SI_UNITS) == 1.68
