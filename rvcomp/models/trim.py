"""A body-fixed trim asymmetry added to the straight-path model (CasADi).

The paper's conclusion contrasts two sources of dispersion: the entry
misalignment, whose dispersion grows with the roll rate p (Eq. 23), and the
body-fixed configurational asymmetries, whose lift-nonaveraging dispersion
falls as 1/p. This module adds the second to the straight-path model of
:mod:`rvcomp.models.straight_path`; :mod:`rvcomp.simulation.trim` runs it for
a case, and :mod:`rvcomp.studies.trade` weighs the two sources in the
roll-rate design trade.

A configurational asymmetry (a bent nose, an offset centre of mass, an
asymmetric ablation) makes the static moment vanish not when the axis n lies
along the velocity û but when the body's *aerodynamic* axis

    a = cos θ_T n + sin θ_T e

does, where e is a unit vector normal to n fixed in the rolling body and θ_T
the trim angle. The static moment of Eq. 5 becomes M/I = ω² a × û, so the
axis trims at θ = θ_T in the body-fixed plane of e, while the lift and drag
still follow the geometric angle of attack of n (Eq. 24): a trimmed vehicle
carries the lift C_L(θ_T) q S, fixed in the body and turning with it.

The body-fixed direction e turns with the body's angular velocity
Ω = p n + n × ṅ (p the axial component, Eq. 4: p = φ̇ + ψ̇ cos θ), so

    ė = Ω × e = p n × e − (ṅ · e) n,

which is Eq. 4 without the Euler angles (regular at θ = 0, where φ and ψ are
not defined): the angle of e measured from the plane of n and û is the roll
angle φ of Eq. 4, φ̇ = p − ψ̇ cos θ (checked in the tests). The axial
component of a × û would change the roll rate, which, as in the paper, is
held constant; only the component normal to n turns the axis, and
:func:`rvcomp.models.angular_motion.axis_acceleration` applies unchanged with the
effective velocity direction (a × û) × n (:func:`trim_moment_direction`).
With θ_T = 0 the model is exactly the complex formulation of
:mod:`rvcomp.models.straight_path`.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..errors import CaseError
from . import aerodynamics, angular_motion, parameters, straight_path

__all__ = ["TRIM_PARAMETERS", "TRIM_STATES", "TRIM_STATE_NAMES", "TRIM_STATE_SCALE",
           "BODY_DIRECTION_STATES", "trim_state_index", "aerodynamic_axis",
           "trim_moment_direction", "body_direction_rate", "TrimModel", "trim_model",
           "trim_integrator", "trim_parameters", "check_trim"]

#: Parameters of the trim model: those of :data:`rvcomp.models.parameters.PARAMETERS`, then θ_T.
TRIM_PARAMETERS = parameters.PARAMETERS + ("trim_angle",)

#: The components of the body-fixed direction e in the velocity frame (û, then the real and
#: imaginary axes of ζ).
BODY_DIRECTION_STATES = ("body_x", "body_y", "body_z")

#: States and scales (physical = scale × scaled): the complex formulation of
#: :mod:`rvcomp.models.straight_path` with the body-fixed direction e after the angular rates.
#: :func:`rvcomp.models.straight_path.straight_path_sigma_derivatives` reads the speed as
#: state 1, so it stays there.
TRIM_STATES = (("time", 1.0), ("speed", 1e3), ("zeta_re", 1.0), ("zeta_im", 1.0),
               ("zeta_re_rate", 1.0), ("zeta_im_rate", 1.0),
               *((name, 1.0) for name in BODY_DIRECTION_STATES), ("v", 1.0), ("w", 1.0))
#: The names of :data:`TRIM_STATES`, in order.
TRIM_STATE_NAMES = tuple(name for name, _ in TRIM_STATES)
#: The scales of :data:`TRIM_STATES` (physical = scale × scaled).
TRIM_STATE_SCALE = np.array([scale for _, scale in TRIM_STATES])


def trim_state_index(name: str) -> int:
    """The row of the state ``name`` in the trim model's state vector (and ``xf``).

    Parameters
    ----------
    name : str
        A name of :data:`TRIM_STATE_NAMES`, e.g. ``"speed"`` or ``"v"``.

    Returns
    -------
    int
        Its position.
    """
    try:
        return TRIM_STATE_NAMES.index(name)
    except ValueError:
        raise KeyError(f"{name!r} is not a state of the trim model; its states are "
                       f"{', '.join(TRIM_STATE_NAMES)}") from None


# --- the physics ------------------------------------------------------------------------


def aerodynamic_axis(axis, body_direction, trim_angle):
    """A = cos θ_T n + sin θ_T e: the body axis along which the static moment vanishes.

    ``body_direction`` is re-projected normal to n and normalised, so the
    round-off of its integration never tilts the trim.

    Parameters
    ----------
    axis : casadi 3-vector
        The geometric axis n, a unit vector [-].
    body_direction : casadi 3-vector
        The body-fixed direction e of the trim plane [-], nearly normal to n.
    trim_angle : casadi.SX or float
        θ_T [rad].

    Returns
    -------
    casadi 3-vector
        a, a unit vector [-].
    """
    normal = body_direction - ca.dot(body_direction, axis) * axis
    normal = normal / ca.norm_2(normal)
    return ca.cos(trim_angle) * axis + ca.sin(trim_angle) * normal


def trim_moment_direction(axis, aerodynamic_axis_, velocity_direction):
    """û_eff = (a × û) × n, with n × û_eff the part of a × û that turns the axis.

    For a unit n, n × ((a × û) × n) = a × û − n (n · (a × û)): the static
    moment ω² a × û without its axial (rolling) component.

    Parameters
    ----------
    axis : casadi 3-vector
        n, a unit vector [-].
    aerodynamic_axis_ : casadi 3-vector
        a of :func:`aerodynamic_axis` [-].
    velocity_direction : casadi 3-vector
        û, a unit vector [-].

    Returns
    -------
    casadi 3-vector
        û_eff [-], which replaces û in the static moment of
        :func:`rvcomp.models.angular_motion.axis_acceleration`.
    """
    return ca.cross(ca.cross(aerodynamic_axis_, velocity_direction), axis)


def body_direction_rate(axis, axis_rate, body_direction, roll_rate):
    """ė = p n × e − (ṅ · e) n: a body-fixed direction normal to n (Eq. 4, vector form).

    Parameters
    ----------
    axis : casadi 3-vector
        n [-].
    axis_rate : casadi 3-vector
        ṅ [1/s].
    body_direction : casadi 3-vector
        e [-], normal to n.
    roll_rate : casadi.SX or float
        p [rad/s].

    Returns
    -------
    casadi 3-vector
        ė [1/s].
    """
    return roll_rate * ca.cross(axis, body_direction) - ca.dot(axis_rate, body_direction) * axis


def _trim_time_derivatives(atmosphere: str, x, p, altitude):
    """dx/dt of the trim model in physical states ``x`` at ``altitude`` (SX)."""
    P = dict(zip(TRIM_PARAMETERS, ca.vertsplit(p), strict=True))
    X = dict(zip(TRIM_STATE_NAMES, ca.vertsplit(x), strict=True))
    rho = parameters.symbolic_density(
        atmosphere, altitude, [P["atmosphere_0"], P["atmosphere_1"], P["atmosphere_2"]])
    speed = X["speed"]
    q = aerodynamics.dynamic_pressure(rho, speed)
    mu_p = P["roll_inertia"] / P["transverse_inertia"] * P["roll_rate"]
    omega2 = aerodynamics.pitch_frequency_squared(rho, speed, P["normal_force_slope"],
                                                  P["reference_area"], P["static_margin"],
                                                  P["transverse_inertia"])
    nu = P["damping_enabled"] * aerodynamics.damping_rate(
        rho, speed, P["mass"], P["reference_area"], P["reference_diameter"],
        P["transverse_inertia"], P["normal_force_slope"], P["pitch_damping_sum"])
    zr, zi, zr_dot, zi_dot = X["zeta_re"], X["zeta_im"], X["zeta_re_rate"], X["zeta_im_rate"]
    body = ca.vertcat(*(X[name] for name in BODY_DIRECTION_STATES))
    sin2 = zr**2 + zi**2
    cos_theta = ca.sqrt(1 - sin2)
    axis = ca.vertcat(cos_theta, zr, zi)
    axis_rate = ca.vertcat(-(zr * zr_dot + zi * zi_dot) / cos_theta, zr_dot, zi_dot)
    velocity_direction = ca.DM([1, 0, 0])
    aero = aerodynamic_axis(axis, body, P["trim_angle"])
    accel = angular_motion.axis_acceleration(
        axis, axis_rate, trim_moment_direction(axis, aero, velocity_direction), omega2, nu, mu_p)
    body_dot = ca.vertsplit(body_direction_rate(axis, axis_rate, body, P["roll_rate"]))
    # The forces follow the geometric axis: L e^{iψ} = (C_L / sin θ) q S ζ (Eq. 24).
    lift_over_sin = aerodynamics.lift_coefficient_per_sin(
        cos_theta, P["normal_force_slope"], P["axial_force_coefficient"]) * q * P["reference_area"]
    drag = aerodynamics.drag_coefficient(cos_theta, ca.sqrt(sin2), P["normal_force_slope"],
                                         P["axial_force_coefficient"]) * q * P["reference_area"]
    rates = {
        "time": 1, "speed": -drag / P["mass"] + P["gravity"] * ca.sin(P["flight_path_angle"]),
        "zeta_re": zr_dot, "zeta_im": zi_dot, "zeta_re_rate": accel[1], "zeta_im_rate": accel[2],
        **dict(zip(BODY_DIRECTION_STATES, body_dot, strict=True)),
        # Eq. 1: dV/dt = −(i/m) L e^{iψ}.
        "v": lift_over_sin * zi / P["mass"], "w": -lift_over_sin * zr / P["mass"],
    }
    return ca.vertcat(*(rates[name] for name in TRIM_STATE_NAMES))


@dataclass(frozen=True)
class TrimModel:
    """The straight-path model with a body-fixed trim (see the module docstring).

    Attributes
    ----------
    atmosphere : str
    rhs : casadi.Function
        ``(x, p, sigma) -> dx/dσ`` in scaled states (:data:`TRIM_STATES`).
    time_rhs : casadi.Function
        ``(x, p, h) -> dx/dt`` in physical states.
    """

    atmosphere: str
    rhs: ca.Function
    time_rhs: ca.Function


@functools.lru_cache(maxsize=None)
def trim_model(atmosphere: str = "us76") -> TrimModel:
    """The CasADi trim model for an atmosphere kind, built once and cached."""
    nx = len(TRIM_STATES)
    scale = ca.DM(TRIM_STATE_SCALE)
    xs, xp = ca.SX.sym("x", nx), ca.SX.sym("x_phys", nx)
    p = ca.SX.sym("p", len(TRIM_PARAMETERS))
    h, sigma = ca.SX.sym("h"), ca.SX.sym("sigma")
    time_rhs = ca.Function("trim_dxdt", [xp, p, h], [_trim_time_derivatives(atmosphere, xp, p, h)],
                           ["x", "p", "h"], ["xdot"])
    P = dict(zip(TRIM_PARAMETERS, ca.vertsplit(p), strict=True))
    dxdsigma = straight_path.straight_path_sigma_derivatives(
        time_rhs, xs, p, sigma, scale, P["entry_altitude"], P["altitude_drop"],
        P["flight_path_angle"])
    rhs = ca.Function("trim_rhs", [xs, p, sigma], [dxdsigma], ["x", "p", "sigma"], ["dxdsigma"])
    return TrimModel(atmosphere, rhs, time_rhs)


@functools.lru_cache(maxsize=32)
def trim_integrator(atmosphere: str, grid: tuple, rtol: float, atol: float,
                    max_steps: int) -> ca.Function:
    """A CVODES integrator of the trim model from σ = 0 with outputs at ``grid``, cached.

    ``grid`` holds the output values of σ = (h_0 − h)/(h_0 − h_stop), increasing
    in (0, 1] or starting at 0.

    Parameters
    ----------
    atmosphere : {"us76", "exponential"}
        Atmosphere structure.
    grid : tuple of float
        Output values of σ [-] (a tuple, so that it can be a cache key).
    rtol, atol : float
        CVODES relative and absolute tolerances on the scaled states
        (:data:`TRIM_STATES`).
    max_steps : int
        CVODES step budget between two outputs.

    Returns
    -------
    casadi.Function
        ``integrator(x0=x0_scaled, p=parameters)`` whose ``xf`` has one column
        per value of ``grid``.
    """
    model = trim_model(atmosphere)
    x = ca.SX.sym("x", len(TRIM_STATES))
    p = ca.SX.sym("p", len(TRIM_PARAMETERS))
    sigma = ca.SX.sym("sigma")
    dae = {"x": x, "p": p, "t": sigma, "ode": model.rhs(x, p, sigma)}
    # Adams/functional, as the core model: the motion is oscillatory, not stiff.
    options = {"reltol": rtol, "abstol": atol, "max_num_steps": max_steps,
               "linear_multistep_method": "adams", "nonlinear_solver_iteration": "functional",
               "disable_internal_warnings": True}
    return ca.integrator(f"trim_{atmosphere}", "cvodes", dae, 0.0, list(grid), options)


# --- parameters of a case -----------------------------------------------------------------


def trim_parameters(case, trim_angle: float) -> np.ndarray:
    """The parameter vector (:data:`TRIM_PARAMETERS`) of a case with trim angle θ_T [rad].

    Parameters
    ----------
    case : Case
        The vehicle, entry and atmosphere.
    trim_angle : float
        θ_T [rad].

    Returns
    -------
    ndarray
        :func:`rvcomp.models.parameters.case_parameters` followed by θ_T, SI.
    """
    return np.concatenate([parameters.case_parameters(case), [float(trim_angle)]])


def check_trim(trim_angle: float, trim_orientation: float = 0.0) -> None:
    """Raise :class:`CaseError` for a trim angle outside [0, 30) deg or a non-finite plane.

    Parameters
    ----------
    trim_angle : float
        θ_T [rad].
    trim_orientation : float
        Initial roll angle φ_T of the trim plane [rad].
    """
    if not (math.isfinite(trim_angle) and 0 <= trim_angle < math.radians(30)):
        raise CaseError("trim_angle", f"{math.degrees(trim_angle):g} deg",
                        "must be in [0, 30) deg (a body-fixed trim of a few degrees at most)")
    if not math.isfinite(trim_orientation):
        raise CaseError("trim_orientation", trim_orientation, "must be finite")
