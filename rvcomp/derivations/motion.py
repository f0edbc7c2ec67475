"""Eqs. 6-14: the angular motion through the atmosphere, derived from Eqs. 2-3.

Eq. 6 as a first integral of Eq. 3 and the constants of Eq. 7; the
quasi-steady precession rates (Eq. 8) and angle of attack (Eq. 9); their
small-angle limits (Eqs. 10-11); the rate of ξ along the path (Eq. 13); the
lift in terms of ξ (Eq. 14). Checked against the CasADi model of Eqs. 2-3
(its accelerations, its linearised modes, a slow-ramp integration) and the
exact simulation of the paper's case.
"""

from __future__ import annotations

import math

import numpy as np
import sympy as sp

from .. import theory
from ..case.atmosphere import ExponentialAtmosphere
from ..models import aerodynamics
from .numerics import (
    lambdify_np,
    mode_eigenvalues,
    model_accelerations,
    paper_numbers,
    paper_simulation,
    slow_ramp,
)
from .records import DerivationRecord, derivation
from .rewriting import dot_notation
from .symbols import (
    C_A,
    MODES,
    SIGN,
    C_Na,
    H,
    I,
    S,
    c,
    gamma,
    l,
    m,
    mu,
    omega,
    p,
    pr,
    psi_t,
    psiddot,
    psidot,
    q,
    rho0,
    t,
    theta,
    theta0,
    theta_t,
    thetadot,
    u,
    x_st,
    xi,
)

__all__ = ["derive_eq6_first_integral", "derive_eq8_quasi_steady_precession",
           "derive_eq9_angle_of_attack", "derive_eq10_11_small_angle", "derive_eq13_xi_rate",
           "derive_eq14_lift"]


# --- Eqs. 3, 6, 7 -----------------------------------------------------------------------


@derivation("eq6_first_integral", "Eq. 6 as a first integral of Eq. 3; the constants of Eq. 7",
            ("Eq. 2", "Eq. 3", "Eq. 6", "Eq. 7"))
def derive_eq6_first_integral(r: DerivationRecord) -> None:
    """Eq. 6 integrates Eq. 3 without yaw damping; Eq. 7's constants from the two entry motions.

    With W = ψ̇ sin θ taken as a function of θ along the motion (d/dt = θ̇ d/dθ),
    Eq. 3 with M_ψ̇ = 0 is θ̇ (dW/dθ + W cot θ − μp) = 0, a linear first-order
    equation that sympy solves: W sin θ + μp cos θ = C, i.e. Eq. 6. The
    constant follows from the exoatmospheric motion: Eq. 2 with ω = 0 and
    θ̈ = θ̇ = 0 has the steady solutions ψ̇ = 0 (no coning, negative precession)
    and ψ̇ = μp/cos θ_0 (symmetric coning, positive precession).
    """
    eq6_printed, eq6_t = _eq6_by_dsolve(r)
    _eq6_conserved_by_the_model(r, eq6_t)
    _eq7_constants(r, eq6_printed)
    _eq6_conserved_by_the_paper_simulation(r)
    r.note("The scan prints the exponent of Eq. 7 as '−τ/2'; it is ∓1 (READING.md), "
           "as derived here.")


def _eq3_left(rate):
    """The left side of Eq. 3 without yaw damping, with ``rate`` for ψ̇."""
    th = theta_t
    return sp.diff(rate * sp.sin(th), t) + th.diff(t) * rate * sp.cos(th) - mu * p * th.diff(t)


