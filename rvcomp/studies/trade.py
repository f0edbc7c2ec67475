"""A body-fixed trim asymmetry: the trim angle of attack of a rolling body, and its dispersion.

The paper's conclusion contrasts two sources of dispersion: the entry
misalignment, whose dispersion grows with the roll rate p (Eq. 23), and the
body-fixed configurational asymmetries, whose lift-nonaveraging dispersion
falls as 1/p. This module adds the second to the straight-path model of
:mod:`rvcomp.models.straight_path` and weighs the two in the roll-rate design trade
(:func:`dispersion_sweep`, :func:`roll_rate_trade`).

The trim model
--------------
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

Lift nonaveraging
-----------------
Once trimmed (below roll resonance, ω² > (1 − μ) p²: the vehicle follows its
trim), the lift per unit mass A = C_L(θ_T) q S / m turns with the body at
about p, and the transverse velocity runs round a circle of radius A/p: the
lift-nonaveraging velocity (:func:`lift_nonaveraging_velocity`), which falls
as 1/p. Near roll resonance ω² ≈ (1 − μ)p² the trim angle is amplified; above
it (p large against ω) gyroscopic stiffness keeps the axis on the velocity and
the trim angle is only ≈ θ_T ω²/((1 − μ)p²).
"""

from __future__ import annotations

import functools
import math
import time
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..models import aerodynamics, angular_motion, parameters, straight_path

from .. import simulation
from ..errors import CaseError, SolverError

#: Parameters of the trim model: those of :data:`rvcomp.models.parameters.PARAMETERS`, then θ_T.
TRIM_PARAMETERS = parameters.PARAMETERS + ("trim_angle",)

#: States and scales (physical = scale × scaled): the complex formulation of
#: :mod:`rvcomp.models.straight_path` with the body-fixed direction e after the angular rates.
TRIM_STATES = (("time", 1.0), ("speed", 1e3), ("zeta_re", 1.0), ("zeta_im", 1.0),
               ("zeta_re_rate", 1.0), ("zeta_im_rate", 1.0),
               ("body_x", 1.0), ("body_y", 1.0), ("body_z", 1.0), ("v", 1.0), ("w", 1.0))
TRIM_STATE_SCALE = np.array([scale for _, scale in TRIM_STATES])


# --- the physics ------------------------------------------------------------------------


def aerodynamic_axis(axis, body_direction, trim_angle):
    """a = cos θ_T n + sin θ_T e: the body axis along which the static moment vanishes.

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
    P = dict(zip(TRIM_PARAMETERS, ca.vertsplit(p)))
    rho = parameters.symbolic_density(
        atmosphere, altitude, [P["atmosphere_0"], P["atmosphere_1"], P["atmosphere_2"]])
    speed = x[1]
    q = aerodynamics.dynamic_pressure(rho, speed)
    mu_p = P["roll_inertia"] / P["transverse_inertia"] * P["roll_rate"]
    omega2 = aerodynamics.pitch_frequency_squared(rho, speed, P["normal_force_slope"],
                                              P["reference_area"], P["static_margin"],
                                              P["transverse_inertia"])
    nu = P["damping_enabled"] * aerodynamics.damping_rate(
        rho, speed, P["mass"], P["reference_area"], P["reference_diameter"],
        P["transverse_inertia"], P["normal_force_slope"], P["pitch_damping_sum"])
    zr, zi, zr_dot, zi_dot = x[2], x[3], x[4], x[5]
    body = x[6:9]
    sin2 = zr**2 + zi**2
    cos_theta = ca.sqrt(1 - sin2)
    axis = ca.vertcat(cos_theta, zr, zi)
    axis_rate = ca.vertcat(-(zr * zr_dot + zi * zi_dot) / cos_theta, zr_dot, zi_dot)
    velocity_direction = ca.DM([1, 0, 0])
    aero = aerodynamic_axis(axis, body, P["trim_angle"])
    accel = angular_motion.axis_acceleration(
        axis, axis_rate, trim_moment_direction(axis, aero, velocity_direction), omega2, nu, mu_p)
    body_dot = body_direction_rate(axis, axis_rate, body, P["roll_rate"])
    # The forces follow the geometric axis: L e^{iψ} = (C_L / sin θ) q S ζ (Eq. 24).
    lift_over_sin = aerodynamics.lift_coefficient_per_sin(
        cos_theta, P["normal_force_slope"], P["axial_force_coefficient"]) * q * P["reference_area"]
    drag = aerodynamics.drag_coefficient(cos_theta, ca.sqrt(sin2), P["normal_force_slope"],
                                     P["axial_force_coefficient"]) * q * P["reference_area"]
    speed_dot = -drag / P["mass"] + P["gravity"] * ca.sin(P["flight_path_angle"])
    # Eq. 1: dV/dt = −(i/m) L e^{iψ}.
    v_dot = lift_over_sin * zi / P["mass"]
    w_dot = -lift_over_sin * zr / P["mass"]
    return ca.vertcat(1, speed_dot, zr_dot, zi_dot, accel[1], accel[2], body_dot, v_dot, w_dot)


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
    P = dict(zip(TRIM_PARAMETERS, ca.vertsplit(p)))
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


# --- cases --------------------------------------------------------------------------------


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
        The physical state of :data:`TRIM_STATES`, SI.
    """
    x0 = simulation.initial_state(case, "complex")
    theta = case.entry.angle_of_attack
    axis = np.array([math.cos(theta), x0[2], x0[3]])
    reference = np.array([0.0, math.cos(trim_orientation), math.sin(trim_orientation)])
    body = reference - axis * (axis @ reference)
    body /= np.linalg.norm(body)
    return np.concatenate([x0[:6], body, x0[6:]])


