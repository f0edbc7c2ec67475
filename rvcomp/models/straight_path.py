"""Symbolic dynamics in CasADi: the angular motion of Eqs. 2-5 and the dispersion of Eq. 1.

The vehicle's axis moves relative to its velocity under the static moment of
Eq. 5 generalised to the local density, ``M(θ) = −C_Nα sin θ q S x_st``,
the gyroscopic coupling of its roll rate p (Eqs. 2-4) and, when enabled, the
damping moments of Appendix B (Eqs. B1-B2). The lift of Eq. 24,
``L = (C_Nα sin θ cos θ − C_A sin θ) q S``, turns the velocity: Eq. 1,
``dV/dt = −(i/m) L e^{iψ}`` with ``V = v + i w`` in the paper's sign
convention.

Two formulations of the same angular motion are provided:

``"euler"``
    Eqs. 2-4 in the Euler angles θ, ψ and their rates. Eq. 3 divides by
    sin θ, so it cannot start at θ_0 = 0 and stiffens as θ → 0.
``"complex"``
    The complex angle of attack ζ = sin θ e^{iψ} (the transverse components
    of the unit axis vector in the velocity frame) and its rate. Derived from
    the vector form of the same equations, ``I n × n̈ + I_x p ṅ = M``, which
    has no singularity: θ_0 = 0 stays exactly at ζ = 0, and θ may pass
    through zero. This is the default.

Along the path the vehicle descends a straight line at constant flight-path
angle γ (the paper's assumption) with drag ``D = (C_A cos θ + C_Nα sin²θ) q S``
and gravity slowing or speeding it. The independent variable is the
normalised altitude drop σ = (h_0 − h)/(h_0 − h_stop) ∈ [0, 1], so that the
integration is a fixed-end problem whatever the case, and one CasADi
integrator serves every case of the same structure (it is built once and
cached). Time is a state.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..case.atmosphere import STANDARD_GRAVITY, Atmosphere, ExponentialAtmosphere, US76Atmosphere

# --- the physics, written once for CasADi expressions -----------------------------------


def dynamic_pressure(density, speed):
    """Dynamic pressure q = ρ u² / 2 [Pa].

    Parameters
    ----------
    density : casadi.SX or float
        ρ [kg/m³].
    speed : casadi.SX or float
        u [m/s].

    Returns
    -------
    casadi.SX or float
        q [Pa].
    """
    return 0.5 * density * speed**2


def pitch_frequency_squared(density, speed, normal_force_slope, reference_area,
                            static_margin, transverse_inertia):
    """ω² = C_Nα q S x_st / I [rad²/s²], the undamped pitch frequency of Eq. 5.

    Parameters
    ----------
    density : casadi.SX or float
        ρ [kg/m³].
    speed : casadi.SX or float
        u [m/s].
    normal_force_slope : casadi.SX or float
        C_Nα [1/rad].
    reference_area : casadi.SX or float
        S [m²].
    static_margin : casadi.SX or float
        x_st [m].
    transverse_inertia : casadi.SX or float
        I [kg m²].

    Returns
    -------
    casadi.SX or float
        ω² [rad²/s²].
    """
    return (normal_force_slope * dynamic_pressure(density, speed) * reference_area
            * static_margin / transverse_inertia)


def damping_rate(density, speed, mass, reference_area, reference_diameter,
                 transverse_inertia, normal_force_slope, pitch_damping_sum):
    """ν [1/s] of Eq. B2: M_θ̇/I ≈ M_ψ̇/I = −ν (Eq. B1).

    ν ≈ (ρ u S / 2m) (C_Nα − (m d² / 2I)(C_mq + C_mα̇)). The argument order
    differs from :func:`rvcomp.theory.damping_rate`.

    Parameters
    ----------
    density : casadi.SX or float
        ρ [kg/m³].
    speed : casadi.SX or float
        u [m/s].
    mass : casadi.SX or float
        m [kg].
    reference_area : casadi.SX or float
        S [m²].
    reference_diameter : casadi.SX or float
        d [m].
    transverse_inertia : casadi.SX or float
        I [kg m²].
    normal_force_slope : casadi.SX or float
        C_Nα [1/rad].
    pitch_damping_sum : casadi.SX or float
        C_mq + C_mα̇ [1/rad].

    Returns
    -------
    casadi.SX or float
        ν [1/s].
    """
    return (density * speed * reference_area / (2 * mass)) * (
        normal_force_slope
        - mass * reference_diameter**2 / (2 * transverse_inertia) * pitch_damping_sum)


def lift_coefficient_per_sin(cos_theta, normal_force_slope, axial_force_coefficient):
    """C_L / sin θ = C_Nα cos θ − C_A [-] (Eq. 24 with C_N = C_Nα sin θ).

    Regular at θ = 0, where sin θ vanishes with the lift.

    Parameters
    ----------
    cos_theta : casadi.SX or float
        cos θ [-].
    normal_force_slope : casadi.SX or float
        C_Nα [1/rad].
    axial_force_coefficient : casadi.SX or float
        C_A [-].

    Returns
    -------
    casadi.SX or float
        C_L / sin θ [-].
    """
    return normal_force_slope * cos_theta - axial_force_coefficient


def drag_coefficient(cos_theta, sin_theta, normal_force_slope, axial_force_coefficient):
    """C_D = C_A cos θ + C_N sin θ = C_A cos θ + C_Nα sin²θ [-], the force along û.

    Parameters
    ----------
    cos_theta, sin_theta : casadi.SX or float
        cos θ and sin θ [-].
    normal_force_slope : casadi.SX or float
        C_Nα [1/rad].
    axial_force_coefficient : casadi.SX or float
        C_A [-].

    Returns
    -------
    casadi.SX or float
        C_D [-].
    """
    return axial_force_coefficient * cos_theta + normal_force_slope * sin_theta**2


def euler_angle_accelerations(theta, theta_dot, psi_dot, omega_squared, nu, axial_spin_term):
    """θ̈ and ψ̈ from Eqs. 2 and 3 with M(θ)/I = −ω² sin θ (Eq. 5) and M_θ̇/I = M_ψ̇/I = −ν.

    Parameters
    ----------
    theta, theta_dot, psi_dot
        θ [rad], θ̇ [rad/s], ψ̇ [rad/s].
    omega_squared : ω² [rad²/s²].
    nu : ν [1/s], zero without damping.
    axial_spin_term : μ p [rad/s].

    Returns
    -------
    (θ̈, ψ̈) [rad/s²]
    """
    s, c = ca.sin(theta), ca.cos(theta)
    theta_ddot = (-axial_spin_term * psi_dot * s + psi_dot**2 * s * c
                  - omega_squared * s - nu * theta_dot)
    # Eq. 3: d/dt(ψ̇ sin θ) = ψ̈ sin θ + ψ̇ θ̇ cos θ.
    psi_ddot = (axial_spin_term * theta_dot - 2 * psi_dot * theta_dot * c) / s - nu * psi_dot
    return theta_ddot, psi_ddot


def axis_acceleration(axis, axis_rate, velocity_direction, omega_squared, nu, axial_spin_term):
    """n̈ for the unit axis vector n: the vector form of Eqs. 2-4, with no singularity.

    The angular momentum of the spinning body is H = I_x p n + I n × ṅ and
    dH/dt = M, with the static moment M/I = ω² n × û (Eq. 5: magnitude
    ω² sin θ, turning the axis toward the velocity direction û) and the
    damping moment M/I = −ν n × ṅ (Eqs. B1-B2). With p constant (Eq. 4 and
    no roll moment) and n·n̈ = −|ṅ|²,

        n̈ = −|ṅ|² n − n × (ω² n × û − ν n × ṅ − μ p ṅ).

    Parameters
    ----------
    axis, axis_rate, velocity_direction : 3-vectors
        n [-], ṅ [1/s], û [-] (unit vectors in any non-rotating frame).
    omega_squared : ω² [rad²/s²].
    nu : ν [1/s].
    axial_spin_term : μ p [rad/s].

    Returns
    -------
    n̈ [1/s²], a 3-vector.
    """
    moment = (omega_squared * ca.cross(axis, velocity_direction)
              - nu * ca.cross(axis, axis_rate) - axial_spin_term * axis_rate)
    return -ca.dot(axis_rate, axis_rate) * axis - ca.cross(axis, moment)


# --- parameters -------------------------------------------------------------------------

#: Names of the entries of the parameter vector every model takes, in order (SI).
PARAMETERS = (
    "mass", "roll_inertia", "transverse_inertia", "static_margin", "reference_area",
    "reference_diameter", "axial_force_coefficient", "normal_force_slope",
    "pitch_damping_sum", "damping_enabled", "flight_path_angle", "roll_rate",
    "entry_altitude", "altitude_drop", "gravity",
    "atmosphere_0", "atmosphere_1", "atmosphere_2",
)


def atmosphere_kind(atmosphere: Atmosphere) -> str:
    """The structural kind of an atmosphere, part of a model's cache key."""
    if isinstance(atmosphere, US76Atmosphere):
        return "us76"
    if isinstance(atmosphere, ExponentialAtmosphere):
        return "exponential"
    raise TypeError(f"unsupported atmosphere {type(atmosphere).__name__}")


