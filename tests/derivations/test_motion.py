"""Eqs. 8-10 as derived, against numpy's roots and a root finder on the derived Eq. 9."""

import math

import numpy as np
import pytest
import sympy as sp
from scipy.optimize import brentq

from rvcomp.derivations.symbols import c, pr, xi

from .conftest import step_expression


def test_eq8_roots_are_numpys_roots_of_the_quadratic(derivation_results):
    positive, negative = step_expression(derivation_results["eq8_quasi_steady_precession"],
                                         "sympy solve")
    rates = sp.lambdify((pr, xi, c), (negative, positive))
    for cos_theta in (0.1, 0.5, 0.9, 1.0):
        for xi_ in (0.01, 1.0, 100.0):
            # Eq. 2 quasi-steady over sin θ: c ψ̇² − 2p_r ψ̇ − ξ p_r² = 0 (p_r = 0.48).
            roots = np.sort(np.roots([cos_theta, -2 * 0.48, -xi_ * 0.48**2]).real)
            # Measured gap 3e-14 (relative).
            np.testing.assert_allclose(rates(0.48, xi_, cos_theta), roots, rtol=1e-12)


def test_eq9_tends_to_eq10_at_small_angles(derivation_results):
    two_c_t0 = sp.lambdify((c, xi), step_expression(derivation_results["eq9_angle_of_attack"],
                                                     "negative: solved for 2 c T_0"))
    theta0 = 0.01
    for xi_ in (0.1, 1.0, 10.0, 100.0):
        # Negative precession: T_0 = cos θ_0, so θ solves 2 cos θ cos θ_0 = the derived side.
        theta = brentq(lambda th, xi_=xi_: two_c_t0(math.cos(th), xi_) - 2 * math.cos(th)
                       * math.cos(theta0), 1e-8, theta0)
        # Eq. 10; the gap is O(θ_0²): measured 3.6e-6 at θ_0 = 0.01 rad.
        assert theta == pytest.approx(theta0 * (1 + xi_)**-0.25, rel=1e-5)
