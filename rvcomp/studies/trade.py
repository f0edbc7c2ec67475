"""The roll-rate design trade: entry misalignment against a body-fixed trim.

The paper's conclusion contrasts two sources of dispersion: the entry
misalignment, whose dispersion grows with the roll rate p (Eq. 23), and the
body-fixed configurational asymmetries, whose lift-nonaveraging dispersion
falls as 1/p. This module weighs the two for a case: both are simulated with
the trim model of :mod:`rvcomp.models.trim` (the misalignment θ_0 without
trim, the trim θ_T with θ_0 = 0) over an altitude window (:class:`TradeWindow`),
against the roll rate (:func:`dispersion_sweep`) and in a design NLP for the
roll rate of least root-sum-square dispersion (:func:`roll_rate_trade`).
Beside them stand the closed forms: Eq. 26 for the misalignment
(:func:`rvcomp.theory.dispersion_velocity_eq26`) and the lift-nonaveraging
velocity A/p for the trim (:mod:`rvcomp.studies.trim_response`), whose
analytic optimum is p* = sqrt(b/a) of the model a p + b/p.
"""

from __future__ import annotations

import functools
import math
import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from .. import theory
from ..errors import CaseError, SolverError
from ..models import aerodynamics, parameters
from ..models.integration import cvodes_error
from ..models.trim import (
    TRIM_PARAMETERS,
    TRIM_STATE_SCALE,
    TRIM_STATES,
    check_trim,
    trim_integrator,
    trim_parameters,
    trim_state_index,
)
from ..results import ResultMixin
from ..simulation import check_tractable
from ..simulation.trim import trim_initial_state
from ..units import as_si
from .trim_response import lift_nonaveraging_velocity, trim_amplification

__all__ = ["DEFAULT_TRADE_WINDOW", "TradeWindow", "dispersion_velocity_function",
           "window_lift_per_mass", "dispersion_sweep", "TradeResult", "fit_inverse_and_linear",
           "TRADE_IPOPT_OPTIONS", "trade_bracket", "roll_rate_trade"]

#: The two sources of each (roll rate) pair of columns of initial states and parameters.
_MISALIGNMENT, _TRIM = 0, 1
_SOURCE_COUNT = 2


#: Default altitude window [m] of the trade: low enough that the paper's vehicle is trimmed
#: (ω² well above (1 − μ) p² for p up to about 1 rev/s) and long enough to hold two roll
#: cycles at 0.5 rev/s.
DEFAULT_TRADE_WINDOW = (15_000.0, 30_000.0)


@dataclass(frozen=True, repr=False)
class TradeWindow(ResultMixin):
    """The altitude band [m] over which the two dispersion velocities are measured.

    The integration runs from entry to ``low``; ``points`` outputs are spread
    uniformly over [low, high] in altitude, weighted by a Hann taper w(σ) ∝
    sin²(π (σ − σ_high)/(1 − σ_high)), which makes the averages smooth in the
    roll rate (a differentiable objective for IPOPT) and insensitive to where
    the band cuts a cycle.
    """

    low: float = DEFAULT_TRADE_WINDOW[0]
    high: float = DEFAULT_TRADE_WINDOW[1]
    points: int = 1501

    def _report(self, units) -> str:
        from ..display import format_quantity

        return (f"{format_quantity(self.low, 'altitude', units)} to "
                f"{format_quantity(self.high, 'altitude', units)} ({self.points} points)")

    def to_dict(self) -> dict:
        """``low_m``, ``high_m`` [m] and ``points`` (SI)."""
        return {"low_m": self.low, "high_m": self.high, "points": self.points}

    def validate(self, case) -> None:
        """Check the window against a case; raise :class:`CaseError` naming the option.

        Parameters
        ----------
        case : Case
            The window must lie between 0 m and the case's entry altitude,
            inside its atmosphere model.

        Raises
        ------
        CaseError
            Naming ``--window`` (bounds) or ``--window-points`` (fewer than 11).
        """
        if not (math.isfinite(self.low) and math.isfinite(self.high)
                and 0 <= self.low < self.high < case.entry.altitude):
            raise CaseError("--window", f"{self.low:g}:{self.high:g} m",
                            f"must satisfy 0 <= low < high < entry altitude "
                            f"({case.entry.altitude:g} m)")
        if not case.atmosphere.covers(self.low):
            raise CaseError("--window", f"{self.low:g} m", "lies outside the atmosphere model")
        if not (isinstance(self.points, int) and self.points >= 11):
            raise CaseError("--window-points", self.points, "must be an integer >= 11")

    def sigma(self, case) -> np.ndarray:
        """σ of the outputs, with σ = 1 at ``low``."""
        h0 = case.entry.altitude
        return np.linspace((h0 - self.high) / (h0 - self.low), 1.0, self.points)

    def altitudes(self, case) -> np.ndarray:
        """The output altitudes [m], from ``high`` down to ``low``.

        Parameters
        ----------
        case : Case
            For the entry altitude h_0 that σ is measured from.

        Returns
        -------
        ndarray
            h [m], ``points`` values.
        """
        return case.entry.altitude - self.sigma(case) * (case.entry.altitude - self.low)

    def weights(self) -> np.ndarray:
        """The Hann taper over the outputs, normalised to sum to 1 [-]."""
        w = np.sin(np.pi * np.linspace(0.0, 1.0, self.points))**2
        return w / w.sum()


