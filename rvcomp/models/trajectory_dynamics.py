"""The equations of the 3-D trajectory: the entry state and the time derivatives.

Both are CasADi expressions of the physical state (:data:`STATES`) and of a
structure's parameter vector (:mod:`rvcomp.models.structure`). Flat and
spherical structures without tables or wind build exactly the graph they
always have; each feature of a structure adds its own step:

* wgs84: the entry point and frame from geodetic coordinates, J2 or
  point-mass gravity, the ellipsoid's normal as "up" (the gradient of the
  geodetic height), and the co-rotating atmosphere ω_E × r;
* a wind: its components along the local horizontal axes, interpolated
  linearly in altitude and held beyond the table;
* Mach tables: the coefficients at the Mach number of the moment, the
  air-relative speed over sqrt(γ R T(h)).

The aerodynamics use the air-relative velocity v_air = v − ω_E × r − v_wind
(the velocity through the air), gravity and the kinematics the inertial one.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from ..case.atmosphere import speed_of_sound
from ..case.mach_table import casadi_tables
from . import aerodynamics, angular_motion, parameters
from .earth import (
    entry_frame,
    entry_position,
    geodetic_entry_frame,
    horizontal_axes,
    local_up_and_gravity,
)
from .geodesy import WGS84_ROTATION_RATE
from .structure import TrajectoryStructure, parameter_names

__all__ = ["STATES", "STATE_SCALE", "state_slice", "DERIVED_PARAMETERS", "named_parameters",
           "derived_parameters", "rotation_rate", "entry_state", "wind_components",
           "air_velocity", "time_derivatives"]

#: States (physical = scale × scaled): time, displacement from the entry point in G (wgs84:
#: in ECI), inertial velocity, unit axis n and its rate ṅ (inertial), and the ascent
#: measure ∫ max(0, ḣ + ḣ_min) dσ [m/s], exactly zero while the path descends faster than
#: the trajectory model's minimum descent rate.
STATES = (("time", 10.0),
          ("x", 1e5), ("y", 1e5), ("z", 1e5),
          ("vx", 1e3), ("vy", 1e3), ("vz", 1e3),
          ("nx", 1.0), ("ny", 1.0), ("nz", 1.0),
          ("nx_rate", 1.0), ("ny_rate", 1.0), ("nz_rate", 1.0),
          ("ascent", 1.0))
STATE_SCALE = np.array([scale for _, scale in STATES])

_STATE_SLICES = {"time": slice(0, 1), "position": slice(1, 4), "velocity": slice(4, 7),
                 "axis": slice(7, 10), "axis_rate": slice(10, 13), "ascent": slice(13, 14)}


def state_slice(name: str) -> slice:
    """The rows of a named quantity in the state vector (:data:`STATES`).

    Parameters
    ----------
    name : {"time", "position", "velocity", "axis", "axis_rate", "ascent"}
        ``"position"`` is the displacement from the entry point (x, y, z).

    Returns
    -------
    slice
        Its rows in a state vector or in an integrator's ``xf``.
    """
    return _STATE_SLICES[name]


#: Constants of one integration computed once from the parameters, not at every evaluation
#: of the right-hand side: the integrators of a structure take the parameter vector followed
#: by these (:func:`derived_parameters`). wgs84: the entry point in ECEF [m].
DERIVED_PARAMETERS = {"wgs84": ("entry_x", "entry_y", "entry_z")}


def named_parameters(structure: TrajectoryStructure, p) -> dict:
    """The entries of a parameter vector by name (:func:`~rvcomp.models.structure.parameter_names`).

    Parameters
    ----------
    structure : TrajectoryStructure
        The model structure.
    p : casadi column
        The parameter vector, optionally followed by the derived parameters
        (:data:`DERIVED_PARAMETERS`).

    Returns
    -------
    dict
        Name -> CasADi expression.
    """
    names = parameter_names(structure)
    if p.shape[0] > len(names):
        names = names + DERIVED_PARAMETERS.get(structure.earth, ())
    return dict(zip(names, ca.vertsplit(p), strict=True))


def derived_parameters(structure: TrajectoryStructure, p):
    """The parameter vector followed by its :data:`DERIVED_PARAMETERS`, if the structure has any.

    Parameters
    ----------
    structure : TrajectoryStructure
        The model structure.
    p : casadi column
        The parameter vector.

    Returns
    -------
    casadi column
        ``p`` itself, or ``p`` and the derived constants.
    """
    if structure.earth != "wgs84":
        return p
    return ca.vertcat(p, entry_position("wgs84", named_parameters(structure, p)))


def _entry_point(structure: TrajectoryStructure, P):
    """The entry point: the derived constant when it was given, else computed."""
    if "entry_x" in P:
        return ca.vertcat(P["entry_x"], P["entry_y"], P["entry_z"])
    return entry_position(structure.earth, P)


def rotation_rate(structure: TrajectoryStructure) -> float:
    """ω_E [rad/s] of the structure: WGS-84's when it rotates, else 0."""
    return WGS84_ROTATION_RATE if structure.rotation else 0.0