@dataclass(frozen=True)
class TrimResult:
    """A solution of the trim model on its output grid (SI).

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


def simulate_trim(case, trim_angle: float, trim_orientation: float = 0.0, *,
                  stop_altitude: float | None = None, output_points: int | None = None,
                  rtol: float | None = None, atol: float | None = None) -> TrimResult:
    """Integrate the straight-path model with a body-fixed trim θ_T (see the module docstring).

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
    changes = {k: v for k, v in {"stop_altitude": stop_altitude, "output_points": output_points,
                                 "rtol": rtol, "atol": atol}.items() if v is not None}
    if changes:
        case = case.with_simulation(**changes)
    opts = case.simulation
    simulation.check_tractable(case)
    kind = parameters.atmosphere_kind(case.atmosphere)
    grid = tuple(np.linspace(0.0, 1.0, opts.output_points).tolist())
    integrator = trim_integrator(kind, grid, opts.rtol, opts.atol, opts.max_steps)
    x0 = trim_initial_state(case, trim_orientation)
    started = time.perf_counter()
    try:
        out = integrator(x0=x0 / TRIM_STATE_SCALE, p=trim_parameters(case, trim_angle))
    except RuntimeError as exc:
        from ..models.integration import cvodes_error
        raise cvodes_error(integrator, exc, f"simulate_trim({case.name})") from None
    wall = time.perf_counter() - started
    X = np.asarray(out["xf"]) * TRIM_STATE_SCALE[:, None]
    if not np.all(np.isfinite(X)):
        raise SolverError("cvodes", f"simulate_trim({case.name})", "non-finite state")
    sigma = np.asarray(grid)
    altitude = case.entry.altitude - sigma * (case.entry.altitude - opts.stop_altitude)
    return TrimResult(case, float(trim_angle), float(trim_orientation), altitude, X[0], X[1],
                      X[2] + 1j * X[3], X[6:9], X[9], X[10], wall)


# --- closed forms -------------------------------------------------------------------------


def roll_resonance_density(roll_rate, inertia_ratio, speed, normal_force_slope, reference_area,
                           static_margin, transverse_inertia):
    """ρ [kg/m³] where ω² = (1 − μ) p², the roll resonance of a body-fixed trim.

    The forced response of the axis to a trim turning with the body at p is
    θ/θ_T ≈ ω² / (ω² − (1 − μ) p²) (undamped, quasi-steady), which is
    singular there. With ω² of Eq. 5 (q = ρu²/2),
    ρ = 2 (1 − μ) p² I / (C_Nα u² S x_st).

    Parameters
    ----------
    roll_rate : array_like
        p [rad/s].
    inertia_ratio : array_like
        μ = I_x / I [-].
    speed : array_like
        u [m/s].
    normal_force_slope : float
        C_Nα [1/rad].
    reference_area : float
        S [m²].
    static_margin : float
        x_st [m].
    transverse_inertia : array_like
        I [kg m²].

    Returns
    -------
    ndarray
        ρ [kg/m³].
    """
    return (2 * (1 - np.asarray(inertia_ratio)) * np.asarray(roll_rate)**2
            * np.asarray(transverse_inertia)
            / (np.asarray(normal_force_slope) * np.asarray(speed)**2 * reference_area
               * static_margin))


