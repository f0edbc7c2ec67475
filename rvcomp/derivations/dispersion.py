"""Eqs. 15-26: the transverse velocity, the precession angle and the dispersion velocity.

Eq. 1 in ξ and in x = sqrt(1 + ξ) (Eqs. 15-17); the precession slope and
angle of both modes (Eqs. 18-20); V = l p_r θ_0 G and its three forms with
Ḡ = −2 (Eqs. 22-23); the lift-curve factor and its effect on Ḡ (Eqs. 24-26).
Checked against mpmath quadratures, the CasADi slow-ramp integration, the
exact simulation of the paper's case and the paper's printed numbers.
"""

from __future__ import annotations

import math

import mpmath
import numpy as np
import sympy as sp

from .. import theory
from ..models import aerodynamics
from ..units import FOOT
from .numerics import (
    RAMP_TIME,
    lambdify_mp,
    lambdify_np,
    paper_numbers,
    paper_simulation,
    slow_ramp,
)
from .quadrature import average_g, dispersion_integral
from .records import DerivationRecord, derivation
from .symbols import (
    C_A,
    MODES,
    SIGN,
    C_Na,
    G,
    H,
    I,
    Ix,
    K,
    X,
    eps,
    gamma,
    kx,
    l,
    m,
    mu,
    p,
    pr,
    theta,
    theta0,
    u,
    x,
    x_st,
    xi,
    y,
)

__all__ = ["derive_eq15_17_transverse_velocity", "derive_eq18_precession_slope",
           "derive_eq19_20_precession_angle", "derive_eq23_dispersion_velocity",
           "derive_eq24_26_lift_curve"]


# --- Eqs. 15 and 17 ---------------------------------------------------------------------


@derivation("eq15_17_transverse_velocity",
            "Eq. 15 from Eqs. 1, 10, 13, 14; Eq. 17 by the change of variables of Eq. 16",
            ("Eq. 1", "Eq. 10", "Eq. 13", "Eq. 14", "Eq. 15", "Eq. 16", "Eq. 17"))
def derive_eq15_17_transverse_velocity(r: DerivationRecord) -> None:
    """Eqs. 15 and 17: Eq. 1 in ξ, then in x = sqrt(1 + ξ).

    Eq. 1's integrand (L/m) e^{iψ} dt with L/m = ξ p_r² l θ_0 (1 + ξ)^(−1/4)
    (Eqs. 10, 14) and dt = H dξ/(u sin γ ξ) (Eq. 13) gives Eq. 15; ξ = x² − 1,
    dξ = 2x dx turns (1 + ξ)^(−1/4) dξ into 2 sqrt(x) dx (Eq. 17).
    """
    dpsi = sp.Symbol("Delta_psi", real=True)
    integrand_t = (-sp.I * xi * pr**2 * l * theta0 * (1 + xi)**sp.Rational(-1, 4)
                   * sp.exp(sp.I * dpsi))
    r.step("Eq. 1 integrand, −(i/m) L e^{iψ}, with Eqs. 10 and 14", integrand_t)
    dt_dxi = H / (u * sp.sin(gamma) * xi)
    integrand_xi = sp.cancel(integrand_t * dt_dxi)
    r.step("times dt/dξ = H/(u sin γ ξ) (Eq. 13)", integrand_xi)
    prefactor15 = -sp.I * l * H * pr**2 * theta0 / (u * sp.sin(gamma))
    r.identity("= −(i l H p_r² θ_0/(u sin γ)) (1 + ξ)^(−1/4) e^{iΔψ}: Eq. 15",
               integrand_xi - prefactor15 * (1 + xi)**sp.Rational(-1, 4) * sp.exp(sp.I * dpsi),
               sp.expand)
    integrand_x = (integrand_xi.subs(xi, x**2 - 1) * sp.diff(x**2 - 1, x))
    r.step("ξ = x² − 1, dξ = 2x dx (Eq. 16); ξ = 0 is x = 1", sp.powsimp(integrand_x))
    prefactor17 = 2 * prefactor15
    r.identity("= −(2i l H p_r² θ_0/(u sin γ)) sqrt(x) e^{iΔψ}: Eq. 17",
               integrand_x - prefactor17 * sp.sqrt(x) * sp.exp(sp.I * dpsi), sp.powsimp,
               sp.expand)
    _eq1_15_17_agree_by_mpmath(r)


