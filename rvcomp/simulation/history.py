"""Time histories of a 3-D trajectory: the output grid, the derived quantities, the files.

:func:`history_sigma_grid` chooses where a history is output: every ~0.01 s
of flight and at most 100 m of altitude apart, whichever is finer at each
point of the path (the integrator's independent variable is the altitude
drop σ, so the times come from a first pass on the 100 m grid, inverted by
cubic Hermite interpolation with the exact dσ/dt = −ḣ/Δh). The derived
quantities (air-relative velocity, θ, ψ, Mach, dynamic pressure, the
transverse velocity V) are computed here, and
:func:`trajectory_dataframe` puts them in a pandas DataFrame whose columns
carry their SI unit in the name (dimensionless ones none):

============================== ==============================================
column                         meaning
============================== ==============================================
``time_s``                     since entry
``altitude_m``                 above the ground model (wgs84: geodetic height)
``latitude_rad``,              geodetic (wgs84 only)
``longitude_rad``
``downrange_m``,               ground track (flat and spherical only)
``crossrange_m``
``speed_m_s``                  Earth-relative speed
``airspeed_m_s``               air-relative speed (the speed without wind and
                               rotation)
``mach``                       airspeed / speed of sound (NaN without a
                               temperature)
``dynamic_pressure_Pa``        ρ airspeed² / 2
``flight_path_angle_rad``      below the local horizontal
``angle_of_attack_rad``        θ, axis to air-relative velocity
``misalignment_orientation_rad`` ψ, from up toward right in the cross plane
``axis_east``, ``axis_north``, the unit axis n in the local east-north-up
``axis_up``                    frame (wgs84), or ``axis_downrange``,
                               ``axis_crossrange``, ``axis_down`` in G
``roll_rate_rad_s``            p
``transverse_velocity_v_m_s``, the paper's V = v + i w relative to the
``transverse_velocity_w_m_s``  θ_0 = 0 trajectory (NaN if not computed)
============================== ==============================================

:func:`write_history` writes such a table as CSV or Parquet.
"""

from __future__ import annotations

import math
import pathlib

import numpy as np
import pymap3d

from ..errors import CaseError, SolverError
from ..io import atomic_write, check_output_path, record_output
from ..models.integration import IntegratorSettings, call_cvodes
from ..models.structure import TrajectoryStructure, parameter_index
from ..models.trajectory import (
    DESCENT_HINT,
    STATE_SCALE,
    grid_integrator,
    trajectory_integrator,
    trajectory_model,
)
from .geodetic import ecef_positions, eci_to_ecef, geodetic_positions

__all__ = ["HISTORY_TIME_STEP", "HISTORY_ALTITUDE_STEP", "HISTORY_FORMATS",
           "history_sigma_grid", "trajectory_states", "air_data", "transverse_velocity_of",
           "trajectory_dataframe", "check_history_path", "write_history"]

#: The longest time between two history points [s].
HISTORY_TIME_STEP = 0.01
#: The largest altitude drop between two history points [m].
HISTORY_ALTITUDE_STEP = 100.0
#: File formats of :func:`write_history`, by suffix.
HISTORY_FORMATS = (".csv", ".parquet")


def trajectory_states(structure: TrajectoryStructure, p, settings: IntegratorSettings, sigma,
                      what: str) -> np.ndarray:
    """Physical states (14, N) at the normalised altitude drops ``sigma`` (entry first).

    Parameters
    ----------
    structure : TrajectoryStructure
        The model.
    p : ndarray
        Its parameter vector.
    settings : IntegratorSettings
        CVODES settings.
    sigma : ndarray
        Increasing, from 0 (entry) to 1 (impact).
    what : str
        What is being computed, for errors.

    Returns
    -------
    ndarray, shape (14, N)
    """
    sigma = np.asarray(sigma, dtype=float)
    model = trajectory_model(structure)
    uniform = np.linspace(0.0, 1.0, sigma.size)
    if np.array_equal(sigma, uniform):
        integrator = trajectory_integrator(structure, None, settings, sigma.size)
    else:
        integrator = grid_integrator(structure, None, settings, sigma[1:])
    x0 = np.asarray(model.entry_state(p), dtype=float).ravel()
    out = call_cvodes(integrator, {"x0": x0 / STATE_SCALE, "p": p}, what, hint=DESCENT_HINT)
    return np.column_stack([x0, np.asarray(out["xf"], dtype=float) * STATE_SCALE[:, None]])


