"""Exact simulation of the paper's model and its per-cycle dispersion.

:func:`simulate` integrates Eqs. 1-5 (see :mod:`rvcomp.models.straight_path`) with
CasADi's CVODES interface from the entry altitude down to the case's stop
altitude and returns a :class:`SimulationResult`.

Per-cycle means and the net dispersion velocity
-----------------------------------------------
The transverse velocity V = v + i w oscillates about a mean while the lift
vector precesses: each revolution of the lift vector adds a nearly closed
loop. The mean over one complete precession cycle is the lift-angle average

    V̄_k = (1/Δψ_k) ∫_cycle V dψ,   |Δψ_k| = 2π,

which removes the loop exactly when V traces a circle uniformly in ψ (the
quasi-steady motion). The *net dispersion velocity* is the mean of V over all
complete precession cycles between entry and the stop altitude,
(1/Σ|Δψ_k|) ∫ V |dψ|: the deflection is complete within the first quarter
cycle (Appendix A), later cycles add nothing to it (Eq. A14), so averaging
over every complete cycle keeps the mean and shrinks what is left of the
oscillation. This is the quantity the paper's "average value of v" refers to
(Fig. 7), and the velocity increment a targeting model must compensate.
"""

from __future__ import annotations

import math
import time
import warnings
from dataclasses import dataclass, field

import numpy as np

from .. import theory
from ..errors import CaseError, PhysicsWarning, SolverError
from ..models import aerodynamics, parameters, straight_path
from ..models.integration import cvodes_error
from ..results import ResultMixin
from .cycles import (
    Cycle,
    net_dispersion_velocity,
    output_altitudes,
    precession_cycles,
    unwrapped_precession,
)

__all__ = ["Cycle", "SimulationResult", "simulate", "initial_rates", "initial_state",
           "MAX_OSCILLATIONS", "estimated_oscillations", "check_tractable",
           "warn_on_approximations"]