def _eq1_15_17_agree_by_mpmath(r: DerivationRecord) -> None:
    """The three forms of the same integral (Eqs. 1, 15, 17) agree, with Δψ of Eq. 19."""
    K_ = 1.68

    def dpsi_x(x_):
        return -K_ * (mpmath.log(2) - 1 + x_ - mpmath.log(1 + x_))

    upper_xi = mpmath.mpf(8)
    form15 = mpmath.quad(lambda s: (1 + s)**-0.25 * mpmath.expj(dpsi_x(mpmath.sqrt(1 + s))),
                         mpmath.linspace(0, upper_xi, 12))
    form17 = 2 * mpmath.quad(lambda x_: mpmath.sqrt(x_) * mpmath.expj(dpsi_x(x_)),
                             mpmath.linspace(1, mpmath.sqrt(1 + upper_xi), 12))
    # The time form of Eq. 1: ξ = ξ_a exp(t/T), T = H/(u sin γ) = K/(2 p_r), p_r = 1.
    T_ = K_ / 2
    xi_a = mpmath.mpf("1e-12")
    t_end = T_ * mpmath.log(upper_xi / xi_a)

    def in_time(t_):
        xi_t = xi_a * mpmath.exp(t_ / T_)
        return xi_t * (1 + xi_t)**-0.25 * mpmath.expj(dpsi_x(mpmath.sqrt(1 + xi_t)))

    form1 = mpmath.quad(in_time, mpmath.linspace(0, t_end, 40)) / T_
    r.close("∫(1+ξ)^(−1/4)e^{iΔψ}dξ = 2∫sqrt(x)e^{iΔψ}dx = (1/T)∫ξ(1+ξ)^(−1/4)e^{iΔψ}dt "
            "(mpmath, K = 1.68, ξ to 8)", [complex(form17), complex(form1)], complex(form15),
            rtol=1e-9, what="forms")


# --- Eq. 18 -------------------------------------------------------------------------------


def _eq18_derived() -> dict:
    out = {}
    for mode in MODES:
        rate11 = pr * (1 + SIGN[mode] * x)          # Eq. 11 with sqrt(1 + ξ) = x
        dt_dx = H / (u * sp.sin(gamma) * xi) * sp.diff(x**2 - 1, x)
        slope = sp.factor(sp.cancel((rate11 * dt_dx).subs(xi, x**2 - 1)))
        out[mode] = {"rate": rate11, "dt_dx": dt_dx.subs(xi, x**2 - 1),
                     "slope": sp.factor(slope.subs(pr, K * u * sp.sin(gamma) / (2 * H)))}
    return out


@derivation("eq18_precession_slope", "Eq. 18, both modes, from Eqs. 11, 13 and 16",
            ("Eq. 11", "Eq. 13", "Eq. 16", "Eq. 18", "Eq. 21"))
