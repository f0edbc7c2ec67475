"""Appendix B: the change of variable of B6, and the damping of B1-B5.

B6 from B5 by y = x − 1; B3-B4, the convergence of the angle of attack with
the damping of B1-B2, derived from the linearised Eqs. 2-3 on each
quasi-steady mode. Checked against mpmath quadratures, the CasADi model's
linearised modes and a damped slow-ramp integration, and the paper's b.
"""

from __future__ import annotations

import math

import mpmath
import numpy as np
import sympy as sp

from .. import theory
from .numerics import lambdify_mp, lambdify_np, mode_eigenvalues, paper_numbers, slow_ramp
from .quadrature import average_g
from .records import DerivationRecord, derivation
from .rewriting import dot_notation
from .symbols import (
    MODES,
    SIGN,
    C_md,
    C_Na,
    H,
    I,
    K,
    S,
    b,
    d,
    eps,
    gamma,
    m,
    mu,
    nu,
    omega,
    p,
    pr,
    psi_of_y,
    psi_t,
    psiddot,
    psidot,
    t,
    theta_t,
    u,
    x,
    x_st,
    xi,
    y,
)

__all__ = ["derive_appendix_b_change_of_variable", "derive_appendix_b_damping"]

@derivation("appendix_b_change_of_variable", "B6 from B5 by y = x − 1",
            ("Eq. A2", "Eq. B5", "Eq. B6"))
def derive_appendix_b_change_of_variable(r: DerivationRecord) -> None:
    """B6: x² − 1 = y(y + 2) and sqrt(x) = sqrt(1 + y) under x = 1 + y; the limits become 0, Y."""
    dpsi = sp.Symbol("psi", real=True)
    b5 = -sp.I * K * sp.sqrt(x) * sp.exp(-b * (x**2 - 1)) * sp.exp(sp.I * dpsi)
    b6 = b5.subs(x, 1 + y)
    r.step("B5's integrand with x = 1 + y (dx = dy; x = 1 is y = 0)", b6)
    r.identity("x² − 1 = y(y + 2)", ((1 + y)**2 - 1) - y * (y + 2), sp.expand)
    r.identity("the integrand is B6's", b6 - (-sp.I * K * sp.sqrt(1 + y) * sp.exp(-b * y * (y + 2))
                                             * sp.exp(sp.I * dpsi)),
               lambda e: sp.expand(e, power_exp=True))
    K_, b_ = 1.68, 0.05
    f_b5 = lambdify_mp(b5.subs(dpsi, -K * (sp.log(2) - 1 + x - sp.log(1 + x))), K, b, x)
    f_b6 = lambdify_mp(b6.subs(dpsi, psi_of_y), K, b, y)
    uppers = [1.0, 3.0, 6.0]
    r.close("mpmath: B5 and B6 integrals agree (K = 1.68, b = 0.05)",
            [complex(mpmath.quad(lambda s: f_b6(K_, b_, s), mpmath.linspace(0, v_, 8)))
             for v_ in uppers],
            [complex(mpmath.quad(lambda s: f_b5(K_, b_, s), mpmath.linspace(1, 1 + v_, 8)))
             for v_ in uppers],
            rtol=1e-12)


@derivation("appendix_b_damping", "B3-B4: angle-of-attack convergence with damping; b",
            ("Eq. 10", "Eq. B1", "Eq. B2", "Eq. B3", "Eq. B4", "Eq. B5"))
def derive_appendix_b_damping(r: DerivationRecord) -> None:
    """B3-B4 from the linearised Eqs. 2-3 with the damping of B1-B2.

    In ζ = θ e^{iψ}, Eqs. 2-3 to first order in θ with M_θ̇/I = M_ψ̇/I = −ν are
    the real and imaginary parts of ζ̈ + (ν − iμp)ζ̇ + ω²ζ = 0. The imaginary
    part (Eq. 3) is θ̇(2ψ̇ − μp) + θψ̈ + νψ̇θ = 0: on a quasi-steady mode
    (Eq. 11, 2ψ̇ − μp = ±2p_r x) it gives d ln θ = −dx/(2x) − (ν/2)(1 ∓ 1/x) dt.
    The first term is Eq. 10, θ ∝ x^(−1/2) = (1 + ξ)^(−1/4): the printed
    (1 + ξ)^(−1/2) of B3 is a misprint. With ν = ν_1 ξ (ν ∝ ρ ∝ ξ) and
    Eq. 13, the damping term integrates to −b(x − 1)² for negative precession
    (−b(x − 1)(x + 3) for positive) with b exactly the printed B4; B3's
    exp[−b(x² − 1)] is the mean of the two, i.e. a damping rate ν/2 that
    ignores the spin.
    """
    imag_part = _complex_angle_equation(r)
    damping_rates = _damping_rates_on_the_modes(r, imag_part)
    b_printed = _damping_exponents(r, damping_rates)
    b_value = _paper_value_of_b(r, b_printed)
    _damping_in_the_model(r)
    losses = _damping_effect_on_g(r, b_value)
    _b3_discrepancies(r, *losses)


