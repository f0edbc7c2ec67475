"""Every number of the paper computed for its case: :func:`reproduce_paper`.

The reproduction is a short sequence of steps, each a function of the case
(and the exact simulation where it needs one): the averages of G
(Appendix A, Figs. 5-6, Eq. 25, Appendix B), Table 1 and its ρ_0
(:mod:`rvcomp.paper.table1`), the factor of Eq. 28 against the simulated
quarter cycle, the deflection plane, what still separates the exact
solution from the closed form, Fig. 4's agreement, and finally the numbers
the paper states beside rvcomp's.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from .. import theory
from ..case import paper_case
from ..simulation import simulate
from ..simulation.cycles import turn_altitude
from ..theory.cross_range import deflection_lead_angle
from ..units import FOOT, KILOFOOT
from .numbers import (
    APPENDIX_B_DAMPING_SUM,
    FIGURE4_THETA0,
    FIGURE56_K,
    PAPER_CORRECTED_AVERAGE,
    PAPER_CORRECTED_VELOCITY,
    PAPER_DAMPING_EXPONENT,
    PAPER_DEFLECTION_LEAD,
    PAPER_EQ23_VELOCITY,
    PAPER_EQ26_VELOCITY,
    PAPER_FIRST_INFLECTION_VALUE,
    PAPER_K,
    PAPER_NEGATIVE_AVERAGE,
    PAPER_SCALE_HEIGHT,
    PAPER_SIMULATED_MEAN_VELOCITY,
    PAPER_TABLE1,
    PaperNumber,
)
from .table1 import reference_density_summary, table1_readings

__all__ = [
    "PaperReproduction",
    "figure4_agreement",
    "reproduce_paper",
    "simulated_turn_altitude",
]

#: The K values over which the report shows how Ḡ of Eq. 22 depends on K.
_AVERAGE_K_RANGE = (1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0)
#: Altitudes [kft] where the report gives the local scale height of the case atmosphere.
_LOCAL_SCALE_HEIGHT_KFT = (225, 250, 275, 295)


@dataclass
class PaperReproduction:
    """Everything :func:`reproduce_paper` computed (SI). See :meth:`to_dict` for the keys."""

    case: object
    result: object
    numbers: list
    tables: dict
    reference_density: dict
    eq28: dict
    figure4: dict
    averages: dict
    deflection_plane: dict
    explanation: dict
    wall_time: float = 0.0
    files: list = field(default_factory=list)

    def number(self, name_start: str) -> PaperNumber:
        """The first paper number whose name starts with ``name_start``."""
        for n in self.numbers:
            if n.name.startswith(name_start):
                return n
        raise KeyError(name_start)

    def to_dict(self) -> dict:
        """The results in SI with unit-suffixed keys (what ``rvcomp paper --json`` prints)."""
        def rows(table):
            return [{"K": r["K"], "h1_m": r["h1_m"],
                     "cr_per_theta0_m_per_rad": r["cr_per_theta0_m_per_rad"],
                     "x1": r.get("x1"), "rho1_kg_m3": r.get("rho1_kg_m3")}
                    for r in table["rows"]]
        return {
            "case": self.case.name,
            "paper_numbers": [n.to_dict() for n in self.numbers],
            "table1": rows(self.tables["implied"]),
            "table1_paper": rows(self.tables["paper"]),
            "table1_us76_density": rows(self.tables["us76"]),
            "table1_us76_density_eq28_printed": rows(self.tables["us76_printed"]),
            "table1_us76_atmosphere": rows(self.tables["us76_atmosphere"]),
            "table1_variants": {key: {"title": t["title"], "scale_height_m": t["scale_height_m"],
                                      "reference_density_kg_m3": t["reference_density_kg_m3"],
                                      "eq28": t["eq28"]}
                                for key, t in self.tables.items()},
            "reference_density": self.reference_density,
            "eq28": self.eq28,
            "figure4": self.figure4,
            "averages": self.averages,
            "deflection_plane": self.deflection_plane,
            "explanation": self.explanation,
            "files": [str(f) for f in self.files],
            "wall_s": self.wall_time,
        }


def simulated_turn_altitude(result, angle: float = math.pi / 2) -> float:
    """Altitude [m] where the simulated lift vector has first turned through ``angle`` [rad].

    Parameters
    ----------
    result : SimulationResult
        An exact solution (:func:`rvcomp.simulate`).
    angle : float
        Precession angle turned since entry [rad]; π/2 is the exact
        counterpart of the h_1 of Eqs. 29-30.

    Returns
    -------
    float
        The altitude [m], interpolated linearly between output points; NaN
        if ψ never turns that far.
    """
    return turn_altitude(result.altitude, result.psi, angle)


def figure4_agreement(theta0: float = FIGURE4_THETA0, xi_max: float = 1e3) -> dict:
    """How closely the small-angle Eqs. 10-11 follow the exact Eqs. 8-9 (Fig. 4).

    Returns the largest |θ_small − θ_exact|/θ_0 and the largest relative
    difference of ψ̇ over 0 < ξ ≤ ``xi_max``, for both modes, with the ξ where
    they occur.

    Parameters
    ----------
    theta0 : float
        θ_0 [rad] (default Fig. 4's 60 deg).
    xi_max : float
        Largest ξ compared [-].

    Returns
    -------
    dict
        ``theta0_rad``, ``xi_max`` and, per mode, the two largest
        differences [-] and the ξ [-] where they occur.
    """
    xi = np.logspace(-4, math.log10(xi_max), 4001)
    out = {"theta0_rad": theta0, "xi_max": xi_max}
    for mode in theory.MODES:
        exact = theory.angle_of_attack_exact(xi, theta0, mode)
        small = theory.angle_of_attack_small_angle(xi, theta0)
        rate_exact = theory.precession_rate_exact(xi, exact, 1.0, mode)
        rate_small = theory.precession_rate_small_angle(xi, 1.0, mode)
        d_theta = np.abs(small - exact) / theta0
        d_rate = np.abs(rate_small - rate_exact) / np.abs(rate_exact)
        i, j = int(np.argmax(d_theta)), int(np.argmax(d_rate))
        out[mode] = {"max_theta_difference_over_theta0": float(d_theta[i]),
                     "xi_at_max_theta_difference": float(xi[i]),
                     "max_rate_relative_difference": float(d_rate[j]),
                     "xi_at_max_rate_difference": float(xi[j])}
    return out


# --- the steps --------------------------------------------------------------------------


def _pair(value: complex) -> list:
    return [value.real, value.imag]


def _axial_over_normal(case) -> float:
    return case.vehicle.axial_force_coefficient / case.vehicle.normal_force_slope


def _velocity_per_unit_average(case) -> float:
    """V̄ [m/s] per unit Ḡ: l p_r θ_0 of Eq. 17 with Eq. 21."""
    v, e = case.vehicle, case.entry
    return float(theory.dispersion_velocity_from_integral(
        1.0, v.roll_inertia, e.roll_rate, e.angle_of_attack, v.mass, v.static_margin))


def _averages(case) -> dict:
    """Ḡ at the paper's K = 1.68 in three estimates, and what the report shows beside it.

    With and without the Eq. 25 factor, its K-dependence, the inflection-point
    values, both modes of Figs. 5-6, and Appendix B's damped Ḡ.
    """
    theta0, a = case.entry.angle_of_attack, _axial_over_normal(case)
    corrected = {m: theory.dispersion_integral_average(PAPER_K, "negative", m, theta0=theta0,
                                                        axial_over_normal=a)
                 for m in theory.AVERAGE_METHODS}
    plain = {m: theory.dispersion_integral_average(PAPER_K, "negative", m)
             for m in theory.AVERAGE_METHODS}
    k_range = np.array(_AVERAGE_K_RANGE)
    plain_range = theory.dispersion_integral_average(k_range, "negative")
    x_infl, g_infl = theory.dispersion_integral_inflection_points(PAPER_K, count=4)
    x_infl_c, g_infl_c = theory.dispersion_integral_inflection_points(
        PAPER_K, count=4, theta0=theta0, axial_over_normal=a)
    positive = theory.dispersion_integral_average(np.array(FIGURE56_K), "positive")
    negative = theory.dispersion_integral_average(np.array(FIGURE56_K), "negative")
    damping_b = theory.case_damping_exponent_b(case, APPENDIX_B_DAMPING_SUM, PAPER_SCALE_HEIGHT)
    damped = theory.dispersion_integral_average(PAPER_K, "negative", theta0=theta0,
                                                axial_over_normal=a, damping_b=damping_b)
    return {
        "K": PAPER_K,
        "corrected": {m: _pair(g) for m, g in corrected.items()},
        "plain": {m: _pair(g) for m, g in plain.items()},
        "plain_over_K": {"K": k_range.tolist(), "real": plain_range.real.tolist(),
                         "imag": plain_range.imag.tolist()},
        "inflection_points_plain": {"x": x_infl.tolist(), "v": g_infl.real.tolist()},
        "inflection_points_corrected": {"x": x_infl_c.tolist(), "v": g_infl_c.real.tolist()},
        "figure56_K": list(FIGURE56_K),
        "negative_limit": [_pair(g) for g in negative],
        "positive_limit": [_pair(g) for g in positive],
        "positive_over_negative_magnitude": (np.abs(positive) / np.abs(negative)).tolist(),
        "positive_epsilon": theory.DEFAULT_EPSILON,
        "velocity_per_unit_G_m_s": _velocity_per_unit_average(case),
        "corrected_damped_limit": _pair(damped),
        "damping_b": damping_b,
    }


def _eq28_check(case, result, band: dict) -> dict:
    """Eq. 28's factor 2 (q = ρu²/2): h_1 in both forms beside the simulated quarter cycle."""
    h1_corrected = theory.case_deflection_altitude(case, eq28="corrected")
    h1_printed = theory.case_deflection_altitude(case, eq28="printed")
    return {
        "K": band["K"],
        "scale_height_m": band["scale_height_m"],
        "h1_corrected_m": h1_corrected,
        "h1_printed_m": h1_printed,
        "h1_corrected_us76_m": band["deflection_altitude_m"],
        "h1_shift_m": h1_printed - h1_corrected,
        "h1_shift_formula_m": band["scale_height_m"] * math.log(2.0),
        "simulated_quarter_cycle_altitude_m": simulated_turn_altitude(result, math.pi / 2),
    }


def _deflection_plane(case, result, closed_form: complex) -> dict:
    """The lead angle λ of V̄ over the misalignment plane (Eq. 23 discussion, conclusion 1).

    λ as defined in docs/frames.md (:func:`rvcomp.theory.cross_range.deflection_lead_angle`),
    of the physical deflection i V̄ (the paper's V is it turned by −90 deg).
    """
    psi0 = case.entry.misalignment_orientation
    eq23 = complex(theory.case_dispersion_velocity_eq23(case)) * np.exp(1j * psi0)
    return {"lead_simulation_rad": deflection_lead_angle(1j * result.dispersion_velocity, psi0),
            "lead_closed_form_rad": deflection_lead_angle(1j * closed_form, psi0),
            "lead_eq23_rad": deflection_lead_angle(1j * eq23, psi0)}


def _closed_form_from_entry(case, band: dict) -> complex:
    """The corrected V̄ [m/s] with G integrated from the entry's x_0 instead of 1."""
    theta0, k = case.entry.angle_of_attack, band["K"]
    x0 = theory.case_entry_x(case)
    g_case = theory.case_dispersion_integral_average(case)
    g_at_x0 = complex(theory.dispersion_integral(x0, k, theta0=theta0,
                                                 axial_over_normal=_axial_over_normal(case)))
    g_from_x0 = (g_case - g_at_x0) * np.exp(-1j * float(theory.precession_angle(x0, k)))
    return _velocity_per_unit_average(case) * g_from_x0


def _scale_heights(case, band: dict) -> dict:
    """The scale heights of the case atmosphere: over 220-300 kft, the band, and locally."""
    atmosphere = case.atmosphere
    return {
        "scale_height_220_300_kft_m": theory.fitted_scale_height(atmosphere, 220 * KILOFOOT,
                                                                 300 * KILOFOOT),
        "scale_height_band_m": band["scale_height_m"],
        "band_m": band["band_m"],
        "local_scale_height_m": {f"{h:g} kft": theory.fitted_scale_height(
            atmosphere, (h - 5) * KILOFOOT, (h + 5) * KILOFOOT)
            for h in _LOCAL_SCALE_HEIGHT_KFT},
    }


def _explanation(case, result, band: dict, closed_form: complex) -> dict:
    """What still separates the exact solution from the closed form (Figs. 7-8)."""
    x0 = theory.case_entry_x(case)
    sim = result.dispersion_velocity
    first_three = result.mean_over_cycles(0, 3) if len(result.cycles) >= 3 else None
    return {
        "entry_x": x0,
        "entry_xi": x0 * x0 - 1.0,
        "closed_form_corrected_m_s": _pair(closed_form),
        "closed_form_from_entry_x_m_s": _pair(_closed_form_from_entry(case, band)),
        "simulation_mean_all_cycles_m_s": _pair(sim),
        "simulation_mean_first_three_cycles_m_s": (
            None if first_three is None else _pair(first_three)),
        **_scale_heights(case, band),
        "cycles": len(result.cycles),
        "cycle_mean_v_max_deviation_m_s": (
            float(max(abs(cy.mean_v - sim.real) for cy in result.cycles))
            if result.cycles else None),
        "eq23_over_simulation": theory.case_dispersion_velocity_eq23(case) / sim.real,
        "stop_altitude_m": float(result.altitude[-1]),
    }


def _stated_numbers(case, result, averages: dict, deflection_plane: dict, k_case: float):
    """The paper's stated numbers outside Table 1, each beside rvcomp's."""
    mean3 = result.mean_over_cycles(0, 3).real if len(result.cycles) >= 3 else math.nan
    plain, corrected = averages["plain"], averages["corrected"]
    plain_over_k = averages["plain_over_K"]["real"]
    b_case = theory.case_damping_exponent_b(case, APPENDIX_B_DAMPING_SUM)
    corrected_velocity = averages["velocity_per_unit_G_m_s"] * complex(*corrected["limit"])
    return [
        PaperNumber("K (Eq. 21, H = 20 kft)", PAPER_K,
                    theory.case_k_parameter(case, PAPER_SCALE_HEIGHT), "", "",
                    f"with H fitted to the case atmosphere over the deflection band "
                    f"(h_1 to h_0): K = {k_case:.3f}"),
        PaperNumber("V̄− from Eq. 23", PAPER_EQ23_VELOCITY,
                    theory.case_dispersion_velocity_eq23(case), "m/s", "ft/s",
                    "−I_x p θ_0/(m x_st)", role="velocity"),
        PaperNumber("average v of the exact solution (Fig. 7)", PAPER_SIMULATED_MEAN_VELOCITY,
                    result.dispersion_velocity.real, "m/s", "ft/s",
                    f"CVODES solution of Eqs. 1-5, mean of v over all {len(result.cycles)} "
                    f"complete precession cycles; over the first three: {mean3 / FOOT:.3f} ft/s",
                    role="velocity"),
        PaperNumber("Ḡ, negative precession, Eq. 22 (Figs. 6, A15)", PAPER_NEGATIVE_AVERAGE,
                    plain["limit"][0], "", "",
                    f"mean level of Re G at K = {PAPER_K}; from K = 1 to 8 it lies in "
                    f"[{min(plain_over_k):.3f}, {max(plain_over_k):.3f}]; "
                    f"inflection-point average {plain['inflection'][0]:.3f}, "
                    f"cycle average {plain['cycle'][0]:.3f}"),
        PaperNumber("v at the first inflection point (Eq. A13)", PAPER_FIRST_INFLECTION_VALUE,
                    averages["inflection_points_plain"]["v"][0], "", "",
                    f"Appendix A's first-order estimate; exact value at K = {PAPER_K}: the "
                    "approximation holds for large K only (A12 neglects μ_1 and ln(1 + y/2) − "
                    "y/2); the mean line through the inflection points is the Ḡ above"),
        PaperNumber("Ḡ with the Eq. 25 factor, K = 1.68", PAPER_CORRECTED_AVERAGE,
                    corrected["limit"][0], "", "",
                    f"inflection-point average {corrected['inflection'][0]:.4f}, cycle "
                    f"average {corrected['cycle'][0]:.4f}"),
        PaperNumber("V̄− from the corrected Ḡ", PAPER_CORRECTED_VELOCITY, corrected_velocity.real,
                    "m/s", "ft/s", "V̄ = l p_r θ_0 Ḡ (Eq. 17 with Eq. 21)", role="velocity"),
        PaperNumber("V̄− from Eq. 26", PAPER_EQ26_VELOCITY,
                    theory.case_dispersion_velocity_eq26(case), "m/s", "ft/s",
                    "Eq. 23 × (1 − C_A/C_Nα)", role="velocity"),
        PaperNumber("b (Eq. B4, C_mq + C_mα̇ = −5)", PAPER_DAMPING_EXPONENT,
                    averages["damping_b"], "", "",
                    f"with H = 20 kft; with the fitted H: {b_case:.4g}"),
        PaperNumber("lead angle λ of the deflection over the misalignment plane",
                    PAPER_DEFLECTION_LEAD, deflection_plane["lead_simulation_rad"], "rad", "deg",
                    "λ from the plane ψ_0 to the deflection i V̄, + toward increasing ψ "
                    "(frames); of the simulation's net V̄; of the corrected closed-form Ḡ: "
                    f"{math.degrees(deflection_plane['lead_closed_form_rad']):.1f} deg "
                    "(Ḡ has an imaginary part); of Eq. 23 (real V̄): "
                    f"{math.degrees(deflection_plane['lead_eq23_rad']):.1f} deg", role="angle",
                    paper_digits=2),
    ]


#: How each Table 1 number was obtained: the h_1 column is fitted (ρ_0 is chosen to match
#: it), the CR/θ_0 column is predicted from the paper's H.
_TABLE1_H1_NOTE = ("fitted: Eq. 30 with the one ρ_0 fitted to the five printed h_1, "
                  "H = 20 kft")
_TABLE1_CR_NOTE = ("predicted: Eq. 31 with the computed h_1 and the paper's H = 20 kft "
                  "(no parameter fitted to this column)")


def _table1_numbers(tables: dict) -> list:
    """Table 1's entries, each beside the implied-ρ_0 reading (the h_1 fitted, CR/θ_0 not)."""
    numbers = []
    for (k, h1, cr), row in zip(PAPER_TABLE1, tables["implied"]["rows"], strict=True):
        numbers.append(PaperNumber(f"Table 1 h_1 at K = {k:g}", h1 * KILOFOOT, row["h1_m"], "m",
                                   "kft", _TABLE1_H1_NOTE, role="altitude"))
        numbers.append(PaperNumber(f"Table 1 CR/θ_0 at K = {k:g}", cr * FOOT,
                                   row["cr_per_theta0_m_per_rad"], "m/rad", "ft/rad",
                                   _TABLE1_CR_NOTE, role="length_per_angle"))
    return numbers


# --- the reproduction -------------------------------------------------------------------


def reproduce_paper(case=None, result=None) -> PaperReproduction:
    """Compute every number, table and check of the paper for its case (SI).

    Parameters
    ----------
    case : Case, optional
        Default: :func:`rvcomp.paper_case`.
    result : SimulationResult, optional
        The exact simulation of ``case`` (computed when not given).

    Returns
    -------
    PaperReproduction
    """
    started = time.perf_counter()
    case = paper_case() if case is None else case
    result = simulate(case) if result is None else result
    band = theory.case_deflection_band(case)
    closed_form = theory.case_dispersion_velocity_corrected(case)
    averages = _averages(case)
    tables = table1_readings(case)
    deflection_plane = _deflection_plane(case, result, closed_form)
    numbers = (_stated_numbers(case, result, averages, deflection_plane, band["K"])
               + _table1_numbers(tables))
    return PaperReproduction(
        case=case, result=result, numbers=numbers, tables=tables,
        reference_density=reference_density_summary(case),
        eq28=_eq28_check(case, result, band), figure4=figure4_agreement(),
        averages=averages, deflection_plane=deflection_plane,
        explanation=_explanation(case, result, band, closed_form),
        wall_time=time.perf_counter() - started)