def derive_eq18_precession_slope(r: DerivationRecord) -> None:
    """Eq. 18: dψ±/dx = ψ̇± dt/dx = ±K x/(x ∓ 1).

    ψ̇± = p_r(1 ± x) (Eq. 11 with Eq. 16), dt = H dξ/(u sin γ ξ) (Eq. 13) and
    dξ = 2x dx: the factor (1 ± x)/(x² − 1) cancels to 1/(x − 1) or
    −1/(x + 1). The printed Eq. 18 is unreadable in the scan; its plausible
    reading, with one overall minus sign, would be wrong for the positive mode.
    """
    derived = _eq18_derived()
    for mode in MODES:
        sign = SIGN[mode]
        r.step(f"{mode}: ψ̇ (Eq. 11, x = sqrt(1 + ξ)) and dt/dx (Eqs. 13, 16)",
               (derived[mode]["rate"], derived[mode]["dt_dx"]))
        r.step(f"{mode}: dψ/dx with p_r = K u sin γ/(2H) (Eq. 21)", derived[mode]["slope"])
        expected = K * x / (x - 1) if sign > 0 else -K * x / (x + 1)
        r.identity(f"{mode}: dψ/dx = {'+K x/(x − 1)' if sign > 0 else '−K x/(x + 1)'}",
                   derived[mode]["slope"] - expected, sp.cancel)
    printed_reading = -K * x / (x - 1)
    r.identity("the printed form read as −K x/(x ∓ 1) has the wrong sign for positive "
               "precession (it is minus the derived slope)",
               printed_reading + derived["positive"]["slope"], sp.cancel)
    # Numerically against the exact motion: the CasADi slow ramp (K = 40, θ_0 = 1 deg):
    # dψ/dx = ψ̇ / (dx/dt), dx/dt = ξ/(2xT) (p_r = 1).
    theta0_ = math.radians(1.0)
    for mode in MODES:
        ramp = slow_ramp(theta0_, mode)
        keep = ramp["xi"] > 0.05
        dx_dt = ramp["xi"][keep] / (2 * ramp["x"][keep] * RAMP_TIME)
        slope_f = lambdify_np(derived[mode]["slope"], K, x)
        r.close(f"{mode}: exact ψ̇/(dx/dt) from the CasADi slow ramp matches dψ/dx",
                ramp["psi_rate"][keep] / dx_dt, slope_f(ramp["K"], ramp["x"][keep]), rtol=2e-3)
        r.close(f"{mode}: rvcomp.theory.precession_angle_derivative is the derived slope",
                theory.precession_angle_derivative(ramp["x"][keep], 1.68, mode),
                slope_f(1.68, ramp["x"][keep]), rtol=1e-14)
    r.discrepancy(
        "Eq. 18", "printed Eq. 18 unreadable in the scan, so whether it is wrong is not known; "
        "derived: dψ±/dx = ±K x/(x ∓ 1)",
        "−(2Hp_r/(u sin γ)) x/(x ≠ l)  [scan; plausibly −K x/(x ∓ 1)]",
        (derived["positive"]["slope"], derived["negative"]["slope"]), "derived",
        "what is known: Eq. 11 gives ψ̇+ = p_r(1 + x) > 0 and ψ̇− = p_r(1 − x) < 0 while x "
        "increases, so the two slopes have opposite signs, and the plausible reading "
        "−K x/(x ∓ 1), with one overall minus sign, holds for the negative mode only; the "
        "paper's own Eqs. 19 and 20 differentiate to the derived −K x/(x + 1) and "
        "+K x/(x − 1), which the paper uses from there on, and the exact CasADi motion agrees.")


# --- Eqs. 19 and 20 -------------------------------------------------------------------


@derivation("eq19_20_precession_angle", "Eqs. 19 and 20 by integrating Eq. 18",
            ("Eq. 18", "Eq. 19", "Eq. 20", "Eq. 21"))
