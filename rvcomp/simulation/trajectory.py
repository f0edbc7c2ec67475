"""One case flown in 3-D from entry to impact: where it lands, its miss, the whole path.

The functions here evaluate the cached CasADi Functions of
:mod:`rvcomp.models.trajectory` for a :class:`~rvcomp.case.Case` and return
named results in SI: :func:`impact_point`, :func:`miss` (the misaligned
impact minus the θ_0 = 0 one), :func:`miss_sensitivities` (its Jacobian by
forward sensitivities through CVODES) and :func:`simulate_trajectory` (the
states on an altitude grid, :meth:`Trajectory.to_dataframe` for a time
history). The case's ``[aerodynamics]`` tables and ``[wind]`` are part of
its model. On the WGS-84 Earth, ground points are measured in a
:class:`~rvcomp.models.earth.GroundFrame` at the target (by default the
nominal impact), downrange along the nominal ground track at impact
(:func:`resolve_ground_frame`). Frames and signs: ``docs/frames.md``.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import SolverError
from ..models.earth import Earth, GroundFrame
from ..models.integration import (
    DEFAULT_INTEGRATOR,
    IMPACT_INTEGRATOR,
    IntegratorSettings,
    call_cvodes,
)
from ..models.structure import (
    PARAMETER_UNITS,
    TrajectoryStructure,
    model_structure,
    parameter_index,
    trajectory_parameters,
)
from ..models.trajectory import (
    DESCENT_HINT,
    SENSITIVITY_PARAMETERS,
    check_descent,
    impact_function,
    mapped_impact_function,
    miss_function,
    miss_jacobian_function,
    nominal_parameters,
    refuse_ascent,
)
from ..results import ResultMixin
from ..units import as_si
from .geodetic import ecef_positions, geodetic_positions, ground_track_azimuth

__all__ = ["ImpactPoint", "impact_point", "impact_points", "Miss", "miss", "MissSensitivities",
           "miss_sensitivities", "resolve_ground_frame", "case_model", "Trajectory",
           "simulate_trajectory"]

_FLAT = Earth()


def resolve_ground_frame(case, earth: Earth = _FLAT,
                         settings: IntegratorSettings = DEFAULT_INTEGRATOR, *,
                         heading: float = 0.0, impact_altitude: float = 0.0,
                         target: tuple | None = None) -> Earth:
    """The Earth with its ground frame at the target (wgs84; other Earths are returned as given).

    The frame's origin is ``target`` (geodetic latitude and longitude, at the
    impact altitude), or without one the impact of the case's entry with
    θ_0 = 0; its downrange axis points along that nominal trajectory's
    Earth-relative ground track at impact. Finding it takes one integration
    of the nominal trajectory.

    Parameters
    ----------
    case : Case
        The entry (its θ_0 is set to zero).
    earth : Earth
        A wgs84 Earth; with a frame already and no ``target`` it is returned as is.
    settings : IntegratorSettings
        CVODES settings of the nominal trajectory.
    heading : float
        A turn of the entry azimuth [rad].
    impact_altitude : float
        Geodetic height of the ground at impact [m].
    target : tuple of float, optional
        (latitude, longitude) [rad] of the frame's origin.

    Returns
    -------
    Earth
        With its :class:`~rvcomp.models.earth.GroundFrame`.

    Raises
    ------
    SolverError
        If the nominal trajectory cannot be integrated to impact.
    """
    heading = as_si(heading, "angle", "heading")
    impact_altitude = as_si(impact_altitude, "length", "impact_altitude")
    if earth.model != "wgs84" or (earth.frame is not None and target is None):
        return earth
    e = case.entry
    provisional = earth.with_frame(earth.frame or GroundFrame(e.latitude, e.longitude, 0.0))
    structure = model_structure(case, provisional)
    p = nominal_parameters(trajectory_parameters(case, provisional, heading=heading,
                                                 impact_altitude=impact_altitude))
    what = f"ground frame of {case.name}: the nominal (theta0 = 0) trajectory"
    out = call_cvodes(impact_function(structure, settings=settings), (p,), what,
                      hint=DESCENT_HINT)
    check_descent(out, what)
    final = np.asarray(out[5], dtype=float).reshape(1, -1)
    azimuth = float(ground_track_azimuth(structure, final, p)[0])
    if target is None:
        latitude, longitude, _ = geodetic_positions(ecef_positions(structure, final, p))
        target = (float(latitude[0]), float(longitude[0]))
    return earth.with_frame(GroundFrame(float(target[0]), float(target[1]), azimuth))


def case_model(case, earth: Earth = _FLAT, settings: IntegratorSettings = DEFAULT_INTEGRATOR,
               *, heading: float = 0.0, impact_altitude: float = 0.0):
    """The model structure, parameter vector and (frame-resolved) Earth of a case.

    Parameters
    ----------
    case : Case
        Vehicle, entry, atmosphere, and its tables and wind.
    earth : Earth
        The Earth model (on wgs84 the frame is resolved if unset,
        :func:`resolve_ground_frame`).
    settings : IntegratorSettings
        CVODES settings of a frame resolution.
    heading : float
        Entry heading χ [rad] (on wgs84 a turn of the entry azimuth).
    impact_altitude : float
        Altitude of the ground at impact [m].

    Returns
    -------
    structure : TrajectoryStructure
    p : ndarray
        The parameter vector (SI).
    earth : Earth
    """
    heading = as_si(heading, "angle", "heading")
    impact_altitude = as_si(impact_altitude, "length", "impact_altitude")
    earth = resolve_ground_frame(case, earth, settings, heading=heading,
                                 impact_altitude=impact_altitude)
    p = trajectory_parameters(case, earth, heading=heading, impact_altitude=impact_altitude)
    return model_structure(case, earth), p, earth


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
        [m/s] (Earth-relative).
    impact_flight_path_angle : float
        Below the local horizontal [rad].
    latitude, longitude : float or None
        Geodetic coordinates of the impact [rad] (wgs84 only).
    """

    downrange: float
    crossrange: float
    time_of_flight: float
    impact_speed: float
    impact_flight_path_angle: float
    latitude: float | None = None
    longitude: float | None = None

    @property
    def vector(self) -> np.ndarray:
        """(downrange, crossrange) [m]."""
        return np.array([self.downrange, self.crossrange])


