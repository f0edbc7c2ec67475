"""The dispersion velocity and the dispersion integral G (rvcomp.theory.dispersion).

Against scipy's adaptive quadrature of Eq. 22 written out here, the small-angle
motion integrated numerically, Appendix A's own formulas, limits, and the
paper's printed numbers.
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from rvcomp import theory
from rvcomp.models.aerodynamics import lift_coefficient_per_sin
from rvcomp.units import FOOT

from .conftest import MOTION_X

THETA0 = math.radians(20.0)
NORMAL_FORCE_SLOPE = 1.9
AXIAL_FORCE_COEFFICIENT = 0.1
A_OVER_N = AXIAL_FORCE_COEFFICIENT / NORMAL_FORCE_SLOPE


def _quad_g(x_top, k, mode, theta0=None, a=None, b=0.0, eps=theory.DEFAULT_EPSILON):
    """G by scipy's adaptive quadrature of Eq. 22 written out here, piece by piece."""
    start = 1.0 if mode == "negative" else 1.0 + eps

    def phase(x):
        if mode == "negative":
            return -k * (math.log(2) - 1 + x - math.log(1 + x))
        return k * (x - 1 + math.log(x - 1) - eps - math.log(eps))

    def integrand(x):
        factor = 1.0 if theta0 is None else math.cos(theta0 / math.sqrt(x)) - (a or 0.0)
        # The damping of the quasi-steady modes (Appendix B as re-derived, not B3's mean).
        damping = -b * (x - 1)**2 if mode == "negative" else -b * (x - 1) * (x + 3)
        return -1j * k * math.sqrt(x) * factor * math.exp(damping) * np.exp(
            1j * phase(x))

    # The positive mode spins as K ln(x − 1) near the start: split geometrically there.
    if mode == "positive":
        near = list(1.0 + eps * np.logspace(0, math.log10(1.0 / eps), 200))
        pts = near + list(np.linspace(2.0, x_top, 400)[1:]) if x_top > 2 else \
            [p for p in near if p < x_top] + [x_top]
    else:
        pts = list(np.linspace(start, x_top, 400))
    total = 0j
    for lo, hi in zip(pts[:-1], pts[1:], strict=True):
        re = quad(lambda t: integrand(t).real, lo, hi, epsabs=1e-14, epsrel=1e-13)[0]
        im = quad(lambda t: integrand(t).imag, lo, hi, epsabs=1e-14, epsrel=1e-13)[0]
        total += re + 1j * im
    return total


# --- the paper's numbers ----------------------------------------------------------------


def test_eq23_and_eq26_in_the_papers_units():
    # I_x = 1.15 slug ft², p = 2 rev/s, θ_0 = 20 deg, m = 8.703 slug, x_st = 0.2 ft as
    # printed. Measured −2.898 and −2.746 ft/s; the paper prints −2.90 and −2.75 (rounding
    # ±0.005).
    args = (1.15, 4 * math.pi, THETA0, 8.703, 0.2)
    assert theory.dispersion_velocity_eq23(*args) == pytest.approx(-2.90, abs=0.005)
    assert theory.dispersion_velocity_eq26(*args, AXIAL_FORCE_COEFFICIENT,
                                           NORMAL_FORCE_SLOPE) == pytest.approx(-2.75,
                                                                                abs=0.005)


@pytest.mark.parametrize("method", theory.AVERAGE_METHODS)
def test_corrected_average_of_g_and_velocity(paper_case, method):
    # The paper: Ḡ = −1.78 with the Eq. 25 factor at K = 1.68, hence −2.59 ft/s. Measured
    # Re Ḡ = −1.7850 (limit), −1.7848 (inflection), −1.7888 (cycle) and −2.5865, −2.5862,
    # −2.5921 ft/s: bounded by 0.01 and by the printed rounding 0.005.
    g = theory.dispersion_integral_average(1.68, "negative", method, theta0=THETA0,
                                           axial_over_normal=A_OVER_N)
    assert g.real == pytest.approx(-1.78, abs=0.01)
    v, e = paper_case.vehicle, paper_case.entry
    velocity = theory.dispersion_velocity_from_integral(g, v.roll_inertia, e.roll_rate,
                                                        e.angle_of_attack, v.mass,
                                                        v.static_margin)
    assert velocity.real / FOOT == pytest.approx(-2.59, abs=0.005)


