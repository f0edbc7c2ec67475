"""reproduce_paper against the paper's printed numbers and against the paper's equations
solved again here (tests/paper/printed.py), never against rvcomp's own constants."""

import math

import numpy as np
import pytest

from rvcomp.units import FOOT, KILOFOOT

from .printed import first_inflection_value, theta_exact_negative

# name start, the value the paper prints (in SI), tolerance on rvcomp − paper (SI).
# Each tolerance is the measured gap plus a stated margin, or the rounding of the print
# where that is larger.
PRINTED = [
    # measured −0.0045; the print rounds to ±0.005
    ("K (Eq. 21", 1.68, 0.005),
    # measured +0.0019 ft/s; the print rounds to ±0.005 ft/s
    ("V̄− from Eq. 23", -2.90 * FOOT, 0.005 * FOOT),
    # measured +0.0014 ft/s (CVODES); print rounding ±0.005 ft/s
    ("average v of the exact solution", -2.60 * FOOT, 0.005 * FOOT),
    # measured +0.036 (the paper's −2.0 is a large-K value); margin 0.009
    ("Ḡ, negative precession", -2.0, 0.045),
    # measured −0.0050; print rounding ±0.005, margin 0.001
    ("Ḡ with the Eq. 25 factor", -1.78, 0.006),
    # measured +0.0035 ft/s; print rounding ±0.005 ft/s
    ("V̄− from the corrected", -2.59 * FOOT, 0.005 * FOOT),
    # measured +0.0044 ft/s; print rounding ±0.005 ft/s
    ("V̄− from Eq. 26", -2.75 * FOOT, 0.005 * FOOT),
    # measured +4.7e-7 (0.23 %); print rounding ±5e-7
    ("b (Eq. B4", 2.05e-4, 5e-7),
    # λ (docs/frames.md): measured −92.86 deg against the paper's "about 90 deg" ahead in the
    # sense of the negative precession, λ = −90 deg; margin 0.64 deg
    ("lead angle λ of the deflection", -math.pi / 2, math.radians(3.5)),
]


@pytest.mark.parametrize("name, printed, tolerance", PRINTED, ids=[p[0] for p in PRINTED])
def test_stated_numbers_against_the_print(rep, name, printed, tolerance):
    n = rep.number(name)
    assert n.paper == pytest.approx(printed, rel=1e-12), "the paper's value is mistyped"
    assert abs(n.rvcomp - printed) <= tolerance, (n.name, n.rvcomp, printed)


def test_eq23_and_eq26_against_their_formulas(paper_case, rep):
    # Eq. 23: V̄− = −I_x p θ_0/(m x_st); Eq. 26 multiplies by (1 − C_A/C_Nα). Measured: exact.
    v, e = paper_case.vehicle, paper_case.entry
    eq23 = -v.roll_inertia * e.roll_rate * e.angle_of_attack / (v.mass * v.static_margin)
    assert rep.number("V̄− from Eq. 23").rvcomp == pytest.approx(eq23, rel=1e-12)
    assert rep.number("V̄− from Eq. 26").rvcomp == pytest.approx(
        eq23 * (1 - v.axial_force_coefficient / v.normal_force_slope), rel=1e-12)


def test_k_against_eq21(paper_case, rep):
    # K = 2 H p_r/(u sin γ) with p_r = (I_x/I) p/2 and H = 20 kft. Measured: exact.
    v, e = paper_case.vehicle, paper_case.entry
    reduced = v.roll_inertia / v.transverse_inertia * e.roll_rate / 2
    k = 2 * 20 * KILOFOOT * reduced / (e.speed * math.sin(e.flight_path_angle))
    assert rep.number("K (Eq. 21").rvcomp == pytest.approx(k, rel=1e-12)


def test_first_inflection_value_by_quadrature(rep):
    # Eq. A13's −2 is a large-K estimate; at K = 1.68 the first zero of v″ (Eq. A3, solved and
    # integrated here with scipy) gives −2.4678. Measured gap 4e-16 relative; allowed 1e-9.
    y1, value = first_inflection_value(1.68)
    assert rep.averages["inflection_points_plain"]["x"][0] - 1 == pytest.approx(y1, rel=1e-9)
    assert rep.number("v at the first inflection point").rvcomp == pytest.approx(value, rel=1e-9)
    assert value < -2.4   # so the paper's −2 is not this value