def _trade_case(case, window: TradeWindow):
    """The case integrated down to the window's low end."""
    return case.with_simulation(stop_altitude=window.low)


@functools.lru_cache(maxsize=16)
def dispersion_velocity_function(atmosphere: str, sigma: tuple, weights: tuple, rtol: float,
                                 atol: float, max_steps: int) -> ca.Function:
    """``(x0, p) -> (mean_velocity, nonaveraging_velocity)`` over the window, cached.

    For one column of initial state and parameters, with V_j the transverse
    velocity at the window's outputs and w_j its weights:

    * ``mean_velocity`` |Σ w_j V_j| [m/s], the window mean of V: the net
      dispersion velocity of the misalignment (Eq. 23) once its precession
      cycles have averaged out;
    * ``nonaveraging_velocity`` sqrt(Σ w_j |V_j − Σ w V|²) [m/s], the RMS
      excursion of V about that mean: for a trim lift turning with the body
      the radius A/p of its velocity circle.

    Both are smooth functions of the parameters, differentiated exactly
    through CVODES (forward sensitivities).

    Parameters
    ----------
    atmosphere : {"us76", "exponential"}
        Atmosphere structure.
    sigma : tuple of float
        The window's outputs in σ [-] (:meth:`TradeWindow.sigma`).
    weights : tuple of float
        w_j [-], summing to 1 (:meth:`TradeWindow.weights`).
    rtol, atol : float
        CVODES tolerances (:func:`rvcomp.models.trim.trim_integrator`).
    max_steps : int
        CVODES step budget between two outputs.

    Returns
    -------
    casadi.Function
        Inputs ``x0`` (physical :data:`rvcomp.models.trim.TRIM_STATES`, SI) and ``p``
        (:data:`rvcomp.models.trim.TRIM_PARAMETERS`, SI); outputs ``mean_velocity`` and
        ``nonaveraging_velocity`` [m/s].
    """
    integrator = trim_integrator(atmosphere, sigma, rtol, atol, max_steps)
    x0 = ca.MX.sym("x0", len(TRIM_STATES))
    p = ca.MX.sym("p", len(TRIM_PARAMETERS))
    xf = integrator(x0=x0 / ca.DM(TRIM_STATE_SCALE), p=p)["xf"]
    v_row, w_row = trim_state_index("v"), trim_state_index("w")
    v, w = xf[v_row, :] * TRIM_STATE_SCALE[v_row], xf[w_row, :] * TRIM_STATE_SCALE[w_row]
    weight = ca.DM(weights).T
    v_mean, w_mean = ca.dot(weight, v), ca.dot(weight, w)
    mean_velocity = ca.sqrt(v_mean**2 + w_mean**2)
    spread = ca.sqrt(ca.dot(weight, (v - v_mean)**2 + (w - w_mean)**2))
    # Forward sensitivities: one direction per roll rate, far cheaper through CVODES than
    # the adjoint over a dense output grid.
    return ca.Function("dispersion_velocities", [x0, p], [mean_velocity, spread],
                       ["x0", "p"], ["mean_velocity", "nonaveraging_velocity"],
                       {"ad_weight": 0, "ad_weight_sp": 0})


