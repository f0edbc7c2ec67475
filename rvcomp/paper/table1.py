"""Table 1 (altitude of trajectory deflection) in four readings, and the ρ_0 behind it.

Table 1 does not state its reference density ρ_0. Its CR/θ_0 column fixes
H (Eq. 31: CR/θ_0 = I K h_1/(m H x_st)); each h_1 entry then fixes ρ_0
through Eq. 30 solved for ρ_0. Their geometric mean is the implied ρ_0: one
number fitted to the five printed h_1. What that fit does not touch, and so
predicts, is the spacing of the rows, h_1(K) − h_1(K′) = H ln[ρ_1(K′)/ρ_1(K)]
(Eqs. 28-30), and the CR/θ_0 column (Eq. 31 with the paper's H).
"""

from __future__ import annotations

import math

import numpy as np

from .. import theory
from ..units import FOOT, KILOFOOT
from .numbers import PAPER_SCALE_HEIGHT, PAPER_TABLE1

__all__ = [
    "implied_reference_density",
    "implied_scale_height",
    "reference_density_summary",
    "table1_readings",
]


def _columns():
    """Table 1's K [-], h_1 [kft] and CR/θ_0 [ft/rad] as arrays."""
    return (np.array(column) for column in zip(*PAPER_TABLE1, strict=True))


def implied_scale_height(case) -> np.ndarray:
    """H [m] that each row of Table 1 implies through Eq. 31: H = I K h_1 / (m x_st CR/θ_0)."""
    v = case.vehicle
    k, h1, cr = _columns()
    return v.transverse_inertia * k * h1 * KILOFOOT / (v.mass * v.static_margin * cr * FOOT)


def implied_reference_density(case, scale_height: float = PAPER_SCALE_HEIGHT,
                              eq28: str = "corrected") -> dict:
    """The reference density ρ_0 that Table 1 implies [kg/m³].

    Each printed h_1 gives ρ_0 = ρ_1 exp[−(h_0 − h_1)/H] (Eq. 30 solved for
    ρ_0, :func:`rvcomp.theory.reference_density_from_deflection_altitude`).
    The combined value is the geometric mean, the least-squares fit of the
    five h_1 in altitude; the spread of the rows is what the rounding of h_1
    to 1 kft allows (±0.5 kft is ±2.5% in ρ_0 at H = 20 kft).

    Parameters
    ----------
    case : Case
        The paper's vehicle and entry (h_0, γ, I, C_Nα, S, x_st).
    scale_height : float
        H [m] (default the paper's 20 kft).
    eq28 : {"corrected", "printed"}
        Form of Eq. 28.

    Returns
    -------
    dict
        ``per_row_kg_m3``, ``combined_kg_m3``, ``spread`` (max/min − 1),
        ``rounding_allowance`` (exp(0.5 kft/H) − 1), ``eq28``, ``scale_height_m``.
    """
    k, h1, _ = _columns()
    v, e = case.vehicle, case.entry
    per_row = theory.reference_density_from_deflection_altitude(
        k, h1 * KILOFOOT, e.altitude, scale_height, e.flight_path_angle, v.transverse_inertia,
        v.normal_force_slope, v.reference_area, v.static_margin, eq28)
    combined = float(np.exp(np.mean(np.log(per_row))))
    return {"per_row_kg_m3": per_row.tolist(), "combined_kg_m3": combined,
            "spread": float(per_row.max() / per_row.min() - 1.0),
            "rounding_allowance": float(math.exp(0.5 * KILOFOOT / scale_height) - 1.0),
            "eq28": eq28, "scale_height_m": float(scale_height)}


def _printed_table():
    """Table 1 as printed, in SI."""
    rows = [{"K": k, "h1_m": h1 * KILOFOOT, "cr_per_theta0_m_per_rad": cr * FOOT, "x1": None,
             "rho1_kg_m3": None} for k, h1, cr in PAPER_TABLE1]
    return {"title": "as printed", "rows": rows, "reference_density_kg_m3": None, "eq28": None,
            "scale_height_m": PAPER_SCALE_HEIGHT}


def _exponential_table(case, title, rho0, eq28, scale_height=PAPER_SCALE_HEIGHT):
    """Table 1 from Eqs. 29-31 in the exponential atmosphere of reference density ``rho0``."""
    v, e = case.vehicle, case.entry
    rows = theory.table1([k for k, _, _ in PAPER_TABLE1], rho0, e.altitude, scale_height,
                         e.flight_path_angle, v.transverse_inertia, v.mass, v.static_margin,
                         v.normal_force_slope, v.reference_area, eq28)
    return {"title": title, "rows": rows, "reference_density_kg_m3": rho0, "eq28": eq28,
            "scale_height_m": scale_height}


