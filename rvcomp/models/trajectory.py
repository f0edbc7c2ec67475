"""The trajectory from atmospheric entry to impact, in three dimensions, and the miss.

The vehicle is a point mass carrying the spinning axis of the core model: its
unit axis n moves under the static and damping moments and the gyroscopic
coupling of its roll rate (the vector form of Eqs. 2-5,
:func:`rvcomp.models.angular_motion.axis_acceleration`), while its centre of mass moves
under gravity and the aerodynamic force of that axis,

    F = q S [(C_Nα cos θ − C_A) n⊥ − (C_A cos θ + C_Nα sin²θ) û],

with n⊥ = n − (n·û) û: the lift L = C_L q S of Eq. 24 along the component of
the axis normal to the velocity (the physical direction of the lift vector,
which the paper's e^{iψ} carries in the cross plane) and the drag along −û.
Nothing is linearised: the velocity frame turns as the lift and gravity turn
the velocity, and the axis follows the velocity as a gyroscope would. That
turning of the velocity toward the axis is the C_Nα part of the damping rate
of Eq. B2, so with pitch damping enabled only the moment part of Eq. B2,
−(ρ u S d²/4I)(C_mq + C_mα̇), enters the axis equation. Without pitch damping
the angle of attack still converges somewhat faster than Eq. 10 says, through
that lift-induced damping, which the straight-path model leaves out.

Earth models (:class:`Earth`): ``"flat"`` (uniform gravity g_0) and
``"spherical"`` (inverse-square gravity μ/r² with μ = g_0 R²), both
non-rotating. The frames, the reference direction of the misalignment plane
and the mapping of the paper's V = v + i w onto them are stated in
``docs/frames.md`` and below.

Frames and conventions
----------------------
Ground frame G: origin on the ground directly below the entry point, x
downrange (horizontal, along the reference heading χ = 0), y crossrange to the
right, z down (right-handed). The spherical model puts the Earth's centre at
z = R + h_0 below the entry point; its downrange is the great-circle arc along
the reference ground track, R atan2(r_x, −r_z), and its crossrange the arc
distance from that track, R asin(r_y / |r|), both from the centre.

Entry velocity: u_0 (cos γ cos χ, cos γ sin χ, sin γ) in G, with γ below the
horizontal and χ to the right of downrange.

Cross plane at entry: e_2 = (sin γ cos χ, sin γ sin χ, −cos γ) is the
direction in the vertical plane normal to the velocity pointing up (a lift
along e_2 makes the path shallower), e_3 = û × e_2 = (−sin χ, cos χ, 0) points
to the right. The misalignment orientation ψ(0) is measured from e_2 toward
e_3, so the entry axis is

    n_0 = cos θ_0 û + sin θ_0 (cos ψ_0 e_2 + sin ψ_0 e_3),

which is the straight-path model's ζ = sin θ e^{iψ} with (e_2, e_3) as its
real and imaginary axes (:mod:`rvcomp.models.straight_path` uses the same right-handed
(û, e_2, e_3)). A transverse velocity change ΔV_phys = Δv·e_2 + i Δv·e_3 is
related to the paper's V by V = −i ΔV_phys (the −i of Eq. 1): v is the
crossrange (rightward) component and w is minus the upward one. The paper's
V̄ < 0 for p > 0 is therefore a deflection to the left when ψ_0 = 0: the
deflection leads the misalignment plane by 90 deg in the sense of the
negative precession (ψ decreasing for p > 0).

Entry angular rates: with ``"zero-coning"`` the axis is at rest in inertial
space (no exoatmospheric coning); ``"symmetric-coning"`` cones about the
entry velocity at ψ̇ = μ p / cos θ_0; ``"rates"`` adds the given θ̇, ψ̇ about
the entry velocity. The slow turn of the velocity under gravity (g cos γ / u,
about 1e-3 rad/s) is not added to the entry rates.

Integration
-----------
Impact at the impact altitude (0 by default) is a fixed-end problem in the
normalised altitude drop σ = (h_0 − h)/(h_0 − h_impact) ∈ [0, 1]: the
density is evaluated at the exact altitude of σ, time is a state, and
d/dσ = (h_0 − h_impact)/(−ḣ) d/dt with ḣ = up · v. This needs ḣ < 0 from
entry to impact, true of ballistic re-entry; a climbing or skipping path is
reported as a :class:`~rvcomp.errors.SolverError`. One CVODES integrator per
structure (Earth model, atmosphere kind, integrator settings) is built, cached
and reused for every case, so CasADi supplies exact forward sensitivities of
the impact point through it (:func:`impact_function`,
:func:`miss_jacobian_function`).

Batched impact points (for Monte Carlo studies)
-----------------------------------------------
:func:`impact_function` returns a cached ``casadi.Function`` mapping one
parameter vector (:data:`TRAJECTORY_PARAMETERS`, SI) to the impact point;
``impact_function(...).map(N, "thread", workers)`` evaluates N columns at once
in parallel, and :func:`impact_points` wraps that for an (N, n_p) array.
:func:`trajectory_parameters` builds the vector of a case.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..caching import built_once
from ..errors import CaseError, SolverError
from . import aerodynamics, angular_motion, parameters
from .earth import (
    EARTH_MODELS,
    Earth,
    entry_frame,
    entry_position,
    ground_point,
    local_up_and_gravity,
)
from .integration import DEFAULT_INTEGRATOR, IntegratorSettings, build_integrator

__all__ = ["TRAJECTORY_PARAMETERS", "PARAMETER_UNITS", "STATES", "STATE_SCALE", "state_slice",
           "MINIMUM_DESCENT_RATE", "SENSITIVITY_PARAMETERS", "parameter_index",
           "trajectory_parameters", "TrajectoryModel", "trajectory_model",
           "trajectory_integrator", "IMPACT_OUTPUTS", "impact_function", "nominal_parameters",
           "miss_function", "miss_jacobian_function", "mapped_impact_function",
           "mapped_miss_function", "check_descent", "refuse_ascent", "DESCENT_HINT"]

#: Names of the entries of the trajectory parameter vector, in order (SI).
TRAJECTORY_PARAMETERS = (
    "mass", "roll_inertia", "transverse_inertia", "static_margin", "reference_area",
    "reference_diameter", "axial_force_coefficient", "normal_force_slope", "pitch_damping_sum",
    "damping_enabled",
    "entry_altitude", "speed", "flight_path_angle", "heading", "roll_rate", "angle_of_attack",
    "misalignment_orientation", "pitch_rate", "precession_rate", "symmetric_coning",
    "impact_altitude", "surface_gravity", "earth_radius",
    "atmosphere_0", "atmosphere_1", "atmosphere_2",
)

#: SI unit of each trajectory parameter, for reports.
PARAMETER_UNITS = {
    "mass": "kg", "roll_inertia": "kg m^2", "transverse_inertia": "kg m^2",
    "static_margin": "m", "reference_area": "m^2", "reference_diameter": "m",
    "axial_force_coefficient": "1", "normal_force_slope": "1/rad", "pitch_damping_sum": "1/rad",
    "damping_enabled": "1", "entry_altitude": "m", "speed": "m/s", "flight_path_angle": "rad",
    "heading": "rad", "roll_rate": "rad/s", "angle_of_attack": "rad",
    "misalignment_orientation": "rad", "pitch_rate": "rad/s", "precession_rate": "rad/s",
    "symmetric_coning": "1", "impact_altitude": "m", "surface_gravity": "m/s^2",
    "earth_radius": "m", "atmosphere_0": "-", "atmosphere_1": "-", "atmosphere_2": "-",
}

#: States (physical = scale × scaled): time, displacement from the entry point in G,
#: inertial velocity in G, unit axis n and its rate ṅ, and the ascent measure
#: ∫ max(0, ḣ + ḣ_min) dσ [m/s], exactly zero while the path descends faster than
#: :data:`MINIMUM_DESCENT_RATE`.
STATES = (("time", 10.0),
          ("x", 1e5), ("y", 1e5), ("z", 1e5),
          ("vx", 1e3), ("vy", 1e3), ("vz", 1e3),
          ("nx", 1.0), ("ny", 1.0), ("nz", 1.0),
          ("nx_rate", 1.0), ("ny_rate", 1.0), ("nz_rate", 1.0),
          ("ascent", 1.0))
STATE_SCALE = np.array([scale for _, scale in STATES])

#: ḣ_min [m/s]: the slowest descent the altitude-as-independent-variable form accepts.
#: Below it (a climbing or skipping path) dt/dσ is held finite, the ascent measure grows, and
#: the result is refused with a SolverError instead of CVODES grinding to a failure.
MINIMUM_DESCENT_RATE = 1.0

#: The parameters the miss is differentiated with respect to by default.
SENSITIVITY_PARAMETERS = ("angle_of_attack", "misalignment_orientation", "roll_rate",
                          "static_margin", "speed", "flight_path_angle")


def parameter_index(name: str) -> int:
    """Position of ``name`` in :data:`TRAJECTORY_PARAMETERS`."""
    try:
        return TRAJECTORY_PARAMETERS.index(name)
    except ValueError:
        raise ValueError(f"unknown trajectory parameter {name!r}; known: "
                         f"{', '.join(TRAJECTORY_PARAMETERS)}") from None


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


_STATE_SLICES = {"time": slice(0, 1), "position": slice(1, 4), "velocity": slice(4, 7),
                 "axis": slice(7, 10), "axis_rate": slice(10, 13), "ascent": slice(13, 14)}
_TIME, _POSITION, _VELOCITY = _STATE_SLICES["time"], _STATE_SLICES["position"], _STATE_SLICES["velocity"]
_AXIS, _AXIS_RATE, _ASCENT = _STATE_SLICES["axis"], _STATE_SLICES["axis_rate"], _STATE_SLICES["ascent"]

#: The hint of a trajectory integration that fails without a CVODES flag that says why.
DESCENT_HINT = ("the altitude must decrease monotonically from entry to impact (it is the "
                "independent variable); a climbing or skipping path, or too tight tolerances, "
                "stop the integration")


def trajectory_parameters(case, earth: Earth = Earth(), *, heading: float = 0.0,
                          impact_altitude: float = 0.0) -> np.ndarray:
    """The trajectory parameter vector (:data:`TRAJECTORY_PARAMETERS`) of a case, SI.

    Parameters
    ----------
    case : Case
    earth : Earth
    heading : float
        Entry heading χ [rad] to the right of the downrange axis.
    impact_altitude : float
        Altitude of the ground at impact [m], below the entry altitude.
    """
    v, e = case.vehicle, case.entry
    if not (math.isfinite(impact_altitude) and 0 <= impact_altitude < e.altitude):
        raise CaseError("targeting.impact_altitude", impact_altitude,
                        f"must be >= 0 and below the entry altitude ({e.altitude:g} m)")
    if not case.atmosphere.covers(impact_altitude):
        raise CaseError("targeting.impact_altitude", impact_altitude,
                        "lies outside the atmosphere model")
    pitch_rate = e.pitch_rate if e.motion == "rates" else 0.0
    precession_rate = e.precession_rate if e.motion == "rates" else 0.0
    return np.array([
        v.mass, v.roll_inertia, v.transverse_inertia, v.static_margin, v.reference_area,
        v.reference_diameter, v.axial_force_coefficient, v.normal_force_slope,
        v.pitch_damping_sum, float(v.damping_enabled),
        e.altitude, e.speed, e.flight_path_angle, heading, e.roll_rate, e.angle_of_attack,
        e.misalignment_orientation, pitch_rate, precession_rate,
        float(e.motion == "symmetric-coning"),
        impact_altitude, earth.surface_gravity, earth.radius,
        *parameters.atmosphere_parameters(case.atmosphere),
    ], dtype=float)


# --- the model --------------------------------------------------------------------------


def _entry_state(p):
    """Physical initial state (:data:`STATES`) from the parameter vector ``p``."""
    P = dict(zip(TRAJECTORY_PARAMETERS, ca.vertsplit(p)))
    u_hat, e_up, e_right = entry_frame(P["flight_path_angle"], P["heading"])
    theta, psi = P["angle_of_attack"], P["misalignment_orientation"]
    e_psi = ca.cos(psi) * e_up + ca.sin(psi) * e_right
    e_psi_normal = -ca.sin(psi) * e_up + ca.cos(psi) * e_right
    axis = ca.cos(theta) * u_hat + ca.sin(theta) * e_psi
    mu_p = P["roll_inertia"] / P["transverse_inertia"] * P["roll_rate"]
    psi_rate = P["precession_rate"] + P["symmetric_coning"] * mu_p / ca.cos(theta)
    axis_rate = (P["pitch_rate"] * (-ca.sin(theta) * u_hat + ca.cos(theta) * e_psi)
                 + psi_rate * ca.sin(theta) * e_psi_normal)
    # time, position (the entry point), velocity, axis, axis rate, ascent measure
    return ca.vertcat(0, 0, 0, 0, P["speed"] * u_hat, axis, axis_rate, 0)


def _time_derivatives(earth_model: str, atmosphere: str, x, p, altitude):
    """dx/dt (physical states) and ḣ at ``altitude``."""
    P = dict(zip(TRAJECTORY_PARAMETERS, ca.vertsplit(p)))
    displacement, velocity = x[_POSITION], x[_VELOCITY]
    axis, axis_rate = x[_AXIS], x[_AXIS_RATE]
    up, gravity = local_up_and_gravity(earth_model, entry_position(earth_model, P) + displacement,
                                       P)
    rho = parameters.symbolic_density(atmosphere, altitude,
                                    [P["atmosphere_0"], P["atmosphere_1"], P["atmosphere_2"]])
    speed = ca.norm_2(velocity)
    u_hat = velocity / speed
    q = aerodynamics.dynamic_pressure(rho, speed)
    area, cna, ca_ = P["reference_area"], P["normal_force_slope"], P["axial_force_coefficient"]
    cos_theta = ca.dot(axis, u_hat)
    axis_normal = axis - cos_theta * u_hat
    sin_theta_sq = ca.dot(axis_normal, axis_normal)
    # Lift along n⊥ with C_L / sin θ (Eq. 24); drag C_A cos θ + C_N sin θ along −û, written
    # with sin²θ = |n⊥|² so that θ = 0 is regular.
    force = q * area * (aerodynamics.lift_coefficient_per_sin(cos_theta, cna, ca_) * axis_normal
                        - (ca_ * cos_theta + cna * sin_theta_sq) * u_hat)
    mu_p = P["roll_inertia"] / P["transverse_inertia"] * P["roll_rate"]
    omega2 = aerodynamics.pitch_frequency_squared(rho, speed, cna, area, P["static_margin"],
                                              P["transverse_inertia"])
    # Only the moment part of Eq. B2: its C_Nα part is the velocity turning toward the axis
    # under the lift, which this model integrates itself.
    nu = P["damping_enabled"] * aerodynamics.damping_rate(
        rho, speed, P["mass"], area, P["reference_diameter"], P["transverse_inertia"], 0.0,
        P["pitch_damping_sum"])
    axis_accel = angular_motion.axis_acceleration(axis, axis_rate, u_hat, omega2, nu, mu_p)
    xdot = ca.vertcat(1, velocity, force / P["mass"] + gravity, axis_rate, axis_accel)
    return xdot, ca.dot(up, velocity)


@dataclass(frozen=True)
class TrajectoryModel:
    """The CasADi functions of one model structure.

    Attributes
    ----------
    earth, atmosphere : str
        Earth model and atmosphere kind.
    rhs : casadi.Function
        ``(x, p, sigma) -> dx/dσ`` in scaled states.
    time_rhs : casadi.Function
        ``(x, p, h) -> (dx/dt, ḣ)`` in physical states at altitude h (dx/dt of
        the 13 motion states, without the ascent measure).
    entry_state : casadi.Function
        ``p -> x_0`` (physical).
    ground_point : casadi.Function
        ``(x, p) -> (downrange, crossrange)`` [m].
    descent_rate : casadi.Function
        ``(x, p) -> ḣ`` [m/s] (negative while descending).
    """

    earth: str
    atmosphere: str
    rhs: ca.Function
    time_rhs: ca.Function
    entry_state: ca.Function
    ground_point: ca.Function
    descent_rate: ca.Function


@built_once(maxsize=None)
def trajectory_model(earth: str = "flat", atmosphere: str = "us76") -> TrajectoryModel:
    """The 3-D entry-to-impact model of a structure, built once and cached.

    Parameters
    ----------
    earth : {"flat", "spherical"}
        Earth model (:class:`Earth`).
    atmosphere : {"us76", "exponential"}
        Atmosphere structure.

    Returns
    -------
    TrajectoryModel
        The right-hand sides in σ and in time, the entry state, the ground
        point and the descent rate, as CasADi Functions of the SI parameter
        vector (:data:`TRAJECTORY_PARAMETERS`).
    """
    if earth not in EARTH_MODELS:
        raise ValueError(f"earth must be 'flat' or 'spherical', got {earth!r}")
    nx, npar = len(STATES), len(TRAJECTORY_PARAMETERS)
    xp, xs = ca.SX.sym("x", nx), ca.SX.sym("x_scaled", nx)
    p, h, sigma = ca.SX.sym("p", npar), ca.SX.sym("h"), ca.SX.sym("sigma")
    xdot, hdot = _time_derivatives(earth, atmosphere, xp, p, h)
    time_rhs = ca.Function("trajectory_dxdt", [xp, p, h], [xdot, hdot], ["x", "p", "h"],
                           ["xdot", "hdot"])
    P = dict(zip(TRAJECTORY_PARAMETERS, ca.vertsplit(p)))
    drop = P["entry_altitude"] - P["impact_altitude"]
    scale = ca.DM(STATE_SCALE)
    xdot_s, hdot_s = time_rhs(scale * xs, p, P["entry_altitude"] - sigma * drop)
    # d/dσ = (dt/dσ) d/dt, dt/dσ = Δh / (−ḣ); both max() are inactive on a valid path.
    descent = ca.fmax(-hdot_s, MINIMUM_DESCENT_RATE)
    ascent = ca.fmax(hdot_s + MINIMUM_DESCENT_RATE, 0)
    rhs = ca.Function("trajectory_rhs", [xs, p, sigma],
                      [ca.vertcat(xdot_s * (drop / descent), ascent) / scale],
                      ["x", "p", "sigma"], ["dxdsigma"])
    entry_state = ca.Function("entry_state", [p], [_entry_state(p)], ["p"], ["x0"])
    ground = ca.Function("ground_point", [xp, p], [ground_point(earth, xp[_POSITION], P)],
                         ["x", "p"], ["ground"])
    up, _ = local_up_and_gravity(earth, entry_position(earth, P) + xp[_POSITION], P)
    descent_rate = ca.Function("descent_rate", [xp, p], [ca.dot(up, xp[_VELOCITY])],
                               ["x", "p"], ["hdot"])
    return TrajectoryModel(earth, atmosphere, rhs, time_rhs, entry_state, ground, descent_rate)


@built_once(maxsize=64)
def trajectory_integrator(earth: str, atmosphere: str, settings: IntegratorSettings,
                          output_points: int = 2) -> ca.Function:
    """A CVODES integrator over σ ∈ [0, 1] with ``output_points`` uniform outputs, cached.

    ``output_points = 2`` gives entry and impact only (what :func:`impact_function`
    uses). The returned ``xf`` holds the scaled states, one column per output
    after the first (σ > 0).

    Parameters
    ----------
    earth : {"flat", "spherical"}
        Earth model.
    atmosphere : {"us76", "exponential"}
        Atmosphere structure.
    settings : IntegratorSettings
        CVODES method, tolerances, step budget and JIT.
    output_points : int
        Number of uniformly spaced points in σ, entry included, ≥ 2.

    Returns
    -------
    casadi.Function
        ``integrator(x0=x0_scaled, p=parameters)``; physical states are
        :data:`STATE_SCALE` times the scaled ones (SI).
    """
    if output_points < 2:
        raise ValueError("output_points must be >= 2")
    model = trajectory_model(earth, atmosphere)
    x = ca.SX.sym("x", len(STATES))
    p = ca.SX.sym("p", len(TRAJECTORY_PARAMETERS))
    sigma = ca.SX.sym("sigma")
    dae = {"x": x, "p": p, "t": sigma, "ode": model.rhs(x, p, sigma)}
    grid = np.linspace(0.0, 1.0, output_points)[1:]
    name = f"trajectory_{earth}_{atmosphere}_{settings.method}"
    return build_integrator(name, dae, grid.tolist(), settings)


#: Outputs of :func:`impact_function`, in order.
IMPACT_OUTPUTS = ("impact", "time_of_flight", "impact_speed", "impact_descent_rate",
                  "ascent", "final_state")


@built_once(maxsize=64)
def impact_function(earth: str = "flat", atmosphere: str = "us76",
                    settings: IntegratorSettings = DEFAULT_INTEGRATOR) -> ca.Function:
    """The impact point of a parameter vector, as a cached CasADi Function.

    ``impact(p)`` integrates from entry (σ = 0) to impact (σ = 1) with CVODES.
    Its derivatives (``jacobian()``, ``forward``) are the exact forward
    sensitivities CVODES computes through the same integration; the Function
    prefers forward mode (``ad_weight = 0``), the cheap one for a few
    parameters. ``impact_function(...).map(N, "thread", workers)`` evaluates
    N parameter columns at once.

    Parameters
    ----------
    earth : {"flat", "spherical"}
    atmosphere : {"us76", "exponential"}
    settings : IntegratorSettings

    Returns
    -------
    casadi.Function
        Input ``p`` (:data:`TRAJECTORY_PARAMETERS`, SI); outputs ``impact``
        (downrange, crossrange) [m], ``time_of_flight`` [s], ``impact_speed``
        [m/s], ``impact_descent_rate`` ḣ [m/s] (negative), ``ascent`` (the
        ascent measure of :data:`STATES`: 0 unless the path failed to descend,
        see :func:`check_descent`), ``final_state`` (:data:`STATES`, physical).
    """
    model = trajectory_model(earth, atmosphere)
    integrator = trajectory_integrator(earth, atmosphere, settings, 2)
    p = ca.MX.sym("p", len(TRAJECTORY_PARAMETERS))
    scale = ca.DM(STATE_SCALE)
    xf = scale * integrator(x0=model.entry_state(p) / scale, p=p)["xf"]
    return ca.Function(
        "impact", [p],
        [model.ground_point(xf, p), xf[_TIME], ca.norm_2(xf[_VELOCITY]),
         model.descent_rate(xf, p), xf[_ASCENT], xf],
        ["p"], list(IMPACT_OUTPUTS), {"ad_weight": 0, "ad_weight_sp": 0})


def nominal_parameters(p):
    """The same parameters with no misalignment (θ_0 = 0): works on arrays and CasADi MX."""
    k = parameter_index("angle_of_attack")
    if isinstance(p, np.ndarray):
        q = np.array(p, dtype=float, copy=True)
        q[k, ...] = 0.0
        return q
    return ca.vertcat(p[:k], 0, p[k + 1:])


@built_once(maxsize=64)
def miss_function(earth: str = "flat", atmosphere: str = "us76",
                  settings: IntegratorSettings = DEFAULT_INTEGRATOR) -> ca.Function:
    """``p -> (miss, impact, nominal_impact, ascent)``: the misaligned impact minus the
    θ_0 = 0 one.

    Both impacts come from the same entry state; the nominal one has θ_0 = 0
    (and so no lift but the small trim that follows the gravity turn).
    ``ascent`` is the sum of both paths' ascent measures (zero for valid
    paths, see :func:`check_descent`).

    Parameters
    ----------
    earth : {"flat", "spherical"}
        Earth model.
    atmosphere : {"us76", "exponential"}
        Atmosphere structure.
    settings : IntegratorSettings
        The integrator of both impacts.

    Returns
    -------
    casadi.Function
        Input ``p`` (:data:`TRAJECTORY_PARAMETERS`, SI); outputs ``miss``,
        ``impact`` and ``nominal_impact`` as (downrange, crossrange) [m] and
        ``ascent`` [m/s].
    """
    impact = impact_function(earth, atmosphere, settings)
    p = ca.MX.sym("p", len(TRAJECTORY_PARAMETERS))
    actual = impact(p=p)
    nominal = impact(p=nominal_parameters(p))
    return ca.Function("miss", [p], [actual["impact"] - nominal["impact"], actual["impact"],
                                     nominal["impact"], actual["ascent"] + nominal["ascent"]],
                       ["p"], ["miss", "impact", "nominal_impact", "ascent"],
                       {"ad_weight": 0, "ad_weight_sp": 0})


@built_once(maxsize=64)
def miss_jacobian_function(earth: str, atmosphere: str, settings: IntegratorSettings,
                           wrt: tuple) -> ca.Function:
    """``p -> (miss, d miss / d p[wrt])``, the Jacobian by forward sensitivities, cached.

    Parameters
    ----------
    earth : {"flat", "spherical"}
        Earth model.
    atmosphere : {"us76", "exponential"}
        Atmosphere structure.
    settings : IntegratorSettings
        The integrator (it also controls the sensitivities' error).
    wrt : tuple of str
        Names from :data:`TRAJECTORY_PARAMETERS` differentiated with respect to.

    Returns
    -------
    casadi.Function
        Inputs ``p`` (SI) and ``offset`` (added to ``p[wrt]``, SI; zero for the
        Jacobian at ``p``); outputs ``miss`` (downrange, crossrange) [m] and
        ``jacobian``, shape (2, len(wrt)) [m per SI unit of each parameter].
    """
    miss = miss_function(earth, atmosphere, settings)
    p = ca.MX.sym("p", len(TRAJECTORY_PARAMETERS))
    z = ca.MX.sym("z", len(wrt))
    selector = np.zeros((len(TRAJECTORY_PARAMETERS), len(wrt)))
    for j, name in enumerate(wrt):
        selector[parameter_index(name), j] = 1.0
    m = miss(p + ca.mtimes(ca.DM(selector), z))[0]
    return ca.Function("miss_jacobian", [p, z], [m, ca.jacobian(m, z)], ["p", "offset"],
                       ["miss", "jacobian"])


@built_once(maxsize=32)
def mapped_impact_function(earth: str, atmosphere: str, settings: IntegratorSettings, count: int,
                           workers: int = 2) -> ca.Function:
    """``impact_function(...).map(count, "thread", workers)``, cached.

    Parameters
    ----------
    earth, atmosphere : str
        Model structure (see :func:`impact_function`).
    settings : IntegratorSettings
        CVODES settings.
    count : int
        Number of parameter columns evaluated per call.
    workers : int
        Threads.

    Returns
    -------
    casadi.Function
        :func:`impact_function` on a (len(TRAJECTORY_PARAMETERS), count) matrix.
    """
    return impact_function(earth, atmosphere, settings).map(count, "thread", workers)


@built_once(maxsize=32)
def mapped_miss_function(earth: str, atmosphere: str, settings: IntegratorSettings, count: int,
                         workers: int = 2) -> ca.Function:
    """``miss_function(...).map(count, "thread", workers)``, cached.

    Parameters
    ----------
    earth, atmosphere : str
        Model structure (see :func:`miss_function`).
    settings : IntegratorSettings
        CVODES settings.
    count : int
        Number of parameter columns evaluated per call.
    workers : int
        Threads.

    Returns
    -------
    casadi.Function
        :func:`miss_function` on a (len(TRAJECTORY_PARAMETERS), count) matrix.
    """
    return miss_function(earth, atmosphere, settings).map(count, "thread", workers)


def check_descent(out, what: str) -> None:
    """Refuse an :func:`impact_function` result whose path did not descend all the way.

    Parameters
    ----------
    out : sequence
        The outputs of an impact Function call (mapped or not), in the order
        of :data:`IMPACT_OUTPUTS`.
    what : str
        What was being computed, for the message.

    Raises
    ------
    SolverError
        If a state is not finite, or the ascent measure is not zero (the
        descent rate fell below :data:`MINIMUM_DESCENT_RATE` somewhere).
    """
    values = {name: np.asarray(v, dtype=float) for name, v in zip(IMPACT_OUTPUTS, out)}
    if not all(np.all(np.isfinite(v)) for v in values.values()):
        raise SolverError("cvodes", what, "non-finite state at impact")
    refuse_ascent(values["ascent"], what)


def refuse_ascent(ascent, what: str) -> None:
    """Raise a SolverError if any ascent measure (see :data:`STATES`) is not zero.

    Parameters
    ----------
    ascent : array_like
        Ascent measures [m/s], one per path.
    what : str
        What was being computed, for the message.

    Raises
    ------
    SolverError
        A measure is positive (the descent rate fell below
        :data:`MINIMUM_DESCENT_RATE`) or not finite.
    """
    ascent = np.atleast_1d(np.asarray(ascent, dtype=float)).ravel()
    if not np.all(np.isfinite(ascent)):
        raise SolverError("cvodes", what, "non-finite state at impact")
    if np.any(ascent > 0):
        k = int(np.argmax(ascent))
        raise SolverError(
            "cvodes", what,
            f"the path does not descend all the way to impact (entry {k}: the descent rate "
            f"fell below {MINIMUM_DESCENT_RATE:g} m/s)",
            "altitude is the independent variable and must decrease monotonically from entry "
            "to impact: a ballistic entry that neither climbs nor skips is required")
