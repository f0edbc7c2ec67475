"""The whole paper reproduced: every figure, table and stated number, beside rvcomp's.

:func:`reproduce_paper` computes everything (SI inside) for the paper's case:
the numbers the paper states (:data:`PAPER_NUMBERS`), Table 1 in several
readings, the reference density ρ_0 that Table 1 implies, the factor of
Eq. 28, and the agreement of the small-angle Eqs. 10-11 with the exact
Eqs. 8-9 (Fig. 4). :func:`report_markdown` turns the result into the report
that ``rvcomp paper`` prints, the ``figure_*`` functions draw Figs. 4-8 and
A1, and :func:`write_paper` writes the PNGs, ``report.md`` and
``paper.json`` to a folder.

Two points the paper leaves open are settled here:

* Eq. 28 as printed lacks the factor 2 that q = ρu²/2 brings:
  ξ = ω²/p_r² with ω² = C_Nα (ρu²/2) S x_st / I gives
  ρ_1 = 2 p_r² I (x_1² − 1)/(C_Nα u² S x_st). The exact simulation confirms
  it: its lift vector completes the first quarter cycle at the altitude the
  corrected form predicts, not the printed one (H ln 2 ≈ 14 kft higher).
* Table 1 does not state ρ_0. Its CR/θ_0 column fixes H (Eq. 31:
  CR/θ_0 = I K h_1/(m H x_st)), and each h_1 entry then fixes ρ_0 through
  Eq. 30 solved for ρ_0; the five estimates agree to the rounding of the
  printed h_1, and their geometric mean is the implied ρ_0. Only ρ_0/c is
  pinned (c = 2 corrected, 1 printed), so both readings are reported.
"""

from __future__ import annotations

import math
import pathlib
import time
from dataclasses import dataclass, field

import numpy as np

from .. import theory
from ..simulation.cycles import turn_altitude
from ..io import atomic_write, save_figure, write_json
from ..units import ureg

FT = 0.3048
KFT = 304.8

#: The paper's Table 1: K, h_1 [kft], CR/θ_0 [ft/rad].
PAPER_TABLE1 = ((0.5, 264.0, 56.9), (1.0, 255.0, 110.0), (2.0, 245.0, 212.0),
                (4.0, 234.0, 403.0), (8.0, 221.0, 763.0))
#: The scale height the paper uses (Analysis section) [m].
PAPER_SCALE_HEIGHT = 20.0 * KFT
#: K of the paper's case as stated [-].
PAPER_K = 1.68
#: θ_0 of Fig. 4 [rad].
FIGURE4_THETA0 = math.radians(60.0)
#: The K values of Figs. 5 and 6.
FIGURE56_K = (0.5, 1.0, 2.0, 4.0, 8.0)
#: C_mq + C_mα̇ of Appendix B's example [1/rad].
APPENDIX_B_DAMPING_SUM = -5.0


@dataclass(frozen=True)
class PaperNumber:
    """A number the paper states beside rvcomp's value (both SI).

    Attributes
    ----------
    name : str
        What the number is, with its equation or figure.
    paper, rvcomp : float
        The paper's value and rvcomp's, in the SI ``unit``.
    unit : str
        SI unit (``""`` for dimensionless).
    display_unit : str
        The paper's unit, used in the report.
    note : str
        How rvcomp computed it, and why it differs where it does.
    """

    name: str
    paper: float
    rvcomp: float
    unit: str
    display_unit: str
    note: str = ""

    @property
    def difference(self) -> float:
        """rvcomp − paper [unit]."""
        return self.rvcomp - self.paper

    @property
    def relative_difference(self) -> float:
        """(rvcomp − paper)/|paper| [-]."""
        return self.difference / abs(self.paper) if self.paper else math.nan

    def display(self, value: float) -> float:
        """``value`` [SI ``unit``] converted to the paper's ``display_unit``.

        Parameters
        ----------
        value : float
            A value in the SI ``unit`` (the paper's, rvcomp's or their difference).

        Returns
        -------
        float
            The same value in ``display_unit``.
        """
        if self.unit == self.display_unit:
            return value
        return ureg.Quantity(value, self.unit or "dimensionless").to(
            self.display_unit).magnitude

    def to_dict(self) -> dict:
        """The number for JSON: both values, their difference and relative difference (SI)."""
        return {"name": self.name, "paper": self.paper, "rvcomp": self.rvcomp,
                "unit": self.unit, "difference": self.difference,
                "relative_difference": self.relative_difference, "note": self.note}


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


# --- the pieces -------------------------------------------------------------------------


def _paper_table_rows():
    return [{"K": k, "h1_m": h1 * KFT, "cr_per_theta0_m_per_rad": cr * FT, "x1": None,
             "rho1_kg_m3": None} for k, h1, cr in PAPER_TABLE1]


def _table_args(case, scale_height):
    v, e = case.vehicle, case.entry
    return (e.altitude, scale_height, e.flight_path_angle, v.transverse_inertia,
            v.normal_force_slope, v.reference_area, v.static_margin)


def implied_scale_height(case) -> np.ndarray:
    """H [m] that each row of Table 1 implies through Eq. 31: H = I K h_1 / (m x_st CR/θ_0)."""
    v = case.vehicle
    k, h1, cr = (np.array(c) for c in zip(*PAPER_TABLE1))
    return v.transverse_inertia * k * h1 * KFT / (v.mass * v.static_margin * cr * FT)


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
    k, h1, _ = (np.array(c) for c in zip(*PAPER_TABLE1))
    v, e = case.vehicle, case.entry
    per_row = theory.reference_density_from_deflection_altitude(
        k, h1 * KFT, e.altitude, scale_height, e.flight_path_angle, v.transverse_inertia,
        v.normal_force_slope, v.reference_area, v.static_margin, eq28)
    combined = float(np.exp(np.mean(np.log(per_row))))
    return {"per_row_kg_m3": per_row.tolist(), "combined_kg_m3": combined,
            "spread": float(per_row.max() / per_row.min() - 1.0),
            "rounding_allowance": float(math.exp(0.5 * KFT / scale_height) - 1.0),
            "eq28": eq28, "scale_height_m": float(scale_height)}