def atmosphere_parameters(atmosphere: Atmosphere) -> list[float]:
    """The three numbers that parametrise an atmosphere of its kind."""
    if isinstance(atmosphere, US76Atmosphere):
        return [atmosphere.density_scale, 0.0, 0.0]
    return [atmosphere.reference_density, atmosphere.scale_height_m,
            atmosphere.reference_altitude]


def symbolic_density(kind: str, altitude, atm):
    """Density [kg/m³] at ``altitude`` for an atmosphere of ``kind`` with parameters ``atm``.

    Parameters
    ----------
    kind : {"us76", "exponential"}
        Atmosphere structure.
    altitude : casadi.SX
        h [m].
    atm : sequence of casadi.SX
        The three numbers of :func:`atmosphere_parameters`: the density scale
        [-] (US76; the other two unused), or ρ_0 [kg/m³], H [m] and h_ref [m]
        (exponential, Eq. 12).

    Returns
    -------
    casadi.SX
        ρ(h) [kg/m³].
    """
    if kind == "us76":
        return atm[0] * US76Atmosphere().casadi_density(altitude)
    return atm[0] * ca.exp(-(altitude - atm[2]) / atm[1])


def case_parameters(case) -> np.ndarray:
    """The parameter vector (:data:`PARAMETERS`) of a case, SI."""
    v, e = case.vehicle, case.entry
    return np.array([
        v.mass, v.roll_inertia, v.transverse_inertia, v.static_margin, v.reference_area,
        v.reference_diameter, v.axial_force_coefficient, v.normal_force_slope,
        v.pitch_damping_sum, float(v.damping_enabled), e.flight_path_angle, e.roll_rate,
        e.altitude, e.altitude - case.simulation.stop_altitude, STANDARD_GRAVITY,
        *atmosphere_parameters(case.atmosphere),
    ], dtype=float)