def _sources(case, theta0: float, trim_angle: float, trim_orientation: float):
    """(x0, p) columns of the two sources at the case's roll rate: misalignment, trim."""
    misaligned = case.with_entry(angle_of_attack=theta0)
    trimmed = case.with_entry(angle_of_attack=0.0)
    x0 = np.column_stack([trim_initial_state(misaligned, trim_orientation),
                          trim_initial_state(trimmed, trim_orientation)])
    p = np.column_stack([trim_parameters(misaligned, 0.0), trim_parameters(trimmed, trim_angle)])
    return x0, p


def _with_roll_rate(case, x0_columns, p_columns, roll_rates):
    """Columns for each roll rate; the initial state depends on p only through ψ̇(0) (linear)."""
    k = TRIM_PARAMETERS.index("roll_rate")
    p0 = case.entry.roll_rate
    rates = np.asarray(roll_rates, dtype=float)
    slope = np.zeros_like(x0_columns)
    if case.entry.motion == "symmetric-coning" and p0 != 0:
        # ψ̇(0) = μ p / cos θ_0 (Fig. 3) reaches the state through ζ̇(0) only.
        rows = [trim_state_index("zeta_re_rate"), trim_state_index("zeta_im_rate")]
        slope[rows] = x0_columns[rows] / p0
    base = x0_columns - slope * p0
    X0 = np.concatenate([base + slope * r for r in rates], axis=1)
    P = np.concatenate([p_columns for _ in rates], axis=1)
    P[k] = np.repeat(rates, p_columns.shape[1])
    return X0, P


def _eq26(case, theta0: float, roll_rate: float) -> float:
    """V̄− of Eq. 26 [m/s] for the case's vehicle at θ_0 and p."""
    return theory.case_dispersion_velocity_eq26(
        case.with_entry(angle_of_attack=theta0, roll_rate=roll_rate))


def window_lift_per_mass(case, trim_angle: float, speed: np.ndarray, window: TradeWindow):
    """RMS over the window of A = C_L(θ_T) q S / m [m/s²], with the simulated speed.

    Parameters
    ----------
    case : Case
        The vehicle and atmosphere.
    trim_angle : float
        θ_T [rad].
    speed : ndarray
        u [m/s] at the window's altitudes (:meth:`TradeWindow.altitudes`).
    window : TradeWindow
        The band and its weights.

    Returns
    -------
    float
        The weighted RMS of A [m/s²]: the b of the analytic trade model.
    """
    v = case.vehicle
    q = aerodynamics.dynamic_pressure(case.atmosphere.density(window.altitudes(case)),
                                      np.asarray(speed))
    a = lift_nonaveraging_velocity(trim_angle, q, 1.0, v.mass, v.reference_area,
                                   v.normal_force_slope, v.axial_force_coefficient)
    return float(np.sqrt(np.sum(window.weights() * a**2)))


def _check_sweep_input(case, theta0, trim_angle, trim_orientation, roll_rates, window):
    """Validate a sweep's input; return its roll rates [rad/s] and the case cut at the window."""
    check_trim(trim_angle, trim_orientation)
    if not (math.isfinite(theta0) and 0 <= theta0 < math.pi / 2):
        raise CaseError("theta0", theta0, "must be in [0, 90) deg")
    rates = np.asarray(roll_rates, dtype=float)
    if rates.ndim != 1 or rates.size == 0 or not np.all(rates > 0):
        raise CaseError("roll_rates", roll_rates, "must be positive roll rates")
    window.validate(case)
    trade_case = _trade_case(case, window)
    for rate in (rates.min(), rates.max()):
        check_tractable(trade_case.with_entry(roll_rate=float(rate)))
    return rates, trade_case


def _window_function(trade_case, window: TradeWindow, rtol: float, atol: float) -> ca.Function:
    """:func:`dispersion_velocity_function` for the case (cut at the window) and window."""
    return dispersion_velocity_function(
        parameters.atmosphere_kind(trade_case.atmosphere), tuple(window.sigma(trade_case).tolist()),
        tuple(window.weights().tolist()), rtol, atol, trade_case.simulation.max_steps)


def _simulated_velocities(trade_case, window, X0, P, rtol, atol):
    """The simulated window mean and RMS excursion of V [m/s] of every column."""
    function = _window_function(trade_case, window, rtol, atol)
    try:
        out = function.map(X0.shape[1])(x0=X0, p=P)
    except RuntimeError as exc:
        raise cvodes_error(function, exc, "dispersion_sweep") from None
    return (np.asarray(out["mean_velocity"]).ravel(),
            np.asarray(out["nonaveraging_velocity"]).ravel())