def _table(case, title, rho0, eq28, scale_height=PAPER_SCALE_HEIGHT):
    v, e = case.vehicle, case.entry
    rows = theory.table1([k for k, _, _ in PAPER_TABLE1], rho0, e.altitude, scale_height,
                         e.flight_path_angle, v.transverse_inertia, v.mass, v.static_margin,
                         v.normal_force_slope, v.reference_area, eq28)
    return {"title": title, "rows": rows, "reference_density_kg_m3": rho0, "eq28": eq28,
            "scale_height_m": scale_height}


def _table_us76_atmosphere(case, scale_height=PAPER_SCALE_HEIGHT):
    """h_1 where the case atmosphere itself reaches ρ_1 (corrected Eq. 28), no exponential fit."""
    v, e = case.vehicle, case.entry
    k = np.array([k for k, _, _ in PAPER_TABLE1])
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


def _lead_angle(velocity: complex, psi0: float) -> float:
    """Angle [rad] by which V̄ leads the initial lift direction −i e^{iψ0}, in the direction
    of negative precession (ψ decreasing)."""
    lift0 = psi0 - math.pi / 2
    return float((lift0 - math.atan2(velocity.imag, velocity.real) + math.pi) % (2 * math.pi)
                 - math.pi)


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
    from ..case import paper_case
    from ..simulation import simulate

    started = time.perf_counter()
    case = paper_case() if case is None else case
    result = simulate(case) if result is None else result
    v, e = case.vehicle, case.entry
    a = v.axial_force_coefficient / v.normal_force_slope
    band = theory.case_deflection_band(case)
    k_case = band["K"]
    k_20 = theory.case_k_parameter(case, PAPER_SCALE_HEIGHT)
    unit_velocity = float(theory.dispersion_velocity_from_integral(
        1.0, v.roll_inertia, e.roll_rate, e.angle_of_attack, v.mass, v.static_margin))

    # Averages of G (Appendix A, Figs. 5-6, Eq. 25).
    corrected = {m: theory.dispersion_integral_average(PAPER_K, "negative", m,
                                                        theta0=e.angle_of_attack,
                                                        axial_over_normal=a)
                 for m in theory.AVERAGE_METHODS}
    plain = {m: theory.dispersion_integral_average(PAPER_K, "negative", m)
             for m in theory.AVERAGE_METHODS}
    k_range = np.array([1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0])
    plain_range = theory.dispersion_integral_average(k_range, "negative")
    x_infl, g_infl = theory.dispersion_integral_inflection_points(PAPER_K, count=4)
    x_infl_c, g_infl_c = theory.dispersion_integral_inflection_points(
        PAPER_K, count=4, theta0=e.angle_of_attack, axial_over_normal=a)
    positive = theory.dispersion_integral_average(np.array(FIGURE56_K), "positive")
    negative = theory.dispersion_integral_average(np.array(FIGURE56_K), "negative")
    averages = {
        "K": PAPER_K,
        "corrected": {m: [g.real, g.imag] for m, g in corrected.items()},
        "plain": {m: [g.real, g.imag] for m, g in plain.items()},
        "plain_over_K": {"K": k_range.tolist(), "real": plain_range.real.tolist(),
                         "imag": plain_range.imag.tolist()},
        "inflection_points_plain": {"x": x_infl.tolist(), "v": g_infl.real.tolist()},
        "inflection_points_corrected": {"x": x_infl_c.tolist(), "v": g_infl_c.real.tolist()},
        "figure56_K": list(FIGURE56_K),
        "negative_limit": [[g.real, g.imag] for g in negative],
        "positive_limit": [[g.real, g.imag] for g in positive],
        "positive_over_negative_magnitude": (np.abs(positive) / np.abs(negative)).tolist(),
        "positive_epsilon": theory.DEFAULT_EPSILON,
        "velocity_per_unit_G_m_s": unit_velocity,
    }
    corrected_velocity = unit_velocity * corrected["limit"]
    corrected_velocity_case = theory.case_dispersion_velocity_corrected(case)

    # Table 1 and the reference density.
    implied = implied_reference_density(case, eq28="corrected")
    implied_printed = implied_reference_density(case, eq28="printed")
    rho_us76 = float(case.atmosphere.density(e.altitude))
    tables = {
        "paper": {"title": "as printed", "rows": _paper_table_rows(),
                  "reference_density_kg_m3": None, "eq28": None,
                  "scale_height_m": PAPER_SCALE_HEIGHT},
        "implied": _table(case, "with the ρ_0 that Table 1 implies (corrected Eq. 28)",
                          implied["combined_kg_m3"], "corrected"),
        "us76": _table(case, "with the US 1976 density at h_0 (corrected Eq. 28)", rho_us76,
                       "corrected"),
        "us76_printed": _table(case, "with the US 1976 density at h_0 (Eq. 28 as printed)",
                               rho_us76, "printed"),
        "us76_atmosphere": _table_us76_atmosphere(case),
    }
    k_rows, h1_rows, cr_rows = (np.array(col) for col in zip(*PAPER_TABLE1))
    h1_from_cr = (cr_rows * FT * v.mass * PAPER_SCALE_HEIGHT * v.static_margin
                  / (v.transverse_inertia * k_rows))
    anchors = theory.altitude_of_density(
        case.atmosphere, np.array([implied["combined_kg_m3"], implied_printed["combined_kg_m3"]]),
        low=0.0, high=e.altitude + 50e3)
    reference_density = {
        "h1_from_cr_column_m": h1_from_cr.tolist(),
        "us76_altitude_of_implied_eq28_corrected_m": float(anchors[0]),
        "us76_altitude_of_implied_eq28_printed_m": float(anchors[1]),
        "implied_eq28_corrected_kg_m3": implied["combined_kg_m3"],
        "implied_eq28_printed_kg_m3": implied_printed["combined_kg_m3"],
        "per_row_eq28_corrected_kg_m3": implied["per_row_kg_m3"],
        "per_row_spread": implied["spread"],
        "rounding_allowance": implied["rounding_allowance"],
        "us76_at_entry_kg_m3": rho_us76,
        "scale_height_per_row_m": implied_scale_height(case).tolist(),
        "scale_height_m": PAPER_SCALE_HEIGHT,
    }

    # Eq. 28: the factor 2 of q = ρu²/2, checked against the simulated quarter cycle.
    h1_corrected = theory.case_deflection_altitude(case, eq28="corrected")
    h1_printed = theory.case_deflection_altitude(case, eq28="printed")
    eq28 = {
        "K": k_case,
        "scale_height_m": band["scale_height_m"],
        "h1_corrected_m": h1_corrected,
        "h1_printed_m": h1_printed,
        "h1_corrected_us76_m": band["deflection_altitude_m"],
        "h1_shift_m": h1_printed - h1_corrected,
        "h1_shift_formula_m": band["scale_height_m"] * math.log(2.0),
        "simulated_quarter_cycle_altitude_m": simulated_turn_altitude(result, math.pi / 2),
    }

    # Damping (Appendix B).
    b_20 = theory.case_damping_exponent_b(case, APPENDIX_B_DAMPING_SUM, PAPER_SCALE_HEIGHT)
    b_case = theory.case_damping_exponent_b(case, APPENDIX_B_DAMPING_SUM)
    g_damped = theory.dispersion_integral_average(PAPER_K, "negative", theta0=e.angle_of_attack,
                                                  axial_over_normal=a, damping_b=b_20)
    averages["corrected_damped_limit"] = [g_damped.real, g_damped.imag]
    averages["damping_b"] = b_20

    # The deflection plane (Eq. 23 discussion, conclusion 1).
    sim_v = result.dispersion_velocity
    lead_sim = _lead_angle(sim_v, e.misalignment_orientation)
    lead_theory = _lead_angle(corrected_velocity_case, e.misalignment_orientation)
    deflection_plane = {"lead_simulation_rad": lead_sim, "lead_closed_form_rad": lead_theory}

    # Why the simulation and the closed form still differ.
    x0 = theory.case_entry_x(case)
    g_case = theory.case_dispersion_integral_average(case)
    g_at_x0 = complex(theory.dispersion_integral(x0, k_case, theta0=e.angle_of_attack,
                                                 axial_over_normal=a))
    g_from_x0 = (g_case - g_at_x0) * np.exp(-1j * float(theory.precession_angle(x0, k_case)))
    explanation = {
        "entry_x": x0,
        "entry_xi": x0 * x0 - 1.0,
        "closed_form_corrected_m_s": [corrected_velocity_case.real,
                                      corrected_velocity_case.imag],
        "closed_form_from_entry_x_m_s": [unit_velocity * g_from_x0.real,
                                         unit_velocity * g_from_x0.imag],
        "simulation_mean_all_cycles_m_s": [sim_v.real, sim_v.imag],
        "simulation_mean_first_three_cycles_m_s": (
            [result.mean_over_cycles(0, 3).real, result.mean_over_cycles(0, 3).imag]
            if len(result.cycles) >= 3 else None),
        "scale_height_220_300_kft_m": theory.fitted_scale_height(case.atmosphere, 220 * KFT,
                                                                 300 * KFT),
        "scale_height_band_m": band["scale_height_m"],
        "band_m": band["band_m"],
        "local_scale_height_m": {f"{h:g} kft": theory.fitted_scale_height(
            case.atmosphere, (h - 5) * KFT, (h + 5) * KFT) for h in (225, 250, 275, 295)},
        "cycles": len(result.cycles),
        "cycle_mean_v_max_deviation_m_s": (
            float(max(abs(cy.mean_v - sim_v.real) for cy in result.cycles))
            if result.cycles else None),
        "eq23_over_simulation": theory.case_dispersion_velocity_eq23(case) / sim_v.real,
        "stop_altitude_m": float(result.altitude[-1]),
    }

    fig4 = figure4_agreement()
    numbers = _paper_numbers(case, result, k_20, k_case, corrected, plain, plain_range, g_infl,
                             corrected_velocity, b_20, b_case, lead_sim, lead_theory, tables)
    return PaperReproduction(case=case, result=result, numbers=numbers, tables=tables,
                             reference_density=reference_density, eq28=eq28, figure4=fig4,
                             averages=averages, deflection_plane=deflection_plane,
                             explanation=explanation,
                             wall_time=time.perf_counter() - started)