def derive_eq19_20_precession_angle(r: DerivationRecord) -> None:
    """Eqs. 19-20: Δψ−(x) from 1 to x and Δψ+(x) from 1 + ε to x, and back.

    The positive slope K x/(x − 1) is singular at x = 1, hence the lower limit
    1 + ε.
    """
    slopes = {mode: _eq18_derived()[mode]["slope"] for mode in MODES}
    neg = sp.integrate(slopes["negative"].subs(x, sp.Symbol("s", positive=True)),
                       (sp.Symbol("s", positive=True), 1, X))
    r.step("∫_1^X of −K x/(x + 1)", neg)
    printed19 = -K * (sp.log(2) - 1 + X - sp.log(1 + X))
    r.identity("equals Eq. 19", neg - printed19, sp.expand_log, sp.expand)
    pos = sp.integrate(slopes["positive"].subs(x, sp.Symbol("s", positive=True)),
                       (sp.Symbol("s", positive=True), 1 + eps, X))
    r.step("∫_{1+ε}^X of K x/(x − 1) (X > 1 + ε)", pos)
    printed20 = K * (X - 1 + sp.log(X - 1) - eps - sp.log(eps))
    r.identity("equals Eq. 20", pos - printed20, sp.expand_log, sp.expand)
    r.identity("back by differentiation: d(Eq. 19)/dX = −K X/(X + 1)",
               sp.diff(printed19, X) - slopes["negative"].subs(x, X), sp.cancel)
    r.identity("back by differentiation: d(Eq. 20)/dX = K X/(X − 1)",
               sp.diff(printed20, X) - slopes["positive"].subs(x, X), sp.cancel)
    r.identity("both vanish at their lower limits",
               printed19.subs(X, 1) + printed20.subs(X, 1 + eps), sp.expand)
    # Numerically: mpmath quadrature of Eq. 18 against the lambdified Eqs. 19-20.
    K_, eps_ = 1.68, 1e-3
    xs = [1.5, 2.0, 3.0, 5.0, 10.0]
    f19, f20 = lambdify_mp(printed19, K, X), lambdify_mp(printed20, K, X, eps)
    s18n, s18p = lambdify_mp(slopes["negative"], K, x), lambdify_mp(slopes["positive"], K, x)
    quad_n = [float(mpmath.quad(lambda s: s18n(K_, s), [1, v_])) for v_ in xs]
    quad_p = [float(mpmath.quad(lambda s: s18p(K_, s), [1 + eps_, 1.01, 1.1, v_])) for v_ in xs]
    r.close("rvcomp.theory.precession_angle is Eqs. 19 and 20",
            [*theory.precession_angle(np.array(xs), K_, "negative"),
             *theory.precession_angle(np.array(xs), K_, "positive", eps_)],
            [float(f19(K_, v_)) for v_ in xs] + [float(f20(K_, v_, eps_)) for v_ in xs],
            rtol=1e-13)
    r.close("mpmath ∫ Eq. 18 = Eqs. 19 and 20 (K = 1.68, ε = 0.001, X to 10)",
            quad_n + quad_p,
            [float(f19(K_, v_)) for v_ in xs] + [float(f20(K_, v_, eps_)) for v_ in xs],
            rtol=1e-12)
    # And against the exact motion: ψ(x) − ψ(x_start) along the CasADi slow ramp.
    theta0_ = math.radians(1.0)
    for mode, formula in (("negative", f19), ("positive", f20)):
        ramp = slow_ramp(theta0_, mode)
        keep = ramp["xi"] > 0.05
        if mode == "negative":
            predicted = [float(formula(ramp["K"], v_)) for v_ in ramp["x"][keep]]
        else:
            predicted = [float(formula(ramp["K"], v_, ramp["x_start"] - 1))
                         for v_ in ramp["x"][keep]]
        r.close(f"{mode}: the exact precession angle of the CasADi slow ramp follows "
                f"Eq. {19 if mode == 'negative' else 20}",
                ramp["psi"][keep] - ramp["psi"][0], predicted, rtol=2e-3)


# --- Eqs. 22 and 23 ---------------------------------------------------------------------


@derivation("eq23_dispersion_velocity", "Eq. 23 from Eqs. 17, 21, 22 and Ḡ = −2; its three forms",
            ("Eq. 17", "Eq. 21", "Eq. 22", "Eq. 23"))