def _complex_angle_equation(r: DerivationRecord):
    """Eqs. 2-3 linearised with the damping of B1 are ζ̈ + (ν − iμp)ζ̇ + ω²ζ = 0.

    Returns the imaginary part of that equation over e^{iψ} (the linearised Eq. 3).
    """
    th_f, ps_f = theta_t, psi_t
    zeta = th_f * sp.exp(sp.I * ps_f)
    linear = sp.diff(zeta, t, 2) + (nu - sp.I * mu * p) * sp.diff(zeta, t) + omega**2 * zeta
    body = sp.expand(linear * sp.exp(-sp.I * ps_f))
    real_part = body.subs(sp.I, 0)
    imag_part = sp.expand((body - real_part) / sp.I)
    r.step("ζ̈ + (ν − iμp)ζ̇ + ω²ζ, ζ = θ e^{iψ}, divided by e^{iψ}: real and imaginary parts",
           (dot_notation(real_part), dot_notation(imag_part)))

    def first_order(expr):
        # θ → εθ, to first order in ε, then ε = 1.
        scaled = expr.subs(th_f, eps * th_f).doit()
        return sp.series(scaled, eps, 0, 2).removeO().subs(eps, 1)

    small2 = first_order(sp.diff(th_f, t, 2) + mu * p * ps_f.diff(t) * sp.sin(th_f)
                         - ps_f.diff(t)**2 * sp.sin(th_f) * sp.cos(th_f)
                         + omega**2 * sp.sin(th_f) + nu * th_f.diff(t))
    r.identity("real part = Eq. 2 with Eq. 5 and M_θ̇/I = −ν, to first order in θ",
               real_part - small2, sp.expand)
    small3 = first_order(sp.diff(ps_f.diff(t) * sp.sin(th_f), t)
                         + th_f.diff(t) * ps_f.diff(t) * sp.cos(th_f) - mu * p * th_f.diff(t)
                         + nu * ps_f.diff(t) * sp.sin(th_f))
    r.identity("imaginary part = Eq. 3 with M_ψ̇/I = −ν, to first order in θ",
               imag_part - small3, sp.expand)
    return imag_part


def _damping_rates_on_the_modes(r: DerivationRecord, imag_part) -> dict:
    """D ln θ/dt on each quasi-steady mode: −(1/(2x)) dx/dt and the damping −(ν/2)(1 ± 1/x).

    Returns the damping part by mode.
    """
    th_f, ps_f = theta_t, psi_t
    dlnth = sp.Symbol("dlntheta_dt")
    amplitude_eq = imag_part.subs(th_f.diff(t), dlnth * th_f).subs(
        ps_f.diff(t, 2), psiddot).subs(ps_f.diff(t), psidot)
    rate_of_log = sp.solve(amplitude_eq, dlnth)[0]
    r.step("d ln θ/dt from the imaginary part", rate_of_log)
    xdot = sp.Symbol("xdot")
    damping_rates = {}
    for mode in MODES:
        sign = SIGN[mode]
        rate11 = pr * (1 + sign * x)
        per_mode = sp.cancel(rate_of_log.subs({psiddot: sp.diff(rate11, x) * xdot,
                                               psidot: rate11, mu: 2 * pr / p}))
        undamped = sp.cancel(per_mode.subs(nu, 0) / xdot)
        damping = sp.cancel(per_mode - per_mode.subs(nu, 0))
        r.step(f"{mode}: d ln θ/dt on ψ̇ = p_r(1 {'+' if sign > 0 else '−'} x): "
               f"(d ln θ/dx) ẋ + damping", (undamped, damping))
        r.identity(f"{mode}: undamped d ln θ/dx = −1/(2x): θ ∝ x^(−1/2) = (1 + ξ)^(−1/4)",
                   undamped + 1 / (2 * x), sp.cancel)
        r.identity(f"{mode}: damping rate −(ν/2)(1 {'+' if sign > 0 else '−'} 1/x)",
                   damping + nu / 2 * (1 + sign / x), sp.cancel)
        damping_rates[mode] = damping
    return damping_rates