# --- the straight-path model ------------------------------------------------------------

#: State names and scales (physical = scale × scaled) of each formulation.
STATES = {
    "complex": (("time", 1.0), ("speed", 1e3), ("zeta_re", 1.0), ("zeta_im", 1.0),
                ("zeta_re_rate", 1.0), ("zeta_im_rate", 1.0), ("v", 1.0), ("w", 1.0)),
    "euler": (("time", 1.0), ("speed", 1e3), ("theta", 1.0), ("theta_rate", 1.0),
              ("psi", 10.0), ("psi_rate", 1.0), ("v", 1.0), ("w", 1.0)),
}


@dataclass(frozen=True)
class StraightPathModel:
    """The paper's model: angular motion (Eqs. 2-5), dispersion (Eq. 1), straight path.

    Attributes
    ----------
    formulation : str
        ``"complex"`` or ``"euler"``.
    atmosphere : str
        ``"us76"`` or ``"exponential"``.
    rhs : casadi.Function
        ``(x, p) -> dx/dσ`` in scaled states.
    time_rhs : casadi.Function
        ``(x, p, h) -> dx/dt`` in physical states at altitude h.
    """

    formulation: str
    atmosphere: str
    rhs: ca.Function
    time_rhs: ca.Function

    @property
    def state_names(self) -> tuple[str, ...]:
        """Names of the states in order (``"time"``, ``"speed"``, ..., ``"v"``, ``"w"``)."""
        return tuple(name for name, _ in STATES[self.formulation])

    @property
    def state_scale(self) -> np.ndarray:
        """Physical state = scale × scaled state, each in its SI unit (s, m/s, rad, 1/s, ...)."""
        return np.array([scale for _, scale in STATES[self.formulation]])