def derive_eq23_dispersion_velocity(r: DerivationRecord) -> None:
    """Eq. 23: V = l p_r θ_0 G, so V̄− = −2 l p_r θ_0 = −I_x p θ_0/(m x_st) = −k_x² p θ_0/x_st.

    Eq. 17 is V = −(2i l H p_r² θ_0/(u sin γ)) J with J = ∫_1^x sqrt(x) e^{iΔψ} dx,
    and Eq. 22 defines G = −iK J; eliminating J with K = 2Hp_r/(u sin γ) leaves
    V = l p_r θ_0 G.
    """
    J = sp.Symbol("J")
    V17 = -2 * sp.I * l * H * pr**2 * theta0 / (u * sp.sin(gamma)) * J
    J_of_G = sp.solve(sp.Eq(G, -sp.I * K * J), J)[0]
    V = sp.cancel(V17.subs(J, J_of_G).subs(K, 2 * H * pr / (u * sp.sin(gamma))))
    r.step("Eq. 17 with J from Eq. 22 and K from Eq. 21", sp.Eq(sp.Symbol("V"), V))
    r.identity("V = l p_r θ_0 G", V - l * pr * theta0 * G, sp.expand)
    form1 = V.subs(G, -2)
    r.step("with Ḡ = −2 (Appendix A)", form1)
    form2 = form1.subs({l: I / (m * x_st), pr: mu * p / 2}).subs(mu, Ix / I)
    form3 = form2.subs(Ix, m * kx**2)
    r.identity("first form = −2 l p_r θ_0", form1 + 2 * l * pr * theta0)
    r.identity("second form: l = I/(m x_st), p_r = I_x p/(2I) give −I_x p θ_0/(m x_st)",
               form2 + Ix * p * theta0 / (m * x_st), sp.cancel)
    r.identity("third form: I_x = m k_x² gives −k_x² p θ_0/x_st",
               form3 + kx**2 * p * theta0 / x_st, sp.cancel)
    # Numerically: the paper's case.
    n = paper_numbers()
    value = float(lambdify_np(form2, Ix, p, theta0, m, x_st)(n["I_x"], n["p"], n["theta_0"], n["m"],
                                                     n["x_st"]))
    r.close("paper's case: Eq. 23 = −2.90 ft/s (as printed, to its 3 digits)", value / FOOT, -2.90,
            atol=0.005)
    r.close("rvcomp.theory.dispersion_velocity_eq23 gives the same", value,
            theory.dispersion_velocity_eq23(n["I_x"], n["p"], n["theta_0"], n["m"], n["x_st"]),
            rtol=1e-12)
    first = float(lambdify_np(form1, l, pr, theta0)(n["I"] / (n["m"] * n["x_st"]), n["p_r"],
                                            n["theta_0"]))
    third = float(lambdify_np(form3, kx, p, theta0, x_st)(math.sqrt(n["I_x"] / n["m"]), n["p"],
                                                  n["theta_0"], n["x_st"]))
    r.close("the three forms agree numerically", [first, third], value, rtol=1e-12,
            what="forms")
    # Ḡ itself, from an independent mpmath quadrature of Eq. 22 (values at v'' = 0).
    g_bar, spread = average_g(1.68)
    r.close(f"mpmath: the Appendix A average of Re G at K = 1.68 is the paper's −2.0 "
            f"(here {g_bar:.3f} ± {spread:.3f})", g_bar, -2.0, atol=0.05)
    uppers = np.array([0.7, 2.0, 5.0, 9.0])
    r.close("two independent quadratures of G: mpmath here, Gauss-Legendre in "
            "rvcomp.theory.dispersion_integral (K = 1.68)",
            theory.dispersion_integral(1.0 + uppers, 1.68),
            [dispersion_integral(1.68, v_) for v_ in uppers], rtol=1e-9, atol=1e-12)
    theory_bar = theory.dispersion_integral_average(1.68, method="inflection", count=8).real
    r.close("rvcomp.theory's inflection-point average agrees with this one", theory_bar, g_bar,
            atol=1e-8)
    result = paper_simulation()
    exact = result.mean_over_cycles(0, 3).real
    r.close("Eq. 23 is 12 % above the exact mean of v over the first three cycles, as the paper "
            "finds (−2.90 against −2.60 ft/s)", value / exact, 2.90 / 2.60, rtol=0.01)
    r.note(f"Exact simulation (paper's case, CVODES): mean v over the first three cycles "
           f"{exact / FOOT:.3f} ft/s (paper, Fig. 7: −2.60 ft/s); K = {result.K:.3f}.")


# --- Eqs. 24 to 26 ----------------------------------------------------------------------


@derivation("eq24_26_lift_curve", "Eqs. 24-26: the lift-curve factor and its effect on Ḡ",
            ("Eq. 10", "Eq. 16", "Eq. 22", "Eq. 24", "Eq. 25", "Eq. 26"))
