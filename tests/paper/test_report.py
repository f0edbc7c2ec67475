"""The report: its numbers table agrees with the paper's print and with itself, and it says
which of Table 1's numbers were fitted and which are predictions."""

import math
import re

import pytest

from rvcomp import paper
from rvcomp.units import KILOFOOT

from .printed import SCALE_HEIGHT_KFT, TABLE1, deflection_density

# The paper's values as the report must show them (in the paper's units).
PRINTED_IN_REPORT = {
    "K (Eq. 21, H = 20 kft)": 1.68, "V̄− from Eq. 23": -2.90,
    "average v of the exact solution (Fig. 7)": -2.60, "V̄− from the corrected Ḡ": -2.59,
    "V̄− from Eq. 26": -2.75, "b (Eq. B4, C_mq + C_mα̇ = −5)": 2.05e-4,
    "Ḡ, negative precession, Eq. 22 (Figs. 6, A15)": -2.0,
    "v at the first inflection point (Eq. A13)": -2.0, "Ḡ with the Eq. 25 factor, K = 1.68": -1.78,
    "lead angle λ of the deflection over the misalignment plane": -90.0,
    **{f"Table 1 h_1 at K = {k:g}": h1 for k, h1, _ in TABLE1},
    **{f"Table 1 CR/θ_0 at K = {k:g}": cr for k, _, cr in TABLE1},
}


@pytest.fixture(scope="module")
def text(rep):
    return paper.report_markdown(rep)


def _numbers_rows(text):
    """{quantity: (paper, rvcomp, difference, unit, note)} of the report's first table."""
    rows = {}
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if len(cells) == 6 and cells[0] not in ("quantity", "---"):
            difference = float(cells[3].split(" (")[0])
            rows[cells[0]] = (float(cells[1]), float(cells[2]), difference, cells[4], cells[5])
    return rows


def test_every_number_is_in_the_table_with_the_printed_value(rep, text):
    rows = _numbers_rows(text)
    assert set(rows) == {n.name for n in rep.numbers}
    for name, printed in PRINTED_IN_REPORT.items():
        assert rows[name][0] == pytest.approx(printed, rel=1e-9), name


def test_difference_column_is_rvcomp_minus_paper(text):
    # As printed (4 significant digits, difference to 3): the shown columns' difference
    # agrees with the shown difference to the rounding of the rvcomp column.
    for name, (ours_paper, ours, difference, _, _) in _numbers_rows(text).items():
        rounding = 10 ** (math.floor(math.log10(abs(ours))) - 3) if ours else 0
        assert ours - ours_paper == pytest.approx(difference, abs=rounding + 1e-3 * abs(
            difference) + 1e-12), name


def test_table1_rows_say_fitted_or_predicted(text):
    rows = _numbers_rows(text)
    for k, _, _ in TABLE1:
        assert rows[f"Table 1 h_1 at K = {k:g}"][4].startswith("fitted:")
        assert rows[f"Table 1 CR/θ_0 at K = {k:g}"][4].startswith("predicted:")
    assert "What is fitted and what is predicted" in text


def test_the_predicted_spacing_quoted_is_eqs_28_29_solved_again(paper_case, text):
    h = SCALE_HEIGHT_KFT * KILOFOOT
    rho8 = deflection_density(8.0, paper_case, h)
    expected = [f"{h * math.log(rho8 / deflection_density(k, paper_case, h)) / KILOFOOT:.1f}"
                for k, _, _ in TABLE1[:-1]]
    match = re.search(r"h_1\(K\) − h_1\(8\).*?rvcomp ([\d., ]+) kft against the paper's "
                      r"([\d., ]+) kft", text)
    assert match, "the spacing of Table 1's rows is not reported"
    assert match.group(1).split(", ") == expected
    assert match.group(2).split(", ") == [f"{h1 - TABLE1[-1][1]:g}" for _, h1, _ in TABLE1[:-1]]


def test_table1_markdown_rows(rep, text):
    # The paper's columns as printed, then the implied-ρ_0 reading, each to 0.1.
    for (k, h1, cr), row in zip(TABLE1, rep.tables["implied"]["rows"], strict=True):
        assert (f"| {k:g} | {h1:g} | {cr:g} | {row['h1_m'] / KILOFOOT:.1f} | "
                f"{row['cr_per_theta0_m_per_rad'] / 0.3048:.1f} |") in text


def test_report_lists_the_files_written(rep, text):
    assert "## Files" not in text     # nothing written yet
    rep_with_files = paper.PaperReproduction(**{**rep.__dict__, "files": ["/x/fig4.png"]})
    assert paper.report_markdown(rep_with_files).endswith("## Files\n\n* `fig4.png`\n")


def test_eq28_verdict_measures_from_the_form_it_names(rep, text):
    # The simulated quarter cycle (237.56 kft) against Eq. 30 corrected (239.93 kft) is
    # 2.37 kft; 2.50 kft is the distance to the US76 altitude of the corrected ρ_1 (240.06).
    q28 = rep.eq28
    sim = q28["simulated_quarter_cycle_altitude_m"]
    to_eq30 = (q28["h1_corrected_m"] - sim) / KILOFOOT
    to_us76 = (q28["h1_corrected_us76_m"] - sim) / KILOFOOT
    assert to_eq30 == pytest.approx(2.37, abs=0.005)
    assert f"{to_eq30:.2f} kft from the corrected Eq. 30 ({to_us76:.2f} kft from the US76 " \
        "altitude of the corrected ρ_1)" in text


def test_every_k_printed_names_its_scale_height(rep, paper_case, text, capsys):
    # K = 2 H p_r/(u_0 sin γ) (Eq. 21), by hand: p_r = p I_x/I... through the theory's p_r,
    # with the paper's H = 20 kft and with the H simulate fits over the deflection band.
    from rvcomp import theory
    from rvcomp.cli import main

    e = paper_case.entry
    p_r = abs(theory.case_reduced_roll_rate(paper_case))

    def k_of(h):
        return 2 * h * p_r / (e.speed * math.sin(e.flight_path_angle))

    k_paper_h = k_of(SCALE_HEIGHT_KFT * KILOFOOT)
    k_fitted = k_of(rep.result.scale_height)
    assert f"**K = {k_paper_h:.3f} with the paper's H = 20 kft**" in text
    assert f"**K = {k_fitted:.3f} with H = {rep.result.scale_height / KILOFOOT:.2f} kft fitted" \
        in text
    assert round(k_paper_h, 3) != round(k_fitted, 3)      # 1.676 and 1.684: two K, two H
    # Every other 3-decimal K of the report is one of the two, said with its H (just before
    # it, as the numbers table's note does, or just after).
    for match in re.finditer(r"K = (\d\.\d{3})", text):
        assert float(match.group(1)) in (round(k_paper_h, 3), round(k_fitted, 3))
        assert "H = " in text[match.end():match.end() + 24] or \
            "H fitted" in text[max(match.start() - 90, 0):match.start()]
    # simulate prints the fitted one, named the same way.
    assert main(["simulate"]) == 0
    out = capsys.readouterr().out
    assert f"K = {k_fitted:.3f} (Eq. 21 with H = " in out and "fitted over the deflection band" \
        in out
