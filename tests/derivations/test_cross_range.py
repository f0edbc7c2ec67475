"""Eqs. 28 and 30 as derived and as printed, against the model's ω² and H ln 2."""

import math

import pytest

from rvcomp.derivations import numerics
from rvcomp.derivations.symbols import C_Na, H, I, S, h0, pr, rho0, u, x1, x_st
from rvcomp.models import aerodynamics
from rvcomp.units import KILOFOOT

from .conftest import discrepancies


def test_eq28_factor_two(derivation_results):
    (d,) = discrepancies(derivation_results, "eq27_31_cross_range", "Eq. 28")
    # The model's ω² at each density: the derived ρ_1 returns ξ_1 = x_1² − 1, the printed half.
    values = {pr: 0.48, I: 20.3, x1: 2.5, C_Na: 1.9, u: 7010.0, S: 0.164, x_st: 0.061}
    for form, expected in ((d.derived.rhs, 1.0), (d.printed.rhs, 0.5)):
        rho = float(form.subs(values))
        omega2 = aerodynamics.pitch_frequency_squared(rho, 7010.0, 1.9, 0.164, 0.061, 20.3)
        assert omega2 / 0.48**2 == pytest.approx(expected * (2.5**2 - 1), rel=1e-12)


def test_printed_eq30_is_h_ln_2_too_high(derivation_results):
    (d,) = discrepancies(derivation_results, "eq27_31_cross_range", "Eq. 30")
    n = numerics.paper_numbers()
    values = {h0: n["h_0"], H: n["H"], pr: n["p_r"], I: n["I"], x1: 2.5, rho0: 3e-6,
              C_Na: n["C_N_alpha"], u: n["u"], S: n["S"], x_st: n["x_st"]}
    shift = float((d.printed.rhs - d.derived.rhs).subs(values))
    # H = 20 kft: 20 ln 2 = 13.86 kft, as the discrepancy's reason states.
    assert shift / KILOFOOT == pytest.approx(20 * math.log(2), rel=1e-12)
    # The Eq. 28 reason states the shift in words; it must be this number.
    (d28,) = discrepancies(derivation_results, "eq27_31_cross_range", "Eq. 28")
    assert f"H ln 2 ≈ {shift / KILOFOOT:.1f} kft" in d28.reason
