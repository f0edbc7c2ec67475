"""Simulating one case with a body-fixed trim: the initial state, the run and its result.

The equations are those of :mod:`rvcomp.models.trim`; this module applies them
to a case as :func:`rvcomp.simulation.simulate` applies the core model: it
builds the initial state from the case's entry (:func:`trim_initial_state`,
on :func:`rvcomp.simulation.initial_state`), refuses intractable cases, runs
CVODES on the case's output grid and returns the states by name
(:class:`TrimResult`). It lives here rather than in :mod:`rvcomp.models.trim`
so that the models, which :mod:`rvcomp.simulation` builds on, never import it.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ..errors import SolverError
from ..models import parameters, straight_path
from ..models.integration import cvodes_error
from ..models.trim import (
    BODY_DIRECTION_STATES,
    TRIM_STATE_NAMES,
    TRIM_STATE_SCALE,
    check_trim,
    trim_integrator,
    trim_parameters,
    trim_state_index,
)
from ..results import ResultMixin
from . import check_tractable, initial_state

__all__ = ["trim_initial_state", "TrimResult", "simulate_trim"]


def trim_initial_state(case, trim_orientation: float = 0.0) -> np.ndarray:
    """The physical initial state: the core model's, with e at roll angle ``trim_orientation``.

    e(0) is the unit vector normal to n(0) nearest to cos φ_T ê_2 + sin φ_T ê_3,
    the cross-plane direction at the angle φ_T from the real axis of ζ (the
    reference direction of ψ).

    Parameters
    ----------
    case : Case
        The entry and vehicle (:func:`rvcomp.simulation.initial_state`).
    trim_orientation : float
        φ_T [rad].

    Returns
    -------
    ndarray
        The physical state of :data:`rvcomp.models.trim.TRIM_STATES`, SI.
    """
    core_names = (name for name, _ in straight_path.STATES["complex"])
    state = dict(zip(core_names, initial_state(case, "complex"), strict=True))
    axis = np.array([math.cos(case.entry.angle_of_attack), state["zeta_re"], state["zeta_im"]])
    reference = np.array([0.0, math.cos(trim_orientation), math.sin(trim_orientation)])
    body = reference - axis * (axis @ reference)
    body /= np.linalg.norm(body)
    state.update(zip(BODY_DIRECTION_STATES, body, strict=True))
    return np.array([state[name] for name in TRIM_STATE_NAMES])


@dataclass(frozen=True, repr=False)
class TrimResult(ResultMixin):
    """A solution of the trim model on its output grid (SI).

    ``summary(units)`` gives its trim angle and final V; ``to_dataframe()``
    the solution, one row per output altitude; ``to_dict()`` the summary (SI).

    Attributes
    ----------
    case : Case
    trim_angle, trim_orientation : float
        θ_T [rad] and the initial roll angle of its plane [rad].
    altitude, time, speed : ndarray
        h [m], t [s], u [m/s].
    zeta : ndarray
        ζ = sin θ e^{iψ}, the geometric axis in the cross plane (complex).
    body_direction : ndarray, shape (3, n)
        e in the velocity frame (û, real and imaginary axes of ζ).
    v, w : ndarray
        V = v + i w [m/s] (Eq. 1).
    wall_time : float
        [s].
    """

    case: object
    trim_angle: float
    trim_orientation: float
    altitude: np.ndarray
    time: np.ndarray
    speed: np.ndarray
    zeta: np.ndarray
    body_direction: np.ndarray
    v: np.ndarray
    w: np.ndarray
    wall_time: float = 0.0

    _repr_fields = ("trim_angle", "trim_orientation", "time", "wall_time")

    def __repr__(self) -> str:
        return f"{ResultMixin.__repr__(self)[:-1]}, case={self.case.name!r})"

    def _report(self, units) -> str:
        from ..display import format_quantity

        def velocity(value):
            return format_quantity(value, "velocity", units, signed=True)

        return (f"trim solution of {self.case.name}: theta_T = "
                f"{format_quantity(self.trim_angle, 'angle', units)} in the plane "
                f"{format_quantity(self.trim_orientation, 'angle', units)}, from "
                f"{format_quantity(self.altitude[0], 'altitude', units)} to "
                f"{format_quantity(self.altitude[-1], 'altitude', units)}; final "
                f"v = {velocity(self.v[-1])}, w = {velocity(self.w[-1])}")

    def to_dict(self) -> dict:
        """The summary in SI, keys the attribute names with their unit suffix."""
        return {"case": self.case.name, "trim_angle_rad": self.trim_angle,
                "trim_orientation_rad": self.trim_orientation,
                "altitude_m": [float(self.altitude[0]), float(self.altitude[-1])],
                "final_transverse_velocity_m_s": [float(self.v[-1]), float(self.w[-1])],
                "wall_s": self.wall_time}

    def to_dataframe(self):
        """The solution as a pandas DataFrame, one row per output altitude (SI)."""
        import pandas as pd

        return pd.DataFrame({
            "time_s": self.time, "altitude_m": self.altitude, "speed_m_s": self.speed,
            "theta_rad": self.theta, "psi_rad": np.angle(self.zeta), "v_m_s": self.v,
            "w_m_s": self.w})

    @property
    def transverse_velocity(self) -> np.ndarray:
        """V = v + i w [m/s] (Eq. 1)."""
        return self.v + 1j * self.w

    @property
    def theta(self) -> np.ndarray:
        """The total angle of attack θ [rad] of the geometric axis."""
        return np.arcsin(np.clip(np.abs(self.zeta), 0.0, 1.0))

    def roll_angle(self) -> np.ndarray:
        """φ [rad] (continuous): the angle of e from the plane of n and û (Eq. 4).

        Measured from e_θ = ∂n/∂θ toward e_ψ = n × e_θ; undefined (NaN) where θ = 0.
        """
        theta, psi = self.theta, np.angle(self.zeta)
        e_theta = np.vstack([-np.sin(theta), np.cos(theta) * np.cos(psi),
                             np.cos(theta) * np.sin(psi)])
        e_psi = np.vstack([np.zeros_like(psi), -np.sin(psi), np.cos(psi)])
        phi = np.arctan2(np.sum(self.body_direction * e_psi, axis=0),
                         np.sum(self.body_direction * e_theta, axis=0))
        return np.where(np.abs(self.zeta) > 0, np.unwrap(phi), np.nan)


def _with_options(case, **changes):
    """The case with the simulation options given (those not None) changed."""
    given = {name: value for name, value in changes.items() if value is not None}
    return case.with_simulation(**given) if given else case


def _trim_result(case, trim_angle, trim_orientation, sigma, states, wall) -> TrimResult:
    """The named states of an integration on the grid ``sigma`` as a :class:`TrimResult`."""
    X = {name: states[trim_state_index(name)] for name in TRIM_STATE_NAMES}
    altitude = case.entry.altitude - sigma * (case.entry.altitude - case.simulation.stop_altitude)
    return TrimResult(case, float(trim_angle), float(trim_orientation), altitude, X["time"],
                      X["speed"], X["zeta_re"] + 1j * X["zeta_im"],
                      np.vstack([X[name] for name in BODY_DIRECTION_STATES]), X["v"], X["w"],
                      wall)


def simulate_trim(case, trim_angle: float, trim_orientation: float = 0.0, *,
                  stop_altitude: float | None = None, output_points: int | None = None,
                  rtol: float | None = None, atol: float | None = None) -> TrimResult:
    """Integrate the straight-path model with a body-fixed trim θ_T (:mod:`rvcomp.models.trim`).

    Parameters
    ----------
    case : Case
        Vehicle, entry (θ_0 and its plane as usual; θ_0 = 0 isolates the trim)
        and atmosphere; ``case.simulation`` sets the stop altitude, output
        grid and tolerances unless given here.
    trim_angle : float
        θ_T [rad].
    trim_orientation : float
        Roll angle of the trim plane at entry [rad] (see :func:`trim_initial_state`).
    stop_altitude : float, optional
        Final altitude [m].
    output_points : int, optional
        Number of outputs, uniform in altitude.
    rtol, atol : float, optional
        CVODES tolerances on the scaled states.

    Returns
    -------
    TrimResult

    Raises
    ------
    CaseError
        For a bad trim angle or options.
    SolverError
        If CVODES fails.
    """
    check_trim(trim_angle, trim_orientation)
    case = _with_options(case, stop_altitude=stop_altitude, output_points=output_points,
                         rtol=rtol, atol=atol)
    opts = case.simulation
    check_tractable(case)
    kind = parameters.atmosphere_kind(case.atmosphere)
    grid = tuple(np.linspace(0.0, 1.0, opts.output_points).tolist())
    integrator = trim_integrator(kind, grid, opts.rtol, opts.atol, opts.max_steps)
    x0 = trim_initial_state(case, trim_orientation)
    where = f"simulate_trim({case.name})"
    started = time.perf_counter()
    try:
        out = integrator(x0=x0 / TRIM_STATE_SCALE, p=trim_parameters(case, trim_angle))
    except RuntimeError as exc:
        raise cvodes_error(integrator, exc, where) from None
    wall = time.perf_counter() - started
    states = np.asarray(out["xf"]) * TRIM_STATE_SCALE[:, None]
    if not np.all(np.isfinite(states)):
        raise SolverError("cvodes", where, "non-finite state")
    return _trim_result(case, trim_angle, trim_orientation, np.asarray(grid), states, wall)