def _straight_path_time_derivatives(formulation, atmosphere, x, p, altitude):
    """dx/dt of the straight-path model in physical states ``x`` at ``altitude``."""
    P = dict(zip(PARAMETERS, ca.vertsplit(p)))
    atm = [P["atmosphere_0"], P["atmosphere_1"], P["atmosphere_2"]]
    rho = symbolic_density(atmosphere, altitude, atm)
    speed = x[1]
    q = dynamic_pressure(rho, speed)
    mu_p = P["roll_inertia"] / P["transverse_inertia"] * P["roll_rate"]
    omega2 = pitch_frequency_squared(rho, speed, P["normal_force_slope"], P["reference_area"],
                                     P["static_margin"], P["transverse_inertia"])
    nu = P["damping_enabled"] * damping_rate(
        rho, speed, P["mass"], P["reference_area"], P["reference_diameter"],
        P["transverse_inertia"], P["normal_force_slope"], P["pitch_damping_sum"])
    if formulation == "complex":
        zr, zi, zr_dot, zi_dot = x[2], x[3], x[4], x[5]
        sin2 = zr**2 + zi**2
        cos_theta = ca.sqrt(1 - sin2)
        axis = ca.vertcat(cos_theta, zr, zi)
        axis_rate = ca.vertcat(-(zr * zr_dot + zi * zi_dot) / cos_theta, zr_dot, zi_dot)
        accel = axis_acceleration(axis, axis_rate, ca.DM([1, 0, 0]), omega2, nu, mu_p)
        angular = [zr_dot, zi_dot, accel[1], accel[2]]
        # L e^{iψ} = (C_L / sin θ) q S ζ: regular at θ = 0.
        lift_over_sin = lift_coefficient_per_sin(cos_theta, P["normal_force_slope"],
                                                 P["axial_force_coefficient"]) * q * P["reference_area"]
        lift_re, lift_im = lift_over_sin * zr, lift_over_sin * zi
        sin_theta_sq = sin2
    else:
        theta, theta_dot, psi, psi_dot = x[2], x[3], x[4], x[5]
        theta_ddot, psi_ddot = euler_angle_accelerations(theta, theta_dot, psi_dot, omega2, nu,
                                                         mu_p)
        angular = [theta_dot, theta_ddot, psi_dot, psi_ddot]
        cos_theta = ca.cos(theta)
        lift = lift_coefficient_per_sin(cos_theta, P["normal_force_slope"],
                                        P["axial_force_coefficient"]) * q * P["reference_area"] \
            * ca.sin(theta)
        lift_re, lift_im = lift * ca.cos(psi), lift * ca.sin(psi)
        sin_theta_sq = ca.sin(theta)**2
    drag = (P["axial_force_coefficient"] * cos_theta
            + P["normal_force_slope"] * sin_theta_sq) * q * P["reference_area"]
    speed_dot = -drag / P["mass"] + P["gravity"] * ca.sin(P["flight_path_angle"])
    # Eq. 1: dV/dt = −(i/m) L e^{iψ}  →  v̇ = L_im/m, ẇ = −L_re/m.
    v_dot = lift_im / P["mass"]
    w_dot = -lift_re / P["mass"]
    return ca.vertcat(1, speed_dot, *angular, v_dot, w_dot)


def straight_path_sigma_derivatives(time_rhs, x_scaled, p, sigma, scale, entry_altitude,
                                    altitude_drop, flight_path_angle):
    """dx/dσ of a straight-path model, in scaled states, from its time derivatives.

    With h = h_0 − σ Δh and dh/dt = −u sin γ (state 1 is the speed u),
    d/dσ = (dt/dσ) d/dt = Δh / (u sin γ) d/dt.

    Parameters
    ----------
    time_rhs : casadi.Function
        ``(x, p, h) -> dx/dt`` in physical states.
    x_scaled, p, sigma
        Symbols of the scaled state, the parameters and σ.
    scale : casadi.DM
        Physical state = scale × scaled state.
    entry_altitude, altitude_drop, flight_path_angle
        h_0 [m], Δh = h_0 − h_stop [m], γ [rad] (expressions of ``p``).
    """
    x_phys = scale * x_scaled
    descent_rate = x_phys[1] * ca.sin(flight_path_angle)
    altitude = entry_altitude - sigma * altitude_drop
    return time_rhs(x_phys, p, altitude) * altitude_drop / descent_rate / scale