def _eq6_by_dsolve(r: DerivationRecord):
    """Eq. 3 as a linear equation in W = ψ̇ sin θ, solved: its constant is Eq. 6's left side.

    Returns the printed left side of Eq. 6 in the symbols θ, ψ̇ and in θ(t), ψ(t).
    """
    th, ps = theta_t, psi_t
    eq3 = _eq3_left(ps.diff(t))
    r.step("Eq. 3 without yaw damping (M_ψ̇ = 0): left side = 0", sp.Eq(dot_notation(eq3), 0))
    W = sp.Function("W")
    ode = sp.Eq(W(theta).diff(theta) + W(theta) * sp.cos(theta) / sp.sin(theta) - mu * p, 0)
    r.step("with W(θ) = ψ̇ sin θ along the motion, d/dt = θ̇ d/dθ: Eq. 3 / θ̇ is linear in W",
           ode)
    r.identity("Eq. 3 with ψ̇ = W(θ)/sin θ is θ̇ times that linear equation",
               _eq3_left(W(th) / sp.sin(th)) - th.diff(t) * ode.lhs.subs(theta, th),
               sp.expand, lambda e: sp.expand(e.doit()))
    solution = r.step("sympy dsolve", sp.dsolve(ode, W(theta)))
    C1 = sp.Symbol("C1")
    wsym = sp.Symbol("W")
    constant = sp.solve(sp.Eq(wsym, solution.rhs), C1)[0].subs(wsym, psidot * sp.sin(theta))
    r.step("solved for the integration constant, with W = ψ̇ sin θ", sp.Eq(C1, constant))
    eq6_printed = psidot * sp.sin(theta)**2 + mu * p * sp.cos(theta)
    r.identity("the constant is the printed left side of Eq. 6", constant - eq6_printed)
    eq6_t = ps.diff(t) * sp.sin(th)**2 + mu * p * sp.cos(th)
    r.identity("back by differentiation: d/dt(Eq. 6) = sin θ × (Eq. 3)",
               sp.diff(eq6_t, t) - sp.sin(th) * eq3)
    return eq6_printed, eq6_t


def _eq6_conserved_by_the_model(r: DerivationRecord, eq6_t) -> None:
    """The CasADi model keeps d/dt(Eq. 6) = 0 at random states (ν = 0)."""
    th, ps = theta_t, psi_t
    dC = sp.diff(eq6_t, t).subs({ps.diff(t, 2): psiddot}).subs(
        {ps.diff(t): psidot, th.diff(t): thetadot}).subs(th, theta)
    dC_f = lambdify_np(dC, theta, thetadot, psidot, psiddot, mu, p)
    rng = np.random.default_rng(6)
    th_s, thd_s, psd_s = rng.uniform(0.05, 1.4, 12), rng.uniform(-2, 2, 12), rng.uniform(-3, 3, 12)
    om2_s, mup_s = rng.uniform(0.1, 20, 12), rng.uniform(0.2, 3, 12)
    _, psdd_s = model_accelerations(th_s, thd_s, psd_s, om2_s, 0.0, mup_s)
    scale = np.abs(psdd_s) + np.abs(psd_s * thd_s) + mup_s * np.abs(thd_s)
    r.close("the CasADi Eqs. 2-3 (ν = 0) keep d/dt(Eq. 6) = 0 at 12 random states",
            dC_f(th_s, thd_s, psd_s, psdd_s, mup_s, 1.0) / scale, 0.0, atol=1e-13,
            what="states")