def _inverted_atmosphere_table(case, scale_height=PAPER_SCALE_HEIGHT):
    """h_1 where the case atmosphere itself reaches ρ_1 (corrected Eq. 28), no exponential fit."""
    v, e = case.vehicle, case.entry
    k, _, _ = _columns()
    rho1 = theory.deflection_density_k(k, scale_height, e.flight_path_angle, v.transverse_inertia,
                                       v.normal_force_slope, v.reference_area, v.static_margin)
    h1 = theory.altitude_of_density(case.atmosphere, rho1, low=0.0, high=e.altitude + 50e3)
    cr = theory.cross_range_per_unit_angle(k, h1, scale_height, v.transverse_inertia, v.mass,
                                           v.static_margin)
    x1 = theory.quarter_cycle_x(k)
    rows = [{"K": float(k[i]), "x1": float(x1[i]), "rho1_kg_m3": float(rho1[i]),
             "h1_m": float(h1[i]), "cr_per_theta0_m_per_rad": float(cr[i])}
            for i in range(k.size)]
    return {"title": "the case atmosphere (US 1976) inverted for ρ_1 directly, corrected Eq. 28",
            "rows": rows, "reference_density_kg_m3": None, "eq28": "corrected",
            "scale_height_m": scale_height}


def table1_readings(case) -> dict:
    """Table 1 as printed and in four readings that differ in ρ_0 and Eq. 28 (SI).

    Parameters
    ----------
    case : Case
        The paper's vehicle, entry and atmosphere.

    Returns
    -------
    dict
        Keyed ``paper`` (as printed), ``implied`` (ρ_0 fitted to the printed
        h_1, corrected Eq. 28), ``us76`` and ``us76_printed`` (ρ_0 = the case
        atmosphere's density at h_0, corrected and printed Eq. 28) and
        ``us76_atmosphere`` (the case atmosphere inverted for ρ_1). Each holds
        ``title``, ``rows`` (``K``, ``h1_m``, ``cr_per_theta0_m_per_rad``,
        ``x1``, ``rho1_kg_m3``), ``reference_density_kg_m3``, ``eq28`` and
        ``scale_height_m``.
    """
    implied = implied_reference_density(case, eq28="corrected")["combined_kg_m3"]
    rho_us76 = float(case.atmosphere.density(case.entry.altitude))
    return {
        "paper": _printed_table(),
        "implied": _exponential_table(
            case, "with the ρ_0 that Table 1 implies (corrected Eq. 28)", implied, "corrected"),
        "us76": _exponential_table(
            case, "with the US 1976 density at h_0 (corrected Eq. 28)", rho_us76, "corrected"),
        "us76_printed": _exponential_table(
            case, "with the US 1976 density at h_0 (Eq. 28 as printed)", rho_us76, "printed"),
        "us76_atmosphere": _inverted_atmosphere_table(case),
    }


def reference_density_summary(case) -> dict:
    """What Table 1 says about H and ρ_0, beside the case atmosphere's density (SI).

    Parameters
    ----------
    case : Case
        The paper's vehicle, entry and atmosphere.

    Returns
    -------
    dict
        ``h1_from_cr_column_m`` (the h_1 each printed CR/θ_0 belongs to at
        H = 20 kft), the implied ρ_0 for both readings of Eq. 28 with the
        altitudes where the case atmosphere has them, the per-row ρ_0
        (corrected Eq. 28), their spread and rounding allowance, the case
        atmosphere's density at h_0, the H each row implies and the paper's H.
    """
    v, e = case.vehicle, case.entry
    implied = implied_reference_density(case, eq28="corrected")
    implied_printed = implied_reference_density(case, eq28="printed")
    k, _, cr = _columns()
    h1_from_cr = (cr * FOOT * v.mass * PAPER_SCALE_HEIGHT * v.static_margin
                  / (v.transverse_inertia * k))
    anchors = theory.altitude_of_density(
        case.atmosphere, np.array([implied["combined_kg_m3"], implied_printed["combined_kg_m3"]]),
        low=0.0, high=e.altitude + 50e3)
    return {
        "h1_from_cr_column_m": h1_from_cr.tolist(),
        "us76_altitude_of_implied_eq28_corrected_m": float(anchors[0]),
        "us76_altitude_of_implied_eq28_printed_m": float(anchors[1]),
        "implied_eq28_corrected_kg_m3": implied["combined_kg_m3"],
        "implied_eq28_printed_kg_m3": implied_printed["combined_kg_m3"],
        "per_row_eq28_corrected_kg_m3": implied["per_row_kg_m3"],
        "per_row_spread": implied["spread"],
        "rounding_allowance": implied["rounding_allowance"],
        "us76_at_entry_kg_m3": float(case.atmosphere.density(e.altitude)),
        "scale_height_per_row_m": implied_scale_height(case).tolist(),
        "scale_height_m": PAPER_SCALE_HEIGHT,
    }
