"""B3-B4 as derived, against the CasADi model's modes and slow-ramp motion, and the paper's b."""

import math

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import quad

from rvcomp import theory
from rvcomp.derivations import numerics
from rvcomp.derivations.symbols import b, x, xi

from .conftest import discrepancies


def _eigenvalue_exponent(x_end, mode, b_):
    """∫ Re λ dt along the slow ramp's path, λ the CasADi model's linearised mode, ν = ν_1 ξ.

    Units p_r = 1: dt = 2xT dx/ξ (Eq. 13 with ξ = x² − 1), ν_1 = 2b/T (Eq. B4).
    """
    ramp_time = numerics.RAMP_TIME
    nu1 = 2 * b_ / ramp_time

    def rate(x_):
        xi_ = x_**2 - 1
        eigenvalue = numerics.mode_eigenvalues(xi_, nu1 * xi_)[mode == "negative"]
        return eigenvalue.real * 2 * x_ * ramp_time / xi_

    return quad(rate, 1.0 + 1e-9, x_end, limit=200)[0]


def test_b3_damping_factor_is_the_integral_of_the_models_modal_decay(derivation_results):
    _, damping = discrepancies(derivation_results, "appendix_b_damping", "Eq. B3")
    derived = sp.lambdify((b, x), sp.log(damping.derived))
    printed = sp.lambdify((b, x), sp.log(damping.printed))
    b_ = 0.02
    for x_end in (1.5, 2.0, 3.0, 5.0):
        exact = _eigenvalue_exponent(x_end, "negative", b_)
        # Measured gap 2.0e-6 relative (second order in ν).
        assert derived(b_, x_end) == pytest.approx(exact, rel=1e-5)
        # The printed exp[−b(x² − 1)] overstates it by (x + 1)/(x − 1).
        assert printed(b_, x_end) / exact == pytest.approx((x_end + 1) / (x_end - 1), rel=1e-5)
    # Positive precession decays as −b(x − 1)(x + 3) (measured gap 1e-6).
    assert _eigenvalue_exponent(3.0, "positive", b_) == pytest.approx(-b_ * 2 * 6, rel=1e-5)


def test_b3_undamped_limit_is_eq10_in_the_exact_motion(derivation_results):
    exponent, _ = discrepancies(derivation_results, "appendix_b_damping", "Eq. B3")
    derived = sp.lambdify((xi, b), exponent.derived.rhs)
    printed = sp.lambdify((xi, b), exponent.printed.rhs)
    theta0 = math.radians(1.0)
    ramp = numerics.slow_ramp(theta0, "negative")
    # Measured gap 2.3e-5 with the derived (1 + ξ)^(−1/4); the printed −1/2 is 124 % off.
    np.testing.assert_allclose(ramp["theta"], theta0 * derived(ramp["xi"], 0.0), rtol=1e-4)
    assert np.max(np.abs(ramp["theta"] / (theta0 * printed(ramp["xi"], 0.0)) - 1)) > 1.0


def test_b4_reproduces_the_papers_b():
    n = numerics.paper_numbers()
    value = theory.damping_exponent_b(n["p_r"], n["I"], n["H"], n["u"], n["m"], n["x_st"],
                                      n["gamma"], n["d"], -5.0, n["C_N_alpha"])
    # The paper prints b = 2.05e-4 (C_mq + C_mα̇ = −5, H = 20 kft); computed 2.0547e-4.
    assert value == pytest.approx(2.05e-4, abs=0.005e-4)