def _hermite(x, y, slope, at):
    """Cubic Hermite interpolation of y(x) with the exact slopes (x increasing)."""
    k = np.clip(np.searchsorted(x, at, side="right") - 1, 0, x.size - 2)
    h = x[k + 1] - x[k]
    s = (at - x[k]) / h
    return ((2 * s**3 - 3 * s**2 + 1) * y[k] + (s**3 - 2 * s**2 + s) * h * slope[k]
            + (-2 * s**3 + 3 * s**2) * y[k + 1] + (s**3 - s**2) * h * slope[k + 1])


def history_sigma_grid(structure: TrajectoryStructure, p, settings: IntegratorSettings,
                       what: str, time_step: float = HISTORY_TIME_STEP,
                       altitude_step: float = HISTORY_ALTITUDE_STEP) -> np.ndarray:
    """The output points of a time history: every ``time_step`` and ``altitude_step`` at most.

    Parameters
    ----------
    structure : TrajectoryStructure
        The model.
    p : ndarray
        Its parameter vector.
    settings : IntegratorSettings
        CVODES settings of the first pass.
    what : str
        What is being computed, for errors.
    time_step : float
        The longest time between two points [s].
    altitude_step : float
        The largest altitude drop between two points [m].

    Returns
    -------
    ndarray
        σ from 0 to 1: the union of a uniform altitude grid and the points
        at multiples of ``time_step``.
    """
    drop = p[parameter_index("entry_altitude")] - p[parameter_index("impact_altitude")]
    coarse = np.linspace(0.0, 1.0, int(math.ceil(drop / altitude_step)) + 1)
    X = trajectory_states(structure, p, settings, coarse, what)
    model = trajectory_model(structure)
    hdot = np.asarray(model.descent_rate(X, np.repeat(p[:, None], X.shape[1], axis=1))).ravel()
    t = X[0]
    if not (np.all(np.diff(t) > 0) and np.all(hdot < 0)):
        raise SolverError("cvodes", what, "the path does not descend all the way to impact",
                          DESCENT_HINT)
    times = np.arange(time_step, t[-1], time_step)
    by_time = _hermite(t, coarse, -hdot / drop, times)
    sigma = np.union1d(coarse, np.clip(by_time, 0.0, 1.0))
    # Points closer than rounding would be two rows for one state.
    return sigma[np.concatenate([[True], np.diff(sigma) > 1e-12])]


def _columns(p, count):
    return np.repeat(np.asarray(p, dtype=float)[:, None], count, axis=1)


def _cross_plane(up, direction):
    """e_2 (up, normal to ``direction``) and e_3 = û × e_2, row-wise."""
    u = direction / np.linalg.norm(direction, axis=1, keepdims=True)
    e2 = up - np.einsum("ij,ij->i", up, u)[:, None] * u
    e2 /= np.linalg.norm(e2, axis=1, keepdims=True)
    return u, e2, np.cross(u, e2)