def _window_speeds(trade_case, window, X0, P, rtol, atol) -> np.ndarray:
    """The speed [m/s] over the window for each column (for the closed forms)."""
    integrator = trim_integrator(parameters.atmosphere_kind(trade_case.atmosphere),
                                 tuple(window.sigma(trade_case).tolist()), rtol, atol,
                                 trade_case.simulation.max_steps)
    xf = np.asarray(integrator.map(X0.shape[1])(x0=X0 / TRIM_STATE_SCALE[:, None], p=P)["xf"])
    speed = trim_state_index("speed")
    return (xf[speed] * TRIM_STATE_SCALE[speed]).reshape(X0.shape[1], -1)


def _trim_quasi_steady(case, trade_case, window, trim_angle, rate, speed) -> float:
    """The RMS over the window of A/p amplified by the quasi-steady θ/θ_T [m/s]."""
    v = case.vehicle
    density = case.atmosphere.density(window.altitudes(trade_case))
    omega2 = aerodynamics.pitch_frequency_squared(density, speed, v.normal_force_slope,
                                                  v.reference_area, v.static_margin,
                                                  v.transverse_inertia)
    kappa = np.abs(trim_amplification(omega2, rate, v.inertia_ratio))
    per_pressure = lift_nonaveraging_velocity(trim_angle, 1.0, rate, v.mass, v.reference_area,
                                              v.normal_force_slope, v.axial_force_coefficient)
    q = aerodynamics.dynamic_pressure(density, speed)
    return float(np.sqrt(np.sum(window.weights() * (per_pressure * q * kappa)**2)))


def dispersion_sweep(case, theta0: float, trim_angle: float, roll_rates, *,
                     trim_orientation: float = 0.0, window: TradeWindow = TradeWindow(),
                     rtol: float = 1e-10, atol: float = 1e-10):
    """Both dispersion velocities against the roll rate, simulated beside their closed forms.

    Parameters
    ----------
    case : Case
        Vehicle, entry and atmosphere (its θ_0 and roll rate are replaced).
    theta0 : float
        Entry misalignment θ_0 [rad] of the misalignment source (no trim).
    trim_angle : float
        θ_T [rad] of the trim source (entry with θ_0 = 0).
    roll_rates : array_like
        p [rad/s].
    trim_orientation : float
        Initial roll angle of the trim plane [rad].
    window : TradeWindow
        The altitude band of the two velocities.
    rtol, atol : float
        CVODES tolerances.

    Returns
    -------
    pandas.DataFrame
        Index ``roll_rate_rad_s``; ``misalignment_m_s`` (simulated window mean
        of V), ``eq26_m_s`` (|Eq. 26|), ``trim_m_s`` (simulated RMS excursion of
        V), ``trim_closed_form_m_s`` (RMS of A over the window divided by p, A
        with the simulated speed: the 1/p law), ``trim_quasi_steady_m_s`` (the
        same with the quasi-steady roll-resonance amplification θ/θ_T of
        :func:`~rvcomp.studies.trim_response.trim_amplification`), ``rss_m_s``
        (RSS of the two simulated).
    """
    theta0 = as_si(theta0, "angle", "theta0", 0, 90, unit="deg", inclusive=(True, False))
    trim_angle = as_si(trim_angle, "angle", "trim_angle")
    trim_orientation = as_si(trim_orientation, "angle", "trim_orientation")
    import pandas as pd  # only the sweeps need it; keep it out of ``import rvcomp``

    rates, trade_case = _check_sweep_input(case, theta0, trim_angle, trim_orientation,
                                           roll_rates, window)
    x0, p = _sources(trade_case, theta0, trim_angle, trim_orientation)
    X0, P = _with_roll_rate(trade_case, x0, p, rates)
    mean, spread = (values.reshape(rates.size, _SOURCE_COUNT) for values in
                    _simulated_velocities(trade_case, window, X0, P, rtol, atol))
    speeds = _window_speeds(trade_case, window, X0[:, _TRIM::_SOURCE_COUNT],
                            P[:, _TRIM::_SOURCE_COUNT], rtol, atol)
    rows = []
    for rate, misalignment, trim, speed in zip(rates, mean[:, _MISALIGNMENT], spread[:, _TRIM],
                                               speeds, strict=True):
        rows.append({
            "roll_rate_rad_s": rate, "misalignment_m_s": misalignment,
            "eq26_m_s": abs(_eq26(case, theta0, rate)), "trim_m_s": trim,
            "trim_closed_form_m_s": window_lift_per_mass(case, trim_angle, speed, window) / rate,
            "trim_quasi_steady_m_s": _trim_quasi_steady(case, trade_case, window, trim_angle,
                                                        rate, speed),
            "rss_m_s": math.hypot(misalignment, trim)})
    return pd.DataFrame(rows).set_index("roll_rate_rad_s")


