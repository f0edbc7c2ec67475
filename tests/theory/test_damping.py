"""Damping (rvcomp.theory.damping, Appendix B): b of Eq. B4 and the exponent of Eq. B3."""

import math

import numpy as np
import pytest

from rvcomp import theory
from rvcomp.units import KILOFOOT

from .conftest import MOTION_DAMPING_B, MOTION_X

H20 = 20 * KILOFOOT


def test_b_of_the_paper_case(paper_case):
    # The paper: b = 2.05e-4 with C_mq + C_mα̇ = −5. Measured 2.0547e-4 with H = 20 kft
    # (inside the printed rounding, 0.25 %) and 2.0651e-4 (0.74 %) with H fitted to US 1976.
    assert theory.case_damping_exponent_b(paper_case, -5.0, H20) == pytest.approx(2.05e-4,
                                                                                 rel=0.0025)
    assert theory.case_damping_exponent_b(paper_case, -5.0) == pytest.approx(2.05e-4, rel=0.0085)


def test_b_is_the_integral_of_the_damping_rate(paper_case):
    # Eq. B4 from Eq. B2: b ξ = ∫ ν/2 dt with dt = H dξ/(ξ u sin γ) (Eq. 13), ν ∝ ρ ∝ ξ;
    # ν and ω² from rvcomp.models.aerodynamics, not from B4.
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


def _log_damping(small_angle_motion, mode):
    damped = small_angle_motion[mode, 20.0, MOTION_DAMPING_B]["zeta"]
    undamped = small_angle_motion[mode, 20.0, 0.0]["zeta"]
    return np.log(np.abs(damped) / np.abs(undamped))


@pytest.mark.parametrize("mode", ["negative", "positive"])
def test_derived_exponent_follows_the_integrated_damped_motion(small_angle_motion, mode):
    # ln(|ζ| damped / |ζ| undamped) of the linear Eqs. 2-3 with the damping of Eq. B1
    # (ν = 2bξ/T), integrated by scipy at K = 20 and b = 0.1. Measured gap to the derived
    # exponent 1.4e-3 (negative) and 1.8e-4 (positive) out of exponents down to −1.6 and
    # −3.2; bounded at 1.5 times those.
    x = np.asarray(MOTION_X)
    measured = _log_damping(small_angle_motion, mode)
    derived = theory.damping_exponent(x, MOTION_DAMPING_B, mode)
    assert np.max(np.abs(measured - derived)) < (2.1e-3 if mode == "negative" else 2.7e-4)
    # B3's printed −b(x² − 1) is far off either mode (measured 0.8 at x = 5).
    printed = theory.damping_exponent(x, MOTION_DAMPING_B, mode, form="printed")
    assert np.max(np.abs(measured - printed)) > 0.5


@pytest.mark.parametrize("mode", ["negative", "positive"])
def test_damped_convergence_follows_the_integrated_damped_motion(small_angle_motion, mode):
    # |ζ|/θ_0 of the damped motion against Eq. B3 with the derived exponent (x^(-1/2)
    # exp(E)): measured 1.4e-3 (negative) and 2.0e-4 (positive) relative, bounded at 1.5×.
    run = small_angle_motion[mode, 20.0, MOTION_DAMPING_B]
    closed = theory.angle_of_attack_damped(np.asarray(MOTION_X), 1.0, MOTION_DAMPING_B, mode)
    assert np.max(np.abs(np.abs(run["zeta"]) / closed - 1)) < \
        (2.1e-3 if mode == "negative" else 3e-4)


def test_printed_exponent_is_the_mean_of_the_two_modes():
    # The spin-free decay rate ν/2 is the mean of the modes' (ν/2)(1 ∓ 1/x).
    x = np.array([1.0, 2.0, 5.0])
    b = 0.01
    mean = 0.5 * (theory.damping_exponent(x, b, "negative")
                  + theory.damping_exponent(x, b, "positive"))
    np.testing.assert_allclose(mean, theory.damping_exponent(x, b, form="printed"), rtol=1e-14)


def test_damping_factor_is_one_without_damping_and_decays_with_it():
    x = np.array([1.0, 2.0, 5.0])
    assert np.all(theory.damping_factor(x) == 1.0)
    factor = theory.damping_factor(x, 0.01, "positive")
    assert factor[0] == 1.0 and np.all(np.diff(factor) < 0)


def test_damping_is_negligible_in_the_paper_case():
    # The paper: b = 2.05e-4 changes Ḡ negligibly (measured 6.6e-4), but it is applied.
    kw = {"theta0": math.radians(20.0), "axial_over_normal": 0.1 / 1.9}
    plain = theory.dispersion_integral_average(1.68, **kw)
    damped = theory.dispersion_integral_average(1.68, damping_b=2.05e-4, **kw)
    assert 0 < abs(damped - plain) < 0.005


def test_bad_form_raises_value_error():
    with pytest.raises(ValueError):
        theory.damping_exponent(np.array([1.0, 2.0]), 0.01, form="guess")
    with pytest.raises(ValueError):
        theory.damping_exponent(np.array([1.0, 2.0]), 0.01, mode="sideways")