def _transport_velocity(structure: TrajectoryStructure, position):
    """ω_E ẑ × r [m/s], the velocity of the co-rotating atmosphere at ``position`` (ECI)."""
    omega = rotation_rate(structure)
    return ca.vertcat(-omega * position[1], omega * position[0], 0)


def entry_state(structure: TrajectoryStructure, p):
    """Physical initial state (:data:`STATES`) of the parameter vector ``p``.

    The entry speed, flight-path angle and heading are those of the
    Earth-relative velocity (on flat and spherical Earths, the inertial one).
    θ_0 and ψ_0 are measured from it; on a rotating Earth the inertial
    velocity adds ω_E × r_0. The entry rates of the axis are inertial.

    Parameters
    ----------
    structure : TrajectoryStructure
        The model structure.
    p : casadi column
        Its parameter vector.

    Returns
    -------
    casadi column
        x_0, physical.
    """
    P = named_parameters(structure, p)
    if structure.earth == "wgs84":
        u_hat, e_up, e_right = geodetic_entry_frame(P["entry_latitude"], P["entry_longitude"],
                                                    P["flight_path_angle"], P["heading"])
    else:
        u_hat, e_up, e_right = entry_frame(P["flight_path_angle"], P["heading"])
    theta, psi = P["angle_of_attack"], P["misalignment_orientation"]
    e_psi = ca.cos(psi) * e_up + ca.sin(psi) * e_right
    e_psi_normal = -ca.sin(psi) * e_up + ca.cos(psi) * e_right
    axis = ca.cos(theta) * u_hat + ca.sin(theta) * e_psi
    mu_p = P["roll_inertia"] / P["transverse_inertia"] * P["roll_rate"]
    psi_rate = P["precession_rate"] + P["symmetric_coning"] * mu_p / ca.cos(theta)
    axis_rate = (P["pitch_rate"] * (-ca.sin(theta) * u_hat + ca.cos(theta) * e_psi)
                 + psi_rate * ca.sin(theta) * e_psi_normal)
    velocity = P["speed"] * u_hat
    if structure.rotation:
        velocity = velocity + _transport_velocity(structure, entry_position("wgs84", P))
    # time, position (the entry point), velocity, axis, axis rate, ascent measure
    return ca.vertcat(0, 0, 0, 0, velocity, axis, axis_rate, 0)


def wind_components(wind, altitude):
    """The two wind components at ``altitude``: linear between the rows, held beyond them.

    Parameters
    ----------
    wind : WindStructure
        The profile (constants of the graph).
    altitude : casadi.SX or casadi.MX
        h [m].

    Returns
    -------
    list of casadi expressions
        The first and second components [m/s] (east and north, or downrange and
        crossrange), unscaled.
    """
    h = np.asarray(wind.altitude, dtype=float)
    if h.size == 1:
        return [float(wind.first[0]), float(wind.second[0])]
    # w(h) = w_0 + Σ_k (slope_k − slope_{k−1}) (clamp(h) − h_k)₊ over the rows but the last:
    # exact piecewise-linear, constant below the first row and above the last; the ramps are
    # shared by both components.
    clamped = ca.fmin(ca.fmax(altitude, h[0]), h[-1])
    ramps = [ca.fmax(clamped - knot, 0.0) if k else clamped - knot
             for k, knot in enumerate(h[:-1])]
    components = []
    for values in (wind.first, wind.second):
        w = np.asarray(values, dtype=float)
        slopes = np.diff(w) / np.diff(h)
        expression = w[0]
        for ramp, jump in zip(ramps, np.diff(slopes, prepend=0.0), strict=True):
            if jump != 0.0:
                expression = expression + jump * ramp
        components.append(expression)
    return components