def _damping_exponents(r: DerivationRecord, damping_rates: dict):
    """The damping rates integrated along the path with ν = ν_1 ξ: −b(x − 1)², b of B4.

    Returns the printed b of B4.
    """
    # ν ∝ ρ ∝ ξ: ν = ν_1 ξ with ν_1 from B2 and ξ from ω² = C_Nα (ρu²/2) S x_st/I.
    rho_ = sp.Symbol("rho", positive=True)
    nu_b2 = rho_ * u * S / (2 * m) * (C_Na - m * d**2 / (2 * I) * C_md)
    rho_of_xi = sp.solve(sp.Eq(xi, C_Na * rho_ * u**2 / 2 * S * x_st / (I * pr**2)), rho_)[0]
    nu1 = sp.cancel(nu_b2.subs(rho_, rho_of_xi) / xi)
    r.step("B2 with ρ from ξ: ν = ν_1 ξ", sp.Eq(sp.Symbol("nu_1"), nu1))
    dt_dxi = H / (u * sp.sin(gamma) * xi)
    exponents = {}
    for mode in MODES:
        integrand = sp.cancel((damping_rates[mode].subs(nu, nu1 * xi) * dt_dxi).subs(
            xi, x**2 - 1) * 2 * x)
        exponents[mode] = sp.factor(sp.integrate(integrand.subs(x, sp.Symbol("s", positive=True)),
                                                 (sp.Symbol("s", positive=True), 1, x)))
        r.step(f"{mode}: ∫ damping dt with Eq. 13, x from 1", exponents[mode])
    b_printed = pr**2 * I * H / (2 * u**2 * m * x_st * sp.sin(gamma)) * (
        1 - m * d**2 / (2 * I) * C_md / C_Na)
    r.identity("negative precession: the exponent is −b (x − 1)² with b the printed B4",
               exponents["negative"] + b_printed * (x - 1)**2, sp.expand)
    r.identity("positive precession: −b (x − 1)(x + 3), same b",
               exponents["positive"] + b_printed * (x - 1) * (x + 3), sp.expand)
    r.identity("B3's exponent −b(x² − 1) = −bξ is the mean of the two modes' exponents",
               (exponents["negative"] + exponents["positive"]) / 2 + b_printed * (x**2 - 1),
               sp.expand)
    r.identity("B3's two sides agree only with the exponent −1/4: (1 + ξ)^(−1/4) = x^(−1/2)",
               ((1 + xi)**sp.Rational(-1, 4)).subs(xi, x**2 - 1) - x**sp.Rational(-1, 2),
               sp.powsimp)
    return b_printed


def _paper_value_of_b(r: DerivationRecord, b_printed) -> float:
    """B4 for the paper's case with C_mq + C_mα̇ = −5 and H = 20 kft: the paper's 2.05e-4."""
    n = paper_numbers()
    b_value = float(lambdify_np(b_printed, pr, I, H, u, m, x_st, gamma, d, C_md, C_Na)(
        n["p_r"], n["I"], n["H"], n["u"], n["m"], n["x_st"], n["gamma"], n["d"], -5.0,
        n["C_N_alpha"]))
    r.close(f"B4 for the paper's case, C_mq + C_mα̇ = −5, H = 20 kft: b = {b_value:.4g} = the "
            "paper's 2.05e-4 (to its 3 digits)", b_value, 2.05e-4, atol=0.005e-4)
    r.close("rvcomp.theory.damping_exponent_b is the derived b",
            theory.damping_exponent_b(n["p_r"], n["I"], n["H"], n["u"], n["m"], n["x_st"],
                                      n["gamma"], n["d"], -5.0, n["C_N_alpha"]), b_value,
            rtol=1e-13)
    return b_value