def air_data(structure: TrajectoryStructure, p, X, case, sigma):
    """Ground track, ḣ, speed and the air data of states ``X`` on the grid ``sigma``.

    Parameters
    ----------
    structure : TrajectoryStructure
        The model.
    p : ndarray
        Its parameter vector.
    X : ndarray, shape (14, N)
        Physical states.
    case : Case
        Its atmosphere gives the density and the speed of sound.
    sigma : ndarray, shape (N,)
        The grid (altitudes).

    Returns
    -------
    ground : ndarray, shape (2, N)
        Downrange and crossrange [m].
    hdot : ndarray, shape (N,)
        [m/s].
    speed : ndarray, shape (N,)
        Earth-relative [m/s].
    air : dict of ndarray
        ``air_velocity`` (N, 3) [m/s], ``angle_of_attack`` and ``orientation``
        (θ, ψ) [rad], ``mach`` [-] and ``dynamic_pressure`` [Pa].
    """
    model = trajectory_model(structure)
    P = _columns(p, X.shape[1])
    h0, h1 = p[parameter_index("entry_altitude")], p[parameter_index("impact_altitude")]
    altitude = h0 - np.asarray(sigma) * (h0 - h1)
    ground = np.asarray(model.ground_point(X, P))
    hdot = np.asarray(model.descent_rate(X, P)).ravel()
    speed = np.linalg.norm(np.asarray(model.earth_velocity(X, P)).T, axis=1)
    airflow = np.asarray(model.air_velocity(X, P, altitude.reshape(1, -1))).T
    up = np.asarray(model.local_up(X, P)).T
    u, e2, e3 = _cross_plane(up, airflow)
    axis = X[7:10].T
    cos_theta = np.einsum("ij,ij->i", axis, u) / np.linalg.norm(axis, axis=1)
    airspeed = np.linalg.norm(airflow, axis=1)
    atmosphere = case.atmosphere
    mach = (airspeed / atmosphere.speed_of_sound(altitude) if atmosphere.has_temperature
            else np.full(altitude.shape, np.nan))
    air = {"air_velocity": airflow,
           "angle_of_attack": np.arccos(np.clip(cos_theta, -1.0, 1.0)),
           "orientation": np.arctan2(np.einsum("ij,ij->i", axis, e3),
                                     np.einsum("ij,ij->i", axis, e2)),
           "mach": mach,
           "dynamic_pressure": 0.5 * atmosphere.density(altitude) * airspeed**2}
    return ground, hdot, speed, air


def transverse_velocity_of(structure: TrajectoryStructure, p, X, nominal) -> np.ndarray:
    """The paper's V = v + i w [m/s]: the velocity relative to the θ_0 = 0 trajectory.

    At each altitude the Earth-relative velocity difference Δv between the
    trajectory and the nominal one (θ_0 = 0, at the same altitude) is taken
    in the nominal's cross plane, ΔV_phys = Δv·e_2 + i Δv·e_3 (e_2 up,
    e_3 right), and turned by −90 deg: V = −i ΔV_phys (``docs/frames.md``).

    Parameters
    ----------
    structure : TrajectoryStructure
        The model.
    p : ndarray
        The parameter vector.
    X, nominal : ndarray, shape (14, N)
        The states of the trajectory and of its θ_0 = 0 counterpart on the
        same altitude grid.

    Returns
    -------
    ndarray of complex, shape (N,)
    """
    model = trajectory_model(structure)
    P = _columns(p, X.shape[1])
    velocity = np.asarray(model.earth_velocity(X, P)).T
    reference = np.asarray(model.earth_velocity(nominal, P)).T
    up = np.asarray(model.local_up(nominal, P)).T
    _, e2, e3 = _cross_plane(up, reference)
    dv = velocity - reference
    return np.einsum("ij,ij->i", dv, e3) - 1j * np.einsum("ij,ij->i", dv, e2)


def _local_axis(trajectory):
    """The axis in the frame the table reports it in: ENU (wgs84) or G."""
    if trajectory.structure.earth != "wgs84":
        return {"axis_downrange": trajectory.axis[:, 0], "axis_crossrange": trajectory.axis[:, 1],
                "axis_down": trajectory.axis[:, 2]}
    ecef_axis = eci_to_ecef(trajectory.axis, trajectory.time, trajectory.earth.rotation_rate)
    latitude, longitude, _ = geodetic_positions(
        ecef_positions(trajectory.structure, trajectory.states, trajectory.parameters))
    east, north, up = pymap3d.ecef2enuv(ecef_axis[:, 0], ecef_axis[:, 1], ecef_axis[:, 2],
                                        latitude, longitude, deg=False)
    return {"axis_east": east, "axis_north": north, "axis_up": up}


