"""Table 1: what the fit of ρ_0 to the printed h_1 leaves unfitted (the spacing of the rows,
the CR/θ_0 column), checked against the print and against Eqs. 28-31 solved again here."""

import math

import numpy as np
import pytest

from rvcomp import paper
from rvcomp.units import FOOT, KILOFOOT

from .printed import SCALE_HEIGHT_KFT, TABLE1, deflection_density, quarter_cycle_x

H = SCALE_HEIGHT_KFT * KILOFOOT


def test_table1_is_typed_in_as_printed():
    assert paper.PAPER_TABLE1 == TABLE1
    assert paper.PAPER_SCALE_HEIGHT == pytest.approx(H, rel=1e-15)


def test_quarter_cycle_x_against_eq29(rep):
    # Eq. 29 solved here by bisection; measured gap 1.6e-13 (K = 8).
    for (k, _, _), row in zip(TABLE1, rep.tables["implied"]["rows"], strict=True):
        assert row["x1"] == pytest.approx(quarter_cycle_x(k), rel=1e-11)


def test_row_spacing_is_predicted(paper_case, rep):
    # h_1(K) − h_1(8) = H ln[ρ_1(8)/ρ_1(K)] does not depend on ρ_0, so the fit of ρ_0 to the
    # printed h_1 does not touch it. Against Eqs. 28-29 solved here: measured 1e-11 kft.
    # Against the print: measured 1.03 kft (K = 0.5: 41.97 against 264 − 221 = 43); the
    # print's two roundings allow ±1 kft; allowed 1.2 kft.
    rho8 = deflection_density(8.0, paper_case, H)
    for key in ("implied", "us76", "us76_printed"):
        rows = rep.tables[key]["rows"]
        for (k, h1, _), row in zip(TABLE1[:-1], rows[:-1], strict=True):
            spacing = (row["h1_m"] - rows[-1]["h1_m"]) / KILOFOOT
            independent = H * math.log(rho8 / deflection_density(k, paper_case, H)) / KILOFOOT
            assert spacing == pytest.approx(independent, abs=1e-6), (key, k)
            assert abs(spacing - (h1 - TABLE1[-1][1])) < 1.2, (key, k, spacing)


def test_cross_range_column_is_predicted(rep):
    # Eq. 31 with the paper's H = 20 kft; nothing is fitted to this column. Measured: within
    # 0.34 % of the print (K = 2, the row whose CR/θ_0 belongs to h_1 = 246.0 kft, not the
    # printed 245); allowed 0.4 %.
    for (k, _, cr), row in zip(TABLE1, rep.tables["implied"]["rows"], strict=True):
        assert row["cr_per_theta0_m_per_rad"] / FOOT == pytest.approx(cr, rel=0.004), k


def test_cross_range_column_fixes_the_papers_scale_height(rep):
    # Each printed row gives H = I K h_1/(m x_st CR/θ_0) (Eq. 31): measured 19.92 to 20.02 kft
    # against the paper's stated 20 kft (0.41 %); allowed 0.5 %.
    per_row = np.array(rep.reference_density["scale_height_per_row_m"]) / KILOFOOT
    np.testing.assert_allclose(per_row, SCALE_HEIGHT_KFT, rtol=0.005)


@pytest.mark.parametrize("key, factor", [("implied_eq28_corrected_kg_m3", 2.0),
                                         ("implied_eq28_printed_kg_m3", 1.0)])
def test_implied_reference_density_solved_again(paper_case, rep, key, factor):
    # ρ_0 = ρ_1 exp[−(h_0 − h_1)/H] for each printed h_1 (Eq. 30 solved for ρ_0), ρ_1 from
    # Eqs. 28-29 solved here; their geometric mean. Measured gap 1e-13 relative.
    h0 = paper_case.entry.altitude
    per_row = [deflection_density(k, paper_case, H, factor) * math.exp(-(h0 - h1 * KILOFOOT) / H)
               for k, h1, _ in TABLE1]
    combined = math.exp(np.mean(np.log(per_row)))
    assert rep.reference_density[key] == pytest.approx(combined, rel=1e-9)
    # It is not the case atmosphere's (US 1976) density at 300 kft in either reading:
    # measured ratios 0.68 and 1.36.
    assert abs(rep.reference_density["us76_at_entry_kg_m3"] / combined - 1) > 0.2


def test_implied_density_is_pinned_by_every_row(rep):
    # Each row alone gives ρ_0 within what rounding h_1 to 1 kft (±2.5 %) and Eq. 29's ≈
    # allow: measured +2.9 % (K = 0.5) at most; allowed 3.5 %.
    rd = rep.reference_density
    per_row = np.array(rd["per_row_eq28_corrected_kg_m3"])
    assert np.all(np.abs(per_row / rd["implied_eq28_corrected_kg_m3"] - 1) < 0.035)


def test_a_new_reference_density_shifts_every_h1_alike(rep):
    # Eq. 30 is h_0 − H ln(ρ_1/ρ_0): another ρ_0 moves every row by H ln(ρ_0′/ρ_0), the
    # printed Eq. 28 (half the ρ_1) by H ln 2.
    rd = rep.reference_density
    shift = H * math.log(rd["us76_at_entry_kg_m3"] / rd["implied_eq28_corrected_kg_m3"])
    for implied, us76 in zip(rep.tables["implied"]["rows"], rep.tables["us76"]["rows"],
                             strict=True):
        assert us76["h1_m"] - implied["h1_m"] == pytest.approx(shift, rel=1e-9)
    for corrected, printed in zip(rep.tables["us76"]["rows"], rep.tables["us76_printed"]["rows"],
                                  strict=True):
        assert printed["h1_m"] - corrected["h1_m"] == pytest.approx(H * math.log(2), rel=1e-9)


def test_inverted_atmosphere_reaches_rho1_at_h1(paper_case, rep):
    # The 'US76 inverted' column: the case atmosphere's density at each h_1 is ρ_1 of Eq. 28
    # (solved here). Measured 3e-15 relative; allowed 1e-9.
    for (k, _, _), row in zip(TABLE1, rep.tables["us76_atmosphere"]["rows"], strict=True):
        density = float(paper_case.atmosphere.density(row["h1_m"]))
        assert density == pytest.approx(deflection_density(k, paper_case, H), rel=1e-9), k