def trim_amplification(omega_squared, roll_rate, inertia_ratio):
    """θ/θ_T ≈ ω² / (ω² − (1 − μ) p²) [-]: the quasi-steady trim response of a rolling body.

    Parameters
    ----------
    omega_squared : array_like
        ω² of Eq. 5 [rad²/s²].
    roll_rate : array_like
        p [rad/s].
    inertia_ratio : array_like
        μ = I_x / I [-].

    Returns
    -------
    ndarray
        θ/θ_T [-]; negative above the resonance (:func:`roll_resonance_density`).
    """
    omega_squared = np.asarray(omega_squared, dtype=float)
    return omega_squared / (omega_squared - (1 - np.asarray(inertia_ratio))
                            * np.asarray(roll_rate)**2)


def lift_nonaveraging_velocity(trim_angle, dynamic_pressure, roll_rate, mass, reference_area,
                               normal_force_slope, axial_force_coefficient):
    """A/|p| with A = C_L(θ_T) q S / m [m/s]: the radius of the velocity circle of a trim lift.

    A lift of constant magnitude turning at p in the cross plane drives the
    transverse velocity round a circle of radius A/|p|: the velocity error a
    trimmed vehicle carries at a random roll phase, which falls as 1/p.
    C_L(θ_T) = (C_Nα cos θ_T − C_A) sin θ_T (Eq. 24).

    Parameters
    ----------
    trim_angle : float
        θ_T [rad].
    dynamic_pressure : array_like
        q = ρu²/2 [Pa].
    roll_rate : array_like
        p [rad/s], non-zero; 1 rad/s gives A itself, in m/s².
    mass : float
        m [kg].
    reference_area : float
        S [m²].
    normal_force_slope : float
        C_Nα [1/rad].
    axial_force_coefficient : float
        C_A [-].

    Returns
    -------
    ndarray
        A/|p| [m/s].
    """
    lift_coefficient = (normal_force_slope * np.cos(trim_angle)
                        - axial_force_coefficient) * np.sin(trim_angle)
    return (lift_coefficient * np.asarray(dynamic_pressure) * reference_area / mass
            / np.abs(np.asarray(roll_rate)))


# --- the roll-rate trade ------------------------------------------------------------------

#: Default altitude window [m] of the trade: low enough that the paper's vehicle is trimmed
#: (ω² well above (1 − μ) p² for p up to about 1 rev/s) and long enough to hold two roll
#: cycles at 0.5 rev/s.
DEFAULT_TRADE_WINDOW = (15_000.0, 30_000.0)