@dataclass(frozen=True, repr=False)
class TradeResult(ResultMixin):
    """The roll-rate design trade (SI).

    Attributes
    ----------
    theta0, trim_angle : float
        [rad].
    bounds : tuple
        Roll-rate bounds of the NLP [rad/s].
    roll_rate : float
        p* of the NLP on the simulated RSS dispersion [rad/s].
    rss : float
        The simulated RSS dispersion velocity at p* [m/s].
    a, b : float
        Coefficients of the analytic model D_mis = a p, D_trim = b / p from
        the closed forms: a = |Eq. 26|/p [m], b = RMS of A over the window
        [m/s²].
    analytic_roll_rate : float
        sqrt(b/a) [rad/s]: the minimum of sqrt((a p)² + (b/p)²) and of a p + b/p.
    analytic_rss : float
        sqrt(2ab) [m/s], the minimum of the RSS model.
    fitted_a, fitted_b : float
        a and b fitted to the simulated sweep by least squares.
    fitted_roll_rate : float
        sqrt(fitted_b / fitted_a) [rad/s].
    rss_at_analytic : float
        The simulated RSS at the analytic p* [m/s].
    solver : dict
        IPOPT's ``status``, ``iterations`` and ``wall_s``; the
        ``bracket_rad_s`` it searched and its ``start_rad_s``.
    sweep : pandas.DataFrame
        :func:`dispersion_sweep` over the bounds.
    window : TradeWindow
    case : Case, optional
        The case traded (its name and unit system for :meth:`summary`).

    ``repr`` is one line; ``summary(units)`` is what ``rvcomp trade`` prints
    (:func:`rvcomp.reports.studies.trade_report`), ``to_dict()`` what
    ``--json`` prints and ``to_dataframe()`` the sweep of roll rates.
    """

    theta0: float
    trim_angle: float
    bounds: tuple
    roll_rate: float
    rss: float
    a: float
    b: float
    analytic_roll_rate: float
    analytic_rss: float
    fitted_a: float
    fitted_b: float
    fitted_roll_rate: float
    rss_at_analytic: float
    solver: dict
    sweep: object
    window: TradeWindow
    case: object = field(default=None, compare=False)

    _repr_fields = ("theta0", "trim_angle", "roll_rate", "rss", "analytic_roll_rate",
                    "analytic_rss", "a", "b")

    def _report(self, units) -> str:
        from ..reports.studies import trade_report

        return trade_report(self, units)

    def to_dataframe(self):
        """The sweep of roll rates (index ``roll_rate_rad_s``; SI, units in the column names)."""
        return self.sweep

    def to_dict(self) -> dict:
        """What ``rvcomp trade --json`` prints (SI): each attribute with its unit suffix.

        ``window`` is ``window_m`` = [low, high]; ``sweep`` holds the sweep's
        columns with ``roll_rate_rad_s``; ``model`` states the analytic model.
        """
        return {
            "case": self.case.name if self.case is not None else None,
            "theta0_rad": self.theta0, "trim_angle_rad": self.trim_angle,
            "bounds_rad_s": list(self.bounds),
            "roll_rate_rad_s": self.roll_rate, "rss_m_s": self.rss,
            "a_m": self.a, "b_m_s2": self.b,
            "analytic_roll_rate_rad_s": self.analytic_roll_rate,
            "analytic_rss_m_s": self.analytic_rss,
            "fitted_a_m": self.fitted_a, "fitted_b_m_s2": self.fitted_b,
            "fitted_roll_rate_rad_s": self.fitted_roll_rate,
            "rss_at_analytic_m_s": self.rss_at_analytic,
            "model": "D = sqrt((a p)^2 + (b/p)^2); p* = sqrt(b/a) also minimises a p + b/p",
            "solver": self.solver,
            "window_m": [self.window.low, self.window.high],
            "sweep": {"roll_rate_rad_s": self.sweep.index.tolist(),
                      **{c: self.sweep[c].tolist() for c in self.sweep.columns}},
        }