@functools.lru_cache(maxsize=None)
def straight_path_model(formulation: str = "complex", atmosphere: str = "us76") -> StraightPathModel:
    """The CasADi straight-path model of a given structure, built once and cached.

    Parameters
    ----------
    formulation : str
        ``"complex"`` or ``"euler"``.
    atmosphere : str
        ``"us76"`` or ``"exponential"``.
    """
    if formulation not in STATES:
        raise ValueError(f"formulation must be 'complex' or 'euler', got {formulation!r}")
    nx = len(STATES[formulation])
    scale = ca.DM([s for _, s in STATES[formulation]])
    xs = ca.SX.sym("x", nx)
    xp = ca.SX.sym("x_phys", nx)
    p = ca.SX.sym("p", len(PARAMETERS))
    h = ca.SX.sym("h")
    sigma = ca.SX.sym("sigma")
    time_rhs = ca.Function(
        "straight_path_dxdt", [xp, p, h],
        [_straight_path_time_derivatives(formulation, atmosphere, xp, p, h)],
        ["x", "p", "h"], ["xdot"])
    P = dict(zip(PARAMETERS, ca.vertsplit(p)))
    dxdsigma = straight_path_sigma_derivatives(time_rhs, xs, p, sigma, scale,
                                               P["entry_altitude"], P["altitude_drop"],
                                               P["flight_path_angle"])
    rhs = ca.Function("straight_path_rhs", [xs, p, sigma], [dxdsigma], ["x", "p", "sigma"],
                      ["dxdsigma"])
    return StraightPathModel(formulation, atmosphere, rhs, time_rhs)


@functools.lru_cache(maxsize=32)
def straight_path_integrator(formulation: str, atmosphere: str, output_points: int, rtol: float,
                             atol: float, max_steps: int) -> ca.Function:
    """A CVODES integrator over σ ∈ [0, 1] with ``output_points`` uniform outputs, cached.

    Parameters
    ----------
    formulation : {"complex", "euler"}
        State formulation (:data:`STATES`).
    atmosphere : {"us76", "exponential"}
        Atmosphere structure.
    output_points : int
        Number of uniformly spaced outputs in σ, both ends included.
    rtol, atol : float
        CVODES relative and absolute tolerances [-] on the scaled states.
    max_steps : int
        CVODES step budget between two outputs.

    Returns
    -------
    casadi.Function
        ``integrator(x0=x0_scaled, p=parameters)`` whose ``xf`` has one column
        per output point (the first is σ = 0).
    """
    model = straight_path_model(formulation, atmosphere)
    nx = len(STATES[formulation])
    x = ca.SX.sym("x", nx)
    p = ca.SX.sym("p", len(PARAMETERS))
    sigma = ca.SX.sym("sigma")
    dae = {"x": x, "p": p, "t": sigma, "ode": model.rhs(x, p, sigma)}
    grid = np.linspace(0.0, 1.0, output_points)
    # The motion is oscillatory, not stiff: Adams steps are about half as many as BDF's at
    # the same accuracy, and functional iteration needs no Jacobian. It also keeps the
    # invariant subspace ζ = ζ̇ = 0 exact (θ_0 = 0 gives V = 0 to the last bit), which
    # the LU solves of a Newton iteration would seed with round-off. SUNDIALS' own
    # failure messages are silenced; rvcomp raises a SolverError instead.
    options = {"reltol": rtol, "abstol": atol, "max_num_steps": max_steps,
               "linear_multistep_method": "adams", "nonlinear_solver_iteration": "functional",
               "disable_internal_warnings": True}
    return ca.integrator(f"straight_path_{formulation}_{atmosphere}", "cvodes", dae, 0.0,
                         grid.tolist(), options)