@dataclass(frozen=True)
class TradeWindow:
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
        CVODES tolerances (:func:`trim_integrator`).
    max_steps : int
        CVODES step budget between two outputs.

    Returns
    -------
    casadi.Function
        Inputs ``x0`` (physical :data:`TRIM_STATES`, SI) and ``p``
        (:data:`TRIM_PARAMETERS`, SI); outputs ``mean_velocity`` and
        ``nonaveraging_velocity`` [m/s].
    """
    integrator = trim_integrator(atmosphere, sigma, rtol, atol, max_steps)
    x0 = ca.MX.sym("x0", len(TRIM_STATES))
    p = ca.MX.sym("p", len(TRIM_PARAMETERS))
    xf = integrator(x0=x0 / ca.DM(TRIM_STATE_SCALE), p=p)["xf"]
    v, w = xf[9, :] * TRIM_STATE_SCALE[9], xf[10, :] * TRIM_STATE_SCALE[10]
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
        slope = x0_columns.copy()
        slope[:] = 0.0
        slope[4:6] = x0_columns[4:6] / p0
        base = x0_columns - slope * p0
    else:
        base = x0_columns
    X0 = np.concatenate([base + slope * r for r in rates], axis=1)
    P = np.concatenate([p_columns for _ in rates], axis=1)
    P[k] = np.repeat(rates, p_columns.shape[1])
    return X0, P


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
    q = 0.5 * case.atmosphere.density(window.altitudes(case)) * np.asarray(speed)**2
    a = lift_nonaveraging_velocity(trim_angle, q, 1.0, v.mass, v.reference_area,
                                   v.normal_force_slope, v.axial_force_coefficient)
    return float(np.sqrt(np.sum(window.weights() * a**2)))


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
        :func:`trim_amplification`), ``rss_m_s`` (RSS of the two simulated).
    """
    import pandas as pd

    check_trim(trim_angle, trim_orientation)
    if not (math.isfinite(theta0) and 0 <= theta0 < math.pi / 2):
        raise CaseError("theta0", theta0, "must be in [0, 90) deg")
    rates = np.asarray(roll_rates, dtype=float)
    if rates.ndim != 1 or rates.size == 0 or not np.all(rates > 0):
        raise CaseError("roll_rates", roll_rates, "must be positive roll rates")
    window.validate(case)
    trade_case = _trade_case(case, window)
    for rate in (rates.min(), rates.max()):
        simulation.check_tractable(trade_case.with_entry(roll_rate=float(rate)))
    kind = parameters.atmosphere_kind(case.atmosphere)
    sigma = tuple(window.sigma(trade_case).tolist())
    function = dispersion_velocity_function(kind, sigma, tuple(window.weights().tolist()),
                                            rtol, atol, trade_case.simulation.max_steps)
    x0, p = _sources(trade_case, theta0, trim_angle, trim_orientation)
    X0, P = _with_roll_rate(trade_case, x0, p, rates)
    try:
        out = function.map(X0.shape[1])(x0=X0, p=P)
    except RuntimeError as exc:
        from ..models.integration import cvodes_error
        raise cvodes_error(function, exc, "dispersion_sweep") from None
    mean = np.asarray(out["mean_velocity"]).ravel()
    spread = np.asarray(out["nonaveraging_velocity"]).ravel()
    speeds = _window_speeds(kind, sigma, rtol, atol, trade_case, X0[:, 1::2], P[:, 1::2])
    v = case.vehicle
    rows = []
    for j, rate in enumerate(rates):
        e26 = abs(float(dynamics_eq26(case, theta0, rate)))
        lift = window_lift_per_mass(case, trim_angle, speeds[j], window)
        omega2 = aerodynamics.pitch_frequency_squared(
            case.atmosphere.density(window.altitudes(trade_case)), speeds[j], v.normal_force_slope,
            v.reference_area, v.static_margin, v.transverse_inertia)
        kappa = np.abs(trim_amplification(omega2, rate, v.inertia_ratio))
        quasi = lift_nonaveraging_velocity(trim_angle, 1.0, rate, v.mass, v.reference_area,
                                           v.normal_force_slope, v.axial_force_coefficient)
        q = 0.5 * case.atmosphere.density(window.altitudes(trade_case)) * speeds[j]**2
        quasi = float(np.sqrt(np.sum(window.weights() * (quasi * q * kappa)**2)))
        rows.append({"roll_rate_rad_s": rate, "misalignment_m_s": mean[2 * j],
                     "eq26_m_s": e26, "trim_m_s": spread[2 * j + 1],
                     "trim_closed_form_m_s": lift / rate, "trim_quasi_steady_m_s": quasi,
                     "rss_m_s": math.hypot(mean[2 * j], spread[2 * j + 1])})
    return pd.DataFrame(rows).set_index("roll_rate_rad_s")


def dynamics_eq26(case, theta0: float, roll_rate: float) -> float:
    """Eq. 26 for the case at θ_0 and p [m/s].

    Parameters
    ----------
    case : Case
        The vehicle.
    theta0 : float
        θ_0 [rad].
    roll_rate : float
        p [rad/s].

    Returns
    -------
    float
        V̄− of Eq. 26 [m/s].
    """
    from .. import theory

    v = case.vehicle
    return float(theory.dispersion_velocity_eq26(v.roll_inertia, roll_rate, theta0, v.mass,
                                                 v.static_margin, v.axial_force_coefficient,
                                                 v.normal_force_slope))


def _window_speeds(kind, sigma, rtol, atol, case, X0, P) -> np.ndarray:
    """The speed [m/s] over the window for each column (for the closed forms)."""
    integrator = trim_integrator(kind, sigma, rtol, atol, case.simulation.max_steps)
    xf = np.asarray(integrator.map(X0.shape[1])(x0=X0 / TRIM_STATE_SCALE[:, None], p=P)["xf"])
    return (xf[1] * TRIM_STATE_SCALE[1]).reshape(X0.shape[1], -1)


