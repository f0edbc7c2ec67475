"""Eqs. 27-31 and Table 1: the cross range and the deflection altitude.

CR = |V̄−| h_1/(u sin γ) (Eq. 27); the first quarter cycle Δψ−(x_1) = −π/2
(Eq. 29); the density and altitude there (Eqs. 28, 30); the cross range in
closed form (Eq. 31). The printed Eq. 28 lacks the 2 of q = ρu²/2 and Eqs.
30-31 inherit it. Checked against the CasADi-model ω², rvcomp.theory and the
rows of Table 1.
"""

from __future__ import annotations

import math

import numpy as np
import sympy as sp

from .. import theory
from ..models import aerodynamics
from ..units import FOOT
from .numerics import lambdify_np, paper_numbers
from .records import DerivationRecord, derivation
from .rewriting import split_logs
from .symbols import C_Na, H, I, Ix, K, S, gamma, h0, h1, m, p, pr, rho0, rho1, theta0, u, x1, x_st

__all__ = ["derive_eq27_31_cross_range"]

#: Table 1's rows: K, and the printed h_1 [kft] and CR/θ_0 [ft/rad].
_TABLE_1_K = np.array([0.5, 1.0, 2.0, 4.0, 8.0])
_TABLE_1_H1_KFT = np.array([264.0, 255.0, 245.0, 234.0, 221.0])
_TABLE_1_CR = np.array([56.9, 110.0, 212.0, 403.0, 763.0])


@derivation("eq27_31_cross_range", "Eqs. 27-31: the cross range and the deflection altitude",
            ("Eq. 5", "Eq. 12", "Eq. 16", "Eq. 19", "Eq. 21", "Eq. 23", "Eq. 27", "Eq. 28",
             "Eq. 29", "Eq. 30", "Eq. 31", "Table 1"))
def derive_eq27_31_cross_range(r: DerivationRecord) -> None:
    """Eqs. 27-31 from Eq. 23, the first quarter cycle and the exponential atmosphere.

    CR = V̄ t_1 with t_1 = h_1/(u sin γ) (Eq. 27). At the deflection,
    Δψ−(x_1) = −π/2 (Eq. 29 from Eq. 19) and x_1² − 1 = ξ_1 = ω_1²/p_r² with
    ω² = C_Nα (ρu²/2) S x_st/I, so ρ_1 = 2p_r² I (x_1² − 1)/(C_Nα u² S x_st):
    the printed Eq. 28 lacks the 2 of q = ρu²/2, and Eqs. 30-31 inherit it.
    """
    _eq27(r)
    eq29 = _eq29(r)
    rho1_derived, rho1_printed = _eq28(r)
    h1_derived, h1_printed = _eq30(r, rho1_derived)
    cr31, cr31_printed, cr31_derived = _eq31(r, h1_derived)
    n = paper_numbers()
    x1s = _eq28_29_in_the_model(r, n, eq29, rho1_derived)
    table_h1, prefactor = _table_1_cross_range(r, n, cr31)
    h1s = _theory_against_eqs_30_31(r, n, x1s, h1_derived, table_h1, prefactor)
    _table_1_altitudes(r, n, table_h1, h1s)
    r.discrepancy(
        "Eq. 28", "printed Eq. 28 lacks the factor 2 from q = ρu²/2 (Eqs. 30, 31 inherit it)",
        sp.Eq(rho1, rho1_printed), sp.Eq(rho1, rho1_derived), "derived",
        "ξ_1 = x_1² − 1 = ω_1²/p_r² with ω² = C_Nα q S x_st/I and q = ρu²/2 (Eq. 5, "
        "nomenclature); the CasADi model's ω² at the derived ρ_1 returns ξ_1 exactly, at the "
        "printed ρ_1 half of it. With the printed form h_1 comes out H ln 2 ≈ 13.9 kft too high "
        "for a given ρ_0.")
    r.discrepancy(
        "Eq. 30", "printed Eq. 30 inherits the missing 2 (h_1 too high by H ln 2)",
        sp.Eq(h1, h1_printed), sp.Eq(h1, h1_derived), "derived",
        "Eq. 30 is Eq. 12 solved at the ρ_1 of Eq. 28.")
    r.discrepancy(
        "Eq. 31", "printed Eq. 31 inherits the missing 2: the log argument should have 2, not 4, "
                  "in its denominator",
        cr31_printed, cr31_derived, "derived",
        "Eq. 31 is Eq. 27 with the h_1 of Eq. 30 and p_r = K u sin γ/(2H).")


def _eq27(r: DerivationRecord) -> None:
    """Eq. 27: the cross range is |V̄−| times the time from h_1 to impact."""
    vbar = -Ix * p * theta0 / (m * x_st)
    cr = sp.Abs(vbar) * h1 / (u * sp.sin(gamma))
    r.step("Eq. 27: |V̄−| times the time h_1/(u sin γ) from h_1 to impact", cr)
    r.identity("Eq. 27's second form", cr - Ix * p * theta0 * h1 / (m * x_st * u * sp.sin(gamma)))
    r.note("Eq. 27's first form V̄− h_1/(u sin γ) is negative with V̄− of Eq. 23; its second "
           "form, the one used, is the magnitude.")


