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

Earth models (:class:`Earth`): ``"flat"`` (uniform gravity g_0),
``"spherical"`` (inverse-square gravity μ/r² with μ = g_0 R²), both
non-rotating, and ``"wgs84"`` (the WGS-84 ellipsoid with J2 or point-mass
gravity, rotating at ω_E or not, in an Earth-centred inertial frame that
coincides with ECEF at entry; the aerodynamics see the velocity relative to
the co-rotating air). Optional Mach tables replace the constant coefficients
and a wind moves the air (:mod:`rvcomp.models.trajectory_dynamics`). The
frames, the reference direction of the misalignment plane and the mapping of
the paper's V = v + i w onto them are stated in ``docs/frames.md`` and below.

Frames and conventions
----------------------
Ground frame G: origin on the ground directly below the entry point, x
downrange (horizontal, along the reference heading χ = 0), y crossrange to the
right, z down (right-handed). The spherical model puts the Earth's centre at
z = R + h_0 below the entry point; its downrange is the great-circle arc along
the reference ground track, R atan2(r_x, −r_z), and its crossrange the arc
distance from that track, R asin(r_y / |r|), both from the centre. On wgs84
the ground point is the east-north offset from the origin of a
:class:`~rvcomp.models.earth.GroundFrame` (the target) turned so that
downrange lies along the frame's azimuth (the nominal ground track at impact).