@dataclass(frozen=True, repr=False)
class SimulationResult(ResultMixin):
    """The exact solution of a case on its output grid (SI).

    ``summary(units)`` is what ``rvcomp simulate`` prints
    (:func:`rvcomp.reports.simulation.simulation_report`), ``to_dict()`` its
    ``--json`` (SI), ``to_dataframe()`` the solution, one row per output altitude.

    Attributes
    ----------
    case : Case
        The simulated case.
    time, altitude, speed : ndarray
        t [s], h [m], u [m/s].
    theta, psi, psi_rate : ndarray
        θ [rad], ψ [rad] (continuous, ψ(0) = misalignment orientation),
        ψ̇ [rad/s]. Where θ = 0 exactly the precession angle is undefined;
        ψ then holds its last defined value and ψ̇ is 0.
    v, w : ndarray
        Real and imaginary parts of V [m/s] (Eq. 1, the paper's convention).
    cycles : list of Cycle
        Complete precession cycles, in order.
    precession_mode : str
        ``"negative"`` (ψ turns against the roll, the paper's large
        dispersion), ``"positive"`` (with the roll) or ``"none"`` (no
        precession: θ_0 = 0 or no roll). Named relative to the roll direction,
        so a negative roll rate gives the mirror image of the same mode.
    dispersion_velocity : complex
        Net dispersion velocity [m/s]: the mean of V over all complete cycles
        (see the module docstring); the final V when no cycle completes.
    closed_form_velocity : float
        V̄− of Eq. 23 [m/s].
    closed_form_velocity_eq26 : float
        V̄− of Eq. 26 [m/s].
    K : float
        Eq. 21 with ``scale_height``.
    scale_height : float
        H [m] fitted to the atmosphere over ``deflection_band``.
    deflection_band : tuple of float
        (h_1, h_0) [m]: from the first quarter-cycle altitude to entry.
    eq6_constant : ndarray
        ψ̇ sin²θ + μ p cos θ [rad/s] along the solution (Eq. 6).
    wall_time : float
        Integration time [s] (model build excluded).
    """

    case: object
    time: np.ndarray
    altitude: np.ndarray
    speed: np.ndarray
    theta: np.ndarray
    psi: np.ndarray
    psi_rate: np.ndarray
    v: np.ndarray
    w: np.ndarray
    cycles: list
    precession_mode: str
    dispersion_velocity: complex
    closed_form_velocity: float
    closed_form_velocity_eq26: float
    K: float
    scale_height: float
    deflection_band: tuple
    eq6_constant: np.ndarray
    wall_time: float = field(default=0.0, compare=False)

    _repr_fields = ("precession_mode", "K", "dispersion_velocity", "closed_form_velocity",
                    "scale_height", "time", "cycles", "wall_time")

    def _report(self, units) -> str:
        from ..reports.simulation import simulation_report

        return simulation_report(self, units)

    def __repr__(self) -> str:
        return f"{ResultMixin.__repr__(self)[:-1]}, case={self.case.name!r})"

    @property
    def eq6_drift(self) -> float:
        """The largest change of the Eq. 6 invariant along the solution [rad/s]."""
        return float(np.max(np.abs(self.eq6_constant - self.eq6_constant[0])))

    def to_dataframe(self):
        """The solution as a pandas DataFrame, one row per output altitude (SI).

        Columns: the array attributes with their unit suffix (``time_s``,
        ``altitude_m``, ``speed_m_s``, ``theta_rad``, ``psi_rad``,
        ``psi_rate_rad_s``, ``v_m_s``, ``w_m_s``, ``eq6_constant_rad_s``).
        """
        import pandas as pd

        return pd.DataFrame({
            "time_s": self.time, "altitude_m": self.altitude, "speed_m_s": self.speed,
            "theta_rad": self.theta, "psi_rad": self.psi, "psi_rate_rad_s": self.psi_rate,
            "v_m_s": self.v, "w_m_s": self.w, "eq6_constant_rad_s": self.eq6_constant})

    @property
    def transverse_velocity(self) -> np.ndarray:
        """V = v + i w [m/s]."""
        return self.v + 1j * self.w

    def mean_over_cycles(self, first: int = 0, count: int | None = None) -> complex:
        """Mean of V over ``count`` complete cycles starting at cycle ``first`` [m/s].

        Parameters
        ----------
        first : int
            Index of the first cycle (0: the first complete cycle after entry).
        count : int, optional
            Number of cycles averaged; default: all from ``first`` on.

        Returns
        -------
        complex
            The mean of the per-cycle means (1/Δψ)∮V dψ, v̄ + i w̄ [m/s].

        Raises
        ------
        ValueError
            No complete cycle is selected.
        """
        chosen = self.cycles[first:None if count is None else first + count]
        if not chosen:
            raise ValueError(f"the simulation has only {len(self.cycles)} complete cycles")
        return net_dispersion_velocity(chosen, self.v, self.w)

    def to_dict(self) -> dict:
        """The summary in SI with unit-suffixed keys (what ``rvcomp simulate --json`` prints)."""
        e = self.case.entry
        return {
            "case": self.case.name,
            "K": self.K,
            "scale_height_m": self.scale_height,
            "deflection_band_m": list(self.deflection_band),
            "precession_mode": self.precession_mode,
            "entry_altitude_m": e.altitude,
            "stop_altitude_m": float(self.altitude[-1]),
            "cycles": [
                {"altitude_start_m": c.altitude_start, "altitude_end_m": c.altitude_end,
                 "time_start_s": c.time_start, "time_end_s": c.time_end,
                 "mean_v_m_s": c.mean_v, "mean_w_m_s": c.mean_w} for c in self.cycles],
            "dispersion_velocity_m_s": [self.dispersion_velocity.real,
                                        self.dispersion_velocity.imag],
            "dispersion_velocity_definition": "mean of V over all complete precession cycles",
            "closed_form_velocity_m_s": self.closed_form_velocity,
            "closed_form_velocity_eq26_m_s": self.closed_form_velocity_eq26,
            "final_velocity_m_s": [float(self.v[-1]), float(self.w[-1])],
            "eq6_drift_rad_s": self.eq6_drift,
            "wall_s": self.wall_time,
        }