@pytest.mark.parametrize("method", ["limit", "inflection", "cycle"])
def test_average_of_g_is_minus_two_over_k_1_to_8(method):
    # "about −2.0 for negative precession over a wide range of K" (Figs. 5-6): measured
    # max |Re Ḡ + 2| = 0.038 over K = 1..8 for each method.
    k = np.linspace(1.0, 8.0, 8)
    g = theory.dispersion_integral_average(k, "negative", method)
    assert np.all(np.abs(g.real + 2.0) <= 0.045), g.real


def test_average_of_g_tends_to_minus_two_for_large_k():
    # Eq. A15: Ḡ = −2, w̄ = 0 for K large enough (measured |Ḡ + 2| = 7.8e-4 at K = 50,
    # 5.0e-5 at K = 200).
    g = theory.dispersion_integral_average(50.0)
    assert abs(g + 2.0) < 1e-3
    assert abs(theory.dispersion_integral_average(200.0) + 2.0) < 0.1 * abs(g + 2.0)


def test_positive_precession_disperses_far_less():
    # Measured |Ḡ+|/|Ḡ−| = 0.052 at K = 1 and at most 2.4e-3 for K ≥ 2.
    k = np.array([1.0, 1.68, 2.0, 4.0, 8.0])
    pos = np.abs(theory.dispersion_integral_average(k, "positive"))
    neg = np.abs(theory.dispersion_integral_average(k, "negative"))
    assert np.all(pos < 0.06 * neg)
    assert np.all(pos[k >= 2] < 0.003 * neg[k >= 2])


def test_positive_mean_magnitude_does_not_depend_on_epsilon():
    # Only the phase reference of Eq. 20 depends on ε as ε → 0 (measured |Ḡ| changes by
    # 6.3e-5 relative from ε = 1e-6 to 1e-8, while Ḡ turns by 0.017).
    a = theory.dispersion_integral_average(1.68, "positive", epsilon=1e-6)
    b = theory.dispersion_integral_average(1.68, "positive", epsilon=1e-8)
    assert abs(a) == pytest.approx(abs(b), rel=1e-4)
    assert abs(a - b) > 1e-3


# --- the dispersion velocity from G (Eqs. 17, 23, 26) -----------------------------------


def test_velocity_from_g_is_l_p_r_theta0_g(paper_case):
    # Eq. 17 with Eq. 21: V = l p_r θ_0 G, l and p_r from their definitions (Eq. 14).
    v, e = paper_case.vehicle, paper_case.entry
    g = -1.78 + 0.19j
    length = theory.characteristic_length(v.transverse_inertia, v.mass, v.static_margin)
    pr = theory.reduced_roll_rate(e.roll_rate, v.roll_inertia, v.transverse_inertia)
    assert theory.dispersion_velocity_from_integral(
        g, v.roll_inertia, e.roll_rate, e.angle_of_attack, v.mass, v.static_margin) == \
        pytest.approx(length * pr * e.angle_of_attack * g, rel=1e-14)


def test_eq26_is_the_large_k_average_with_the_small_angle_lift_factor(paper_case):
    # Eq. 26 in closed form against V = l p_r θ_0 Ḡ with Ḡ computed with the factor
    # 1 − C_A/C_Nα at K = 50, where Ḡ → −2 (A15): measured gap 3.9e-4 relative.
    v, e = paper_case.vehicle, paper_case.entry
    g = theory.dispersion_integral_average(50.0, axial_over_normal=A_OVER_N)
    from_g = theory.dispersion_velocity_from_integral(
        g, v.roll_inertia, e.roll_rate, e.angle_of_attack, v.mass, v.static_margin)
    eq26 = theory.dispersion_velocity_eq26(v.roll_inertia, e.roll_rate, e.angle_of_attack,
                                           v.mass, v.static_margin, AXIAL_FORCE_COEFFICIENT,
                                           NORMAL_FORCE_SLOPE)
    assert abs(from_g / eq26 - 1) < 1e-3