def _eq7_constants(r: DerivationRecord, eq6_printed) -> None:
    """Eq. 7: the constant of Eq. 6 for the two exoatmospheric motions (rest and coning)."""
    steady = sp.expand(mu * p * psidot * sp.sin(theta0)
                       - psidot**2 * sp.sin(theta0) * sp.cos(theta0))
    r.step("Eq. 2 exoatmospheric (ω = 0), θ̈ = θ̇ = 0 at θ_0", sp.Eq(steady, 0))
    rates = sorted(sp.solve(steady, psidot), key=lambda e: e != 0)
    r.step("steady precession rates: ψ̇ = 0 (no coning) and the coning rate", rates)
    r.identity("the coning rate is μp/cos θ_0 (Fig. 3d)", rates[1] - mu * p / sp.cos(theta0),
               sp.cancel)
    printed7 = {"positive": mu * p * (1 / sp.cos(theta0) - sp.cos(theta)),
                "negative": mu * p * (sp.cos(theta0) - sp.cos(theta))}
    for mode, rate in (("negative", rates[0]), ("positive", rates[1])):
        const = eq6_printed.subs({psidot: rate, theta: theta0})
        eq7 = sp.solve(sp.Eq(eq6_printed, const), psidot)[0] * sp.sin(theta)**2
        r.step(f"{mode} precession: constant of Eq. 6 and ψ̇ sin²θ", (const, eq7))
        power = "-1" if mode == "positive" else "+1"
        r.identity(f"Eq. 7, {mode} precession: ψ̇ sin²θ = μp[(cos θ_0)^({power}) − cos θ]",
                   (eq7 - printed7[mode]).subs(sp.sin(theta0)**2, 1 - sp.cos(theta0)**2),
                   sp.expand, sp.cancel)


def _eq6_conserved_by_the_paper_simulation(r: DerivationRecord) -> None:
    """The exact simulation of the paper's case (zero coning) keeps the negative constant."""
    result = paper_simulation()
    e, v = result.case.entry, result.case.vehicle
    mu_p = v.inertia_ratio * e.roll_rate
    r.close("exact simulation of the paper's case: ψ̇ sin²θ + μp cos θ stays μp cos θ_0",
            result.eq6_constant / mu_p, math.cos(e.angle_of_attack), atol=1e-6,
            what="output points")


# --- Eq. 8 --------------------------------------------------------------------------------


def _eq8_rates() -> dict:
    """ψ̇± solved from Eq. 2 quasi-steady with Eq. 5 (c = cos θ)."""
    quasi_steady = mu * p * psidot * sp.sin(theta) - psidot**2 * sp.sin(theta) * sp.cos(theta) \
        + omega**2 * sp.sin(theta)
    quadratic = sp.expand(sp.cancel(quasi_steady / sp.sin(theta))).subs(
        {mu * p: 2 * pr, omega**2: xi * pr**2}).subs(sp.cos(theta), c)
    roots = sp.solve(quadratic, psidot)
    roots = sorted(roots, key=lambda e: float(e.subs({pr: 1, c: sp.Rational(1, 2), xi: 1})))
    return {"quasi_steady": quasi_steady, "quadratic": quadratic,
            "negative": roots[0], "positive": roots[1]}


def _eq8_printed(mode: str):
    return pr / c * (1 + SIGN[mode] * sp.sqrt(1 + xi * c))


@derivation("eq8_quasi_steady_precession", "Eq. 8 from Eq. 2 with θ̈ = θ̇ = 0 and Eq. 5",
            ("Eq. 2", "Eq. 5", "Eq. 8"))