def _paper_numbers(case, result, k_20, k_case, corrected, plain, plain_range, g_infl,
                   corrected_velocity, b_20, b_case, lead_sim, lead_theory, tables):
    v, e = case.vehicle, case.entry
    mean3 = result.mean_over_cycles(0, 3).real if len(result.cycles) >= 3 else math.nan
    n = [
        PaperNumber("K (Eq. 21, H = 20 kft)", PAPER_K, k_20, "", "",
                    f"with H fitted to the case atmosphere over the deflection band "
                    f"(h_1 to h_0): K = {k_case:.3f}"),
        PaperNumber("V̄− from Eq. 23", -2.90 * FT, theory.case_dispersion_velocity_eq23(case),
                    "m/s", "ft/s", "−I_x p θ_0/(m x_st)"),
        PaperNumber("average v of the exact solution (Fig. 7)", -2.60 * FT,
                    result.dispersion_velocity.real, "m/s", "ft/s",
                    f"CVODES solution of Eqs. 1-5, mean of v over all {len(result.cycles)} "
                    f"complete precession cycles; over the first three: {mean3 / FT:.3f} ft/s"),
        PaperNumber("Ḡ, negative precession, Eq. 22 (Figs. 6, A15)", -2.0, plain["limit"].real,
                    "", "",
                    f"mean level of Re G at K = {PAPER_K}; from K = 1 to 8 it lies in "
                    f"[{plain_range.real.min():.3f}, {plain_range.real.max():.3f}]; "
                    f"inflection-point average {plain['inflection'].real:.3f}, "
                    f"cycle average {plain['cycle'].real:.3f}"),
        PaperNumber("v at the first inflection point (Eq. A13)", -2.0, float(g_infl[0].real),
                    "", "",
                    f"Appendix A's first-order estimate; exact value at K = {PAPER_K}: the "
                    "approximation holds for large K only (A12 neglects μ_1 and ln(1 + y/2) − "
                    "y/2); the mean line through the inflection points is the Ḡ above"),
        PaperNumber("Ḡ with the Eq. 25 factor, K = 1.68", -1.78, corrected["limit"].real, "", "",
                    f"inflection-point average {corrected['inflection'].real:.4f}, cycle "
                    f"average {corrected['cycle'].real:.4f}"),
        PaperNumber("V̄− from the corrected Ḡ", -2.59 * FT, corrected_velocity.real, "m/s",
                    "ft/s", "V̄ = l p_r θ_0 Ḡ (Eq. 17 with Eq. 21)"),
        PaperNumber("V̄− from Eq. 26", -2.75 * FT, theory.case_dispersion_velocity_eq26(case),
                    "m/s", "ft/s", "Eq. 23 × (1 − C_A/C_Nα)"),
        PaperNumber("b (Eq. B4, C_mq + C_mα̇ = −5)", 2.05e-4, b_20, "", "",
                    f"with H = 20 kft; with the fitted H: {b_case:.4g}"),
        PaperNumber("lead of the deflection plane over the misalignment plane", math.pi / 2,
                    lead_sim, "rad", "deg",
                    f"from the simulation's net V̄; from the closed-form Ḡ: "
                    f"{math.degrees(lead_theory):.1f} deg (Ḡ has an imaginary part)"),
    ]
    implied = tables["implied"]["rows"]
    for (k, h1, cr), row in zip(PAPER_TABLE1, implied):
        n.append(PaperNumber(f"Table 1 h_1 at K = {k:g}", h1 * KFT, row["h1_m"], "m", "kft",
                             "Eq. 30 with the implied ρ_0, H = 20 kft"))
        n.append(PaperNumber(f"Table 1 CR/θ_0 at K = {k:g}", cr * FT,
                             row["cr_per_theta0_m_per_rad"], "m/rad", "ft/rad",
                             "Eq. 31 with the computed h_1"))
    return n


