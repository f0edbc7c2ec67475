"""Eqs. 18 and 25 as derived, against rvcomp.theory's Eqs. 19-20 and the exact simulation."""

import numpy as np
import pytest
import sympy as sp

from rvcomp import theory
from rvcomp.derivations import numerics, quadrature
from rvcomp.derivations.symbols import K, x, y

from .conftest import discrepancies


def test_eq18_slopes_are_the_derivatives_of_eqs_19_20(derivation_results):
    (d,) = discrepancies(derivation_results, "eq18_precession_slope", "Eq. 18")
    assert "unreadable" in d.summary
    xs, h = np.array([1.3, 2.0, 3.0, 5.0, 10.0]), 1e-5
    for mode, slope in zip(("positive", "negative"), d.derived, strict=True):
        derived = sp.lambdify((K, x), slope)(1.68, xs)
        numeric = (theory.precession_angle(xs + h, 1.68, mode)
                   - theory.precession_angle(xs - h, 1.68, mode)) / (2 * h)
        # Central differences of the closed forms; measured gap 3e-10 (relative).
        np.testing.assert_allclose(derived, numeric, rtol=1e-8)
        # ψ̇+ > 0 and ψ̇− < 0 while x grows: one printed sign cannot fit both modes.
        assert np.all(np.sign(derived) == (1 if mode == "positive" else -1))


def test_exact_simulation_mean_against_the_corrected_integral():
    # V = l p_r θ_0 Ḡ with the Eq. 25 factor written out here, Ḡ by mpmath, against the
    # exact mean of v over the first three cycles (the paper: −2.59 against −2.60 ft/s).
    n = numerics.paper_numbers()
    result = numerics.paper_simulation()
    amplitude = sp.sqrt(1 + y) * (sp.cos(n["theta_0"] / sp.sqrt(1 + y))
                                  - n["C_A"] / n["C_N_alpha"])
    g, spread = quadrature.average_g(result.K, amplitude)
    assert spread < 0.005                   # measured 0.0016
    velocity = n["I"] / (n["m"] * n["x_st"]) * n["p_r"] * n["theta_0"] * g
    # Measured gap 0.25 % (the average's spread is 0.09 % of Ḡ; the rest is the theory's
    # approximations): allowed 0.5 %.
    assert velocity == pytest.approx(result.mean_over_cycles(0, 3).real, rel=0.005)