def test_figure4_largest_differences_by_an_independent_solution_of_eq9(rep):
    theta0 = math.radians(60.0)
    neg = rep.figure4["negative"]
    # At the reported ξ, Eq. 9 solved here by bisection against Eq. 10; measured 5e-16.
    xi = neg["xi_at_max_theta_difference"]
    theta = theta_exact_negative(xi, theta0)
    assert neg["max_theta_difference_over_theta0"] == pytest.approx(
        abs(theta0 * (1 + xi) ** -0.25 - theta) / theta0, rel=1e-9)
    # Eq. 8 against Eq. 11 at the reported ξ; measured 3e-15.
    xi = neg["xi_at_max_rate_difference"]
    theta = theta_exact_negative(xi, theta0)
    exact_rate = (1 - math.sqrt(1 + xi * math.cos(theta))) / math.cos(theta)
    assert neg["max_rate_relative_difference"] == pytest.approx(
        abs(1 - math.sqrt(1 + xi) - exact_rate) / abs(exact_rate), rel=1e-9)
    # And it is the largest: on an independent grid nothing exceeds it (measured: 1.4863 %
    # on the grid, 1.4864 % reported).
    grid = np.logspace(-4, 3, 300)
    on_grid = max(abs(theta0 * (1 + x) ** -0.25 - theta_exact_negative(x, theta0)) / theta0
                  for x in grid)
    assert on_grid <= neg["max_theta_difference_over_theta0"] * (1 + 1e-9)


def test_figure4_positive_rate_limit(rep):
    # As ξ → 0 Eq. 8 keeps the exoatmospheric 2 p_r/cos θ_0 and Eq. 11 gives 2 p_r: the
    # relative difference tends to 1 − cos θ_0 = 0.5. Measured at ξ = 1e-4: 1.1e-5 below.
    assert rep.figure4["positive"]["max_rate_relative_difference"] == pytest.approx(
        1 - math.cos(math.radians(60.0)), abs=2e-5)


def test_simulation_settles_the_eq28_factor(rep):
    # The exact lift vector completes its quarter cycle 2.50 kft below the corrected Eq. 28's
    # h_1 (allowed 3.0 kft) and 16.3 kft below the printed one (required > 14 kft).
    q = rep.eq28
    sim = q["simulated_quarter_cycle_altitude_m"]
    assert abs(sim - q["h1_corrected_us76_m"]) < 3.0 * KILOFOOT
    assert abs(sim - q["h1_printed_m"]) > 14.0 * KILOFOOT


def test_eq23_over_the_simulation_as_printed(rep):
    # The paper's −2.90/−2.60 = 1.1154 (each print ±0.005 ft/s: ±0.0029); measured 1.1153.
    assert rep.explanation["eq23_over_simulation"] == pytest.approx(2.90 / 2.60, abs=0.003)


def test_corrected_closed_form_against_the_simulation(rep):
    # Measured: the corrected closed form (the case's K) is 0.0123 ft/s above the simulated
    # mean; allowed 0.015 ft/s.
    x = rep.explanation
    assert x["closed_form_corrected_m_s"][0] == pytest.approx(
        x["simulation_mean_all_cycles_m_s"][0], abs=0.015 * FOOT)


def test_entry_xi_from_the_case_data(paper_case, rep):
    # ξ_0 = ω²/p_r² at h_0 with ω² = C_Nα (ρu²/2) S x_st/I (Eq. 5) and p_r = (I_x/I) p/2;
    # measured: exact (0.2618).
    v, e = paper_case.vehicle, paper_case.entry
    rho = float(paper_case.atmosphere.density(e.altitude))
    omega2 = (v.normal_force_slope * rho * e.speed ** 2 / 2 * v.reference_area * v.static_margin
              / v.transverse_inertia)
    reduced = v.roll_inertia / v.transverse_inertia * e.roll_rate / 2
    assert rep.explanation["entry_xi"] == pytest.approx(omega2 / reduced ** 2, rel=1e-12)


def test_to_dict_is_si_with_the_tables(rep):
    data = rep.to_dict()
    assert [r["K"] for r in data["table1"]] == [0.5, 1.0, 2.0, 4.0, 8.0]
    assert data["table1_paper"][1]["h1_m"] == pytest.approx(255 * 304.8, rel=1e-12)
    assert set(data["table1_variants"]) == {"paper", "implied", "us76", "us76_printed",
                                            "us76_atmosphere"}
    assert {n["name"] for n in data["paper_numbers"]} == {n.name for n in rep.numbers}



def test_closed_form_deflection_plane_leads_by_about_90_deg(rep):
    # The corrected closed-form Ḡ has an imaginary part: measured λ = −96.0 deg against the
    # paper's "about 90" ahead in the sense of the negative precession (λ = −90); allowed 6.5.
    assert math.degrees(rep.deflection_plane["lead_closed_form_rad"]) == pytest.approx(-90,
                                                                                      abs=6.5)