def test_lift_curve_factor_is_eq24_along_eq10():
    # C_L/(C_Nα sin θ) from rvcomp.models.aerodynamics (Eq. 24) at the θ of Eq. 10.
    x = np.array([1.0, 1.5, 4.0, 20.0])
    theta = theory.angle_of_attack_small_angle(x**2 - 1, THETA0)
    eq24 = lift_coefficient_per_sin(np.cos(theta), NORMAL_FORCE_SLOPE,
                                    AXIAL_FORCE_COEFFICIENT) / NORMAL_FORCE_SLOPE
    np.testing.assert_allclose(theory.lift_curve_factor(x, THETA0, A_OVER_N), eq24, rtol=1e-14)
    # θ_0 → 0 is Eq. 26's constant factor, and without C_A it is Eq. 22's factor 1.
    np.testing.assert_allclose(theory.lift_curve_factor(x, 1e-9, A_OVER_N),
                               theory.lift_curve_factor(x, None, A_OVER_N), rtol=1e-15)
    np.testing.assert_allclose(theory.lift_curve_factor(x, 1e-9), theory.lift_curve_factor(x),
                               rtol=1e-15)
    assert np.all(theory.lift_curve_factor(x) == 1.0)


# --- the dispersion integral: quadrature ------------------------------------------------


@pytest.mark.parametrize("k", [0.5, 1.68, 8.0])
@pytest.mark.parametrize("mode", ["negative", "positive"])
def test_dispersion_integral_against_scipy_quad(k, mode):
    # Measured agreement 2e-14 at worst (K = 8, positive mode).
    x = np.array([1.2, 2.5, 9.0]) if mode == "negative" else np.array([1.01, 1.7, 6.0])
    g = theory.dispersion_integral(x, k, mode, theta0=0.5, axial_over_normal=0.05,
                                   damping_b=1e-3)
    ref = [_quad_g(xx, k, mode, 0.5, 0.05, 1e-3) for xx in x]
    np.testing.assert_allclose(g, ref, rtol=0, atol=1e-12)


@pytest.mark.parametrize("mode", ["negative", "positive"])
def test_dispersion_integral_follows_the_integrated_small_angle_motion(small_angle_motion,
                                                                       mode):
    # G = V/(l p_r θ_0) of the linear Eqs. 2-3 integrated by scipy with Eq. 1's lift at
    # K = 20, against the quasi-steady G. Measured gap 1.46e-2 (negative) and 9.5e-3
    # (positive) out of |G| ≈ 2-3, bounded at 1.5 times those; it is the slow-density
    # limit, so the gap shrinks with K (measured ratio 0.34 and 0.50 from K = 10 to 20).
    x = np.asarray(MOTION_X)
    run = small_angle_motion[mode, 20.0, 0.0]
    gap = np.max(np.abs(run["g"] - theory.dispersion_integral(x, 20.0, mode,
                                                              epsilon=run["epsilon"])))
    assert gap < (2.2e-2 if mode == "negative" else 1.5e-2)
    run_10 = small_angle_motion[mode, 10.0, 0.0]
    gap_10 = np.max(np.abs(run_10["g"] - theory.dispersion_integral(x, 10.0, mode,
                                                                    epsilon=run_10["epsilon"])))
    assert gap < 0.6 * gap_10


def test_dispersion_integral_small_k_limit():
    # K → 0 at fixed X: Δψ → 0, G → −iK (2/3)(X^{3/2} − 1). Measured 6.7e-6 relative at
    # K = 1e-5 (the next order in K).
    k, x = 1e-5, np.array([1.5, 3.0])
    np.testing.assert_allclose(theory.dispersion_integral(x, k),
                               -1j * k * 2 / 3 * (x**1.5 - 1), rtol=2e-5)


def test_dispersion_integral_broadcasts_over_k():
    x = np.array([[2.0], [3.0]])
    k = np.array([1.0, 4.0])
    g = theory.dispersion_integral(x, k)
    assert g.shape == (2, 2)
    assert g[1, 1] == pytest.approx(theory.dispersion_integral(3.0, 4.0), abs=1e-14)
    assert theory.dispersion_integral(1.0, 2.0) == 0


def test_limit_is_the_integral_to_infinity_when_damped():
    # With b > 0 the integral converges: the contour value (a ray into the complex plane)
    # must equal the real-axis integral to X = 40, where exp(−b(X − 1)²) ≈ 1e-33.
    # Measured 3.6e-16.
    b, k = 0.05, 1.68
    direct = theory.dispersion_integral(40.0, k, theta0=THETA0, axial_over_normal=A_OVER_N,
                                        damping_b=b)
    limit = theory.dispersion_integral_average(k, theta0=THETA0, axial_over_normal=A_OVER_N,
                                               damping_b=b)
    assert limit == pytest.approx(complex(direct), abs=1e-13)