def derive_eq8_quasi_steady_precession(r: DerivationRecord) -> None:
    """Eq. 8: the quasi-steady precession rates, roots of the quadratic that Eq. 2 becomes.

    Eq. 2 with θ̈ = θ̇ = 0 and M(θ)/I = −ω² sin θ, divided by sin θ, is
    ψ̇² cos θ − μp ψ̇ − ω² = 0; with μp = 2p_r and ω² = ξ p_r² its roots are
    (p_r/cos θ)(1 ± sqrt(1 + ξ cos θ)).
    """
    rates = _eq8_rates()
    r.step("Eq. 2 with θ̈ = θ̇ = 0 and Eq. 5 (all terms on the left)",
           sp.Eq(rates["quasi_steady"], 0))
    r.step("divided by sin θ, with μp = 2p_r, ω² = ξ p_r², c = cos θ", sp.Eq(rates["quadratic"], 0))
    r.step("sympy solve: the two roots", (rates["positive"], rates["negative"]))
    for mode in MODES:
        which = "upper" if mode == "positive" else "lower"
        r.identity(f"the {mode} root is the printed Eq. 8 with the {which} sign",
                   rates[mode] - _eq8_printed(mode), sp.expand)
    # Numerically: the CasADi Eq. 2 has θ̈ = 0 at θ̇ = 0 and ψ̇ from Eq. 8.
    grid_theta = np.radians([5.0, 20.0, 45.0, 60.0, 80.0])
    grid_xi = np.array([0.1, 1.0, 10.0, 100.0])
    T, XI = np.meshgrid(grid_theta, grid_xi)
    pr_value = 0.4817
    for mode in MODES:
        rate = lambdify_np(rates[mode], pr, xi, c)(pr_value, XI, np.cos(T))
        theta_ddot, _ = model_accelerations(T, 0.0, rate, XI * pr_value**2, 0.0, 2 * pr_value)
        r.close(f"CasADi Eq. 2 gives θ̈ = 0 on the {mode} Eq. 8 rate (θ 5-80 deg, ξ to 100)",
                theta_ddot / (XI * pr_value**2 * np.sin(T)), 0.0, atol=1e-13)
        r.close(f"rvcomp.theory.precession_rate_exact is the derived {mode} rate",
                theory.precession_rate_exact(XI, T, pr_value, mode), rate, rtol=1e-13)


# --- Eq. 9 --------------------------------------------------------------------------------


def _eq9_derived() -> dict:
    """2 cos θ (cos θ_0)^(∓1) from Eq. 7 with Eq. 8 substituted."""
    T0 = sp.Symbol("T_0", positive=True)   # (cos θ_0)^(∓1)
    rates = _eq8_rates()
    out = {}
    for mode in MODES:
        eq7 = sp.Eq(rates[mode] * (1 - c**2), 2 * pr * (T0 - c))
        T_solved = sp.solve(eq7, T0)[0]
        out[mode] = {"eq7": eq7, "T": T_solved, "lhs": sp.expand(2 * c * T_solved)}
    return out


def _eq9_theta(xi_, theta0_, mode: str):
    """θ solving Eq. 9 (derived form) for arrays of ξ, by bisection on cos θ in [cos θ_0, 1]."""
    derived = _eq9_derived()[mode]["lhs"]
    rhs = lambdify_np(derived, c, xi)
    c0 = math.cos(theta0_)
    power = 1.0 / c0 if mode == "positive" else c0
    xi_ = np.asarray(xi_, dtype=float)
    lo, hi = np.full(xi_.shape, c0), np.ones(xi_.shape)
    # residual(c) = 2c (cos θ0)^(∓1) − [1 + c² ± sqrt(1 + ξc) sin²θ]: opposite signs at the ends.
    sign_lo = np.sign(2 * c0 * power - rhs(c0, xi_))
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        same = np.sign(2 * mid * power - rhs(mid, xi_)) == sign_lo
        lo, hi = np.where(same, mid, lo), np.where(same, hi, mid)
    return np.arccos(0.5 * (lo + hi))