Entry velocity: u_0 (cos γ cos χ, cos γ sin χ, sin γ) in G, with γ below the
horizontal and χ to the right of downrange (wgs84: Earth-relative, γ below
the ellipsoid's tangent plane, χ the azimuth clockwise from north).

Cross plane at entry: e_2 = (sin γ cos χ, sin γ sin χ, −cos γ) is the
direction in the vertical plane normal to the velocity pointing up (a lift
along e_2 makes the path shallower), e_3 = û × e_2 = (−sin χ, cos χ, 0) points
to the right (wgs84: e_2 is the ellipsoid normal with its component along û
removed). The misalignment orientation ψ(0) is measured from e_2 toward
e_3, so the entry axis is

    n_0 = cos θ_0 û + sin θ_0 (cos ψ_0 e_2 + sin ψ_0 e_3),

which is the straight-path model's ζ = sin θ e^{iψ} with (e_2, e_3) as its
real and imaginary axes (:mod:`rvcomp.models.straight_path` uses the same right-handed
(û, e_2, e_3)). A transverse velocity change ΔV_phys = Δv·e_2 + i Δv·e_3 is
related to the paper's V by V = −i ΔV_phys (the −i of Eq. 1): v is the
crossrange (rightward) component and w is minus the upward one. The paper's
V̄ < 0 for p > 0 is therefore a deflection to the left when ψ_0 = 0: the
closed form's lead angle λ = −90 deg (docs/frames.md).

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
d/dσ = (h_0 − h_impact)/(−ḣ) d/dt with ḣ = up · v. On wgs84 h is the
geodetic height and "up" the ellipsoid's normal through the vehicle, which is
exactly the gradient of the geodetic height (h is the distance to the
ellipsoid along that normal), so ḣ = n̂ · v is the exact rate of the height
of the position: integrating dr/dσ = v dt/dσ keeps h(r(σ)) = h_0 − σ (h_0 −
h_impact) to the integration error, and σ = 1 is the impact height. The
height is invariant under rotation about the polar axis, so the same
expression holds in ECI and ECEF. This needs ḣ < 0 from
entry to impact, true of ballistic re-entry; a climbing or skipping path is
reported as a :class:`~rvcomp.errors.SolverError`. One CVODES integrator per
structure (:class:`~rvcomp.models.structure.TrajectoryStructure`: Earth model,
atmosphere kind, tables, wind, and the integrator settings) is built, cached
and reused for every case, so CasADi supplies exact forward sensitivities of
the impact point through it (:func:`impact_function`,
:func:`miss_jacobian_function`). Every builder takes ``earth`` as ``"flat"``
or ``"spherical"`` with an ``atmosphere`` kind, as it always has, or as a
whole :class:`~rvcomp.models.structure.TrajectoryStructure`
(:func:`~rvcomp.models.structure.model_structure` of a case).

Batched impact points (for Monte Carlo studies)
-----------------------------------------------
:func:`impact_function` returns a cached ``casadi.Function`` mapping one
parameter vector (:func:`~rvcomp.models.structure.parameter_names`, SI) to the impact point;
``impact_function(...).map(N, "thread", workers)`` evaluates N columns in one
call (serially by default: threads were measured no faster on two cores, and
worker processes are the parallel path), and :func:`impact_points` wraps that
for an (N, n_p) array.
:func:`trajectory_parameters` builds the vector of a case.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..caching import built_once
from ..errors import SolverError
from . import geodesy
from .earth import Earth, entry_position, ground_point, local_up_and_gravity
from .integration import DEFAULT_INTEGRATOR, IntegratorSettings, build_integrator
from .structure import (
    PARAMETER_UNITS,
    TRAJECTORY_PARAMETERS,
    TrajectoryStructure,
    as_structure,
    model_structure,
    parameter_index,
    parameter_names,
    trajectory_parameters,
)
from .trajectory_dynamics import (
    STATE_SCALE,
    STATES,
    air_velocity,
    derived_parameters,
    entry_state,
    named_parameters,
    rotation_rate,
    state_slice,
    time_derivatives,
)

__all__ = ["clear_caches", "TRAJECTORY_PARAMETERS", "PARAMETER_UNITS", "STATES",
           "STATE_SCALE", "state_slice",
           "MINIMUM_DESCENT_RATE", "SENSITIVITY_PARAMETERS", "parameter_index",
           "parameter_names", "trajectory_parameters", "TrajectoryStructure", "as_structure",
           "model_structure", "TrajectoryModel", "trajectory_model", "trajectory_integrator",
           "grid_integrator", "integration_statistics", "IMPACT_OUTPUTS", "impact_function",
           "nominal_parameters", "miss_function", "miss_jacobian_function",
           "mapped_impact_function", "mapped_miss_function", "check_descent", "refuse_ascent",
           "DESCENT_HINT", "SEGMENT_FIRST_STEP", "Earth"]

#: ḣ_min [m/s]: the slowest descent the altitude-as-independent-variable form accepts.
#: Below it (a climbing or skipping path) dt/dσ is held finite, the ascent measure grows, and
#: the result is refused with a SolverError instead of CVODES grinding to a failure.
MINIMUM_DESCENT_RATE = 1.0

#: The parameters the miss is differentiated with respect to by default.
SENSITIVITY_PARAMETERS = ("angle_of_attack", "misalignment_orientation", "roll_rate",
                          "static_margin", "speed", "flight_path_angle")

_TIME, _POSITION, _VELOCITY = state_slice("time"), state_slice("position"), state_slice("velocity")
_AXIS, _AXIS_RATE, _ASCENT = state_slice("axis"), state_slice("axis_rate"), state_slice("ascent")

#: The first step of each stretch between wind rows, as a fraction of its length (τ).
SEGMENT_FIRST_STEP = 1e-5

#: The hint of a trajectory integration that fails without a CVODES flag that says why.
DESCENT_HINT = ("the altitude must decrease monotonically from entry to impact (it is the "
                "independent variable); a climbing or skipping path, or too tight tolerances, "
                "stop the integration")


@dataclass(frozen=True)
class TrajectoryModel:
    """The CasADi functions of one model structure.

    Attributes
    ----------
    earth, atmosphere : str
        Earth model and atmosphere kind.
    rhs : casadi.Function
        ``(x, p, sigma) -> dx/dσ`` in scaled states; on wgs84 ``p`` is followed
        by the derived parameters (:func:`~rvcomp.models.trajectory_dynamics.derived_parameters`),
        as the integrators pass it.
    time_rhs : casadi.Function
        ``(x, p, h) -> (dx/dt, ḣ)`` in physical states at altitude h (dx/dt of
        the 13 motion states, without the ascent measure).
    entry_state : casadi.Function
        ``p -> x_0`` (physical).
    ground_point : casadi.Function
        ``(x, p) -> (downrange, crossrange)`` [m].
    descent_rate : casadi.Function
        ``(x, p) -> ḣ`` [m/s] (negative while descending).
    structure : TrajectoryStructure
        What the model was built for.
    earth_velocity : casadi.Function
        ``(x, p) -> v − ω_E × r`` [m/s], the Earth-relative velocity in the
        integration frame (the inertial one on flat and spherical Earths).
    air_velocity : casadi.Function
        ``(x, p, h) -> v_air`` [m/s], the velocity through the air at altitude h.
    geodetic_point : casadi.Function or None
        wgs84: ``(x, p) -> (φ, λ, h)`` [rad, rad, m] of the position in ECEF
        (Heikkinen's exact conversion); None on the other Earths.
    local_up : casadi.Function
        ``(x, p) -> up`` [-], the local vertical at the position, in the
        integration frame (wgs84: the ellipsoid's normal).
    """

    earth: str
    atmosphere: str
    rhs: ca.Function
    time_rhs: ca.Function
    entry_state: ca.Function
    ground_point: ca.Function
    descent_rate: ca.Function
    structure: TrajectoryStructure = None
    earth_velocity: ca.Function = None
    air_velocity: ca.Function = None
    geodetic_point: ca.Function = None
    local_up: ca.Function = None


def trajectory_model(earth="flat", atmosphere: str | None = "us76") -> TrajectoryModel:
    """The 3-D entry-to-impact model of a structure, built once and cached.

    Parameters
    ----------
    earth : {"flat", "spherical"} or TrajectoryStructure
        Earth model (:class:`Earth`), or a whole structure
        (:func:`~rvcomp.models.structure.model_structure`).
    atmosphere : {"us76", "exponential"}, optional
        Atmosphere structure (ignored with a structure that has its own).

    Returns
    -------
    TrajectoryModel
        The right-hand sides in σ and in time, the entry state, the ground
        point and the descent rate, as CasADi Functions of the SI parameter
        vector (:func:`~rvcomp.models.structure.parameter_names`).
    """
    return _trajectory_model(_structure(earth, atmosphere))


def _structure(earth, atmosphere) -> TrajectoryStructure:
    # A whole structure carries its own atmosphere kind: the argument is then ignored.
    if isinstance(earth, TrajectoryStructure):
        return earth
    return as_structure(earth, atmosphere)


@built_once(maxsize=None)
def _trajectory_model(structure: TrajectoryStructure) -> TrajectoryModel:
    nx, npar = len(STATES), len(parameter_names(structure))
    xp, xs = ca.SX.sym("x", nx), ca.SX.sym("x_scaled", nx)
    p, h, sigma = ca.SX.sym("p", npar), ca.SX.sym("h"), ca.SX.sym("sigma")
    xdot, hdot = time_derivatives(structure, xp, p, h)
    time_rhs = ca.Function("trajectory_dxdt", [xp, p, h], [xdot, hdot], ["x", "p", "h"],
                           ["xdot", "hdot"])
    # The integrators' parameters: p and the constants derived from it once per integration.
    derived = derived_parameters(structure, p).shape[0]
    if derived == npar:
        q, q_time_rhs = p, time_rhs
    else:
        q = ca.SX.sym("q", derived)
        q_time_rhs = ca.Function("trajectory_dxdt_derived", [xp, q, h],
                                 list(time_derivatives(structure, xp, q, h)))
    P = named_parameters(structure, q)
    drop = P["entry_altitude"] - P["impact_altitude"]
    scale = ca.DM(STATE_SCALE)
    xdot_s, hdot_s = q_time_rhs(scale * xs, q, P["entry_altitude"] - sigma * drop)
    # d/dσ = (dt/dσ) d/dt, dt/dσ = Δh / (−ḣ); both max() are inactive on a valid path.
    descent = ca.fmax(-hdot_s, MINIMUM_DESCENT_RATE)
    ascent = ca.fmax(hdot_s + MINIMUM_DESCENT_RATE, 0)
    dxdsigma = ca.vertcat(xdot_s * (drop / descent), ascent) / scale
    if not structure.is_plain:
        # The features' expressions repeat a few subexpressions (the radius from the axis,
        # the normal's components): evaluate each once. The paper's structures keep the
        # graph they have always had.
        dxdsigma = ca.cse(dxdsigma)
    rhs = ca.Function("trajectory_rhs", [xs, q, sigma], [dxdsigma], ["x", "p", "sigma"],
                      ["dxdsigma"])
    entry = ca.Function("entry_state", [p], [entry_state(structure, p)], ["p"], ["x0"])
    P = named_parameters(structure, p)
    omega = rotation_rate(structure)
    ground = ca.Function("ground_point", [xp, p],
                         [ground_point(structure.earth, xp[_POSITION], P, xp[_TIME], omega)],
                         ["x", "p"], ["ground"])
    position = entry_position(structure.earth, P) + xp[_POSITION]
    up, _ = local_up_and_gravity(structure.earth, position, P, structure.gravity)
    descent_rate = ca.Function("descent_rate", [xp, p], [ca.dot(up, xp[_VELOCITY])],
                               ["x", "p"], ["hdot"])
    earth_velocity = ca.Function(
        "earth_velocity", [xp, p],
        [xp[_VELOCITY] - ca.vertcat(-omega * position[1], omega * position[0], 0)],
        ["x", "p"], ["v_earth"])
    airflow = ca.Function("air_velocity", [xp, p, h],
                          [air_velocity(structure, position, xp[_VELOCITY], up, h, P)],
                          ["x", "p", "h"], ["v_air"])
    geodetic = None
    if structure.earth == "wgs84":
        ecef = ca.mtimes(geodesy.rotation_to_ecef(omega * xp[_TIME]), position)
        geodetic = ca.Function("geodetic_point", [xp, p],
                               [ca.vertcat(*geodesy.ecef_to_geodetic(ecef))], ["x", "p"],
                               ["geodetic"])
    local_up = ca.Function("local_up", [xp, p], [up], ["x", "p"], ["up"])
    return TrajectoryModel(structure.earth, structure.atmosphere, rhs, time_rhs, entry, ground,
                           descent_rate, structure, earth_velocity, airflow, geodetic, local_up)


def trajectory_integrator(earth, atmosphere: str | None, settings: IntegratorSettings,
                          output_points: int = 2) -> ca.Function:
    """A CVODES integrator over σ ∈ [0, 1] with ``output_points`` uniform outputs, cached.

    ``output_points = 2`` gives entry and impact only (what :func:`impact_function`
    uses). The returned ``xf`` holds the scaled states, one column per output
    after the first (σ > 0).

    Parameters
    ----------
    earth : {"flat", "spherical"} or TrajectoryStructure
        Earth model, or a whole structure.
    atmosphere : {"us76", "exponential"} or None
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
    return _uniform_integrator(_structure(earth, atmosphere), settings, output_points)


@built_once(maxsize=64)
def _uniform_integrator(structure: TrajectoryStructure, settings: IntegratorSettings,
                        output_points: int) -> ca.Function:
    return _integrator(structure, settings, np.linspace(0.0, 1.0, output_points)[1:])


def grid_integrator(earth, atmosphere: str | None, settings: IntegratorSettings,
                    sigma) -> ca.Function:
    """A CVODES integrator with outputs at the normalised altitude drops ``sigma`` (not cached).

    Parameters
    ----------
    earth : {"flat", "spherical"} or TrajectoryStructure
        Earth model, or a whole structure.
    atmosphere : {"us76", "exponential"} or None
        Atmosphere structure.
    settings : IntegratorSettings
        CVODES settings.
    sigma : array_like
        Strictly increasing output points in (0, 1], σ = 0 being entry.

    Returns
    -------
    casadi.Function
        As :func:`trajectory_integrator`, one ``xf`` column per point of ``sigma``.
    """
    grid = np.asarray(sigma, dtype=float)
    if not (grid.ndim == 1 and grid.size and grid[0] > 0 and grid[-1] <= 1
            and np.all(np.diff(grid) > 0)):
        raise ValueError("sigma must be strictly increasing within (0, 1]")
    return _integrator(_structure(earth, atmosphere), settings, grid)


def _integrator(structure: TrajectoryStructure, settings: IntegratorSettings, grid):
    raw = _raw_integrator(structure, settings, grid)
    npar = len(parameter_names(structure))
    if raw.size1_in(raw.index_in("p")) == npar:
        return raw
    # Take the parameter vector, and derive the integration's constants from it once.
    x0, p = ca.MX.sym("x0", len(STATES)), ca.MX.sym("p", npar)
    xf = raw(x0=x0, p=derived_parameters(structure, p))["xf"]
    return ca.Function(raw.name(), [x0, p], [xf], ["x0", "p"], ["xf"])


def _raw_integrator(structure: TrajectoryStructure, settings: IntegratorSettings, grid):
    """CVODES on the right-hand side, taking the parameters with their derived constants."""
    model = _trajectory_model(structure)
    x = ca.SX.sym("x", len(STATES))
    q = ca.SX.sym("q", model.rhs.size1_in(1))
    sigma = ca.SX.sym("sigma")
    dae = {"x": x, "p": q, "t": sigma, "ode": model.rhs(x, q, sigma)}
    name = f"trajectory_{structure.label}_{settings.method}"
    return build_integrator(name, dae, list(grid), settings)


def integration_statistics(earth, atmosphere: str | None, settings: IntegratorSettings,
                           p) -> dict:
    """CVODES's work for one trajectory to impact, as :func:`impact_function` integrates it.

    Parameters
    ----------
    earth : {"flat", "spherical"} or TrajectoryStructure
        Earth model, or a whole structure.
    atmosphere : {"us76", "exponential"} or None
        Atmosphere structure.
    settings : IntegratorSettings
        CVODES settings.
    p : array_like
        The parameter vector.

    Returns
    -------
    dict
        ``steps``, ``rhs_evaluations`` and ``segments`` (the integrations, one
        per stretch between wind rows), summed over the segments.
    """
    structure = _structure(earth, atmosphere)
    model = _trajectory_model(structure)
    p = ca.DM(np.asarray(p, dtype=float))
    q = ca.Function("q", [], [derived_parameters(structure, p)])()["o0"]
    x = np.asarray(model.entry_state(p), dtype=float).ravel() / STATE_SCALE
    if not _wind_kinks(structure):
        stretches, integrator = [None], _raw_integrator(structure, settings, [1.0])
    else:
        breaks = [0.0, *(float(b) for b in _wind_breaks(structure,
                                                        named_parameters(structure, p))), 1.0]
        stretches = list(zip(breaks[:-1], breaks[1:], strict=True))
        integrator = _segment_integrator(structure, settings)
    totals = {"steps": 0, "rhs_evaluations": 0, "segments": len(stretches)}
    for stretch in stretches:
        parameters = q if stretch is None else ca.vertcat(q, *stretch)
        x = integrator(x0=x, p=parameters)["xf"]
        stats = integrator.stats()
        totals["steps"] += int(stats.get("nsteps", 0))
        totals["rhs_evaluations"] += int(stats.get("nfevals", 0))
    return totals


#: Outputs of :func:`impact_function`, in order (wgs84 adds ``impact_geodetic``).
IMPACT_OUTPUTS = ("impact", "time_of_flight", "impact_speed", "impact_descent_rate",
                  "ascent", "final_state")


def impact_function(earth="flat", atmosphere: str | None = "us76",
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
    earth : {"flat", "spherical"} or TrajectoryStructure
        Earth model, or a whole structure.
    atmosphere : {"us76", "exponential"} or None
        Atmosphere structure.
    settings : IntegratorSettings

    Returns
    -------
    casadi.Function
        Input ``p`` (:func:`~rvcomp.models.structure.parameter_names`, SI);
        outputs ``impact`` (downrange, crossrange) [m], ``time_of_flight``
        [s], ``impact_speed`` [m/s] (Earth-relative), ``impact_descent_rate``
        ḣ [m/s] (negative), ``ascent`` (the ascent measure of
        :data:`STATES`: 0 unless the path failed to descend, see
        :func:`check_descent`), ``final_state`` (:data:`STATES`, physical)
        and, on wgs84, ``impact_geodetic`` (φ, λ) [rad].
    """
    return _impact_function(_structure(earth, atmosphere), settings)


@built_once(maxsize=64)
def _segment_integrator(structure: TrajectoryStructure,
                        settings: IntegratorSettings) -> ca.Function:
    """CVODES over one stretch [σ_a, σ_b] of the path, in τ ∈ [0, 1]: σ = σ_a + τ (σ_b − σ_a).

    Its parameters are the trajectory's (with their derived constants) followed by σ_a and σ_b.
    """
    model = _trajectory_model(structure)
    x = ca.SX.sym("x", len(STATES))
    q = ca.SX.sym("q", model.rhs.size1_in(1))
    ends, tau = ca.SX.sym("ends", 2), ca.SX.sym("tau")
    width = ends[1] - ends[0]
    dae = {"x": x, "p": ca.vertcat(q, ends), "t": tau,
           "ode": width * model.rhs(x, q, ends[0] + tau * width)}
    # Each stretch starts with a step of 1e-5 of its length: CVODES's own estimate of a first
    # step costs more evaluations than the few small steps it would save, once per restart.
    return build_integrator(f"trajectory_{structure.label}_{settings.method}_segment", dae,
                            [1.0], settings, cvodes_extra={"step0": SEGMENT_FIRST_STEP})


def _wind_kinks(structure: TrajectoryStructure) -> list:
    """The altitudes [m] of the wind's rows where its slope changes (its kinks), descending."""
    wind = structure.wind
    if wind is None or len(wind.altitude) < 2:
        return []
    h = np.asarray(wind.altitude)
    slopes = [np.diff(np.asarray(c)) / np.diff(h) for c in (wind.first, wind.second)]
    # Beyond the table the profile is held: the end rows are kinks unless the end slopes
    # are zero; an inner row is one where the slope changes.
    kinks = [h[k] for k in range(h.size)
             if any((s[k - 1] if k > 0 else 0.0) != (s[k] if k < h.size - 1 else 0.0)
                    for s in slopes)]
    return sorted(kinks, reverse=True)


def _wind_breaks(structure: TrajectoryStructure, P) -> list:
    """σ of the wind's kinks within the path, in increasing order (clipped to [0, 1])."""
    drop = P["entry_altitude"] - P["impact_altitude"]
    return [ca.fmin(ca.fmax((P["entry_altitude"] - h) / drop, 0.0), 1.0)
            for h in _wind_kinks(structure)]


def _final_state(structure: TrajectoryStructure, settings: IntegratorSettings, p):
    """The scaled state at impact: one integration, or one per stretch between wind rows.

    A tabulated wind is linear between its rows, so the right-hand side has a kink where
    its slope changes, at a known σ: CVODES restarts there instead of stepping through the
    kink with a cascade of rejected steps (a 6-row profile: 8199 steps to 7333, and a
    quarter fewer evaluations). Stretches outside the path have zero length; a profile
    without kinks (a constant or zero wind) is one integration.
    """
    model = _trajectory_model(structure)
    scale = ca.DM(STATE_SCALE)
    x = model.entry_state(p) / scale
    if not _wind_kinks(structure):
        return _uniform_integrator(structure, settings, 2)(x0=x, p=p)["xf"]
    segment = _segment_integrator(structure, settings)
    q = derived_parameters(structure, p)
    breaks = [0.0, *_wind_breaks(structure, named_parameters(structure, p)), 1.0]
    for start, end in zip(breaks[:-1], breaks[1:], strict=True):
        x = segment(x0=x, p=ca.vertcat(q, start, end))["xf"]
    return x


@built_once(maxsize=64)
def _impact_function(structure: TrajectoryStructure,
                     settings: IntegratorSettings) -> ca.Function:
    model = _trajectory_model(structure)
    p = ca.MX.sym("p", len(parameter_names(structure)))
    scale = ca.DM(STATE_SCALE)
    xf = scale * _final_state(structure, settings, p)
    names = list(IMPACT_OUTPUTS)
    if structure.earth == "wgs84":
        speed = ca.norm_2(model.earth_velocity(xf, p))
    else:
        speed = ca.norm_2(xf[_VELOCITY])
    outputs = [model.ground_point(xf, p), xf[_TIME], speed, model.descent_rate(xf, p),
               xf[_ASCENT], xf]
    if model.geodetic_point is not None:
        outputs.append(model.geodetic_point(xf, p)[:2])
        names.append("impact_geodetic")
    return ca.Function("impact", [p], outputs, ["p"], names,
                       {"ad_weight": 0, "ad_weight_sp": 0})


def nominal_parameters(p):
    """The same parameters with no misalignment (θ_0 = 0): works on arrays and CasADi MX."""
    k = parameter_index("angle_of_attack")
    if isinstance(p, np.ndarray):
        q = np.array(p, dtype=float, copy=True)
        q[k, ...] = 0.0
        return q
    return ca.vertcat(p[:k], 0, p[k + 1:])


def miss_function(earth="flat", atmosphere: str | None = "us76",
                  settings: IntegratorSettings = DEFAULT_INTEGRATOR) -> ca.Function:
    """``p -> (miss, impact, nominal_impact, ascent)``: the misaligned impact minus θ_0 = 0's.

    Both impacts come from the same entry state; the nominal one has θ_0 = 0
    (and so no lift but the small trim that follows the gravity turn).
    ``ascent`` is the sum of both paths' ascent measures (zero for valid
    paths, see :func:`check_descent`).

    Parameters
    ----------
    earth : {"flat", "spherical"} or TrajectoryStructure
        Earth model, or a whole structure.
    atmosphere : {"us76", "exponential"} or None
        Atmosphere structure.
    settings : IntegratorSettings
        The integrator of both impacts.

    Returns
    -------
    casadi.Function
        Input ``p`` (SI); outputs ``miss``, ``impact`` and ``nominal_impact``
        as (downrange, crossrange) [m] and ``ascent`` [m/s]; on wgs84 also
        ``impact_geodetic`` and ``nominal_impact_geodetic`` (φ, λ) [rad].
    """
    return _miss_function(_structure(earth, atmosphere), settings)


@built_once(maxsize=64)
def _miss_function(structure: TrajectoryStructure, settings: IntegratorSettings) -> ca.Function:
    impact = _impact_function(structure, settings)
    p = ca.MX.sym("p", len(parameter_names(structure)))
    actual = impact(p=p)
    nominal = impact(p=nominal_parameters(p))
    outputs = [actual["impact"] - nominal["impact"], actual["impact"], nominal["impact"],
               actual["ascent"] + nominal["ascent"]]
    names = ["miss", "impact", "nominal_impact", "ascent"]
    if structure.earth == "wgs84":
        outputs += [actual["impact_geodetic"], nominal["impact_geodetic"]]
        names += ["impact_geodetic", "nominal_impact_geodetic"]
    return ca.Function("miss", [p], outputs, ["p"], names, {"ad_weight": 0, "ad_weight_sp": 0})


def miss_jacobian_function(earth, atmosphere: str | None, settings: IntegratorSettings,
                           wrt: tuple) -> ca.Function:
    """``p -> (miss, d miss / d p[wrt])``, the Jacobian by forward sensitivities, cached.

    Parameters
    ----------
    earth : {"flat", "spherical"} or TrajectoryStructure
        Earth model, or a whole structure.
    atmosphere : {"us76", "exponential"} or None
        Atmosphere structure.
    settings : IntegratorSettings
        The integrator (it also controls the sensitivities' error).
    wrt : tuple of str
        Parameter names differentiated with respect to.

    Returns
    -------
    casadi.Function
        Inputs ``p`` (SI) and ``offset`` (added to ``p[wrt]``, SI; zero for the
        Jacobian at ``p``); outputs ``miss`` (downrange, crossrange) [m] and
        ``jacobian``, shape (2, len(wrt)) [m per SI unit of each parameter].
    """
    return _miss_jacobian_function(_structure(earth, atmosphere), settings, tuple(wrt))


@built_once(maxsize=64)
def _miss_jacobian_function(structure: TrajectoryStructure, settings: IntegratorSettings,
                            wrt: tuple) -> ca.Function:
    miss = _miss_function(structure, settings)
    count = len(parameter_names(structure))
    p = ca.MX.sym("p", count)
    z = ca.MX.sym("z", len(wrt))
    selector = np.zeros((count, len(wrt)))
    for j, name in enumerate(wrt):
        selector[parameter_index(name, structure), j] = 1.0
    m = miss(p + ca.mtimes(ca.DM(selector), z))[0]
    return ca.Function("miss_jacobian", [p, z], [m, ca.jacobian(m, z)], ["p", "offset"],
                       ["miss", "jacobian"])


def mapped_impact_function(earth, atmosphere: str | None, settings: IntegratorSettings,
                           count: int, workers: int = 1) -> ca.Function:
    """``impact_function(...).map(count, "thread", workers)``, cached.

    Parameters
    ----------
    earth, atmosphere
        Model structure (see :func:`impact_function`).
    settings : IntegratorSettings
        CVODES settings.
    count : int
        Number of parameter columns evaluated per call.
    workers : int
        Threads of ``Function.map``: 1 (the default) maps serially; more threads
        were measured no faster on two cores (worker processes are the parallel path).

    Returns
    -------
    casadi.Function
        :func:`impact_function` on a (number of parameters, count) matrix.
    """
    return _mapped_impact(_structure(earth, atmosphere), settings, count, workers)


@built_once(maxsize=32)
def _mapped_impact(structure, settings, count, workers) -> ca.Function:
    return _impact_function(structure, settings).map(count, "thread", workers)


def mapped_miss_function(earth, atmosphere: str | None, settings: IntegratorSettings,
                         count: int, workers: int = 1) -> ca.Function:
    """``miss_function(...).map(count, "thread", workers)``, cached.

    Parameters
    ----------
    earth, atmosphere
        Model structure (see :func:`miss_function`).
    settings : IntegratorSettings
        CVODES settings.
    count : int
        Number of parameter columns evaluated per call.
    workers : int
        Threads of ``Function.map``: 1 (the default) maps serially; more threads
        were measured no faster on two cores (worker processes are the parallel path).

    Returns
    -------
    casadi.Function
        :func:`miss_function` on a (number of parameters, count) matrix.
    """
    return _mapped_miss(_structure(earth, atmosphere), settings, count, workers)


@built_once(maxsize=32)
def _mapped_miss(structure, settings, count, workers) -> ca.Function:
    return _miss_function(structure, settings).map(count, "thread", workers)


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
    # A wgs84 impact Function has one output more (impact_geodetic), not checked here.
    values = {name: np.asarray(v, dtype=float)
              for name, v in zip(IMPACT_OUTPUTS, out, strict=False)}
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


def clear_caches() -> None:
    """Forget every built 3-D model, integrator and Function, so the next use builds anew.

    The builders cache by structure for the life of the process; a test that
    swaps a piece of the graph (the density spline, say) clears them before and
    after.
    """
    for cached in (_trajectory_model, _uniform_integrator, _segment_integrator,
                   _impact_function, _miss_function, _miss_jacobian_function, _mapped_impact,
                   _mapped_miss):
        cached.cache_clear()