def initial_rates(entry, vehicle) -> tuple[float, float]:
    """θ̇(0), ψ̇(0) [rad/s] for the entry motion (Eq. 7 and Fig. 3).

    ``"zero-coning"``: the axis is at rest relative to the velocity,
    θ̇ = ψ̇ = 0, so the constant of Eq. 6 is μ p cos θ_0 (negative
    precession). ``"symmetric-coning"``: coning about the velocity at the
    exoatmospheric rate ψ̇ = μ p / cos θ_0, constant μ p / cos θ_0 (positive
    precession). ``"rates"``: the given pitch and precession rates.

    Parameters
    ----------
    entry : Entry
        The entry state; its ``motion`` chooses the rates.
    vehicle : Vehicle
        For μ = I_x / I.

    Returns
    -------
    tuple of float
        θ̇(0) and ψ̇(0) [rad/s].
    """
    if entry.motion == "zero-coning":
        return 0.0, 0.0
    if entry.motion == "symmetric-coning":
        return 0.0, vehicle.inertia_ratio * entry.roll_rate / math.cos(entry.angle_of_attack)
    return entry.pitch_rate, entry.precession_rate


def initial_state(case, formulation: str) -> np.ndarray:
    """The physical initial state vector of a straight-path model.

    Parameters
    ----------
    case : Case
        The entry (θ_0, ψ(0), rates of :func:`initial_rates`) and vehicle.
    formulation : {"complex", "euler"}
        State layout of :data:`rvcomp.models.straight_path.STATES`.

    Returns
    -------
    ndarray
        Time 0 s, speed u_0 [m/s], the angular states (θ [rad], θ̇ [rad/s],
        ψ [rad], ψ̇ [rad/s], or ζ [-] and ζ̇ [1/s] as real and imaginary
        parts), v = w = 0 [m/s].

    Raises
    ------
    CaseError
        The Euler formulation with θ_0 = 0, where Eq. 3 is singular.
    """
    e = case.entry
    theta_rate, psi_rate = initial_rates(e, case.vehicle)
    theta, psi = e.angle_of_attack, e.misalignment_orientation
    if formulation == "euler":
        if theta == 0.0:
            raise CaseError("simulation.formulation", "euler",
                            "Eqs. 2-3 in Euler angles are singular at θ_0 = 0; use "
                            "formulation = 'complex'")
        angular = [theta, theta_rate, psi, psi_rate]
    else:
        # ζ = sin θ e^{iψ}, ζ̇ = (θ̇ cos θ + i ψ̇ sin θ) e^{iψ}.
        zeta = math.sin(theta) * complex(math.cos(psi), math.sin(psi))
        zeta_rate = complex(theta_rate * math.cos(theta), psi_rate * math.sin(theta)) * complex(
            math.cos(psi), math.sin(psi))
        angular = [zeta.real, zeta.imag, zeta_rate.real, zeta_rate.imag]
    return np.array([0.0, e.speed, *angular, 0.0, 0.0])


#: Largest number of angular oscillations a single simulation may have to resolve;
#: beyond it CVODES would run for minutes, so the case is refused with a reason.
MAX_OSCILLATIONS = 20_000


def estimated_oscillations(case, stop_altitude: float | None = None) -> float:
    """Estimate how many angular oscillations the integration must resolve.

    The pitch frequency grows as sqrt(ρ) ∝ exp(−h/2H) along the descent, so
    the precession angle accumulated down to h_stop is about
    ∫ω dt ≈ 2 H ω(h_stop) / (u sin γ); the nutation adds μ|p| per unit time.

    Parameters
    ----------
    case : Case
    stop_altitude : float, optional
        Final altitude [m], default the case's.

    Returns
    -------
    float
        Number of cycles [-].
    """
    e, v = case.entry, case.vehicle
    stop = case.simulation.stop_altitude if stop_altitude is None else stop_altitude
    descent = e.speed * math.sin(e.flight_path_angle)
    rho = float(case.atmosphere.density(stop))
    omega = math.sqrt(max(aerodynamics.pitch_frequency_squared(
        rho, e.speed, v.normal_force_slope, v.reference_area, v.static_margin,
        v.transverse_inertia), 0.0))
    scale_height = case.atmosphere.scale_height(stop, max(stop + 1.0, min(e.altitude, stop + 10e3)))
    duration = (e.altitude - stop) / descent
    radians = 2 * scale_height * omega / descent + v.inertia_ratio * abs(e.roll_rate) * duration
    return radians / (2 * math.pi)