# --- figures ----------------------------------------------------------------------------


def figure_4(theta0: float = FIGURE4_THETA0):
    """Fig. 4: θ/θ_0 and ψ̇−/p_r against ξ, exact Eqs. 8-9 against small-angle Eqs. 10-11."""
    from ..plotting import plt
    xi = np.logspace(-2, 3, 600)
    exact = theory.angle_of_attack_exact(xi, theta0, "negative")
    small = theory.angle_of_attack_small_angle(xi, theta0)
    fig, (ax_t, ax_p) = plt.subplots(1, 2, figsize=(11, 4.6))
    ax_t.semilogx(xi, exact / theta0, "C0-", lw=1.6, label="exact, Eq. 9 (negative mode)")
    ax_t.semilogx(xi, small / theta0, "C3--", lw=1.4, label="small angle, Eq. 10")
    ax_t.set_ylabel("θ/θ₀ [-]")
    ax_t.set_title(f"angle-of-attack convergence, θ₀ = {math.degrees(theta0):g} deg")
    ax_p.semilogx(xi, theory.precession_rate_exact(xi, exact, 1.0, "negative"), "C0-", lw=1.6,
                  label="exact, Eq. 8 with θ from Eq. 9")
    ax_p.semilogx(xi, theory.precession_rate_small_angle(xi, 1.0, "negative"), "C3--", lw=1.4,
                  label="small angle, Eq. 11")
    ax_p.set_ylabel("ψ̇₋/p_r, negative precession rate [-]")
    ax_p.set_title("precession rate")
    for ax in (ax_t, ax_p):
        ax.set_xlabel("ξ = ω²/p_r² [-]")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=9, loc="lower left")
    fig.suptitle("Fig. 4: small-angle approximations against the exact large-angle values",
                 fontsize=11)
    fig.tight_layout()
    return fig


