"""The paper reproduced: its numbers, Table 1, the implied density, Eq. 28, the report."""

import json
import math

import numpy as np
import pytest

from rvcomp import paper, theory

from .conftest import FT, KFT


@pytest.fixture(scope="module")
def rep(paper_case, paper_result):
    return paper.reproduce_paper(paper_case, paper_result)


@pytest.mark.parametrize("name, tolerance", [
    ("K (Eq. 21", 0.005),
    ("V̄− from Eq. 23", 0.005 * FT),
    ("V̄− from Eq. 26", 0.005 * FT),
    ("Ḡ with the Eq. 25 factor", 0.02),
    ("V̄− from the corrected", 0.03 * FT),
    ("average v of the exact solution", 0.03 * FT),
    ("Ḡ, negative precession", 0.05),
])
def test_paper_numbers_reproduced(rep, name, tolerance):
    n = rep.number(name)
    assert abs(n.difference) <= tolerance, (n.name, n.paper, n.rvcomp)


def test_b_within_one_percent(rep):
    assert rep.number("b (Eq. B4").relative_difference == pytest.approx(0.0, abs=0.01)


def test_deflection_plane_leads_by_about_90_deg(rep):
    assert math.degrees(rep.deflection_plane["lead_simulation_rad"]) == pytest.approx(90, abs=5)
    assert math.degrees(rep.deflection_plane["lead_closed_form_rad"]) == pytest.approx(90, abs=10)


def test_first_inflection_value_is_reported_honestly(rep):
    # Eq. A13's −2 is a large-K estimate; at K = 1.68 the first inflection value is not −2.
    n = rep.number("v at the first inflection point")
    assert n.rvcomp < -2.3
    assert n.rvcomp == pytest.approx(theory.dispersion_integral_inflection_points(1.68, count=1)[
        1][0].real, rel=1e-12)


def test_table1_with_the_implied_density(rep):
    rows = rep.tables["implied"]["rows"]
    for (k, h1, cr), row in zip(paper.PAPER_TABLE1, rows):
        assert row["K"] == k
        assert abs(row["h1_m"] / KFT - h1) <= 1.0, (k, row["h1_m"] / KFT)
        assert row["cr_per_theta0_m_per_rad"] / FT == pytest.approx(cr, rel=0.01)


def test_implied_density_is_pinned_by_the_rows(rep):
    rd = rep.reference_density
    per_row = np.array(rd["per_row_eq28_corrected_kg_m3"])
    # Each row alone gives ρ_0 within what rounding h_1 to 1 kft (and Eq. 29's ≈) allows.
    assert np.all(np.abs(per_row / rd["implied_eq28_corrected_kg_m3"] - 1) < 0.04)
    # Only ρ_0/c is pinned: the printed Eq. 28 reading is exactly half.
    assert rd["implied_eq28_printed_kg_m3"] == pytest.approx(
        rd["implied_eq28_corrected_kg_m3"] / 2, rel=1e-12)
    # The CR/θ_0 column fixes H = 20 kft.
    np.testing.assert_allclose(np.array(rd["scale_height_per_row_m"]) / KFT, 20.0, rtol=0.005)
    # It is not the US 1976 density at 300 kft in either reading.
    assert abs(rd["us76_at_entry_kg_m3"] / rd["implied_eq28_corrected_kg_m3"] - 1) > 0.2
    assert abs(rd["us76_at_entry_kg_m3"] / rd["implied_eq28_printed_kg_m3"] - 1) > 0.2


def test_table1_with_the_us76_density_is_shifted_by_h_ln_ratio(rep):
    rd = rep.reference_density
    shift = paper.PAPER_SCALE_HEIGHT * math.log(rd["us76_at_entry_kg_m3"]
                                                / rd["implied_eq28_corrected_kg_m3"])
    for implied, us76 in zip(rep.tables["implied"]["rows"], rep.tables["us76"]["rows"]):
        assert us76["h1_m"] - implied["h1_m"] == pytest.approx(shift, rel=1e-9)
    for corrected, printed in zip(rep.tables["us76"]["rows"], rep.tables["us76_printed"]["rows"]):
        assert printed["h1_m"] - corrected["h1_m"] == pytest.approx(
            paper.PAPER_SCALE_HEIGHT * math.log(2), rel=1e-9)


def test_simulation_settles_the_eq28_factor(rep):
    q = rep.eq28
    sim = q["simulated_quarter_cycle_altitude_m"]
    assert abs(sim - q["h1_corrected_us76_m"]) < 5 * KFT
    assert abs(sim - q["h1_printed_m"]) > 10 * KFT
    assert q["h1_shift_m"] == pytest.approx(q["scale_height_m"] * math.log(2), rel=1e-9)


def test_figure4_agreement_quantified(rep):
    neg = rep.figure4["negative"]
    assert neg["max_theta_difference_over_theta0"] < 0.02
    assert neg["max_rate_relative_difference"] < 0.08


def test_simulation_and_closed_form_agree_as_the_paper_says(rep):
    x = rep.explanation
    sim = x["simulation_mean_all_cycles_m_s"][0]
    assert x["closed_form_corrected_m_s"][0] == pytest.approx(sim, abs=0.03 * FT)
    assert x["eq23_over_simulation"] > 1.05  # Eq. 23 is the 'small discrepancy' high
    assert x["entry_xi"] > 0


def test_report_lists_every_paper_number(rep):
    text = paper.report_markdown(rep)
    for n in rep.numbers:
        assert n.name in text
    for k, h1, cr in paper.PAPER_TABLE1:
        assert f"| {k:g} | {h1:g} | {cr:g} |" in text
    for value in ("1.68", "-2.9", "-2.6", "-1.78", "-2.59", "-2.75", "2.050e-04", "90"):
        assert value in text
    assert "ρ_0 = " in text and "H ln 2" in text


def test_write_paper(tmp_path, rep):
    out = paper.write_paper(tmp_path / "p", rep)
    names = {f.name for f in out.files}
    assert names == set(paper.FIGURES) | {"report.md", "paper.json"}
    for name in paper.FIGURES:
        data = (tmp_path / "p" / name).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 30_000
    assert (tmp_path / "p" / "report.md").read_text() == paper.report_markdown(out)
    data = json.loads((tmp_path / "p" / "paper.json").read_text())
    assert data["table1"][0].keys() >= {"K", "h1_m", "cr_per_theta0_m_per_rad"}