def check_tractable(case, stop_altitude: float | None = None) -> None:
    """Refuse a case whose motion has too many oscillations to integrate in reasonable time.

    Parameters
    ----------
    case : Case
        The vehicle, entry and atmosphere.
    stop_altitude : float, optional
        Final altitude [m], default the case's.

    Raises
    ------
    CaseError
        Naming ``simulation.stop_altitude`` with the estimated count.
    """
    count = estimated_oscillations(case, stop_altitude)
    if not count <= MAX_OSCILLATIONS:
        stop = case.simulation.stop_altitude if stop_altitude is None else stop_altitude
        raise CaseError(
            "simulation.stop_altitude", f"{stop:g} m",
            f"reaching it needs about {count:.3g} angular oscillations for this vehicle and "
            f"entry (at most {MAX_OSCILLATIONS} are allowed); raise the stop altitude or check "
            "the vehicle's inertia, static margin and roll rate")


def warn_on_approximations(case, band: dict | None = None) -> None:
    """Warn when valid input leaves the range of an approximation of the paper.

    * θ_0 above 60 deg: the small-angle Eqs. 10-11 behind Eq. 23 were checked
      by the paper only up to 60 deg (Fig. 4).
    * A static margin under 1 % of the diameter: the vehicle is nearly
      neutrally stable and the quasi-steady motion of Eq. 8 may not hold.
    * A roll rate within 20 % of the pitch frequency where the deflection is
      made: pitch-roll resonance there would amplify any body-fixed trim
      asymmetry, which Eqs. 1-5 and Eq. 23 leave out.
    * No roll: the paper's theory (Eqs. 8-31) is that of a spinning vehicle;
      its K, h_1 and Eq. 23 say nothing of a non-spinning one.
    * An entry that is not hypersonic (Mach under 5 where the atmosphere gives
      a temperature, else under 1500 m/s): Eqs. 1-5 take the aerodynamic
      coefficients as constants and the drag as small over a precession cycle.
    * K far outside the paper's range (Table 1 spans 0.5 to 8): the averages
      of Appendix A were derived for moderate K.

    Parameters
    ----------
    case : Case
        The vehicle, entry and atmosphere.
    band : dict, optional
        :func:`rvcomp.theory.case_deflection_band` of the case, if already
        computed (its ``deflection_altitude_m`` is used).

    Warns
    -----
    PhysicsWarning
        One per approximation left.
    """
    e, v = case.entry, case.vehicle
    if e.angle_of_attack > math.radians(60):
        warnings.warn(
            f"entry.angle_of_attack = {math.degrees(e.angle_of_attack):.4g} deg is beyond the "
            "range where the paper checked its small-angle Eqs. 10-11 (Fig. 4, 60 deg); the "
            "closed-form values are less accurate, the simulation is exact", PhysicsWarning,
            stacklevel=3)
    if v.static_margin < 0.01 * v.reference_diameter:
        warnings.warn(
            f"vehicle.static_margin = {v.static_margin:.4g} m is under 1% of the diameter: "
            "the vehicle is nearly neutrally stable and the quasi-steady motion of Eq. 8 "
            "may not hold", PhysicsWarning, stacklevel=3)
    if e.roll_rate == 0:
        warnings.warn(
            "entry.roll_rate = 0: a non-spinning vehicle is outside the paper's theory "
            "(Eqs. 8-31 are for a spinning one); its K, h1 and Eq. 23 are not meaningful here, "
            "the simulation is exact", PhysicsWarning, stacklevel=3)
        return
    _warn_if_not_hypersonic(case)
    band = theory.case_deflection_band(case) if band is None else band
    if not 0.25 <= band["K"] <= 16.0:
        warnings.warn(
            f"K = {band['K']:.3g} is far outside the paper's range (Table 1: 0.5 to 8): the "
            "averages of Appendix A behind Eqs. 22-26 were derived for moderate K; the "
            "simulation is exact", PhysicsWarning, stacklevel=3)
    h1 = band["deflection_altitude_m"]
    omega = math.sqrt(aerodynamics.pitch_frequency_squared(
        float(case.atmosphere.density(h1)), e.speed, v.normal_force_slope, v.reference_area,
        v.static_margin, v.transverse_inertia))
    if e.roll_rate != 0 and abs(abs(e.roll_rate) - omega) < 0.2 * omega:
        warnings.warn(
            f"entry.roll_rate = {abs(e.roll_rate):.4g} rad/s is within 20% of the pitch "
            f"frequency ({omega:.4g} rad/s) at the deflection altitude {h1:.6g} m: pitch-roll "
            "resonance there would amplify body-fixed trim asymmetries, which the paper's "
            "model leaves out", PhysicsWarning, stacklevel=3)


