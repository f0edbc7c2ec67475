"""The mpmath route to G (Eq. 22, Appendix A) against rvcomp.theory's and Appendix A's results."""

import math

import numpy as np
import pytest

from rvcomp import theory
from rvcomp.derivations import quadrature


@pytest.mark.parametrize("k", [0.8, 5.0])
def test_mpmath_dispersion_integral_matches_theorys_gauss_legendre(k):
    uppers = np.array([0.3, 1.0, 4.0])
    mine = [quadrature.dispersion_integral(k, v) for v in uppers]
    np.testing.assert_allclose(mine, theory.dispersion_integral(1 + uppers, k), rtol=1e-9,
                               atol=1e-12)


def test_inflection_points_satisfy_a6():
    k = 7.0
    for n, y_n in enumerate(quadrature.inflection_points(k, 3), start=1):
        psi = k * (math.log(1 + y_n / 2) - y_n)
        assert math.tan(psi) == pytest.approx(2 * k * (1 + y_n)**2 / (2 + y_n), rel=1e-9)
        assert -(2 * n - 1) * math.pi / 2 - math.pi / 2 < psi < -(2 * n - 1) * math.pi / 2


@pytest.mark.parametrize("k", [20.0, 50.0, 100.0])
def test_average_tends_to_minus_two(k):
    # A15: Ḡ → −2 as K grows. The inflection-point average comes within O(1/K²) of it:
    # measured K² (Ḡ + 2) = 1.71, 2.04, 2.12 at K = 20, 50, 100 (bounds ±0.2 beyond those).
    average, spread = quadrature.average_g(k)
    assert 1.5 < k**2 * (average + 2) < 2.35
    assert spread < 1e-3