@derivation("eq9_angle_of_attack", "Eq. 9 from Eqs. 7 and 8", ("Eq. 7", "Eq. 8", "Eq. 9"))
def derive_eq9_angle_of_attack(r: DerivationRecord) -> None:
    """Eq. 9: the quasi-steady angle of attack, from Eq. 8 substituted in Eq. 7.

    With T_0 = (cos θ_0)^(∓1), Eq. 7 reads ψ̇ sin²θ = 2p_r(T_0 − cos θ);
    substituting Eq. 8 and solving for T_0 gives 2 cos θ T_0 =
    1 + cos²θ ± sqrt(1 + ξ cos θ) sin²θ.
    """
    derived = _eq9_derived()
    for mode in MODES:
        sign = SIGN[mode]
        r.step(f"{mode}: Eq. 7 with Eq. 8 substituted (c = cos θ, T_0 = (cos θ_0)^({-sign}))",
               derived[mode]["eq7"])
        r.step(f"{mode}: solved for 2 c T_0", derived[mode]["lhs"])
        printed = 1 + c**2 + sign * sp.sqrt(1 + xi * c) * (1 - c**2)
        which = "upper" if sign > 0 else "lower"
        r.identity(f"equals the printed right side of Eq. 9, {which} sign",
                   derived[mode]["lhs"] - printed, sp.expand)
    # Numerically against the exact dynamics: a slow ramp of ξ through Eqs. 2-3 in CasADi,
    # from the two exoatmospheric motions at θ_0 = 60 deg (Fig. 4's case).
    theta0_ = math.radians(60.0)
    for mode in MODES:
        ramp = slow_ramp(theta0_, mode)
        keep = ramp["xi"] > 1e-3
        quasi = _eq9_theta(ramp["xi"][keep], theta0_, mode)
        r.close(f"{mode}: the exact motion (CasADi, slow ξ ramp, θ_0 = 60 deg) follows Eq. 9",
                ramp["theta"][keep], quasi, rtol=1e-3)
        r.close(f"{mode}: rvcomp.theory.angle_of_attack_exact solves the derived Eq. 9",
                theory.angle_of_attack_exact(ramp["xi"][keep], theta0_, mode), quasi, rtol=1e-12)


# --- Eqs. 10 and 11 -----------------------------------------------------------------------


@derivation("eq10_11_small_angle", "Eqs. 10 and 11 as the small-angle limits of Eqs. 9 and 8",
            ("Eq. 8", "Eq. 9", "Eq. 10", "Eq. 11"))
def derive_eq10_11_small_angle(r: DerivationRecord) -> None:
    """Eqs. 10-11: leading-order series of Eqs. 9 and 8 in θ and θ_0.

    θ = εa, θ_0 = εa_0: the ε² term of Eq. 9's residual is
    a² sqrt(1 + ξ) − a_0² for both modes, so θ/θ_0 = (1 + ξ)^(−1/4); the ε⁰ term
    of Eq. 8 is p_r(1 ± sqrt(1 + ξ)).
    """
    e, a, a0 = sp.symbols("varepsilon a a_0", positive=True)
    ratio = sp.Symbol("theta_ratio", positive=True)
    for mode in MODES:
        sign = SIGN[mode]
        power = 1 / sp.cos(e * a0) if mode == "positive" else sp.cos(e * a0)
        residual = 2 * sp.cos(e * a) * power - 1 - sp.cos(e * a)**2 \
            - sign * sp.sqrt(1 + xi * sp.cos(e * a)) * sp.sin(e * a)**2
        series = sp.series(residual, e, 0, 4).removeO()
        r.step(f"{mode}: Eq. 9 residual with θ = εa, θ_0 = εa_0, to order ε³", sp.factor(series))
        r.identity(f"{mode}: no ε⁰ or ε¹ term", series.coeff(e, 0) + series.coeff(e, 1))
        lead = series.coeff(e, 2)
        solution = [s for s in sp.solve(lead.subs(a, ratio * a0), ratio) if s.is_positive]
        r.step(f"{mode}: the ε² term = 0 solved for θ/θ_0", solution)
        r.identity(f"{mode}: θ/θ_0 = (1 + ξ)^(−1/4) (Eq. 10)",
                   solution[0] - (1 + xi)**sp.Rational(-1, 4), sp.expand)
        rate = _eq8_rates()[mode].subs(c, sp.cos(theta))
        rate_series = sp.series(rate, theta, 0, 3).removeO()
        r.step(f"{mode}: Eq. 8 to order θ²", rate_series)
        r.identity(f"{mode}: its θ⁰ term is p_r(1 {'+' if sign > 0 else '−'} sqrt(1 + ξ)) (Eq. 11)",
                   rate_series.coeff(theta, 0) - pr * (1 + sign * sp.sqrt(1 + xi)), sp.expand)
    # Numerically: the linearised CasADi model's modes have Eq. 11's precession rates.
    eq11 = {mode: lambdify_np(pr * (1 + SIGN[mode] * sp.sqrt(1 + xi)), pr, xi) for mode in MODES}
    xis = np.array([0.01, 0.5, 3.0, 30.0, 300.0])
    eig = np.array([mode_eigenvalues(v_) for v_ in xis])
    r.close("the linearised CasADi model's mode frequencies are Eq. 11's |ψ̇+|, |ψ̇−| (p_r = 1)",
            np.abs(eig.imag).ravel(),
            np.abs(np.column_stack([eq11["positive"](1.0, xis),
                                    eq11["negative"](1.0, xis)])).ravel(),
            rtol=1e-9)
    eq10 = lambdify_np((1 + xi)**sp.Rational(-1, 4), xi)
    r.close("rvcomp.theory's small-angle θ and ψ̇± are the derived Eqs. 10-11",
            [*theory.angle_of_attack_small_angle(xis, 0.3),
             *theory.precession_rate_small_angle(xis, 0.7, "positive"),
             *theory.precession_rate_small_angle(xis, 0.7, "negative")],
            [*(0.3 * eq10(xis)), *eq11["positive"](0.7, xis), *eq11["negative"](0.7, xis)],
            rtol=1e-14)
    # And the exact motion from a 1 deg misalignment through a slow ramp follows Eq. 10.
    theta0_ = math.radians(1.0)
    for mode in MODES:
        ramp = slow_ramp(theta0_, mode)
        r.close(f"{mode}: exact motion (CasADi, slow ramp, θ_0 = 1 deg) follows θ_0 (1 + ξ)^(−1/4)",
                ramp["theta"], theta0_ * eq10(ramp["xi"]), rtol=1e-3)
    large = math.radians(60.0)
    xis = np.linspace(0.0, 100.0, 401)
    worst = np.max(np.abs(large * eq10(xis) / _eq9_theta(xis, large, "negative") - 1))
    r.note(f"Fig. 4: for θ_0 = 60 deg, Eq. 10 departs from Eq. 9 (negative precession) by at "
           f"most {100 * worst:.1f} % for ξ ≤ 100.")


