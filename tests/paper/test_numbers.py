"""PaperNumber: the difference, the relative difference and the paper's display units."""

import math

import pytest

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