def fit_inverse_and_linear(roll_rates, misalignment, trim) -> tuple[float, float]:
    """Least-squares a in D_mis ≈ a p and b in D_trim ≈ b / p.

    Parameters
    ----------
    roll_rates : array_like
        p [rad/s], non-zero.
    misalignment : array_like
        D_mis [m/s] at each roll rate.
    trim : array_like
        D_trim [m/s] at each roll rate.

    Returns
    -------
    a : float
        [m] (m/s per rad/s).
    b : float
        [m/s²].
    """
    p = np.asarray(roll_rates, dtype=float)
    a = float(np.sum(np.asarray(misalignment) * p) / np.sum(p**2))
    b = float(np.sum(np.asarray(trim) / p) / np.sum(1.0 / p**2))
    return a, b


#: IPOPT options of the trade NLP. Its objective, RSS²/(2ab) in y = ln(p/p_0), is about
#: cosh(2(y − y*)), so |∂f/∂y| < tol puts p within tol/4 (relative) of the optimum and
#: its RSS within ~tol²/8 of the least. The objective carries CVODES's integration noise,
#: which does not vary smoothly with p (adaptive steps): measured 2e-7 relative at
#: rtol = atol = 1e-10, 4e-9 at 1e-12, while its exact gradient (forward sensitivities)
#: agrees with central differences at 1e-12 to 5e-5 in ∂f/∂y (2e-6 at 1e-12). Below
#: |∂f/∂y| ~ 1e-3 a step promises a decrease IPOPT's line search can no longer see
#: through that noise, so a tighter ``tol`` only stalls it (1e-6 did: tens of
#: backtracking steps per iteration, 50 iterations, 30-50 s). The bracket is already
#: narrow and the start inside it, so the barrier starts small (mu = 1e-4, monotone: the
#: adaptive rule ignores mu_init and left the complementarity above tol).
TRADE_IPOPT_OPTIONS = {
    "ipopt.hessian_approximation": "limited-memory", "ipopt.tol": 1e-3,
    "ipopt.acceptable_tol": 1e-2, "ipopt.acceptable_iter": 4, "ipopt.max_iter": 30,
    "ipopt.mu_strategy": "monotone", "ipopt.mu_init": 1e-4,
    "ipopt.print_level": 0, "ipopt.sb": "yes", "print_time": False,
}


def trade_bracket(roll_rates, rss, analytic_roll_rate: float):
    """The bracket of the trade NLP and its start, from a sweep of the simulated RSS.

    Parameters
    ----------
    roll_rates : array_like
        Increasing roll rates of the sweep [rad/s].
    rss : array_like
        Simulated RSS dispersion at each [m/s].
    analytic_roll_rate : float
        sqrt(b/a) [rad/s].

    Returns
    -------
    bracket : (float, float)
        The sweep's neighbours of its least RSS [rad/s]: the sweep is the
        global search, and the NLP refines inside this bracket, which holds
        the minimum when the RSS is unimodal between sweep points.
    start : float
        The analytic optimum if it lies in the bracket, else the sweep's best
        roll rate [rad/s].
    """
    rates = np.asarray(roll_rates, dtype=float)
    best = int(np.argmin(np.asarray(rss, dtype=float)))
    bracket = (float(rates[max(best - 1, 0)]), float(rates[min(best + 1, rates.size - 1)]))
    inside = bracket[0] < analytic_roll_rate < bracket[1]
    return bracket, float(analytic_roll_rate if inside else rates[best])


def _trade_bounds(case, bounds, theta0: float, trim_angle: float) -> tuple[float, float]:
    """The roll-rate bounds of the trade [rad/s], checked with its two sources."""
    p_case = abs(case.entry.roll_rate)
    if bounds is None:
        if p_case == 0:
            raise CaseError("--bounds", "(missing)",
                            "give roll-rate bounds for a non-rolling case")
        bounds = (p_case / 8, 2 * p_case)
    lo, hi = (float(b) for b in bounds)
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
        raise CaseError("--bounds", f"{lo:g}:{hi:g} rad/s", "must satisfy 0 < low < high")
    if theta0 <= 0 or trim_angle <= 0:
        raise CaseError("--theta0" if theta0 <= 0 else "--trim",
                        theta0 if theta0 <= 0 else trim_angle,
                        "the trade needs both sources: give θ_0 > 0 and θ_T > 0")
    return lo, hi