def derive_eq24_26_lift_curve(r: DerivationRecord) -> None:
    """Eqs. 24-26: C_L/C_N per unit angle = cos θ − C_A/C_Nα, θ = θ_0/sqrt(x), and Eq. 26.

    C_L = C_N cos θ − C_A sin θ with C_N = C_Nα sin θ; per unit angle
    (sin θ ≈ θ) and divided by C_Nα, cos θ − C_A/C_Nα (Eq. 24); Eqs. 10 and 16
    make θ = θ_0 x^(−1/2) (Eq. 25); with cos → 1 the factor is a constant and
    Ḡ = −2(1 − C_A/C_Nα) (Eq. 26).
    """
    factor24 = sp.cancel((C_Na * sp.sin(theta) * sp.cos(theta) - C_A * sp.sin(theta))
                         / (C_Na * sp.sin(theta)))
    r.step("C_L/(C_Nα sin θ)", factor24)
    r.identity("= cos θ − C_A/C_Nα (Eq. 24)", factor24 - (sp.cos(theta) - C_A / C_Na), sp.expand)
    theta_x = (theta0 * (1 + xi)**sp.Rational(-1, 4)).subs(xi, x**2 - 1)
    r.identity("Eq. 10 with Eq. 16: θ = θ_0/sqrt(x)", theta_x - theta0 / sp.sqrt(x), sp.powsimp)
    factor25 = factor24.subs(theta, theta_x)
    r.step("Eq. 25: the factor in the integrand of Eq. 22", factor25)
    eq26 = (-2 * l * pr * theta0 * factor25.subs(sp.cos(theta_x), 1)).subs(
        {l: I / (m * x_st), pr: Ix * p / (2 * I)})
    r.identity("with cos → 1: V̄− = −(I_x p θ_0/(m x_st))(1 − C_A/C_Nα) (Eq. 26)",
               eq26 + Ix * p * theta0 / (m * x_st) * (1 - C_A / C_Na), sp.expand)
    n = paper_numbers()
    v26 = float(lambdify_np(eq26, Ix, p, theta0, m, x_st, C_A, C_Na)(
        n["I_x"], n["p"], n["theta_0"], n["m"], n["x_st"], n["C_A"], n["C_N_alpha"]))
    r.close("paper's case: Eq. 26 = −2.75 ft/s", v26 / FOOT, -2.75, atol=0.005)
    r.close("CasADi lift / (C_Nα q S sin θ) is the Eq. 24 factor",
            [float(aerodynamics.lift_coefficient_per_sin(math.cos(v_), n["C_N_alpha"], n["C_A"]))
             / n["C_N_alpha"] for v_ in (0.1, 0.35, 0.7)],
            [float(lambdify_np(factor24, theta, C_A, C_Na)(v_, n["C_A"], n["C_N_alpha"]))
             for v_ in (0.1, 0.35, 0.7)],
            rtol=1e-14)
    # Ḡ with the Eq. 25 factor in the integrand, by mpmath: the paper's −1.78 and −2.59 ft/s.
    amplitude = sp.sqrt(1 + y) * factor25.subs(x, 1 + y).subs(
        {theta0: n["theta_0"], C_A: n["C_A"], C_Na: n["C_N_alpha"]})
    g25, spread = average_g(1.68, amplitude)
    r.close(f"mpmath: average of Re G with the Eq. 25 factor at K = 1.68 is the paper's −1.78 "
            f"(here {g25:.3f} ± {spread:.3f})", g25, -1.78, atol=0.01)
    result = paper_simulation()
    g25_case, _ = average_g(result.K, amplitude)
    v25 = n["I"] / (n["m"] * n["x_st"]) * n["p_r"] * n["theta_0"] * g25_case
    exact = result.mean_over_cycles(0, 3).real
    r.close(f"l p_r θ_0 Ḡ (Eq. 25 factor, case K = {result.K:.3f}) = {v25 / FOOT:.3f} ft/s matches "
            f"the exact mean of v, {exact / FOOT:.3f} ft/s (paper: −2.59 against −2.60)",
            v25, exact, rtol=0.01)