def _warn_if_not_hypersonic(case) -> None:
    e = case.entry
    if case.atmosphere.has_temperature:
        mach = e.speed / float(case.atmosphere.speed_of_sound(e.altitude))
        if mach < 5.0:
            warnings.warn(
                f"entry.speed = {e.speed:.4g} m/s is Mach {mach:.2g} at entry: not hypersonic, "
                "while Eqs. 1-5 take the aerodynamic coefficients as constants and the drag as "
                "small over a precession cycle; the closed form may be far off, the simulation "
                "is exact for the model's constant coefficients", PhysicsWarning, stacklevel=4)
    elif e.speed < 1500.0:
        warnings.warn(
            f"entry.speed = {e.speed:.4g} m/s is not hypersonic (under 1500 m/s): Eqs. 1-5 take "
            "the aerodynamic coefficients as constants and the drag as small over a precession "
            "cycle; the closed form may be far off", PhysicsWarning, stacklevel=4)


#: The tractability checks passed, by their inputs (at most 256; see _check_tractable_once).
_TRACTABLE: dict = {}


def _check_tractable_once(case) -> None:
    """:func:`check_tractable`, skipped for inputs that already passed it.

    Its estimate fits a scale height (about 70 µs, 1.5 % of the paper case's
    integration); a repeated simulation of equal inputs need not pay it again.
    """
    e = case.entry
    key = (case.vehicle, case.atmosphere, e.altitude, e.speed, e.flight_path_angle,
           e.roll_rate, case.simulation.stop_altitude)
    try:
        if key in _TRACTABLE:
            return
    except TypeError:               # an input that does not hash
        check_tractable(case)
        return
    check_tractable(case)
    if len(_TRACTABLE) >= 256:
        _TRACTABLE.clear()
    _TRACTABLE[key] = True


def _integrate_into_array(integrator, x0: np.ndarray, params: np.ndarray) -> np.ndarray:
    """The integrator's ``xf`` (n_states, n_outputs), written by CasADi straight into numpy.

    Through the Function's buffer interface: the 8 × 4001 solution of the
    paper case never becomes a ``casadi.DM`` (whose conversion to numpy goes
    through a Python list of its 32,000 elements and cost a third of the
    integration). A failed integration raises RuntimeError, as a call does.
    """
    x0 = np.ascontiguousarray(x0, dtype=float)
    params = np.ascontiguousarray(params, dtype=float)
    rows, columns = integrator.size_out("xf")
    # CasADi's dense storage is column-major: the transpose of a C-ordered array.
    solution = np.empty((columns, rows))
    buffer, evaluate = integrator.buffer()
    buffer.set_arg(integrator.index_in("x0"), memoryview(x0))
    buffer.set_arg(integrator.index_in("p"), memoryview(params))
    buffer.set_res(integrator.index_out("xf"), memoryview(solution))
    evaluate()
    return np.ascontiguousarray(solution.T)