def impact_point(case, earth: Earth = _FLAT, settings: IntegratorSettings = IMPACT_INTEGRATOR,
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
    heading = as_si(heading, "angle", "heading")
    impact_altitude = as_si(impact_altitude, "length", "impact_altitude")
    structure, p, _ = case_model(case, earth, settings, heading=heading,
                                 impact_altitude=impact_altitude)
    function = impact_function(structure, settings=settings)
    out = call_cvodes(function, (p,), f"impact_point({case.name})", hint=DESCENT_HINT)
    check_descent(out, f"impact_point({case.name})")
    ground, tof, speed, hdot = (np.asarray(v, dtype=float).ravel() for v in out[:4])
    geodetic = (np.asarray(out[6], dtype=float).ravel() if len(out) > 6 else (None, None))
    return ImpactPoint(float(ground[0]), float(ground[1]), float(tof[0]), float(speed[0]),
                       float(math.asin(min(1.0, -hdot[0] / speed[0]))),
                       *(None if g is None else float(g) for g in geodetic))


def impact_points(parameters, earth="flat", atmosphere: str | None = "us76",
                  settings: IntegratorSettings = IMPACT_INTEGRATOR, workers: int = 1) -> dict:
    """Impact points of many parameter vectors at once (threads), for Monte Carlo studies.

    Parameters
    ----------
    parameters : array_like, shape (N, number of parameters)
        One parameter vector per row (see :func:`trajectory_parameters`).
    earth : str or TrajectoryStructure
        ``"flat"`` or ``"spherical"`` (with ``atmosphere``), or a whole structure.
    atmosphere : str, optional
        Atmosphere kind.
    settings : IntegratorSettings
    workers : int
        Threads of ``Function.map(N, "thread", workers)``: 1 (the default) maps
        serially; more threads were measured no faster on two cores (worker
        processes are the parallel path).

    Returns
    -------
    dict of ndarray
        ``impact`` (N, 2) [m], ``time_of_flight`` (N,) [s], ``impact_speed`` (N,) [m/s].
    """
    structure = (earth if isinstance(earth, TrajectoryStructure)
                 else TrajectoryStructure(earth, atmosphere))
    count = len(structure.parameter_names)
    P = np.atleast_2d(np.asarray(parameters, dtype=float))
    if P.shape[1] != count:
        raise ValueError(f"parameters must have {count} columns")
    mapped = mapped_impact_function(structure, None, settings, P.shape[0], workers)
    out = call_cvodes(mapped, (P.T,), f"impact_points({P.shape[0]} entries)")
    check_descent(out, f"impact_points({P.shape[0]} entries)")
    ground, tof, speed = (np.asarray(v, dtype=float) for v in out[:3])
    return {"impact": ground.T.copy(), "time_of_flight": tof.ravel(),
            "impact_speed": speed.ravel()}


@dataclass(frozen=True, repr=False)
class Miss(ResultMixin):
    """The miss of a misaligned entry (SI).

    Attributes
    ----------
    downrange, crossrange : float
        Impact of the misaligned vehicle minus that of the same entry with
        θ_0 = 0 [m].
    impact, nominal_impact : ndarray
        The two impact points (downrange, crossrange) [m].
    impact_geodetic, nominal_impact_geodetic : ndarray or None
        wgs84: the two impacts' geodetic (latitude, longitude) [rad].
    earth : Earth or None
        The Earth the miss was measured on (wgs84: with its ground frame).
    """

    downrange: float
    crossrange: float
    impact: np.ndarray
    nominal_impact: np.ndarray
    impact_geodetic: np.ndarray | None = None
    nominal_impact_geodetic: np.ndarray | None = None
    earth: Earth | None = None

    @property
    def vector(self) -> np.ndarray:
        """(downrange, crossrange) miss [m]."""
        return np.array([self.downrange, self.crossrange])

    @property
    def magnitude(self) -> float:
        """Distance between the two impact points [m]."""
        return float(math.hypot(self.downrange, self.crossrange))

    _repr_fields = ("downrange", "crossrange", "impact", "nominal_impact")

    def _case_for_units(self):
        return None

    def _report(self, units) -> str:
        from ..reports.targeting import miss_report

        return miss_report(self, units)

    def to_dict(self) -> dict:
        """The miss in SI: ``downrange_m``, ``crossrange_m``, ``magnitude_m``, the impacts."""
        data = {"downrange_m": self.downrange, "crossrange_m": self.crossrange,
                "magnitude_m": self.magnitude,
                "impact_m": _ground_dict(self.impact),
                "nominal_impact_m": _ground_dict(self.nominal_impact)}
        if self.impact_geodetic is not None:
            data["impact_geodetic_rad"] = [float(v) for v in self.impact_geodetic]
            data["nominal_impact_geodetic_rad"] = [float(v) for v in self.nominal_impact_geodetic]
        return data


def _ground_dict(vector) -> dict:
    return {"downrange": float(vector[0]), "crossrange": float(vector[1])}


def miss(case, earth: Earth = _FLAT, settings: IntegratorSettings = DEFAULT_INTEGRATOR,
         *, heading: float = 0.0, impact_altitude: float = 0.0) -> Miss:
    """The ground miss of a case's misalignment: its impact minus that with θ_0 = 0.

    Parameters
    ----------
    case : Case
        The vehicle, entry and atmosphere.
    earth : Earth
        Earth model (on wgs84 the miss is measured in its ground frame,
        resolved at the nominal impact if unset).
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
    heading = as_si(heading, "angle", "heading")
    impact_altitude = as_si(impact_altitude, "length", "impact_altitude")
    structure, p, earth = case_model(case, earth, settings, heading=heading,
                                     impact_altitude=impact_altitude)
    function = miss_function(structure, settings=settings)
    out = [np.asarray(v, dtype=float).ravel()
           for v in call_cvodes(function, (p,), f"miss({case.name})")]
    m, actual, nominal, ascent = out[:4]
    refuse_ascent(ascent, f"miss({case.name})")
    geodetic = out[4:6] if len(out) > 4 else (None, None)
    return Miss(float(m[0]), float(m[1]), actual, nominal, *geodetic,
                earth=earth if earth.model == "wgs84" else None)


@dataclass(frozen=True, repr=False)
class MissSensitivities(ResultMixin):
    """The linear correction coefficients of the miss (SI).

    ``summary(units)`` is the table ``rvcomp compensate --sensitivities``
    prints (:func:`rvcomp.reports.targeting.sensitivities_report`).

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

    _repr_fields = ("miss", "parameters", "jacobian")

    def _case_for_units(self):
        return None

    def _report(self, units) -> str:
        from ..reports.targeting import sensitivities_report

        return sensitivities_report(self, units)

    def to_dict(self) -> dict:
        """``{parameter: {"downrange": ∂/∂, "crossrange": ∂/∂, "unit": "m/<SI unit>"}}``.

        Keyed by parameter (the JSON of ``--sensitivities``), each with its unit.
        """
        return {name: {"downrange": float(self.jacobian[0, j]),
                       "crossrange": float(self.jacobian[1, j]), "unit": f"m/({unit})"}
                for j, (name, unit) in enumerate(zip(self.parameters, self.units, strict=True))}


def miss_sensitivities(case, earth: Earth = _FLAT,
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
        Parameter names (:func:`~rvcomp.models.structure.parameter_names`); by
        default θ_0, its orientation, the roll rate, the static margin, the
        entry speed and flight-path angle. A case with Mach tables also has
        ``<column>_scale``, one with a wind ``wind_scale``.

    Returns
    -------
    MissSensitivities
    """
    heading = as_si(heading, "angle", "heading")
    impact_altitude = as_si(impact_altitude, "length", "impact_altitude")
    wrt = tuple(wrt)
    structure, p, _ = case_model(case, earth, settings, heading=heading,
                                 impact_altitude=impact_altitude)
    for name in wrt:
        parameter_index(name, structure)
    function = miss_jacobian_function(structure, None, settings, wrt)
    m, jac = call_cvodes(function, (p, np.zeros(len(wrt))), f"miss_sensitivities({case.name})")
    return MissSensitivities(np.asarray(m, dtype=float).ravel(), wrt,
                             np.asarray(jac, dtype=float), tuple(PARAMETER_UNITS[n] for n in wrt))


# --- the whole trajectory ----------------------------------------------------------------


@dataclass(frozen=True, repr=False)
class Trajectory(ResultMixin):
    """A trajectory from entry to impact on an altitude grid (SI).

    ``summary(units)`` gives where it lands, its time of flight and impact
    speed; ``to_dataframe()`` its time history; ``to_dict()`` the impact (SI).

    Attributes
    ----------
    case : Case
    earth : Earth
        (wgs84: with its ground frame.)
    altitude, time : ndarray
        h [m] (from h_0 down to the impact altitude; geodetic on wgs84), t [s].
    position : ndarray, shape (N, 3)
        Displacement from the entry point in the ground frame G (wgs84: ECI) [m].
    velocity : ndarray, shape (N, 3)
        Inertial velocity in G (wgs84: ECI) [m/s].
    axis, axis_rate : ndarray, shape (N, 3)
        n [-] and ṅ [1/s], inertial, in G (wgs84: ECI).
    downrange, crossrange : ndarray
        Ground track [m] (wgs84: in the ground frame at the target).
    speed, flight_path_angle : ndarray
        Earth-relative speed u [m/s] and γ below the local horizontal [rad].
    angle_of_attack : ndarray
        θ = angle between n and the air-relative velocity [rad].
    descent_rate : ndarray
        ḣ [m/s].
    wall_time : float
        Integration time [s].
    structure : TrajectoryStructure
        The model flown.
    parameters : ndarray
        Its parameter vector (SI).
    air_velocity : ndarray, shape (N, 3)
        v_air = v − ω_E × r − v_wind in G (wgs84: ECI) [m/s].
    misalignment_orientation : ndarray
        ψ, the plane of the axis in the cross plane of the air-relative
        velocity, from up toward right [rad] (see ``docs/frames.md``).
    mach, dynamic_pressure : ndarray
        M = |v_air| / a(h) [-] (NaN without a temperature) and q = ρ |v_air|²/2 [Pa].
    latitude, longitude : ndarray or None
        Geodetic position [rad] (wgs84).
    transverse_velocity : ndarray or None
        V = v + i w [m/s], the paper's transverse velocity: the Earth-relative
        velocity minus that of the θ_0 = 0 trajectory at the same altitude,
        in the latter's cross plane, turned by −90 deg (v rightward, w minus
        upward); None if it was not computed.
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
    structure: TrajectoryStructure | None = field(default=None, compare=False)
    parameters: np.ndarray | None = field(default=None, compare=False, repr=False)
    air_velocity: np.ndarray | None = field(default=None, compare=False, repr=False)
    misalignment_orientation: np.ndarray | None = field(default=None, compare=False,
                                                        repr=False)
    mach: np.ndarray | None = field(default=None, compare=False, repr=False)
    dynamic_pressure: np.ndarray | None = field(default=None, compare=False, repr=False)
    latitude: np.ndarray | None = field(default=None, compare=False, repr=False)
    longitude: np.ndarray | None = field(default=None, compare=False, repr=False)
    transverse_velocity: np.ndarray | None = field(default=None, compare=False, repr=False)

    _repr_fields = ("time", "altitude", "wall_time")

    def __repr__(self) -> str:
        return (f"{ResultMixin.__repr__(self)[:-1]}, earth={self.earth.model!r}, "
                f"impact_downrange={self.downrange[-1]:.6g}, "
                f"impact_crossrange={self.crossrange[-1]:.6g}, case={self.case.name!r})")

    def to_dict(self) -> dict:
        """The impact in SI: ``time_of_flight_s``, ``impact_speed_m_s``, ``impact_m``, Mach."""
        mach = [None if self.mach is None or not math.isfinite(m) else float(m)
                for m in ((self.mach[0], self.mach[-1]) if self.mach is not None else (0, 0))]
        data = {"case": self.case.name, "earth": self.earth.model,
                "time_of_flight_s": float(self.time[-1]),
                "impact_speed_m_s": float(self.speed[-1]),
                "impact_m": _ground_dict((self.downrange[-1], self.crossrange[-1])),
                "mach_entry": mach[0], "mach_impact": mach[1], "wall_s": self.wall_time}
        if self.latitude is not None:
            data["impact_geodetic_rad"] = [float(self.latitude[-1]),
                                           float(self.longitude[-1])]
        return data

    def _report(self, units) -> str:
        from ..reports.simulation import trajectory_report

        return trajectory_report(self, units)

    @property
    def states(self) -> np.ndarray:
        """The physical states (:data:`~rvcomp.models.trajectory.STATES`), one row per point."""
        ascent = np.zeros((self.time.size, 1))
        return np.column_stack([self.time, self.position, self.velocity, self.axis,
                                self.axis_rate, ascent])

    @property
    def roll_rate(self) -> float:
        """The roll rate p [rad/s], constant along the trajectory (no roll moment)."""
        return float(self.case.entry.roll_rate)

    def to_dataframe(self):
        """The time history as a pandas DataFrame, SI, the unit in each column's name.

        Columns (see :func:`rvcomp.simulation.history.trajectory_dataframe`):
        time, altitude, latitude and longitude (wgs84) or downrange and
        crossrange, speed, airspeed, Mach, dynamic pressure, flight-path
        angle, θ, ψ, the axis, the roll rate and the transverse velocity V.

        Returns
        -------
        pandas.DataFrame
        """
        from .history import trajectory_dataframe

        return trajectory_dataframe(self)


def simulate_trajectory(case, earth: Earth = _FLAT,
                        settings: IntegratorSettings = DEFAULT_INTEGRATOR,
                        output_points: int | None = None, *, heading: float = 0.0,
                        impact_altitude: float = 0.0,
                        transverse_velocity: bool = True) -> Trajectory:
    """Integrate a case from entry to impact and return the states on an altitude grid.

    Parameters
    ----------
    case : Case
        The vehicle, entry and atmosphere (and its tables and wind).
    earth : Earth
        Earth model.
    settings : IntegratorSettings
        CVODES settings.
    output_points : int, optional
        Number of altitudes, uniformly spaced from h_0 to the impact
        altitude. By default (None) the history resolution: a point every
        ~0.01 s and at most 100 m of altitude apart
        (:func:`rvcomp.simulation.history.history_sigma_grid`).
    heading : float
        Entry heading χ [rad] to the right of the downrange axis.
    impact_altitude : float
        Altitude of the ground at impact [m], below the entry altitude.
    transverse_velocity : bool
        Also integrate the θ_0 = 0 trajectory on the same altitudes for the
        transverse velocity V (twice the work; skipped when θ_0 = 0).

    Returns
    -------
    Trajectory
        The states on the grid, SI.

    Raises
    ------
    SolverError
        If CVODES fails or the altitude stops decreasing somewhere on the grid.
    """
    heading = as_si(heading, "angle", "heading")
    impact_altitude = as_si(impact_altitude, "length", "impact_altitude")
    from .history import history_sigma_grid, trajectory_states

    structure, p, earth = case_model(case, earth, settings, heading=heading,
                                     impact_altitude=impact_altitude)
    what = f"simulate_trajectory({case.name})"
    started = time.perf_counter()
    if output_points is None:
        sigma = history_sigma_grid(structure, p, settings, what)
    else:
        sigma = np.linspace(0.0, 1.0, output_points)
    X = trajectory_states(structure, p, settings, sigma, what)
    wall = time.perf_counter() - started
    nominal = None
    if transverse_velocity and case.entry.angle_of_attack != 0:
        nominal = trajectory_states(structure, nominal_parameters(p), settings, sigma, what)
    return _trajectory(case, earth, structure, p, sigma, X, nominal, wall)


def _trajectory(case, earth, structure, p, sigma, X, nominal, wall) -> Trajectory:
    from .history import air_data, transverse_velocity_of

    ground, hdot, speed, air = air_data(structure, p, X, case, sigma)
    what = f"simulate_trajectory({case.name})"
    check_descent((ground[:, -1], X[0, -1], 0.0, hdot[-1], X[13, -1]), what)
    if not np.all(np.isfinite(X)):
        raise SolverError("cvodes", what, "non-finite state in the solution")
    altitude = case.entry.altitude - sigma * (case.entry.altitude - p[parameter_index(
        "impact_altitude")])
    latitude = longitude = None
    if structure.earth == "wgs84":
        latitude, longitude, _ = geodetic_positions(ecef_positions(structure, X.T, p))
    if nominal is not None:
        velocity_v = transverse_velocity_of(structure, p, X, nominal)
    elif case.entry.angle_of_attack == 0:
        velocity_v = np.zeros(X.shape[1], dtype=complex)
    else:
        velocity_v = None
    return Trajectory(
        case=case, earth=earth, altitude=altitude, time=X[0], position=X[1:4].T,
        velocity=X[4:7].T, axis=X[7:10].T, axis_rate=X[10:13].T, downrange=ground[0],
        crossrange=ground[1], speed=speed,
        flight_path_angle=np.arcsin(np.clip(-hdot / speed, -1.0, 1.0)),
        angle_of_attack=air["angle_of_attack"], descent_rate=hdot, wall_time=wall,
        structure=structure, parameters=p, air_velocity=air["air_velocity"],
        misalignment_orientation=air["orientation"], mach=air["mach"],
        dynamic_pressure=air["dynamic_pressure"], latitude=latitude, longitude=longitude,
        transverse_velocity=velocity_v)