def _eq29(r: DerivationRecord):
    """Eq. 29 from Eq. 19 at the first quarter cycle; returns its residual in x_1 and K."""
    quarter = sp.Eq(-K * (sp.log(2) - 1 + x1 - sp.log(1 + x1)), -sp.pi / 2)
    r.step("Eq. 19 at the first quarter cycle: Δψ−(x_1) = −π/2", quarter)
    eq29 = sp.log((x1 + 1) / 2) - x1 - (-sp.pi / (2 * K) - 1)
    r.identity("divided by K and rearranged: ln[(x_1 + 1)/2] − x_1 = −π/(2K) − 1 (Eq. 29)",
               (quarter.lhs - quarter.rhs) / K - eq29, split_logs)
    return eq29


def _eq28(r: DerivationRecord):
    """ρ_1 from ξ_1 = x_1² − 1 and ω² of Eq. 5: twice the printed Eq. 28.

    Returns the derived and the printed ρ_1.
    """
    rho_ = sp.Symbol("rho", positive=True)
    omega2 = C_Na * (rho_ * u**2 / 2) * S * x_st / I
    rho1_derived = sp.solve(sp.Eq(x1**2 - 1, omega2 / pr**2), rho_)[0]
    r.step("x_1² − 1 = ξ_1 = ω²/p_r², ω² = C_Nα (ρu²/2) S x_st / I, solved for ρ_1",
           sp.Eq(rho1, rho1_derived))
    rho1_printed = pr**2 * I * (x1**2 - 1) / (C_Na * u**2 * S * x_st)
    r.identity("the derived ρ_1 is twice the printed Eq. 28", rho1_derived / rho1_printed - 2,
               sp.cancel)
    return rho1_derived, rho1_printed


def _eq30(r: DerivationRecord, rho1_derived):
    """h_1 from Eq. 12 at ρ_1; the printed Eq. 30 is H ln 2 higher. Returns derived, printed."""
    h1_derived = h0 - H * sp.log(rho1_derived / rho0)
    r.step("Eq. 12, ρ = ρ_0 exp[(h_0 − h)/H], at ρ_1: h_1", sp.Eq(h1, h1_derived))
    h1_printed = h0 - H * sp.log(pr**2 * I * (x1**2 - 1) / (rho0 * C_Na * u**2 * S * x_st))
    r.identity("the printed Eq. 30 is the same with the printed ρ_1 (so it lacks the 2: "
               "h_1 printed − derived = H ln 2)",
               sp.expand_log(h1_printed - h1_derived, force=True) - H * sp.log(2), sp.expand)
    return h1_derived, h1_printed


def _eq31(r: DerivationRecord, h1_derived):
    """Eq. 31: Eq. 27 with Eq. 30 and p_r = K u sin γ/(2H).

    Returns the cross range so derived, the printed Eq. 31 and its corrected form.
    """
    cr31 = (Ix * p * theta0 * h1_derived / (m * x_st * u * sp.sin(gamma))).subs(
        p, 2 * I * pr / Ix).subs(pr, K * u * sp.sin(gamma) / (2 * H))
    r.step("Eq. 27 with Eq. 30, p = 2Ip_r/I_x and p_r = K u sin γ/(2H)", cr31)
    cr31_printed = theta0 * I * K / (m * H * x_st) * (h0 - H * sp.log(
        K**2 * (x1**2 - 1) * I * sp.sin(gamma)**2 / (4 * rho0 * H**2 * C_Na * S * x_st)))
    r.identity("the printed Eq. 31's prefactor θ_0 I K/(m H x_st) is right",
               sp.expand(cr31).coeff(h0) - sp.expand(cr31_printed).coeff(h0), sp.cancel)
    cr31_derived = theta0 * I * K / (m * H * x_st) * (h0 - H * sp.log(
        K**2 * (x1**2 - 1) * I * sp.sin(gamma)**2 / (2 * rho0 * H**2 * C_Na * S * x_st)))
    r.identity("Eq. 31 derived: the log argument has 2, not 4, in its denominator",
               cr31 - cr31_derived, split_logs)
    difference31 = sp.expand(sp.expand_log(cr31_printed - cr31, force=True))
    r.identity("the printed Eq. 31 exceeds the derived one by (θ_0 I K/(m x_st)) ln 2",
               difference31 - theta0 * I * K / (m * x_st) * sp.log(2), sp.expand)
    return cr31, cr31_printed, cr31_derived