@dataclass(frozen=True)
class TradeResult:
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

    def to_dict(self) -> dict:
        """What ``rvcomp trade --json`` prints (SI)."""
        return {
            "theta0_rad": self.theta0, "trim_angle_rad": self.trim_angle,
            "roll_rate_bounds_rad_s": list(self.bounds),
            "window_m": [self.window.low, self.window.high],
            "optimum": {"roll_rate_rad_s": self.roll_rate, "rss_m_s": self.rss},
            "analytic": {"a_m": self.a, "b_m_s2": self.b,
                         "roll_rate_rad_s": self.analytic_roll_rate,
                         "rss_m_s": self.analytic_rss,
                         "simulated_rss_m_s": self.rss_at_analytic,
                         "model": "D = sqrt((a p)^2 + (b/p)^2); p* = sqrt(b/a) also "
                                  "minimises a p + b/p"},
            "fitted": {"a_m": self.fitted_a, "b_m_s2": self.fitted_b,
                       "roll_rate_rad_s": self.fitted_roll_rate},
            "solver": self.solver,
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
    theta0, trim_angle : float
        θ_0 and θ_T [rad].
    bounds : (float, float), optional
        (p_min, p_max) [rad/s]; default (p/8, 2p) of the case's roll rate.
    trim_orientation : float
        [rad].
    window : TradeWindow
    sweep_points : int
        Roll rates (log-spaced over the bounds) of the sweep reported beside
        the optimum and of the fitted a, b.

    Returns
    -------
    TradeResult

    Raises
    ------
    CaseError
        For bad input.
    SolverError
        If IPOPT does not succeed.
    """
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
    rates = np.geomspace(lo, hi, sweep_points)
    sweep_table = dispersion_sweep(case, theta0, trim_angle, rates,
                                   trim_orientation=trim_orientation, window=window,
                                   rtol=rtol, atol=atol)
    a = abs(dynamics_eq26(case, theta0, 1.0))
    b = float(np.mean(sweep_table["trim_closed_form_m_s"].to_numpy() * rates))
    analytic = math.sqrt(b / a)
    fitted_a, fitted_b = fit_inverse_and_linear(rates, sweep_table["misalignment_m_s"],
                                                sweep_table["trim_m_s"])

    trade_case = _trade_case(case, window)
    kind = parameters.atmosphere_kind(case.atmosphere)
    function = dispersion_velocity_function(kind, tuple(window.sigma(trade_case).tolist()),
                                            tuple(window.weights().tolist()), rtol, atol,
                                            trade_case.simulation.max_steps)
    x0, p = _sources(trade_case, theta0, trim_angle, trim_orientation)
    bracket, start = trade_bracket(rates, sweep_table["rss_m_s"].to_numpy(), analytic)
    # The decision variable is y = ln(p / p_0): the model RSS² / (2ab) is cosh(2 ln(p/p*)),
    # so y is unit-scaled, the objective near 1 and convex on the whole bracket.
    y = ca.MX.sym("y")
    rate = start * ca.exp(y)
    k = TRIM_PARAMETERS.index("roll_rate")
    X0, _ = _with_roll_rate(trade_case, x0, p, [1.0])
    X0_zero, _ = _with_roll_rate(trade_case, x0, p, [0.0])
    x0_of_rate = ca.DM(X0_zero) + (ca.DM(X0) - ca.DM(X0_zero)) * rate
    p_of_rate = ca.vertcat(ca.DM(p[:k]), ca.repmat(rate, 1, 2), ca.DM(p[k + 1:]))
    out = function.map(2)(x0=x0_of_rate, p=p_of_rate)
    mis, trim = out["mean_velocity"][0], out["nonaveraging_velocity"][1]
    # nlpsol's ad_weight does not reach the gradient it builds, which then runs CVODES
    # backward (adjoint, with checkpoints over the 1501 outputs): 0.37 s a call. Wrapped in
    # a Function with ad_weight 0 the gradient is one forward sensitivity, 0.10 s.
    objective = ca.Function("trade_objective", [y], [(mis**2 + trim**2) / (2 * a * b)],
                            {"ad_weight": 0, "ad_weight_sp": 0})
    rss_function = ca.Function("rss", [y], [ca.sqrt(mis**2 + trim**2)])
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
    best_y = float(sol["x"])
    best = start * math.exp(best_y)
    return TradeResult(
        theta0=float(theta0), trim_angle=float(trim_angle), bounds=(lo, hi), roll_rate=best,
        rss=float(rss_function(best_y)), a=a, b=b, analytic_roll_rate=analytic,
        analytic_rss=math.sqrt(2 * a * b), fitted_a=fitted_a, fitted_b=fitted_b,
        fitted_roll_rate=math.sqrt(fitted_b / fitted_a),
        rss_at_analytic=float(rss_function(math.log(analytic / start))) if lo <= analytic <= hi
        else math.nan,
        solver={"status": status, "iterations": int(stats.get("iter_count", 0)),
                "wall_s": wall, "bracket_rad_s": list(bracket), "start_rad_s": start},
        sweep=sweep_table, window=window)