def simulate(case, *, stop_altitude: float | None = None, output_points: int | None = None,
             rtol: float | None = None, atol: float | None = None,
             formulation: str | None = None) -> SimulationResult:
    """Integrate the paper's model (Eqs. 1-5) for a case with CVODES.

    Parameters
    ----------
    case : Case
        The vehicle, entry state and atmosphere.
    stop_altitude : float, optional
        Final altitude [m], or a quantity such as ``"30 km"``; default from
        ``case.simulation``.
    output_points : int, optional
        Number of uniformly spaced output altitudes.
    rtol, atol : float, optional
        CVODES tolerances on the scaled states.
    formulation : {"complex", "euler"}, optional
        Angular-motion formulation (see :mod:`rvcomp.models.straight_path`).

    Returns
    -------
    SimulationResult

    Raises
    ------
    CaseError
        For options out of range.
    SolverError
        If CVODES fails; the message gives its status and the altitude reached.
    """
    changes = {k: val for k, val in {"stop_altitude": stop_altitude, "output_points": output_points,
                                     "rtol": rtol, "atol": atol,
                                     "formulation": formulation}.items() if val is not None}
    if changes:
        case = case.with_simulation(**changes)
    opts = case.simulation
    _check_tractable_once(case)
    band = theory.case_deflection_band(case)
    warn_on_approximations(case, band)
    kind = parameters.atmosphere_kind(case.atmosphere)
    integrator = straight_path.straight_path_integrator(opts.formulation, kind, opts.output_points,
                                                   opts.rtol, opts.atol, opts.max_steps)
    scale = straight_path.straight_path_model(opts.formulation, kind).state_scale
    x0 = initial_state(case, opts.formulation)
    params = parameters.case_parameters(case)
    started = time.perf_counter()
    try:
        X = _integrate_into_array(integrator, x0 / scale, params)
    except RuntimeError:
        try:
            integrator(x0=x0 / scale, p=params)  # again, for CasADi's error and the stats
        except RuntimeError as exc:
            drop = case.entry.altitude - opts.stop_altitude
            raise cvodes_error(
                integrator, exc,
                f"simulate({case.name}) from {case.entry.altitude:g} m to "
                f"{opts.stop_altitude:g} m",
                position=lambda sigma: f"altitude {case.entry.altitude - sigma * drop:.6g} m",
            ) from None
        raise
    wall = time.perf_counter() - started
    X *= scale[:, None]
    if not np.all(np.isfinite(X)):
        raise SolverError("cvodes", f"simulate({case.name})", "non-finite state in the solution")
    altitude = output_altitudes(case)
    time_, speed, v, w = X[0], X[1], X[6], X[7]
    mu_p = case.vehicle.inertia_ratio * case.entry.roll_rate
    if opts.formulation == "complex":
        zeta = X[2] + 1j * X[3]
        zeta_rate = X[4] + 1j * X[5]
        sin_theta = np.abs(zeta)
        theta = np.arcsin(np.clip(sin_theta, 0.0, 1.0))
        psi, defined = unwrapped_precession(zeta, case.entry.misalignment_orientation)
        # ψ̇ sin²θ = Im(conj(ζ) ζ̇): the angular momentum about the velocity.
        h_axial = np.imag(np.conj(zeta) * zeta_rate)
        psi_rate = np.divide(h_axial, sin_theta**2, out=np.zeros_like(h_axial), where=defined)
        eq6 = h_axial + mu_p * np.cos(theta)
    else:
        theta, psi, psi_rate = X[2], X[4], X[5]
        eq6 = psi_rate * np.sin(theta)**2 + mu_p * np.cos(theta)
    cycles = precession_cycles(time_, altitude, psi, v, w)
    turned = psi[-1] - psi[0]
    # The mode is named relative to the roll direction (the paper's p > 0): a negative
    # roll rate mirrors the motion, and its negative mode turns ψ the other way.
    roll = math.copysign(1.0, case.entry.roll_rate) if case.entry.roll_rate else 0.0
    mode = "none" if case.entry.angle_of_attack == 0 or turned == 0 or roll == 0 else (
        "negative" if turned * roll < 0 else "positive")
    dispersion = net_dispersion_velocity(cycles, v, w)
    return SimulationResult(
        case=case, time=time_, altitude=altitude, speed=speed, theta=theta, psi=psi,
        psi_rate=psi_rate, v=v, w=w, cycles=cycles, precession_mode=mode,
        dispersion_velocity=dispersion,
        closed_form_velocity=theory.case_dispersion_velocity_eq23(case),
        closed_form_velocity_eq26=theory.case_dispersion_velocity_eq26(case),
        K=band["K"], scale_height=band["scale_height_m"],
        deflection_band=tuple(band["band_m"]), eq6_constant=eq6, wall_time=wall)