def _eq28_29_in_the_model(r: DerivationRecord, n: dict, eq29, rho1_derived):
    """x_1 of rvcomp.theory solves Eq. 29; the CasADi-model ω² at the derived ρ_1 gives ξ_1.

    Returns x_1 at Table 1's K.
    """
    ks = _TABLE_1_K
    x1s = theory.quarter_cycle_x(ks)
    eq29_f = lambdify_np(eq29, x1, K)
    r.close("rvcomp.theory.quarter_cycle_x solves Eq. 29", eq29_f(x1s, ks), 0.0, atol=1e-12)
    rho1_f = lambdify_np(rho1_derived, pr, I, x1, C_Na, u, S, x_st)
    rho1s = rho1_f(n["p_r"], n["I"], x1s, n["C_N_alpha"], n["u"], n["S"], n["x_st"])
    omega2s = aerodynamics.pitch_frequency_squared(rho1s, n["u"], n["C_N_alpha"], n["S"],
                                                   n["x_st"], n["I"])
    r.close("the CasADi-model ω² at the derived ρ_1 gives ξ = x_1² − 1 exactly",
            omega2s / n["p_r"]**2, x1s**2 - 1, rtol=1e-12)
    r.close("rvcomp.theory.deflection_density is the derived Eq. 28",
            theory.deflection_density(n["p_r"], n["I"], x1s, n["C_N_alpha"], n["u"], n["S"],
                                      n["x_st"]), rho1s, rtol=1e-12)
    return x1s


def _table_1_cross_range(r: DerivationRecord, n: dict, cr31):
    """Table 1: CR/θ_0 from its own h_1 with Eq. 31's prefactor (H = 20 kft).

    Within the rounding of both printed columns (h_1 to 1 kft, CR/θ_0 to 3
    digits). Returns Table 1's h_1 [m] and the prefactor CR/(θ_0 h_1) by row.
    """
    table_h1 = _TABLE_1_H1_KFT * 1e3 * FOOT
    prefactor = lambdify_np(sp.expand(cr31).coeff(h0) / theta0, I, K, m, H, x_st)(
        n["I"], _TABLE_1_K, n["m"], n["H"], n["x_st"])
    rounding = prefactor * 0.5e3 + np.array([0.05, 0.5, 0.5, 0.5, 0.5])    # ft/rad
    r.close("Table 1: CR/θ_0 = (I K/(m H x_st)) h_1 from the tabulated h_1 (H = 20 kft)",
            prefactor * table_h1 / FOOT, _TABLE_1_CR, atol=rounding, what="rows")
    return table_h1, prefactor


def _theory_against_eqs_30_31(r: DerivationRecord, n: dict, x1s, h1_derived, table_h1,
                              prefactor):
    """rvcomp.theory's deflection altitude and cross range are the derived Eqs. 30-31.

    Returns h_1 of Eq. 30 with ρ_0 = 1 kg/m³ at Table 1's K [m].
    """
    ks = _TABLE_1_K
    h1_f = lambdify_np(h1_derived.subs(pr, K * u * sp.sin(gamma) / (2 * H)), h0, H, K, I, x1,
                       rho0, C_Na, u, gamma, S, x_st)
    h1s = h1_f(n["h_0"], n["H"], ks, n["I"], x1s, 1.0, n["C_N_alpha"], n["u"], n["gamma"],
               n["S"], n["x_st"])
    us76_rho0 = float(n["case"].atmosphere.density(n["h_0"]))
    r.close("rvcomp.theory.deflection_altitude (corrected Eq. 28) is the derived Eq. 30",
            theory.deflection_altitude(ks, us76_rho0, n["h_0"], n["H"], n["gamma"], n["I"],
                                       n["C_N_alpha"], n["S"], n["x_st"]),
            h1s + n["H"] * math.log(us76_rho0), rtol=1e-12, what="rows")
    r.close("rvcomp.theory.cross_range_per_unit_angle is Eq. 31's prefactor times h_1",
            theory.cross_range_per_unit_angle(ks, table_h1, n["H"], n["I"], n["m"], n["x_st"]),
            prefactor * table_h1, rtol=1e-13, what="rows")
    return h1s


def _table_1_altitudes(r: DerivationRecord, n: dict, table_h1, h1s) -> None:
    """Table 1's h_1: their differences (independent of ρ_0), and the ρ_0 they imply."""
    r.close("Table 1: the differences of h_1 between rows (independent of ρ_0), within 1 kft",
            np.diff(h1s) / (1e3 * FOOT), np.diff(table_h1) / (1e3 * FOOT), atol=1.0,
            what="rows")
    implied = np.exp((table_h1 - h1s) / n["H"])      # h_1(ρ_0) = h_1(1) + H ln ρ_0
    implied_derived = float(np.exp(np.mean(np.log(implied))))
    us76 = float(n["case"].atmosphere.density(n["h_0"]))
    r.note(f"Table 1's h_1 imply ρ_0 ≈ {implied_derived:.3g} kg/m³ at 300 kft with the factor "
           f"2, {implied_derived / 2:.3g} kg/m³ with the printed Eq. 28; the US 1976 atmosphere "
           f"has {us76:.3g} kg/m³ there. ρ_0 is not stated, so Table 1 cannot settle the factor, "
           f"which q = ρu²/2 does.")