def _warn_outside_theory(case, theta0: float, bounds) -> None:
    """The physics warnings of :func:`rvcomp.simulate` at both roll-rate bounds, once each."""
    from ..display import display_units, format_quantity
    from .sweep import warn_outside_theory

    units = display_units(case, "case")
    points = [(f"roll rate p = {format_quantity(rate, 'angular_rate', units)} (the {end} "
               f"bound), theta0 = {format_quantity(theta0, 'angle', units)}",
               case.with_entry(roll_rate=float(rate), angle_of_attack=float(theta0)))
              for rate, end in zip(bounds, ("lower", "upper"), strict=True)]
    warn_outside_theory(points, "trade", stacklevel=4)


def _rss_of_log_rate(trade_case, window, x0, p, start, a, b, rtol, atol):
    """The objective RSS²/(2ab) and the RSS [m/s] as Functions of y = ln(p / start)."""
    # In y the model RSS² / (2ab) is cosh(2 ln(p/p*)): unit-scaled, near 1 and convex on
    # the whole bracket.
    y = ca.MX.sym("y")
    rate = start * ca.exp(y)
    k = TRIM_PARAMETERS.index("roll_rate")
    X0, _ = _with_roll_rate(trade_case, x0, p, [1.0])
    X0_zero, _ = _with_roll_rate(trade_case, x0, p, [0.0])
    x0_of_rate = ca.DM(X0_zero) + (ca.DM(X0) - ca.DM(X0_zero)) * rate
    p_of_rate = ca.vertcat(ca.DM(p[:k]), ca.repmat(rate, 1, _SOURCE_COUNT), ca.DM(p[k + 1:]))
    out = _window_function(trade_case, window, rtol, atol).map(_SOURCE_COUNT)(
        x0=x0_of_rate, p=p_of_rate)
    mis = out["mean_velocity"][_MISALIGNMENT]
    trim = out["nonaveraging_velocity"][_TRIM]
    # nlpsol's ad_weight does not reach the gradient it builds, which then runs CVODES
    # backward (adjoint, with checkpoints over the 1501 outputs): 0.37 s a call. Wrapped in
    # a Function with ad_weight 0 the gradient is one forward sensitivity, 0.10 s.
    objective = ca.Function("trade_objective", [y], [(mis**2 + trim**2) / (2 * a * b)],
                            {"ad_weight": 0, "ad_weight_sp": 0})
    return objective, ca.Function("rss", [y], [ca.sqrt(mis**2 + trim**2)])


def _solve_trade_nlp(objective: ca.Function, bracket, start: float) -> tuple[float, dict]:
    """IPOPT on y = ln(p / start) within the bracket; the optimal y and the solver's report."""
    decision = ca.MX.sym("y")
    solver = ca.nlpsol("roll_rate_trade", "ipopt", {"x": decision, "f": objective(decision)},
                       TRADE_IPOPT_OPTIONS)
    started = time.perf_counter()
    try:
        sol = solver(x0=0.0, lbx=math.log(bracket[0] / start), ubx=math.log(bracket[1] / start))
    except RuntimeError as exc:
        raise SolverError("ipopt", "roll_rate_trade", str(exc).strip().splitlines()[-1]) from None
    wall = time.perf_counter() - started
    stats = solver.stats()
    status = stats.get("return_status", "unknown")
    if not stats.get("success", False):
        raise SolverError("ipopt", "roll_rate_trade", status,
                          "widen or narrow the roll-rate bounds, or check θ_0 and θ_T")
    return float(sol["x"]), {"status": status, "iterations": int(stats.get("iter_count", 0)),
                             "wall_s": wall, "bracket_rad_s": list(bracket), "start_rad_s": start}