# --- Eq. 13 -------------------------------------------------------------------------------


@derivation("eq13_xi_rate", "Eq. 13 from Eq. 12 and the definition of ξ",
            ("Eq. 5", "Eq. 12", "Eq. 13"))
def derive_eq13_xi_rate(r: DerivationRecord) -> None:
    """Eq. 13: dξ/ξ = (u sin γ/H) dt at constant speed and path angle.

    ξ = ω²/p_r² with ω² = C_Nα (ρu²/2) S x_st/I ∝ ρ, ρ = ρ_0 exp(z/H) (Eq. 12)
    and z measured downward, dz/dt = u sin γ.
    """
    z0 = sp.Symbol("z_0", real=True)
    rho = rho0 * sp.exp((z0 + u * sp.sin(gamma) * t) / H)
    xi_t = C_Na * (rho * u**2 / 2) * S * x_st / (I * pr**2)
    r.step("ξ(t) with Eq. 12 along the straight path z = z_0 + u sin γ t", xi_t)
    rate = sp.cancel(sp.diff(xi_t, t) / xi_t)
    r.step("d ln ξ/dt", rate)
    r.identity("d ln ξ/dt = u sin γ / H (Eq. 13)", rate - u * sp.sin(gamma) / H)
    # Numerically: the package's exponential atmosphere and ω² (rvcomp.models.straight_path).
    n = paper_numbers()
    atm = ExponentialAtmosphere(2.6e-6, n["H"], n["h_0"])
    descent = n["u"] * math.sin(n["gamma"])
    times = np.linspace(0.0, 20.0, 9)
    step = 1e-3

    def log_xi(t_):
        omega2 = aerodynamics.pitch_frequency_squared(atm.density(n["h_0"] - descent * t_), n["u"],
                                                  n["C_N_alpha"], n["S"], n["x_st"], n["I"])
        return np.log(omega2 / n["p_r"]**2)

    numeric = (log_xi(times + step) - log_xi(times - step)) / (2 * step)
    r.close("finite-difference d ln ξ/dt from rvcomp's exponential atmosphere and ω²",
            numeric, lambdify_np(rate, u, gamma, H)(n["u"], n["gamma"], n["H"]), rtol=1e-6)


