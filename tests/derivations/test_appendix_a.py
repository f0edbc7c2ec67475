"""A10 as derived and as printed, against the exact inflection points of v (mpmath)."""

import math

import pytest
import sympy as sp

from rvcomp.derivations import quadrature
from rvcomp.derivations.symbols import K

from .conftest import discrepancies


def _mu(psi_n, n):
    """μ_n of A7 from ψ(y_n) = −[(2n − 1)π/2 + μ_n]."""
    return -psi_n - (2 * n - 1) * math.pi / 2


def test_a10_derived_form_finds_the_inflection_points_and_the_printed_does_not(
        derivation_results):
    (d,) = discrepancies(derivation_results, "appendix_a_inflection_points", "Eq. A10")
    y_n = sp.Symbol("y_n", positive=True)
    assert d.printed.has(sp.sqrt(y_n + 2)) and not d.derived.has(sp.sqrt(y_n + 2))
    (n_,) = [s for s in d.derived.free_symbols if s.name == "n"]
    k = 50.0      # the derivation itself checks K = 20
    for n, y in enumerate(quadrature.inflection_points(k, 3), start=1):
        exact = _mu(float(quadrature.psi_negative(k, y)), n)
        at = {K: k, y_n: y, n_: n}
        # The derived A10 drops arctan z − z: measured 1.1e-4 relative at n = 1.
        assert _mu(float(d.derived.subs(at)), n) == pytest.approx(exact, rel=3e-4)
        # The printed square root is 30-34 % off.
        assert abs(_mu(float(d.printed.subs(at)), n) / exact - 1) > 0.25