def air_velocity(structure: TrajectoryStructure, position, velocity, up, altitude, P):
    """v_air = v − ω_E × r − v_wind: the velocity through the air [m/s].

    Parameters
    ----------
    structure : TrajectoryStructure
        The model structure.
    position : casadi 3-vector
        From the origin of :func:`~rvcomp.models.earth.entry_position` [m].
    velocity : casadi 3-vector
        Inertial [m/s].
    up : casadi 3-vector
        The local vertical at ``position``.
    altitude : casadi.SX
        h [m] (the wind's argument).
    P : dict
        Parameters by name (``wind_scale``).

    Returns
    -------
    casadi 3-vector
        The air-relative velocity [m/s]; the inertial one itself on a flat
        or spherical Earth without wind.
    """
    if structure.rotation:
        velocity = velocity - _transport_velocity(structure, position)
    if structure.wind is not None:
        first_axis, second_axis = horizontal_axes(structure.earth, position, up)
        first, second = wind_components(structure.wind, altitude)
        velocity = velocity - P["wind_scale"] * (first * first_axis + second * second_axis)
    return velocity


def _coefficients(structure: TrajectoryStructure, P, altitude, speed):
    """C_A, C_Nα, x_st, C_mq + C_mα̇ and ρ: constants, or the tables at the local Mach number."""
    atm = [P["atmosphere_0"], P["atmosphere_1"], P["atmosphere_2"]]
    names = ("axial_force_coefficient", "normal_force_slope", "static_margin",
             "pitch_damping_sum")
    coefficients = {name: P[name] for name in names}
    if structure.tables is None:
        return coefficients, parameters.symbolic_density(structure.atmosphere, altitude, atm)
    rho, temperature = parameters.symbolic_density_and_temperature(
        structure.atmosphere, altitude, atm, P.get("air_temperature"))
    mach = speed / speed_of_sound(temperature)
    tables = structure.tables
    for name, value in zip(tables.columns, casadi_tables(mach, tables.mach, tables.values,
                                                         tables.slopes), strict=True):
        coefficients[name] = P[f"{name}_scale"] * value
    return coefficients, rho


def time_derivatives(structure: TrajectoryStructure, x, p, altitude):
    """dx/dt (physical states, without the ascent measure) and ḣ at ``altitude``.

    Parameters
    ----------
    structure : TrajectoryStructure
        The model structure.
    x : casadi column
        The physical state (:data:`STATES`).
    p : casadi column
        The parameter vector (optionally followed by the derived parameters).
    altitude : casadi.SX
        h [m], at which the atmosphere (and wind) are evaluated: the
        altitude of σ, which the integration keeps equal to that of the
        position.

    Returns
    -------
    xdot : casadi column
        dx/dt of the 13 motion states.
    hdot : casadi.SX
        ḣ = up · v [m/s], the rate of the altitude (on wgs84 the geodetic height).
    """
    P = named_parameters(structure, p)
    displacement, velocity = x[_STATE_SLICES["position"]], x[_STATE_SLICES["velocity"]]
    axis, axis_rate = x[_STATE_SLICES["axis"]], x[_STATE_SLICES["axis_rate"]]
    position = _entry_point(structure, P) + displacement
    up, gravity = local_up_and_gravity(structure.earth, position, P, structure.gravity)
    airflow = air_velocity(structure, position, velocity, up, altitude, P)
    speed = ca.norm_2(airflow)
    coefficients, rho = _coefficients(structure, P, altitude, speed)
    u_hat = airflow / speed
    q = aerodynamics.dynamic_pressure(rho, speed)
    area = P["reference_area"]
    cna, ca_ = coefficients["normal_force_slope"], coefficients["axial_force_coefficient"]
    cos_theta = ca.dot(axis, u_hat)
    axis_normal = axis - cos_theta * u_hat
    sin_theta_sq = ca.dot(axis_normal, axis_normal)
    # Lift along n⊥ with C_L / sin θ (Eq. 24); drag C_A cos θ + C_N sin θ along −û, written
    # with sin²θ = |n⊥|² so that θ = 0 is regular.
    force = q * area * (aerodynamics.lift_coefficient_per_sin(cos_theta, cna, ca_) * axis_normal
                        - (ca_ * cos_theta + cna * sin_theta_sq) * u_hat)
    mu_p = P["roll_inertia"] / P["transverse_inertia"] * P["roll_rate"]
    omega2 = aerodynamics.pitch_frequency_squared(rho, speed, cna, area,
                                                  coefficients["static_margin"],
                                                  P["transverse_inertia"])
    # Only the moment part of Eq. B2: its C_Nα part is the velocity turning toward the axis
    # under the lift, which this model integrates itself.
    nu = P["damping_enabled"] * aerodynamics.damping_rate(
        rho, speed, P["mass"], area, P["reference_diameter"], P["transverse_inertia"], 0.0,
        coefficients["pitch_damping_sum"])
    axis_accel = angular_motion.axis_acceleration(axis, axis_rate, u_hat, omega2, nu, mu_p)
    xdot = ca.vertcat(1, velocity, force / P["mass"] + gravity, axis_rate, axis_accel)
    return xdot, ca.dot(up, velocity)