def roll_rate_trade(case, theta0: float, trim_angle: float, *, bounds=None,
                    trim_orientation: float = 0.0, window: TradeWindow = TradeWindow(),
                    sweep_points: int = 9, rtol: float = 1e-10,
                    atol: float = 1e-10) -> TradeResult:
    """The roll rate minimising the RSS of the misalignment and trim dispersion velocities.

    The design NLP (``casadi.nlpsol`` with IPOPT)

        minimise  D_mis(p)² + D_trim(p)²   over  p_min ≤ p ≤ p_max

    has the simulated dispersion velocities of :func:`dispersion_velocity_function`
    (the misalignment θ_0 without trim, and the trim θ_T with θ_0 = 0, both
    integrated by CVODES at the roll rate p) in its objective, with exact
    first derivatives through the integrator (forward sensitivities) and a
    limited-memory Hessian. It is compared with the analytic optimum of the
    model D_mis = a p (Eq. 26), D_trim = b/p (lift nonaveraging): the RSS
    sqrt((a p)² + (b/p)²) and the sum a p + b/p are both least at
    p* = sqrt(b/a) (with minima sqrt(2ab) and 2 sqrt(ab)).

    The sweep over the bounds is the global search: the NLP refines inside
    the bracket of its least RSS (:func:`trade_bracket`), from the analytic
    p* when it lies there (else from the sweep's best), in the variable
    y = ln(p/p_0), in which the model objective RSS²/(2ab) is cosh(2 ln(p/p*))
    (unit-scaled, convex), to IPOPT's ``tol`` = 1e-3 on ∂f/∂y: p within
    about 0.03 % of the simulated optimum, the tolerance the objective's
    integration noise allows (see :data:`TRADE_IPOPT_OPTIONS`). Near roll
    resonance the trim dispersion exceeds b/p and the simulated optimum lies
    below the analytic one (for θ_T = 0.2 deg, θ_0 = 5 deg on the paper's
    vehicle: 10.4 against 27.5 rad/s).

    Parameters
    ----------
    case : Case
        Vehicle, entry and atmosphere.
    theta0, trim_angle : float
        θ_0 and θ_T [rad].
    bounds : (float, float), optional
        (p_min, p_max) [rad/s]; default (p/8, 2p) of the case's roll rate.
    trim_orientation : float
        [rad].
    window : TradeWindow
        The altitude band of the two velocities.
    sweep_points : int
        Roll rates (log-spaced over the bounds) of the sweep reported beside
        the optimum and of the fitted a, b.
    rtol, atol : float
        CVODES tolerances.

    Returns
    -------
    TradeResult

    Raises
    ------
    CaseError
        For bad input.
    SolverError
        If IPOPT does not succeed.

    Warns
    -----
    PhysicsWarning
        Once per assumption of the paper's theory that the case at either
        roll-rate bound leaves (not hypersonic, K far outside the paper's
        range, roll resonance, ...), naming the roll rate.
    """
    theta0 = as_si(theta0, "angle", "theta0", 0, 90, unit="deg", inclusive=(True, False))
    trim_angle = as_si(trim_angle, "angle", "trim_angle")
    trim_orientation = as_si(trim_orientation, "angle", "trim_orientation")
    lo, hi = _trade_bounds(case, bounds, theta0, trim_angle)
    _warn_outside_theory(case, theta0, (lo, hi))
    rates = np.geomspace(lo, hi, sweep_points)
    sweep_table = dispersion_sweep(case, theta0, trim_angle, rates,
                                   trim_orientation=trim_orientation, window=window,
                                   rtol=rtol, atol=atol)
    a = abs(_eq26(case, theta0, 1.0))
    b = float(np.mean(sweep_table["trim_closed_form_m_s"].to_numpy() * rates))
    analytic = math.sqrt(b / a)
    fitted_a, fitted_b = fit_inverse_and_linear(rates, sweep_table["misalignment_m_s"],
                                                sweep_table["trim_m_s"])
    bracket, start = trade_bracket(rates, sweep_table["rss_m_s"].to_numpy(), analytic)
    trade_case = _trade_case(case, window)
    x0, p = _sources(trade_case, theta0, trim_angle, trim_orientation)
    objective, rss_function = _rss_of_log_rate(trade_case, window, x0, p, start, a, b,
                                               rtol, atol)
    best_y, solver = _solve_trade_nlp(objective, bracket, start)
    return TradeResult(
        theta0=float(theta0), trim_angle=float(trim_angle), bounds=(lo, hi),
        roll_rate=start * math.exp(best_y), rss=float(rss_function(best_y)), a=a, b=b,
        analytic_roll_rate=analytic, analytic_rss=math.sqrt(2 * a * b), fitted_a=fitted_a,
        fitted_b=fitted_b, fitted_roll_rate=math.sqrt(fitted_b / fitted_a),
        rss_at_analytic=float(rss_function(math.log(analytic / start))) if lo <= analytic <= hi
        else math.nan,
        solver=solver, sweep=sweep_table, window=window, case=case)