# --- Eq. 14 -------------------------------------------------------------------------------


@derivation("eq14_lift", "Eq. 14: the lift per unit mass in terms of ξ",
            ("Eq. 5", "Eq. 14", "Eq. 24"))
def derive_eq14_lift(r: DerivationRecord) -> None:
    """Eq. 14: L/m = C_Lθ q S θ/m ≈ ξ p_r² l θ.

    C_L = C_N cos θ − C_A sin θ with C_N = C_Nα sin θ; to first order in θ and
    with C_A neglected (restored by Eqs. 24-26), C_Lθ = C_Nα, and
    q S = ω² I/(C_Nα x_st) from Eq. 5, so L/m = ω² I θ/(m x_st) = ξ p_r² l θ.
    """
    lift_coefficient = C_Na * sp.sin(theta) * sp.cos(theta) - C_A * sp.sin(theta)
    slope = sp.diff(lift_coefficient, theta).subs(theta, 0)
    r.step("C_L(θ) = C_Nα sin θ cos θ − C_A sin θ; its slope at θ = 0", slope)
    q_of_omega = sp.solve(sp.Eq(omega**2, C_Na * q * S * x_st / I), q)[0]
    r.step("q from ω² = C_Nα q S x_st / I (Eq. 5)", sp.Eq(q, q_of_omega))
    lift = (slope.subs(C_A, 0) * q * S * theta / m).subs(q, q_of_omega)
    eq14 = lift.subs(omega**2, xi * pr**2).subs(I, l * m * x_st)
    r.step("L/m = C_Lθ q S θ/m with C_A = 0, ω² = ξ p_r², I = l m x_st", eq14)
    r.identity("L/m = ξ p_r² l θ (Eq. 14)", eq14 - xi * pr**2 * l * theta, sp.cancel)
    ratio_series = sp.series((lift_coefficient / (C_Na * theta)).subs(C_A, 0), theta, 0, 4)
    r.step("the exact lift over Eq. 14's, C_A = 0: series in θ", ratio_series)
    coefficient = ratio_series.removeO().coeff(theta, 2)
    r.identity("the first correction is −(2/3)θ²", coefficient + sp.Rational(2, 3))
    # Numerically: the CasADi lift of rvcomp.models.straight_path against ξ p_r² l θ.
    n = paper_numbers()
    thetas = np.array([1e-3, 3e-3, 1e-2, 3e-2])
    rho_, speed = 2.6e-6, n["u"]
    omega2 = aerodynamics.pitch_frequency_squared(rho_, speed, n["C_N_alpha"], n["S"], n["x_st"],
                                              n["I"])
    lift_model = np.array([
        float(aerodynamics.lift_coefficient_per_sin(math.cos(v_), n["C_N_alpha"], 0.0))
        * aerodynamics.dynamic_pressure(rho_, speed) * n["S"] * math.sin(v_)
        for v_ in thetas]) / n["m"]
    eq14_f = lambdify_np(xi * pr**2 * l * theta * (1 + coefficient * theta**2), xi, pr, l, theta)
    predicted = eq14_f(omega2 / n["p_r"]**2, n["p_r"], n["I"] / (n["m"] * n["x_st"]), thetas)
    r.close("CasADi lift / m = ξ p_r² l θ (1 − 2θ²/3) to O(θ⁴) (θ = 0.001 to 0.03 rad)",
            lift_model, predicted, rtol=1e-6)


