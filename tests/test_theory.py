"""The closed-form theory against the paper's numbers, limits, identities and scipy."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from rvcomp import theory

from .conftest import FT, KFT

THETA0 = math.radians(20.0)
A_OVER_N = 0.1 / 1.9
H20 = 20.0 * KFT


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
    for lo, hi in zip(pts[:-1], pts[1:]):
        re = quad(lambda t: integrand(t).real, lo, hi, epsabs=1e-14, epsrel=1e-13)[0]
        im = quad(lambda t: integrand(t).imag, lo, hi, epsabs=1e-14, epsrel=1e-13)[0]
        total += re + 1j * im
    return total


# --- the paper's numbers ----------------------------------------------------------------


def test_k_of_the_paper_case(paper_case):
    assert round(theory.case_k_parameter(paper_case, H20), 2) == 1.68
    assert round(theory.case_k_parameter(paper_case), 2) == 1.68  # H fitted to US 1976


def test_eq23_and_eq26(paper_case):
    assert theory.case_dispersion_velocity_eq23(paper_case) / FT == pytest.approx(-2.90, abs=0.005)
    assert theory.case_dispersion_velocity_eq26(paper_case) / FT == pytest.approx(-2.75, abs=0.005)


@pytest.mark.parametrize("method", theory.AVERAGE_METHODS)
def test_corrected_average_of_g_and_velocity(paper_case, method):
    g = theory.dispersion_integral_average(1.68, "negative", method, theta0=THETA0,
                                           axial_over_normal=A_OVER_N)
    assert g.real == pytest.approx(-1.78, abs=0.02)
    v, e = paper_case.vehicle, paper_case.entry
    velocity = theory.dispersion_velocity_from_integral(g, v.roll_inertia, e.roll_rate,
                                                        e.angle_of_attack, v.mass,
                                                        v.static_margin)
    assert velocity.real / FT == pytest.approx(-2.59, abs=0.03)


def test_case_corrected_velocity(paper_case):
    assert theory.case_dispersion_velocity_corrected(paper_case).real / FT == pytest.approx(
        -2.59, abs=0.03)


def test_damping_exponent_b(paper_case):
    assert theory.case_damping_exponent_b(paper_case, -5.0, H20) == pytest.approx(2.05e-4,
                                                                                 rel=0.01)
    assert theory.case_damping_exponent_b(paper_case, -5.0) == pytest.approx(2.05e-4, rel=0.01)


def test_b_is_the_integral_of_the_damping_rate(paper_case):
    # Eq. B3 from Eq. B2: b ξ = ∫ ν/2 dt with dt = H dξ/(ξ u sin γ) (Eq. 13), ν ∝ ρ ∝ ξ.
    v, e = paper_case.vehicle, paper_case.entry
    pr = theory.case_reduced_roll_rate(paper_case)
    rho = 1e-5
    xi = theory.xi_parameter(theory.pitch_frequency_squared(
        rho, e.speed, v.normal_force_slope, v.reference_area, v.static_margin,
        v.transverse_inertia), pr)
    nu = theory.damping_rate(rho, e.speed, v.mass, v.reference_area, v.reference_diameter,
                             v.transverse_inertia, v.normal_force_slope, -5.0)
    b = nu / xi * H20 / (2 * e.speed * math.sin(e.flight_path_angle))
    assert b == pytest.approx(theory.case_damping_exponent_b(paper_case, -5.0, H20), rel=1e-12)


def test_damping_is_negligible():
    plain = theory.dispersion_integral_average(1.68, theta0=THETA0, axial_over_normal=A_OVER_N)
    damped = theory.dispersion_integral_average(1.68, theta0=THETA0, axial_over_normal=A_OVER_N,
                                                damping_b=2.05e-4)
    assert abs(damped - plain) < 0.005
    assert abs(damped - plain) > 0  # the factor is applied


@pytest.mark.parametrize("method", ["limit", "inflection", "cycle"])
def test_average_of_g_is_minus_two_over_k_1_to_8(method):
    k = np.linspace(1.0, 8.0, 8)
    g = theory.dispersion_integral_average(k, "negative", method)
    assert np.all(np.abs(g.real + 2.0) <= 0.05), g.real


def test_average_of_g_tends_to_minus_two_for_large_k():
    # Eq. A15: Ḡ = −2, w̄ = 0 for K large enough.
    g = theory.dispersion_integral_average(50.0)
    assert abs(g + 2.0) < 2e-3
    assert abs(theory.dispersion_integral_average(200.0) + 2.0) < abs(g + 2.0)


def test_positive_precession_disperses_far_less():
    k = np.array([1.0, 1.68, 2.0, 4.0, 8.0])
    pos = np.abs(theory.dispersion_integral_average(k, "positive"))
    neg = np.abs(theory.dispersion_integral_average(k, "negative"))
    assert np.all(pos < 0.06 * neg)
    assert np.all(pos[k >= 2] < 0.01 * neg[k >= 2])


def test_positive_mean_magnitude_does_not_depend_on_epsilon():
    # Only the phase reference of Eq. 20 depends on ε as ε → 0.
    a = theory.dispersion_integral_average(1.68, "positive", epsilon=1e-6)
    b = theory.dispersion_integral_average(1.68, "positive", epsilon=1e-8)
    assert abs(a) == pytest.approx(abs(b), rel=1e-3)
    assert abs(a - b) > 1e-3  # the direction turns with ε


# --- the dispersion integral: quadrature and averages -----------------------------------


@pytest.mark.parametrize("k", [0.5, 1.68, 8.0])
@pytest.mark.parametrize("mode", ["negative", "positive"])
def test_dispersion_integral_against_scipy_quad(k, mode):
    x = np.array([1.2, 2.5, 9.0]) if mode == "negative" else np.array([1.01, 1.7, 6.0])
    g = theory.dispersion_integral(x, k, mode, theta0=0.5, axial_over_normal=0.05,
                                   damping_b=1e-3)
    ref = [_quad_g(xx, k, mode, 0.5, 0.05, 1e-3) for xx in x]
    np.testing.assert_allclose(g, ref, atol=1e-9)


def test_dispersion_integral_small_k_limit():
    # K → 0 at fixed X: Δψ → 0, G → −iK (2/3)(X^{3/2} − 1).
    k, x = 1e-5, np.array([1.5, 3.0])
    np.testing.assert_allclose(theory.dispersion_integral(x, k),
                               -1j * k * 2 / 3 * (x**1.5 - 1), rtol=1e-4)


def test_dispersion_integral_broadcasts_over_k():
    x = np.array([[2.0], [3.0]])
    k = np.array([1.0, 4.0])
    g = theory.dispersion_integral(x, k)
    assert g.shape == (2, 2)
    assert g[1, 1] == pytest.approx(theory.dispersion_integral(3.0, 4.0), abs=1e-14)
    assert theory.dispersion_integral(1.0, 2.0) == 0


def test_limit_is_the_integral_to_infinity_when_damped():
    # With b > 0 the integral converges; the contour value must equal the direct one.
    b, k = 0.05, 1.68
    direct = theory.dispersion_integral(40.0, k, theta0=THETA0, axial_over_normal=A_OVER_N,
                                        damping_b=b)
    limit = theory.dispersion_integral_average(k, theta0=THETA0, axial_over_normal=A_OVER_N,
                                               damping_b=b)
    assert limit == pytest.approx(complex(direct), abs=1e-11)


def test_inflection_points_satisfy_eq_a6():
    # Plain Eq. A3: tan ψ(y_n) = 2K(1 + y_n)²/(2 + y_n).
    k = 1.68
    x, g = theory.dispersion_integral_inflection_points(k, count=6)
    y = x - 1
    psi = theory.precession_angle(x, k)
    np.testing.assert_allclose(np.tan(psi), 2 * k * (1 + y)**2 / (2 + y), rtol=1e-7)
    assert np.all(np.diff(x) > 0)
    # ψ(y_n) = −[(2n − 1)π/2 + μ_n] with small μ_n (Eq. A7).
    mu = -psi - (2 * np.arange(1, 7) - 1) * np.pi / 2
    assert np.all((mu > 0) & (mu < 0.5))
    # The values alternate about the mean level (Fig. A1).
    mean = theory.dispersion_integral_average(k).real
    assert np.all(np.sign(g.real - mean)[::2] < 0) and np.all(np.sign(g.real - mean)[1::2] > 0)


def test_first_inflection_point_approaches_eq_a12_and_a13_for_large_k():
    for k in (20.0, 80.0):
        x, g = theory.dispersion_integral_inflection_points(k, count=1)
        assert x[0] - 1 == pytest.approx(math.pi / k, rel=3 / k)
        assert g[0].real == pytest.approx(-2.0, abs=3 / k)


def test_cycle_means_against_the_trapezoid_rule():
    k = 1.68
    edges, means = theory.dispersion_integral_cycle_means(k, cycles=2)
    x = np.linspace(edges[0], edges[1], 20001)
    g = theory.dispersion_integral(x, k)
    psi = theory.precession_angle(x, k)
    manual = np.trapezoid(g, psi) / (psi[-1] - psi[0])
    assert means[0] == pytest.approx(manual, abs=1e-6)
    np.testing.assert_allclose(theory.precession_angle(edges, k), [0, -2 * np.pi, -4 * np.pi],
                               atol=1e-10)


def test_average_methods_agree():
    for kw in ({}, {"theta0": THETA0, "axial_over_normal": A_OVER_N}):
        limit = theory.dispersion_integral_average(2.0, **kw)
        inflection = theory.dispersion_integral_average(2.0, method="inflection", **kw)
        assert inflection == pytest.approx(limit, abs=2e-3)
        assert theory.dispersion_integral_average(2.0, method="cycle", **kw).real == \
            pytest.approx(limit.real, abs=0.01)


def test_lift_curve_factor_forms():
    assert theory.lift_curve_factor(4.0, 0.6, 0.1) == pytest.approx(math.cos(0.3) - 0.1)
    assert theory.lift_curve_factor(4.0, None, 0.1) == pytest.approx(0.9)  # Eq. 26
    assert theory.lift_curve_factor(4.0) == 1.0


def test_eq26_is_eq23_with_the_small_angle_lift_factor():
    # Ḡ with the factor 1 − C_A/C_Nα is that factor times Ḡ: Eq. 26 = Eq. 23 × (1 − C_A/C_Nα).
    g = theory.dispersion_integral_average(1.68, axial_over_normal=A_OVER_N)
    assert g == pytest.approx((1 - A_OVER_N) * theory.dispersion_integral_average(1.68),
                              rel=1e-12)


def test_velocity_from_g_minus_two_is_eq23(paper_case):
    v, e = paper_case.vehicle, paper_case.entry
    assert theory.dispersion_velocity_from_integral(
        -2.0, v.roll_inertia, e.roll_rate, e.angle_of_attack, v.mass, v.static_margin) == \
        pytest.approx(theory.case_dispersion_velocity_eq23(paper_case), rel=1e-14)


def test_corrected_velocity_mirrors_and_rotates_like_the_simulation(paper_case):
    base = theory.case_dispersion_velocity_corrected(paper_case)
    mirrored = theory.case_dispersion_velocity_corrected(
        paper_case.with_entry(roll_rate=-paper_case.entry.roll_rate))
    assert mirrored == pytest.approx(-base.conjugate(), rel=1e-12)
    turned = theory.case_dispersion_velocity_corrected(
        paper_case.with_entry(misalignment_orientation=1.0))
    assert turned == pytest.approx(base * complex(math.cos(1.0), math.sin(1.0)), rel=1e-12)


# --- precession and convergence (Eqs. 7-11, 18-20) --------------------------------------


@pytest.mark.parametrize("mode", ["negative", "positive"])
def test_exact_convergence_satisfies_eq7_with_eq8(mode):
    # Eq. 9 is Eq. 8 substituted in Eq. 7: check Eq. 7 with the solved θ (μp = 2 p_r).
    theta0 = math.radians(60)
    xi = np.logspace(-3, 3, 50)
    theta = theory.angle_of_attack_exact(xi, theta0, mode)
    rate = theory.precession_rate_exact(xi, theta, 1.0, mode)
    power = -1.0 if mode == "positive" else 1.0
    np.testing.assert_allclose(rate * np.sin(theta)**2,
                               2.0 * (math.cos(theta0)**power - np.cos(theta)), atol=1e-12)
    assert np.all(np.diff(theta) < 0) and np.all(theta < theta0)


def test_exact_forms_reduce_to_small_angle_ones():
    xi = np.logspace(-2, 2, 30)
    theta0 = math.radians(0.5)
    for mode in ("negative", "positive"):
        exact = theory.angle_of_attack_exact(xi, theta0, mode)
        np.testing.assert_allclose(exact, theory.angle_of_attack_small_angle(xi, theta0),
                                   rtol=1e-4)
        np.testing.assert_allclose(theory.precession_rate_exact(xi, exact, 0.4, mode),
                                   theory.precession_rate_small_angle(xi, 0.4, mode), rtol=1e-4)
    assert np.all(theory.angle_of_attack_exact(xi, 0.0) == 0.0)
    assert np.all(theory.angle_of_attack_exact(0.0, 0.7, "positive") == pytest.approx(0.7))


def test_figure4_small_angle_agreement_at_60_deg():
    xi = np.logspace(-3, 3, 2000)
    theta0 = math.radians(60)
    exact = theory.angle_of_attack_exact(xi, theta0, "negative")
    small = theory.angle_of_attack_small_angle(xi, theta0)
    assert np.max(np.abs(small - exact)) / theta0 < 0.02
    rate_exact = theory.precession_rate_exact(xi, exact, 1.0, "negative")
    rate_small = theory.precession_rate_small_angle(xi, 1.0, "negative")
    assert np.max(np.abs(rate_small / rate_exact - 1)) < 0.08


def test_damped_convergence_eq_b3():
    x = np.array([1.0, 2.0, 5.0])
    np.testing.assert_allclose(theory.angle_of_attack_damped(x, 0.3, 0.0),
                               theory.angle_of_attack_small_angle(x**2 - 1, 0.3))
    # Negative precession damps as exp[−b(x − 1)²]; B3 as printed has exp[−b(x² − 1)].
    assert theory.angle_of_attack_damped(2.0, 0.3, 0.1) == pytest.approx(
        0.3 / math.sqrt(2) * math.exp(-0.1))
    assert theory.angle_of_attack_damped(2.0, 0.3, 0.1, form="printed") == pytest.approx(
        0.3 / math.sqrt(2) * math.exp(-0.3))


@pytest.mark.parametrize("mode", ["negative", "positive"])
def test_precession_angle_derivative_is_eq18(mode):
    k, x, h = 1.7, np.array([1.3, 2.0, 6.0]), 1e-6
    numeric = (theory.precession_angle(x + h, k, mode) - theory.precession_angle(x - h, k, mode)
               ) / (2 * h)
    np.testing.assert_allclose(numeric, theory.precession_angle_derivative(x, k, mode),
                               rtol=1e-7)


def test_precession_angle_starts_at_zero():
    assert theory.precession_angle(1.0, 3.0) == pytest.approx(0.0, abs=1e-15)
    assert theory.precession_angle(1.0 + 1e-4, 3.0, "positive", epsilon=1e-4) == \
        pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("mode", ["negative", "positive"])
def test_x_of_precession_angle_inverts_eqs_19_20(mode):
    k = np.array([0.5, 1.68, 8.0])
    # Positive mode: angles past x = 1.1, where Δψ+ evaluated from x keeps full precision
    # (near 1 + ε, x − 1 itself carries only ~1e-16/(x − 1) relative accuracy).
    angle = np.array([0.3, np.pi / 2, 40.0]) if mode == "negative" else \
        np.array([8.0, 20.0, 200.0])
    x = theory.x_of_precession_angle(angle, k, mode)
    np.testing.assert_allclose(np.abs(theory.precession_angle(x, k, mode)), angle, rtol=1e-12)


def test_quarter_cycle_is_eq29():
    k = np.array([0.5, 1.0, 2.0, 4.0, 8.0])
    x1 = theory.quarter_cycle_x(k)
    np.testing.assert_allclose(np.log((x1 + 1) / 2) - x1, -np.pi / (2 * k) - 1, rtol=1e-13)
    np.testing.assert_allclose(x1, theory.x_of_precession_angle(np.pi / 2, k), rtol=1e-13)


# --- deflection altitude, cross range, Table 1 ------------------------------------------


def test_eq28_in_k_matches_the_p_r_form(paper_case):
    v, e = paper_case.vehicle, paper_case.entry
    pr = theory.case_reduced_roll_rate(paper_case)
    k = theory.case_k_parameter(paper_case, H20)
    x1 = theory.quarter_cycle_x(k)
    rho_pr = theory.deflection_density(pr, v.transverse_inertia, x1, v.normal_force_slope,
                                       e.speed, v.reference_area, v.static_margin)
    args = (k, H20, e.flight_path_angle, v.transverse_inertia, v.normal_force_slope,
            v.reference_area, v.static_margin)
    assert theory.deflection_density_k(*args) == pytest.approx(rho_pr, rel=1e-12)
    assert theory.deflection_density_k(*args, eq28="printed") == pytest.approx(rho_pr / 2,
                                                                               rel=1e-12)


def test_corrected_eq28_puts_h1_lower_by_h_ln2(paper_case):
    corrected = theory.case_deflection_altitude(paper_case, scale_height=H20)
    printed = theory.case_deflection_altitude(paper_case, scale_height=H20, eq28="printed")
    assert printed - corrected == pytest.approx(H20 * math.log(2), rel=1e-12)


def test_reference_density_inverts_eq30(paper_case):
    v, e = paper_case.vehicle, paper_case.entry
    args = (e.altitude, H20, e.flight_path_angle, v.transverse_inertia, v.normal_force_slope,
            v.reference_area, v.static_margin)
    k = np.array([0.5, 2.0, 8.0])
    h1 = theory.deflection_altitude(k, 3e-6, *args)
    np.testing.assert_allclose(theory.reference_density_from_deflection_altitude(k, h1, *args),
                               3e-6, rtol=1e-12)


def test_eq31_is_eq27_with_eq23(paper_case):
    v, e = paper_case.vehicle, paper_case.entry
    k = theory.case_k_parameter(paper_case, H20)
    h1 = 75e3
    cr27 = theory.cross_range(theory.case_dispersion_velocity_eq23(paper_case), h1, e.speed,
                              e.flight_path_angle)
    cr31 = theory.cross_range_per_unit_angle(k, h1, H20, v.transverse_inertia, v.mass,
                                             v.static_margin) * e.angle_of_attack
    assert -cr27 == pytest.approx(cr31, rel=1e-12)


def test_table1_rows(paper_case):
    rows = theory.case_table1(paper_case, reference_density=3.9e-6, scale_height=H20)
    assert [r["K"] for r in rows] == [0.5, 1.0, 2.0, 4.0, 8.0]
    h1 = np.array([r["h1_m"] for r in rows])
    assert np.all(np.diff(h1) < 0)  # h_1 falls as K grows, slowly (Table 1)
    assert set(rows[0]) == {"K", "x1", "rho1_kg_m3", "h1_m", "cr_per_theta0_m_per_rad"}


def test_fitted_scale_height_near_20_kft(paper_case):
    assert theory.fitted_scale_height(paper_case.atmosphere, 220 * KFT, 300 * KFT) / KFT == \
        pytest.approx(20.0, abs=1.0)


def test_entry_x_of_the_paper_case(paper_case):
    x0 = theory.case_entry_x(paper_case)
    assert 1.05 < x0 < 1.2


# --- bad input -------------------------------------------------------------------------


@pytest.mark.parametrize("call", [
    lambda: theory.precession_angle(2.0, 1.0, "sideways"),
    lambda: theory.dispersion_integral(0.5, 1.0),
    lambda: theory.dispersion_integral(1.0, 1.0, "positive"),
    lambda: theory.dispersion_integral(2.0, -1.0),
    lambda: theory.dispersion_integral(np.nan, 1.0),
    lambda: theory.dispersion_integral_average(1.0, method="median"),
    lambda: theory.dispersion_integral_average(1.0, damping_b=-1e-3),
    lambda: theory.dispersion_integral_average(1.0, "positive", epsilon=0.0),
    lambda: theory.x_of_precession_angle(-1.0, 1.0),
    lambda: theory.angle_of_attack_exact(-1.0, 0.3),
    lambda: theory.angle_of_attack_exact(1.0, 2.0),
    lambda: theory.deflection_density_k(1.0, H20, 0.5, 1.0, 1.0, 1.0, 1.0, eq28="maybe"),
    lambda: theory.dispersion_integral_inflection_points(1.0, count=0),
])
def test_bad_input_raises_value_error(call):
    with pytest.raises(ValueError):
        call()


def test_damping_exponent_derived_and_printed_forms():
    x = np.array([1.0, 2.0, 5.0])
    b = 0.01
    np.testing.assert_allclose(theory.damping_exponent(x, b, "negative"), -b * (x - 1)**2)
    np.testing.assert_allclose(theory.damping_exponent(x, b, "positive"), -b * (x - 1) * (x + 3))
    np.testing.assert_allclose(theory.damping_exponent(x, b, form="printed"), -b * (x**2 - 1))
    # B3's printed exponent is the mean of the two modes' exponents.
    np.testing.assert_allclose(
        0.5 * (theory.damping_exponent(x, b, "negative") + theory.damping_exponent(x, b, "positive")),
        theory.damping_exponent(x, b, form="printed"))
    with pytest.raises(ValueError):
        theory.damping_exponent(x, b, form="guess")