def trajectory_dataframe(trajectory):
    """The time history of a :class:`~rvcomp.simulation.trajectory.Trajectory` (see the module).

    Parameters
    ----------
    trajectory : Trajectory
        From :func:`~rvcomp.simulation.trajectory.simulate_trajectory`.

    Returns
    -------
    pandas.DataFrame
        One row per output point, SI, the unit in each column's name.
    """
    import pandas as pd

    t = trajectory
    columns = {"time_s": t.time, "altitude_m": t.altitude}
    if t.structure.earth == "wgs84":
        columns.update(latitude_rad=t.latitude, longitude_rad=t.longitude)
    else:
        columns.update(downrange_m=t.downrange, crossrange_m=t.crossrange)
    airspeed = np.linalg.norm(t.air_velocity, axis=1)
    columns.update(speed_m_s=t.speed, airspeed_m_s=airspeed, mach=t.mach,
                   dynamic_pressure_Pa=t.dynamic_pressure,
                   flight_path_angle_rad=t.flight_path_angle,
                   angle_of_attack_rad=t.angle_of_attack,
                   misalignment_orientation_rad=t.misalignment_orientation)
    columns.update(_local_axis(t))
    columns["roll_rate_rad_s"] = np.full(t.time.shape, t.roll_rate)
    v = (t.transverse_velocity if t.transverse_velocity is not None
         else np.full(t.time.shape, np.nan + 0j))
    columns.update(transverse_velocity_v_m_s=v.real, transverse_velocity_w_m_s=v.imag)
    return pd.DataFrame(columns)


def check_history_path(path, *, force: bool = False, command: str | None = None,
                       option: str = "--history") -> pathlib.Path:
    """Refuse a history file that :func:`write_history` could not or should not write.

    The output-file policy of :func:`rvcomp.io.check_output_path`, before the
    work: the format by the suffix, a missing folder refused, and a file the
    command did not write kept unless ``force``.

    Parameters
    ----------
    path : str or os.PathLike
        Must end in ``.csv`` or ``.parquet``, in a folder that exists.
    force : bool
        Replace a file rvcomp did not write (``--force``).
    command : str, optional
        The rvcomp command that will write it; a history it wrote may be replaced.
    option : str
        The option named in errors.

    Returns
    -------
    pathlib.Path

    Raises
    ------
    CaseError
        Naming ``option``, the path and what is allowed.
    """
    path = pathlib.Path(path)
    if path.suffix.lower() not in HISTORY_FORMATS:
        raise CaseError(option, str(path),
                        "must end in .csv or .parquet (the format is chosen by the suffix)")
    return check_output_path(option, path, "table", force=force, command=command).path


def write_history(table, path, *, command: str | None = None) -> pathlib.Path:
    """Write a history table (or a Trajectory's) as CSV or Parquet, by the file's suffix.

    The file is written atomically (:func:`rvcomp.io.atomic_write`); whoever
    calls it has checked the path (:func:`check_history_path`) before the work.

    Parameters
    ----------
    table : pandas.DataFrame or Trajectory
        The history (:func:`trajectory_dataframe`).
    path : str or os.PathLike
        Ends in ``.csv`` or ``.parquet``.
    command : str, optional
        The rvcomp command writing it, marked as its own (:func:`rvcomp.io.record_output`).

    Returns
    -------
    pathlib.Path
        The file written.

    Raises
    ------
    CaseError
        For another suffix, or a folder that does not exist.
    """
    path = check_history_path(path, force=True)
    if hasattr(table, "to_dataframe"):
        table = table.to_dataframe()
    if path.suffix.lower() == ".csv":
        with atomic_write(path) as file:
            table.to_csv(file, index=False, float_format="%.10g")
    else:
        with atomic_write(path, "wb") as file:
            table.to_parquet(file, index=False)
    if command:
        record_output(path, command)
    return path
