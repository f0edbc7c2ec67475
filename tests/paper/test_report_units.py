"""The report in another unit system (``--units``): every physical number converted, the
paper's own values with the digits it printed them with, the default left as the paper's."""

import re

import pytest

from rvcomp import paper
from rvcomp.display import ENGLISH_UNITS, SI_UNITS

from .printed import TABLE1

#: A foot unit as a token (ft, kft, ft/s, ft/rad), not inside a word ("left").
FOOT_TOKEN = re.compile(r"(?<![A-Za-z])k?ft\b")
# The foot, independently of rvcomp.units: exact by definition (1959).
FOOT_M = 0.3048


@pytest.fixture(scope="module")
def english(rep):
    return paper.report_markdown(rep)


@pytest.fixture(scope="module")
def si(rep):
    return paper.report_markdown(rep, SI_UNITS)


def _rows(text):
    """{quantity: (paper cell, rvcomp, unit)} of the report's first table."""
    rows = {}
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if len(cells) == 6 and cells[0] not in ("quantity", "---"):
            rows[cells[0]] = (cells[1], float(cells[2]), cells[4])
    return rows


def test_the_default_is_the_papers_english_units(rep, english):
    assert paper.report_markdown(rep, ENGLISH_UNITS) == english
    # Key lines of the report as it was before --units existed.
    assert "| V̄− from Eq. 23 | -2.9 | -2.898 |" in english
    assert "| average v of the exact solution (Fig. 7) | -2.6 | -2.599 |" in english
    assert "| Table 1 h_1 at K = 1 | 255 | 255.1 |" in english
    assert "**K = 1.676 with the paper's H = 20 kft**" in english
    assert "| K | paper h_1 [kft] | paper CR/θ_0 [ft/rad] |" in english
    assert "in the paper's units. SI values are in `paper.json`." in english
    assert "converted" not in english.split("\n\n")[1]


def test_si_report_has_no_english_unit(si):
    found = [line for line in si.splitlines()
             if FOOT_TOKEN.search(line) or re.search(r"\bslug", line)]
    assert not found, found
    assert "The paper's values are converted from its English units" in si
    assert "| K | paper h_1 [km] | paper CR/θ_0 [m/rad] |" in si


def test_si_report_shows_the_papers_values_converted_with_their_digits(si):
    rows = _rows(si)
    # The paper prints -2.60 ft/s (Fig. 7) and -2.90 ft/s (Eq. 23): 3 significant digits.
    assert rows["average v of the exact solution (Fig. 7)"][0] == f"{-2.60 * FOOT_M:.3g}"
    assert rows["average v of the exact solution (Fig. 7)"][0] == "-0.792"
    assert rows["V̄− from Eq. 23"][0] == f"{-2.90 * FOOT_M:.3g}" == "-0.884"
    assert rows["V̄− from Eq. 23"][2] == "m/s"
    for k, h1, cr in TABLE1:
        assert rows[f"Table 1 h_1 at K = {k:g}"][0] == f"{h1 * FOOT_M:.3g}"
        assert rows[f"Table 1 h_1 at K = {k:g}"][2] == "km"
        assert rows[f"Table 1 CR/θ_0 at K = {k:g}"][0] == f"{cr * FOOT_M:.3g}"
    # Dimensionless numbers and angles are the paper's as printed.
    assert rows["Ḡ with the Eq. 25 factor, K = 1.68"][0] == "-1.78"
    assert rows["lead angle λ of the deflection over the misalignment plane"][0] == "-90"
    # The names and notes' quantities too: the paper's H = 20 kft is 6.096 km.
    assert f"K (Eq. 21, H = {20 * FOOT_M:.4g} km)" in rows


def test_si_and_english_rvcomp_columns_are_one_value(english, si):
    # rvcomp's value converted by the test's own factor: the two columns are printed to 4
    # significant digits, so they agree to the rounding of both (5e-4 relative, plus margin).
    factor = {"ft/s": ("m/s", FOOT_M), "kft": ("km", FOOT_M), "ft/rad": ("m/rad", FOOT_M),
              "-": ("-", 1.0), "deg": ("deg", 1.0)}
    rows_si = {name: row for name, row in _rows(si).items()}
    for name, (_, ours, unit) in _rows(english).items():
        si_unit, scale = factor[unit]
        name_si = name.replace("H = 20 kft", f"H = {20 * FOOT_M:.4g} km")
        _, ours_si, unit_si = rows_si[name_si]
        assert unit_si == si_unit, name
        assert ours_si == pytest.approx(ours * scale, rel=1.2e-3), name


def test_si_prose_keeps_the_resolution_of_the_english_figures(si):
    # 0.1 kft is 0.03 km: a figure with one decimal in kft has two in km.
    table = [line for line in si.splitlines() if line.startswith("| 1 |")][0]
    cells = table.strip("|").split("|")
    assert re.fullmatch(r" \d+\.\d\d ", cells[3]), cells
    assert re.search(r"v̄ = -0\.\d{4} m/s", si)