def _damping_in_the_model(r: DerivationRecord) -> None:
    """The CasADi model: linearised modal damping, and a slow ramp with ν = ν_1 ξ.

    The integration tells the derived damping factor from the printed one.
    """
    xis = np.array([0.3, 3.0, 30.0])
    nu_small = 1e-4
    eig = np.array([mode_eigenvalues(v_, nu_small) for v_ in xis])
    xs_ = np.sqrt(1 + xis)
    r.close("linearised CasADi modes decay at −(ν/2)(1 ± 1/x)", eig.real.ravel(),
            np.column_stack([-(nu_small / 2) * (1 + 1 / xs_),
                             -(nu_small / 2) * (1 - 1 / xs_)]).ravel(),
            rtol=1e-6)
    b_ramp = 0.02
    theta0_ = math.radians(1.0)
    exponent_symbolic = {"negative": -b * (x - 1)**2, "positive": -b * (x - 1) * (x + 3)}
    for mode in MODES:
        ramp = slow_ramp(theta0_, mode, b_ramp)
        predicted = theta0_ / np.sqrt(ramp["x"]) * lambdify_np(
            sp.exp(exponent_symbolic[mode]), b, x)(b_ramp, ramp["x"])
        r.close(f"{mode}: exact damped motion (CasADi slow ramp, b = {b_ramp}) follows "
                f"x^(−1/2) exp({sp.sstr(exponent_symbolic[mode])})", ramp["theta"], predicted,
                rtol=2e-3)
    ramp = slow_ramp(theta0_, "negative", b_ramp)
    printed_factor = theta0_ / np.sqrt(ramp["x"]) * np.exp(-b_ramp * (ramp["x"]**2 - 1))
    miss = float(np.max(np.abs(ramp["theta"] / printed_factor - 1)))
    r.condition("the printed factor exp[−b(x² − 1)] misses the exact negative mode by over 10 % "
                "at x = 5", miss > 0.10, f"largest relative error {miss:.3f}")


def _damping_effect_on_g(r: DerivationRecord, b_value: float) -> tuple:
    """The paper's b leaves Ḡ essentially unchanged (the paper's conclusion).

    Returns x_1 of Eq. 29 (K = 1.68) and the losses 1 − exp(exponent) there,
    printed and derived.
    """
    amplitude_damped = sp.sqrt(1 + y) * sp.exp(-b_value * y**2)
    g0, _ = average_g(1.68)
    gd, _ = average_g(1.68, amplitude_damped)
    gp, _ = average_g(1.68, sp.sqrt(1 + y) * sp.exp(-b_value * y * (y + 2)))
    r.close("with b = 2.05e-4, the damping changes Ḡ (K = 1.68) by under 1 % with either factor",
            [gd, gp], g0, rtol=0.01, what="factors")
    x_quarter = float(theory.quarter_cycle_x(1.68))
    loss_printed = 1 - math.exp(-b_value * (x_quarter**2 - 1))
    loss_derived = 1 - math.exp(-b_value * (x_quarter - 1)**2)
    r.condition("B6's damping term stays within 1 % of unity up to the deflection (x_1 of "
                "Eq. 29, K = 1.68), printed or derived", max(loss_printed, loss_derived) < 0.01,
                f"x_1 = {x_quarter:.3f}: 1 − exp[−b(x_1² − 1)] = {loss_printed:.2e}, "
                f"1 − exp[−b(x_1 − 1)²] = {loss_derived:.2e}")
    return x_quarter, loss_printed, loss_derived


def _b3_discrepancies(r: DerivationRecord, x_quarter: float, loss_printed: float,
                      loss_derived: float) -> None:
    """B3's exponent misprint and its spin-free damping factor."""
    r.discrepancy(
        "Eq. B3", "printed B3 exponent (1 + ξ)^(−1/2) is a misprint for (1 + ξ)^(−1/4)",
        sp.Eq(sp.Symbol("theta_ratio"), (1 + xi)**sp.Rational(-1, 2) * sp.exp(-b * xi)),
        sp.Eq(sp.Symbol("theta_ratio"), (1 + xi)**sp.Rational(-1, 4) * sp.exp(-b * xi)),
        "derived",
        "the undamped limit must be Eq. 10, (1 + ξ)^(−1/4), which the amplitude equation "
        "derives, and B3's own right side x^(−1/2) equals (1 + ξ)^(−1/4).")
    r.discrepancy(
        "Eq. B3", "B3's damping factor exp(−bξ) is the spin-free mean; negative precession "
                  "damps as exp[−b(x − 1)²]",
        sp.exp(-b * (x**2 - 1)), sp.exp(-b * (x - 1)**2), "derived",
        "on the quasi-steady negative mode of Eqs. 2-3 with B1 the amplitude decays at "
        "(ν/2)(1 − 1/x), not ν/2 (linearised CasADi eigenvalues and a CasADi integration "
        "confirm it); b itself is B4's. exp(−bξ) overstates the exponent by (x + 1)/(x − 1), "
        "which does not change the paper's conclusion: with b = 2.05e-4 at the deflection "
        f"(x_1 = {x_quarter:.2f}) the factors differ from 1 by {loss_printed:.1e} (printed) and "
        f"{loss_derived:.1e} (derived).")
