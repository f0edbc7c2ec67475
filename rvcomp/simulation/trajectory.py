"""One case flown in 3-D from entry to impact: where it lands, its miss, the whole path.

The functions here evaluate the cached CasADi Functions of
:mod:`rvcomp.models.trajectory` for a :class:`~rvcomp.case.Case` and return
named results in SI: :func:`impact_point`, :func:`miss` (the misaligned
impact minus the θ_0 = 0 one), :func:`miss_sensitivities` (its Jacobian by
forward sensitivities through CVODES) and :func:`simulate_trajectory` (the
states on an altitude grid). Frames and signs: ``docs/frames.md``.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import SolverError
from ..models import parameters
from ..models.earth import Earth
from ..models.integration import (DEFAULT_INTEGRATOR, IMPACT_INTEGRATOR, IntegratorSettings,
                                  call_cvodes)
from ..models.trajectory import (DESCENT_HINT, PARAMETER_UNITS, SENSITIVITY_PARAMETERS,
                                 STATE_SCALE, TRAJECTORY_PARAMETERS, check_descent,
                                 impact_function, mapped_impact_function, miss_function,
                                 miss_jacobian_function, parameter_index, refuse_ascent,
                                 trajectory_integrator, trajectory_model,
                                 trajectory_parameters)

__all__ = ["ImpactPoint", "impact_point", "impact_points", "Miss", "miss", "MissSensitivities",
           "miss_sensitivities", "Trajectory", "simulate_trajectory"]


@dataclass(frozen=True)
class ImpactPoint:
    """Where one entry lands (SI).

    Attributes
    ----------
    downrange, crossrange : float
        Ground coordinates [m] (see the module docstring).
    time_of_flight : float
        From entry to impact [s].
    impact_speed : float
        [m/s].
    impact_flight_path_angle : float
        Below the local horizontal [rad].
    """

    downrange: float
    crossrange: float
    time_of_flight: float
    impact_speed: float
    impact_flight_path_angle: float

    @property
    def vector(self) -> np.ndarray:
        """(downrange, crossrange) [m]."""
        return np.array([self.downrange, self.crossrange])


def impact_point(case, earth: Earth = Earth(), settings: IntegratorSettings = IMPACT_INTEGRATOR,
                 *, heading: float = 0.0, impact_altitude: float = 0.0) -> ImpactPoint:
    """Integrate a case from entry to impact and return where it lands.

    Parameters
    ----------
    case : Case
        The vehicle, entry and atmosphere.
    earth : Earth
        Earth model.
    settings : IntegratorSettings
        Integrator; the default (compiled DOP853, rtol = atol = 1e-7) lands
        within 1 mm of a tight solution (:data:`IMPACT_INTEGRATOR`).
    heading : float
        Entry heading χ [rad] to the right of the downrange axis.
    impact_altitude : float
        Altitude of the ground at impact [m], below the entry altitude.

    Returns
    -------
    ImpactPoint
        Ground coordinates [m], time of flight [s], impact speed [m/s] and
        flight-path angle [rad].

    Raises
    ------
    SolverError
        If CVODES fails or the path does not descend to impact.
    """
    p = trajectory_parameters(case, earth, heading=heading, impact_altitude=impact_altitude)
    function = impact_function(earth.model, parameters.atmosphere_kind(case.atmosphere), settings)
    out = call_cvodes(function, (p,), f"impact_point({case.name})",
                      hint=DESCENT_HINT)
    check_descent(out, f"impact_point({case.name})")
    ground, tof, speed, hdot = (np.asarray(v, dtype=float).ravel() for v in out[:4])
    return ImpactPoint(float(ground[0]), float(ground[1]), float(tof[0]), float(speed[0]),
                       float(math.asin(min(1.0, -hdot[0] / speed[0]))))


def impact_points(parameters, earth: str = "flat", atmosphere: str = "us76",
                  settings: IntegratorSettings = IMPACT_INTEGRATOR, workers: int = 2) -> dict:
    """Impact points of many parameter vectors at once (threads), for Monte Carlo studies.

    Parameters
    ----------
    parameters : array_like, shape (N, len(TRAJECTORY_PARAMETERS))
        One parameter vector per row (see :func:`trajectory_parameters`).
    earth, atmosphere : str
        Model structure.
    settings : IntegratorSettings
    workers : int
        Threads of ``Function.map(N, "thread", workers)``.

    Returns
    -------
    dict of ndarray
        ``impact`` (N, 2) [m], ``time_of_flight`` (N,) [s], ``impact_speed`` (N,) [m/s].
    """
    P = np.atleast_2d(np.asarray(parameters, dtype=float))
    if P.shape[1] != len(TRAJECTORY_PARAMETERS):
        raise ValueError(f"parameters must have {len(TRAJECTORY_PARAMETERS)} columns")
    mapped = mapped_impact_function(earth, atmosphere, settings, P.shape[0], workers)
    out = call_cvodes(mapped, (P.T,), f"impact_points({P.shape[0]} entries)")
    check_descent(out, f"impact_points({P.shape[0]} entries)")
    ground, tof, speed = (np.asarray(v, dtype=float) for v in out[:3])
    return {"impact": ground.T.copy(), "time_of_flight": tof.ravel(),
            "impact_speed": speed.ravel()}


@dataclass(frozen=True)
class Miss:
    """The miss of a misaligned entry (SI).

    Attributes
    ----------
    downrange, crossrange : float
        Impact of the misaligned vehicle minus that of the same entry with
        θ_0 = 0 [m].
    impact, nominal_impact : ndarray
        The two impact points (downrange, crossrange) [m].
    """

    downrange: float
    crossrange: float
    impact: np.ndarray
    nominal_impact: np.ndarray

    @property
    def vector(self) -> np.ndarray:
        """(downrange, crossrange) miss [m]."""
        return np.array([self.downrange, self.crossrange])

    @property
    def magnitude(self) -> float:
        """Distance between the two impact points [m]."""
        return float(math.hypot(self.downrange, self.crossrange))


def miss(case, earth: Earth = Earth(), settings: IntegratorSettings = DEFAULT_INTEGRATOR,
         *, heading: float = 0.0, impact_altitude: float = 0.0) -> Miss:
    """The ground miss of a case's misalignment: its impact minus that with θ_0 = 0.

    Parameters
    ----------
    case : Case
        The vehicle, entry and atmosphere.
    earth : Earth
        Earth model.
    settings : IntegratorSettings
        CVODES settings of both impacts.
    heading : float
        Entry heading χ [rad] to the right of the downrange axis.
    impact_altitude : float
        Altitude of the ground at impact [m], below the entry altitude.

    Returns
    -------
    Miss
        The miss and both impact points [m].

    Raises
    ------
    SolverError
        If CVODES fails or a path does not descend to impact.
    """
    p = trajectory_parameters(case, earth, heading=heading, impact_altitude=impact_altitude)
    function = miss_function(earth.model, parameters.atmosphere_kind(case.atmosphere), settings)
    m, actual, nominal, ascent = (np.asarray(v, dtype=float).ravel()
                                  for v in call_cvodes(function, (p,), f"miss({case.name})"))
    refuse_ascent(ascent, f"miss({case.name})")
    return Miss(float(m[0]), float(m[1]), actual, nominal)


@dataclass(frozen=True)
class MissSensitivities:
    """The linear correction coefficients of the miss (SI).

    Attributes
    ----------
    miss : ndarray
        (downrange, crossrange) [m] at the case.
    parameters : tuple of str
        The parameters differentiated with respect to.
    jacobian : ndarray, shape (2, len(parameters))
        ∂(downrange, crossrange)/∂parameter [m per SI unit of the parameter].
    units : tuple of str
        SI unit of each parameter.
    """

    miss: np.ndarray
    parameters: tuple
    jacobian: np.ndarray
    units: tuple

    def to_dict(self) -> dict:
        """``{parameter: {"downrange": ∂/∂, "crossrange": ∂/∂, "unit": "m/<SI unit>"}}``."""
        return {name: {"downrange": float(self.jacobian[0, j]),
                       "crossrange": float(self.jacobian[1, j]), "unit": f"m/({unit})"}
                for j, (name, unit) in enumerate(zip(self.parameters, self.units))}


def miss_sensitivities(case, earth: Earth = Earth(),
                       settings: IntegratorSettings = DEFAULT_INTEGRATOR,
                       wrt: tuple = SENSITIVITY_PARAMETERS, *, heading: float = 0.0,
                       impact_altitude: float = 0.0) -> MissSensitivities:
    """The Jacobian of the miss by algorithmic differentiation through CVODES.

    Parameters
    ----------
    case : Case
    earth : Earth
    settings : IntegratorSettings
        Also the accuracy of the sensitivities (CVODES controls their error).
    wrt : tuple of str
        Names from :data:`TRAJECTORY_PARAMETERS`; by default θ_0, its orientation,
        the roll rate, the static margin, the entry speed and flight-path angle.

    Returns
    -------
    MissSensitivities
    """
    wrt = tuple(wrt)
    for name in wrt:
        parameter_index(name)
    p = trajectory_parameters(case, earth, heading=heading, impact_altitude=impact_altitude)
    function = miss_jacobian_function(earth.model, parameters.atmosphere_kind(case.atmosphere),
                                      settings, wrt)
    m, jac = call_cvodes(function, (p, np.zeros(len(wrt))), f"miss_sensitivities({case.name})")
    return MissSensitivities(np.asarray(m, dtype=float).ravel(), wrt,
                             np.asarray(jac, dtype=float), tuple(PARAMETER_UNITS[n] for n in wrt))


# --- the whole trajectory ----------------------------------------------------------------


@dataclass(frozen=True)
class Trajectory:
    """A trajectory from entry to impact on a uniform altitude grid (SI).

    Attributes
    ----------
    case : Case
    earth : Earth
    altitude, time : ndarray
        h [m] (from h_0 down to the impact altitude), t [s].
    position : ndarray, shape (N, 3)
        Displacement from the entry point in the ground frame G [m].
    velocity : ndarray, shape (N, 3)
        Inertial velocity in G [m/s].
    axis, axis_rate : ndarray, shape (N, 3)
        n [-] and ṅ [1/s] in G.
    downrange, crossrange : ndarray
        Ground track [m].
    speed, flight_path_angle : ndarray
        u [m/s], γ below the local horizontal [rad].
    angle_of_attack : ndarray
        θ = angle between n and the velocity [rad].
    descent_rate : ndarray
        ḣ [m/s].
    wall_time : float
        Integration time [s].
    """

    case: object
    earth: Earth
    altitude: np.ndarray
    time: np.ndarray
    position: np.ndarray
    velocity: np.ndarray
    axis: np.ndarray
    axis_rate: np.ndarray
    downrange: np.ndarray
    crossrange: np.ndarray
    speed: np.ndarray
    flight_path_angle: np.ndarray
    angle_of_attack: np.ndarray
    descent_rate: np.ndarray
    wall_time: float = field(default=0.0, compare=False)


def simulate_trajectory(case, earth: Earth = Earth(),
                        settings: IntegratorSettings = DEFAULT_INTEGRATOR,
                        output_points: int = 2001, *, heading: float = 0.0,
                        impact_altitude: float = 0.0) -> Trajectory:
    """Integrate a case from entry to impact and return the states on an altitude grid.

    Parameters
    ----------
    case : Case
        The vehicle, entry and atmosphere.
    earth : Earth
        Earth model.
    settings : IntegratorSettings
        CVODES settings.
    output_points : int
        Number of altitudes, uniformly spaced from h_0 to the impact altitude.
    heading : float
        Entry heading χ [rad] to the right of the downrange axis.
    impact_altitude : float
        Altitude of the ground at impact [m], below the entry altitude.

    Returns
    -------
    Trajectory
        The states on the grid, SI.

    Raises
    ------
    SolverError
        If CVODES fails or the altitude stops decreasing somewhere on the grid.
    """
    kind = parameters.atmosphere_kind(case.atmosphere)
    model = trajectory_model(earth.model, kind)
    integrator = trajectory_integrator(earth.model, kind, settings, output_points)
    p = trajectory_parameters(case, earth, heading=heading, impact_altitude=impact_altitude)
    x0 = np.asarray(model.entry_state(p), dtype=float).ravel()
    what = f"simulate_trajectory({case.name})"
    started = time.perf_counter()
    out = call_cvodes(integrator, {"x0": x0 / STATE_SCALE, "p": p}, what)
    wall = time.perf_counter() - started
    X = np.column_stack([x0, np.asarray(out["xf"], dtype=float) * STATE_SCALE[:, None]])
    if not np.all(np.isfinite(X)):
        raise SolverError("cvodes", what, "non-finite state in the solution")
    ground = np.asarray(model.ground_point(X, np.repeat(p[:, None], X.shape[1], axis=1)))
    hdot = np.asarray(model.descent_rate(X, np.repeat(p[:, None], X.shape[1], axis=1))).ravel()
    check_descent((ground[:, -1], X[0, -1], 0.0, hdot[-1], X[13, -1]), what)
    velocity = X[4:7].T
    speed = np.linalg.norm(velocity, axis=1)
    axis = X[7:10].T
    cos_theta = np.einsum("ij,ij->i", axis, velocity) / (np.linalg.norm(axis, axis=1) * speed)
    sigma = np.linspace(0.0, 1.0, output_points)
    altitude = case.entry.altitude - sigma * (case.entry.altitude - impact_altitude)
    return Trajectory(
        case=case, earth=earth, altitude=altitude, time=X[0], position=X[1:4].T,
        velocity=velocity, axis=axis, axis_rate=X[10:13].T, downrange=ground[0],
        crossrange=ground[1], speed=speed,
        flight_path_angle=np.arcsin(np.clip(-hdot / speed, -1.0, 1.0)),
        angle_of_attack=np.arccos(np.clip(cos_theta, -1.0, 1.0)), descent_rate=hdot,
        wall_time=wall)