# --- the average of G (Appendix A) ------------------------------------------------------


def test_inflection_points_satisfy_eqs_a6_a7_a9():
    k = 1.68
    x, g = theory.dispersion_integral_inflection_points(k, count=6)
    y = x - 1
    psi = theory.precession_angle(x, k)
    # Eq. A6: tan ψ(y_n) = 2K(1 + y_n)²/(2 + y_n) (measured 1.2e-13 relative).
    np.testing.assert_allclose(np.tan(psi), 2 * k * (1 + y)**2 / (2 + y), rtol=1e-11)
    assert np.all(np.diff(x) > 0)
    # Eq. A7: ψ(y_n) = −[(2n − 1)π/2 + μ_n] with the small μ_n of Eq. A9,
    # (2 + y_n)/(2K(1 + y_n)²): measured within 0.81 % (n = 1), 0.02 % by n = 6.
    mu = -psi - (2 * np.arange(1, 7) - 1) * np.pi / 2
    np.testing.assert_allclose(mu, (2 + y) / (2 * k * (1 + y)**2), rtol=0.01)
    # The values alternate about the mean level (Fig. A1).
    mean = theory.dispersion_integral_average(k).real
    assert np.all(np.sign(g.real - mean)[::2] < 0) and np.all(np.sign(g.real - mean)[1::2] > 0)


def test_first_inflection_point_approaches_eq_a12_and_a13_for_large_k():
    # Eq. A12 y_1 = π/K and Eq. A13 v(y_1) = −2 hold to O(1/K): measured K·(y_1 K/π − 1) =
    # −0.22, −0.17 and K·(v(y_1) + 2) = −1.67, −1.90 at K = 20, 80.
    for k in (20.0, 80.0):
        x, g = theory.dispersion_integral_inflection_points(k, count=1)
        assert x[0] - 1 == pytest.approx(math.pi / k, rel=0.3 / k)
        assert g[0].real == pytest.approx(-2.0, abs=2.5 / k)


def test_cycle_means_against_the_trapezoid_rule():
    # The per-cycle mean by parts against the trapezoid rule in ψ on 20001 points
    # (measured 3.3e-9).
    k = 1.68
    edges, means = theory.dispersion_integral_cycle_means(k, cycles=2)
    x = np.linspace(edges[0], edges[1], 20001)
    g = theory.dispersion_integral(x, k)
    psi = theory.precession_angle(x, k)
    manual = np.trapezoid(g, psi) / (psi[-1] - psi[0])
    assert means[0] == pytest.approx(manual, abs=1e-8)
    np.testing.assert_allclose(theory.precession_angle(edges, k), [0, -2 * np.pi, -4 * np.pi],
                               atol=1e-10)


def test_average_methods_agree():
    # Measured at K = 2: inflection vs limit 2.8e-4, cycle vs limit 3.2e-3 (real part).
    for kw in ({}, {"theta0": THETA0, "axial_over_normal": A_OVER_N}):
        limit = theory.dispersion_integral_average(2.0, **kw)
        inflection = theory.dispersion_integral_average(2.0, method="inflection", **kw)
        assert inflection == pytest.approx(limit, abs=5e-4)
        assert theory.dispersion_integral_average(2.0, method="cycle", **kw).real == \
            pytest.approx(limit.real, abs=5e-3)


@pytest.mark.parametrize("call", [
    lambda: theory.dispersion_integral(0.5, 1.0),
    lambda: theory.dispersion_integral(1.0, 1.0, "positive"),
    lambda: theory.dispersion_integral(2.0, -1.0),
    lambda: theory.dispersion_integral(np.nan, 1.0),
    lambda: theory.dispersion_integral(2.0, 1.0, damping_b=np.inf),
    lambda: theory.dispersion_integral_average(1.0, method="median"),
    lambda: theory.dispersion_integral_average(1.0, damping_b=-1e-3),
    lambda: theory.dispersion_integral_average(1.0, "positive", epsilon=0.0),
    lambda: theory.dispersion_integral_average(1.0, method="inflection", count=2),
    lambda: theory.dispersion_integral_inflection_points(1.0, count=0),
    lambda: theory.dispersion_integral_inflection_points(1.0, part="both"),
    lambda: theory.dispersion_integral_cycle_means(1.0, cycles=0),
])
def test_bad_input_raises_value_error(call):
    with pytest.raises(ValueError):
        call()