def figure_5_6(mode: str, k_values=FIGURE56_K, cycles: float = 3.0):
    """Fig. 5 (positive) or Fig. 6 (negative): Re G and Im G against x, one row per K.

    Each row spans ``cycles`` precession cycles of its K. The mean levels Ḡ
    (:func:`rvcomp.theory.dispersion_integral_average`) are drawn dashed;
    for the negative mode the values of v and w at their inflection points
    (Appendix A) are drawn as dots.

    Parameters
    ----------
    mode : {"positive", "negative"}
        Precession mode: Fig. 5 or Fig. 6.
    k_values : sequence of float
        K of each row [-].
    cycles : float
        Precession cycles shown per row.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from ..plotting import plt
    start = 1.0 if mode == "negative" else 1.0 + theory.DEFAULT_EPSILON
    fig, axes = plt.subplots(len(k_values), 2, figsize=(12, 2.3 * len(k_values) + 0.8),
                             squeeze=False)
    for row, k in enumerate(k_values):
        turned = 2 * np.pi * cycles
        if mode == "positive":
            turned += float(theory.precession_angle(2.0, k, mode))
        x_max = float(theory.x_of_precession_angle(turned, k, mode))
        x = np.linspace(start, x_max, 2500)
        g = theory.dispersion_integral(x, k, mode)
        mean = theory.dispersion_integral_average(k, mode)
        for col, part in enumerate(("real", "imag")):
            ax = axes[row, col]
            ax.plot(x, getattr(g, part), color=f"C{row}", lw=1.2, label="G(x)")
            level = getattr(mean, part)
            ax.axhline(level, color="k", ls="--", lw=1.0, label="mean level Ḡ")
            if mode == "negative":
                count = max(1, int(2 * cycles) - 1)
                xs, gs = theory.dispersion_integral_inflection_points(k, mode, count=count,
                                                                      part=part)
                ax.plot(xs, getattr(gs, part), "o", color="k", ms=3.5,
                        label="values at the inflection points (Appendix A)")
            ax.grid(alpha=0.3)
            name = "Re" if part == "real" else "Im"
            shown = f"{level:+.3f}" if abs(level) >= 5e-4 else f"{level:+.1e}"
            ax.set_ylabel(f"{name} G, K = {k:g} [-]\n{name} Ḡ = {shown}", fontsize=9)
            if row == len(k_values) - 1:
                ax.set_xlabel("x = sqrt(1 + ξ) [-]")
    axes[0, 0].set_title("real part: v = l p_r θ₀ Re G")
    axes[0, 1].set_title("imaginary part: w = l p_r θ₀ Im G")
    title = "Fig. 5: positive precession" if mode == "positive" else "Fig. 6: negative precession"
    extra = (f" (Eq. 20 from x = 1 + ε, ε = {theory.DEFAULT_EPSILON:g})"
             if mode == "positive" else "")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper center", ncol=3, fontsize=9,
               bbox_to_anchor=(0.5, 0.975), frameon=False)
    fig.suptitle(f"{title}: the dispersion integral G of Eq. 22 over {cycles:g} precession "
                 f"cycles{extra}", fontsize=11, y=0.995)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    return fig


def figure_a1(k: float = PAPER_K, theta0: float | None = None, axial_over_normal=None,
              x_max: float = 14.0):
    """Fig. A1: v = Re G against y = x − 1, with its inflection points and the mean level.

    Parameters
    ----------
    k : float
        K [-] (default the paper's 1.68).
    theta0 : float, optional
        θ_0 [rad] for the Eq. 25 factor; None plots Eq. A3.
    axial_over_normal : float, optional
        C_A / C_Nα [-] for the Eq. 25 factor.
    x_max : float
        Largest x = 1 + y shown [-].

    Returns
    -------
    matplotlib.figure.Figure
    """
    from ..plotting import plt
    x = np.linspace(1.0, x_max, 2500)
    kw = dict(theta0=theta0, axial_over_normal=axial_over_normal)
    g = theory.dispersion_integral(x, k, "negative", **kw)
    count = max(3, int((float(theory.precession_angle(x_max, k)) / -np.pi)) - 1)
    xs, gs = theory.dispersion_integral_inflection_points(k, "negative", count=count, **kw)
    mean = theory.dispersion_integral_average(k, "negative", **kw)
    fig, ax = plt.subplots(figsize=(8.5, 5.4))
    ax.plot(x - 1.0, g.real, "C0-", lw=1.3, label="v(y) = Re G")
    ax.plot(xs - 1.0, gs.real, "ko", ms=4, label="inflection points, v″ = 0 (Eq. A5)")
    ax.axhline(mean.real, color="C3", ls="--", lw=1.2,
               label=f"mean level v̄ = {mean.real:.3f}")
    ax.axhline(-2.0, color="0.5", ls=":", lw=1.0, label="Eq. A13: −2")
    ax.axvline(math.pi / k, color="C2", ls="-.", lw=1.0, label=f"Eq. A12: y₁ = π/K = "
               f"{math.pi / k:.2f}")
    ax.set_xlabel("y = x − 1 [-]")
    ax.set_ylabel("v = Re G [-]")
    what = "with the Eq. 25 factor" if theta0 is not None else "Eq. A3"
    ax.set_title(f"Fig. A1: average value of v(y), K = {k:g}, {what}")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=3)
    fig.tight_layout()
    return fig


def figure_7_8(rep: PaperReproduction):
    """Figs. 7 and 8: v and w of the exact solution, with Eqs. 23, 26 and the corrected level."""
    from ..plotting import plot_transverse_velocity
    return plot_transverse_velocity(rep.result, corrected_velocity=rep.number(
        "V̄− from the corrected").rvcomp)


# --- the report -------------------------------------------------------------------------


def _fmt(value: float, digits: int = 4) -> str:
    if value is None or not math.isfinite(value):
        return "—"
    if value != 0 and (abs(value) < 1e-3 or abs(value) >= 1e5):
        return f"{value:.{digits - 1}e}"
    return f"{value:.{digits}g}"


def _q(value, unit_from, unit_to):
    return ureg.Quantity(value, unit_from).to(unit_to).magnitude


def _verdict(q28) -> str:
    sim = q28["simulated_quarter_cycle_altitude_m"]
    corrected = abs(q28["h1_corrected_us76_m"] - sim)
    printed = abs(q28["h1_printed_m"] - sim)
    better = "corrected" if corrected < printed else "printed"
    return (f"{min(corrected, printed) / KFT:.1f} kft from the {better} form and "
            f"{max(corrected, printed) / KFT:.1f} kft from the other: the {better} form is "
            "right")


def report_markdown(rep: PaperReproduction) -> str:
    """The Markdown report: every number the paper states, rvcomp's value, the difference."""
    e = rep.case.entry
    x = rep.explanation
    rd = rep.reference_density
    q28 = rep.eq28
    lines = [
        f"# Platus's paper reproduced by rvcomp ({rep.case.name})",
        "",
        "Every number the paper states, with rvcomp's value and the difference "
        "(rvcomp − paper), in the paper's units. SI values are in `paper.json`.",
        "",
        "| quantity | paper | rvcomp | difference | unit | how rvcomp computed it |",
        "|---|---|---|---|---|---|",
    ]
    for n in rep.numbers:
        unit = n.display_unit or "-"
        paper = n.display(n.paper)
        ours = n.display(n.rvcomp)
        rel = f" ({100 * n.relative_difference:+.1f}%)" if n.paper else ""
        lines.append(f"| {n.name} | {_fmt(paper)} | {_fmt(ours)} | {_fmt(ours - paper, 3)}{rel} "
                     f"| {unit} | {n.note} |")

    lines += ["", "## Table 1 (altitude of trajectory deflection)", "",
              "| K | paper h_1 [kft] | paper CR/θ_0 [ft/rad] | "
              + " | ".join(f"{t} h_1 [kft] | CR/θ_0 [ft/rad]"
                           for t in ("implied ρ_0", "US76 ρ_0", "US76 ρ_0, Eq. 28 printed",
                                     "US76 inverted")) + " |",
              "|---" * 11 + "|"]
    keys = ("implied", "us76", "us76_printed", "us76_atmosphere")
    for i, (k, h1, cr) in enumerate(PAPER_TABLE1):
        cells = [f"{k:g}", f"{h1:g}", f"{cr:g}"]
        for key in keys:
            row = rep.tables[key]["rows"][i]
            cells += [f"{row['h1_m'] / KFT:.1f}", f"{row['cr_per_theta0_m_per_rad'] / FT:.1f}"]
        lines.append("| " + " | ".join(cells) + " |")
    h_rows = ", ".join(f"{h / KFT:.2f}" for h in rd["scale_height_per_row_m"])
    h1_cr = np.array(rd["h1_from_cr_column_m"]) / KFT
    odd = int(np.argmax(np.abs(h1_cr - np.array([r[1] for r in PAPER_TABLE1]))))
    rho_rows = ", ".join(f"{r:.3e}" for r in rd["per_row_eq28_corrected_kg_m3"])
    deviations = np.array(rd["per_row_eq28_corrected_kg_m3"]) / rd[
        "implied_eq28_corrected_kg_m3"] - 1.0
    outside = [i for i, d in enumerate(deviations) if abs(d) > rd["rounding_allowance"]]
    lines += [
        "",
        "All columns use H = 20 kft and Eqs. 29-31; they differ only in ρ_0 and Eq. 28. "
        "'US76 inverted' solves ρ_US76(h_1) = ρ_1 in the standard atmosphere itself.",
        "",
        "### The reference density behind Table 1",
        "",
        f"* The CR/θ_0 column fixes H: Eq. 31 gives CR/θ_0 = I K h_1/(m H x_st), so each row "
        f"implies H = I K h_1/(m x_st CR/θ_0) = {h_rows} kft: the paper's H = 20 kft. "
        f"With H = 20 kft the CR/θ_0 entries belong to h_1 = "
        + ", ".join(f"{h:.1f}" for h in h1_cr) + " kft; the largest mismatch with the printed "
        f"h_1 is the K = {PAPER_TABLE1[odd][0]:g} row ({h1_cr[odd]:.1f} against "
        f"{PAPER_TABLE1[odd][1]:g} kft), a rounding or typesetting slip of the paper.",
        f"* With H fixed, each h_1 fixes ρ_0 by Eq. 30 solved for ρ_0, "
        f"ρ_0 = ρ_1 exp[−(h_0 − h_1)/H]: {rho_rows} kg/m³ (corrected Eq. 28), within "
        + ", ".join(f"{100 * d:+.1f}%" for d in deviations) + " of their geometric mean. "
        f"Rounding h_1 to 1 kft allows ±{100 * rd['rounding_allowance']:.1f}%; "
        + (f"the K = {', '.join(f'{PAPER_TABLE1[i][0]:g}' for i in outside)} row"
           f"{'s' if len(outside) > 1 else ''} exceed{'' if len(outside) > 1 else 's'} it "
           "slightly (a coarse solution of Eq. 29, which the paper writes with ≈, would do it)"
           if outside else "every row is inside it") + ".",
        f"* Their geometric mean (the least-squares fit of the five h_1) is "
        f"**ρ_0 = {rd['implied_eq28_corrected_kg_m3']:.3e} kg/m³** with the corrected Eq. 28, "
        f"or {rd['implied_eq28_printed_kg_m3']:.3e} kg/m³ "
        f"({_q(rd['implied_eq28_printed_kg_m3'], 'kg/m**3', 'slug/ft**3'):.3e} slug/ft³) if "
        "the table was computed with Eq. 28 as printed: Table 1 pins only ρ_0/c.",
        f"* The US 1976 density at h_0 = {e.altitude / KFT:g} kft is "
        f"{rd['us76_at_entry_kg_m3']:.3e} kg/m³: "
        f"{rd['implied_eq28_printed_kg_m3'] / rd['us76_at_entry_kg_m3']:.2f} times the implied "
        "value with the printed Eq. 28, "
        f"{rd['implied_eq28_corrected_kg_m3'] / rd['us76_at_entry_kg_m3']:.2f} times with the "
        "corrected one. The paper does not name its standard atmosphere; in US 1976 terms, "
        "Table 1's exponential atmosphere is anchored at the density US 1976 has at "
        f"{rd['us76_altitude_of_implied_eq28_corrected_m'] / KFT:.1f} kft (corrected Eq. 28) "
        f"or {rd['us76_altitude_of_implied_eq28_printed_m'] / KFT:.1f} kft (printed), not at "
        f"{e.altitude / KFT:g} kft.",
        "",
        "### The factor of Eq. 28",
        "",
        "ξ = ω²/p_r² = x² − 1 with ω² = C_Nα q S x_st/I and q = ρu²/2 gives "
        "ρ_1 = **2** p_r² I (x_1² − 1)/(C_Nα u² S x_st); the printed Eq. 28 lacks the 2. "
        f"For a given ρ_0 the printed form puts h_1 higher by H ln 2 = "
        f"{q28['h1_shift_formula_m'] / KFT:.1f} kft. For the paper case (K = {q28['K']:.3f}, "
        f"H = {q28['scale_height_m'] / KFT:.2f} kft fitted, ρ_0 = US76 at h_0) Eq. 30 gives "
        f"h_1 = {q28['h1_corrected_m'] / KFT:.1f} kft corrected, "
        f"{q28['h1_printed_m'] / KFT:.1f} kft printed; the US76 atmosphere itself reaches "
        f"the corrected ρ_1 at {q28['h1_corrected_us76_m'] / KFT:.1f} kft. The exact "
        "simulation's lift vector completes its first quarter cycle at "
        f"**{q28['simulated_quarter_cycle_altitude_m'] / KFT:.1f} kft**, "
        + _verdict(q28) + ".",
    ]

    f4 = rep.figure4
    neg, pos = f4["negative"], f4["positive"]
    lines += [
        "",
        f"## Fig. 4: small-angle against exact, θ_0 = {math.degrees(f4['theta0_rad']):g} deg",
        "",
        f"Over 0 < ξ ≤ {f4['xi_max']:g}, negative precession (the mode of Fig. 4): the "
        f"largest |θ_small − θ_exact| is {100 * neg['max_theta_difference_over_theta0']:.2f}% "
        f"of θ_0 (at ξ = {neg['xi_at_max_theta_difference']:.3g}); the largest relative "
        f"difference of ψ̇− is {100 * neg['max_rate_relative_difference']:.1f}% (at ξ = "
        f"{neg['xi_at_max_rate_difference']:.3g}). The paper calls them good approximations "
        "even for very large angles, which holds. For the positive mode (not in Fig. 4) "
        f"they differ more: {100 * pos['max_theta_difference_over_theta0']:.1f}% of θ_0 and "
        f"{100 * pos['max_rate_relative_difference']:.0f}% in ψ̇+ as ξ → 0, where Eq. 8 "
        "keeps the exoatmospheric rate 2p_r/cos θ_0 and Eq. 11 gives 2p_r.",
    ]

    av = rep.averages
    c, p = av["corrected"], av["plain"]
    lines += [
        "",
        "## The average of G (Appendix A, Figs. 5, 6 and A1)",
        "",
        "G oscillates about a mean level with an amplitude growing as sqrt(x). Appendix A "
        "defines the average by the values of v at its inflection points (v″ = 0). Those "
        "values alternate about the mean level "
        f"(K = {av['K']}: v = " + ", ".join(f"{val:.3f}" for val in
                                            av["inflection_points_plain"]["v"])
        + ", …), so the paper's −2.0 and −1.78 are the mean line through them. rvcomp "
        "gives three estimates, which agree:",
        "",
        "| K = 1.68 | mean level (Abel limit) | inflection points | mean of 12 cycles |",
        "|---|---|---|---|",
        f"| Eq. 22 | {p['limit'][0]:.4f} {p['limit'][1]:+.4f}i | {p['inflection'][0]:.4f} "
        f"{p['inflection'][1]:+.4f}i | {p['cycle'][0]:.4f} {p['cycle'][1]:+.4f}i |",
        f"| with the Eq. 25 factor | {c['limit'][0]:.4f} {c['limit'][1]:+.4f}i | "
        f"{c['inflection'][0]:.4f} {c['inflection'][1]:+.4f}i | {c['cycle'][0]:.4f} "
        f"{c['cycle'][1]:+.4f}i |",
        "",
        "Re Ḡ of Eq. 22 against K: " + ", ".join(
            f"{k:g}: {r:.3f}" for k, r in zip(av["plain_over_K"]["K"], av["plain_over_K"]["real"]))
        + ". The imaginary part tends to 0 only slowly with K (Eq. A15 'for K large "
        "enough'): " + ", ".join(f"{k:g}: {i:.3f}" for k, i in zip(av["plain_over_K"]["K"],
                                                                    av["plain_over_K"]["imag"]))
        + ".",
        "",
        "Positive precession (Fig. 5, Eq. 20 from x = 1 + ε with ε = "
        f"{av['positive_epsilon']:g}): |Ḡ+| = " + ", ".join(
            f"{math.hypot(*g):.4f}" for g in av["positive_limit"]) + " for K = "
        + ", ".join(f"{k:g}" for k in av["figure56_K"]) + ", i.e. "
        + ", ".join(f"{100 * r:.1f}%" for r in av["positive_over_negative_magnitude"])
        + " of |Ḡ−|; only its direction depends on ε.",
        "",
        f"With Appendix B's damping (b = {av['damping_b']:.3g}) the corrected Ḡ becomes "
        f"{av['corrected_damped_limit'][0]:.4f} {av['corrected_damped_limit'][1]:+.4f}i: the "
        "paper's 'negligible effect' holds.",
    ]

    sim = x["simulation_mean_all_cycles_m_s"]
    cf = x["closed_form_corrected_m_s"]
    cf0 = x["closed_form_from_entry_x_m_s"]
    lines += [
        "",
        "## Figs. 7 and 8: the exact solution against the closed form",
        "",
        f"The exact solution's mean over {x['cycles']} complete cycles (to "
        f"{x['stop_altitude_m'] / KFT:.0f} kft) is v̄ = {sim[0] / FT:.3f} ft/s, "
        f"w̄ = {sim[1] / FT:.3f} ft/s; the corrected closed form gives "
        f"{cf[0] / FT:.3f} {cf[1] / FT:+.3f}i ft/s, Eq. 23 {rep.number('V̄− from Eq. 23').rvcomp / FT:.3f} "
        f"and Eq. 26 {rep.number('V̄− from Eq. 26').rvcomp / FT:.3f} ft/s. As the paper says, "
        f"Eq. 23 is high, by {100 * (x['eq23_over_simulation'] - 1):.1f}%, and the Eq. 25 "
        f"correction leaves {100 * (cf[0] / sim[0] - 1):+.1f}%. What remains:",
        "",
        f"* The theory starts at ξ = 0; the entry at {e.altitude / KFT:g} kft is already at "
        f"ξ_0 = {x['entry_xi']:.3f} (x_0 = {x['entry_x']:.3f}), where the vehicle is released "
        "without precession while the quasi-steady theory has it precessing. Integrating G "
        f"from x_0 instead of 1 gives {cf0[0] / FT:.3f} {cf0[1] / FT:+.3f}i ft/s.",
        f"* The atmosphere is not exponential: the local scale height of US 1976 is "
        + ", ".join(f"{val / KFT:.1f} kft at {key}" for key, val in
                    x["local_scale_height_m"].items())
        + f"; the fit over 220-300 kft gives {x['scale_height_220_300_kft_m'] / KFT:.2f} kft, "
        f"over the deflection band {x['band_m'][0] / KFT:.0f}-{x['band_m'][1] / KFT:.0f} kft "
        f"{x['scale_height_band_m'] / KFT:.2f} kft.",
        "* The exact motion has nutation about the quasi-steady precession (θ̈, θ̇ ≠ 0), the "
        "exact large-angle convergence (Eq. 9, not Eq. 10), the sin θ cos θ lift, and drag "
        "slows the vehicle; the per-cycle means of v wander up to "
        f"{(x['cycle_mean_v_max_deviation_m_s'] or 0.0) / FT:.3f} ft/s about their mean.",
        "* The imaginary part differs most (w̄ is the small difference of large oscillations): "
        "the closed form's w̄ is the Im Ḡ that Eq. A15 neglects.",
        "",
        f"Deflection plane: it leads the plane of the initial misalignment by "
        f"{math.degrees(rep.deflection_plane['lead_simulation_rad']):.1f} deg in the "
        "simulation and "
        f"{math.degrees(rep.deflection_plane['lead_closed_form_rad']):.1f} deg by the closed "
        "form (paper: about 90 deg).",
    ]
    if rep.files:
        lines += ["", "## Files", ""] + [f"* `{pathlib.Path(f).name}`" for f in rep.files]
    lines.append("")
    return "\n".join(lines)


# --- writing ----------------------------------------------------------------------------

FIGURES = ("fig4.png", "fig5.png", "fig6.png", "fig7_fig8.png", "figA1.png")


def write_paper(out_dir, rep: PaperReproduction | None = None) -> PaperReproduction:
    """Write the figures (PNG), ``report.md`` and ``paper.json`` to ``out_dir``.

    Every file is written atomically (:mod:`rvcomp.io`).

    Parameters
    ----------
    out_dir : str or os.PathLike
        Folder, created if missing.
    rep : PaperReproduction, optional
        A reproduction already computed; default :func:`reproduce_paper`.

    Returns
    -------
    PaperReproduction
        With ``files`` filled in.
    """
    from ..plotting import plt
    rep = reproduce_paper() if rep is None else rep
    out = pathlib.Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    e, v = rep.case.entry, rep.case.vehicle
    drawers = {
        "fig4.png": lambda: figure_4(),
        "fig5.png": lambda: figure_5_6("positive"),
        "fig6.png": lambda: figure_5_6("negative"),
        "fig7_fig8.png": lambda: figure_7_8(rep),
        "figA1.png": lambda: figure_a1(PAPER_K, e.angle_of_attack,
                                       v.axial_force_coefficient / v.normal_force_slope),
    }
    files = []
    for name in FIGURES:
        fig = drawers[name]()
        save_figure(fig, out / name)
        plt.close(fig)
        files.append(out / name)
    files += [out / "report.md", out / "paper.json"]
    rep.files = files
    with atomic_write(out / "report.md") as f:
        f.write(report_markdown(rep))
    write_json(rep.to_dict(), out / "paper.json")
    return rep
