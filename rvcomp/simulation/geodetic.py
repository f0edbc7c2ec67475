"""Geodetic post-processing of WGS-84 trajectory states, with pymap3d.

The trajectory model integrates in an Earth-centred inertial frame (ECI) that
coincides with ECEF at entry (:mod:`rvcomp.models.earth`). These functions
turn its states into Earth-fixed quantities outside the CasADi graph:
ECEF positions, geodetic latitude, longitude and height (pymap3d's
``ecef2geodetic``), and the Earth-relative velocity in the local east-north-up
frame, whose horizontal direction is the ground-track azimuth.
"""

from __future__ import annotations

import math

import numpy as np
import pymap3d

from ..models.structure import TrajectoryStructure, parameter_index
from ..models.trajectory_dynamics import rotation_rate, state_slice

# States by name (rows of the state vector; columns of a history's state matrix).
_TIME, _POSITION, _VELOCITY = (state_slice(n) for n in ("time", "position", "velocity"))

__all__ = ["eci_to_ecef", "entry_position_ecef", "ecef_positions", "geodetic_positions",
           "earth_relative_velocities_enu", "ground_track_azimuth"]


def eci_to_ecef(vectors, times, rotation_rate: float) -> np.ndarray:
    """Rotate ECI vectors into ECEF, the Earth having turned by ω_E t since entry.

    Parameters
    ----------
    vectors : array_like, shape (N, 3)
        ECI components.
    times : array_like, shape (N,)
        t since entry [s].
    rotation_rate : float
        ω_E [rad/s] (0 for a non-rotating model).

    Returns
    -------
    ndarray, shape (N, 3)
        ECEF components: R₃(ω_E t) v.
    """
    v = np.atleast_2d(np.asarray(vectors, dtype=float))
    angle = rotation_rate * np.asarray(times, dtype=float).reshape(-1)
    c, s = np.cos(angle), np.sin(angle)
    return np.column_stack([c * v[:, 0] + s * v[:, 1], -s * v[:, 0] + c * v[:, 1], v[:, 2]])


def entry_position_ecef(structure: TrajectoryStructure, p) -> np.ndarray:
    """The entry point in ECEF (= ECI at entry) [m] of a wgs84 parameter vector.

    Parameters
    ----------
    structure : TrajectoryStructure
        A wgs84 structure.
    p : array_like
        Its parameter vector (:mod:`rvcomp.models.structure`).

    Returns
    -------
    ndarray, shape (3,)
        (x, y, z) [m].
    """
    p = np.asarray(p, dtype=float)
    latitude = p[parameter_index("entry_latitude", structure)]
    longitude = p[parameter_index("entry_longitude", structure)]
    height = p[parameter_index("entry_altitude")]
    return np.array(pymap3d.geodetic2ecef(latitude, longitude, height, deg=False))


def ecef_positions(structure: TrajectoryStructure, states, p) -> np.ndarray:
    """ECEF positions [m] of wgs84 states (:data:`~rvcomp.models.trajectory.STATES`).

    Parameters
    ----------
    structure : TrajectoryStructure
        The wgs84 structure they were integrated with.
    states : array_like, shape (N, 14)
        Physical states, one per row.
    p : array_like
        The parameter vector they were integrated with.

    Returns
    -------
    ndarray, shape (N, 3)
    """
    X = np.atleast_2d(np.asarray(states, dtype=float))
    eci = entry_position_ecef(structure, p)[None, :] + X[:, _POSITION]
    return eci_to_ecef(eci, X[:, _TIME][:, 0], rotation_rate(structure))


def geodetic_positions(ecef) -> tuple:
    """Geodetic latitude, longitude [rad] and height [m] of ECEF points (pymap3d).

    Parameters
    ----------
    ecef : array_like, shape (N, 3)
        [m].

    Returns
    -------
    tuple of ndarray
        φ, λ [rad] and h [m], each of shape (N,).
    """
    r = np.atleast_2d(np.asarray(ecef, dtype=float))
    latitude, longitude, height = pymap3d.ecef2geodetic(r[:, 0], r[:, 1], r[:, 2], deg=False)
    return (np.atleast_1d(latitude).astype(float), np.atleast_1d(longitude).astype(float),
            np.atleast_1d(height).astype(float))


def earth_relative_velocities_enu(structure: TrajectoryStructure, states, p) -> np.ndarray:
    """East, north and up components [m/s] of the Earth-relative velocity of wgs84 states.

    Parameters
    ----------
    structure : TrajectoryStructure
        The wgs84 structure.
    states : array_like, shape (N, 14)
        Physical states.
    p : array_like
        The parameter vector.

    Returns
    -------
    ndarray, shape (N, 3)
        v − ω_E × r in the local geodetic frame of each position.
    """
    X = np.atleast_2d(np.asarray(states, dtype=float))
    omega = rotation_rate(structure)
    eci = entry_position_ecef(structure, p)[None, :] + X[:, _POSITION]
    time = X[:, _TIME][:, 0]
    relative = X[:, _VELOCITY] - omega * np.column_stack([-eci[:, 1], eci[:, 0],
                                                           np.zeros(len(X))])
    ecef_velocity = eci_to_ecef(relative, time, omega)
    latitude, longitude, _ = geodetic_positions(eci_to_ecef(eci, time, omega))
    east, north, up = pymap3d.ecef2enuv(ecef_velocity[:, 0], ecef_velocity[:, 1],
                                        ecef_velocity[:, 2], latitude, longitude, deg=False)
    return np.column_stack([east, north, up])


def ground_track_azimuth(structure: TrajectoryStructure, states, p) -> np.ndarray:
    """Azimuth [rad] of the Earth-relative ground track, clockwise from north, in [0, 2π).

    Parameters
    ----------
    structure : TrajectoryStructure
        The wgs84 structure.
    states : array_like, shape (N, 14)
        Physical states.
    p : array_like
        The parameter vector.

    Returns
    -------
    ndarray, shape (N,)
    """
    enu = earth_relative_velocities_enu(structure, states, p)
    return np.mod(np.arctan2(enu[:, 0], enu[:, 1]), 2 * math.pi)
