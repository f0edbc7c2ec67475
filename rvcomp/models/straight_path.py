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

from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..caching import built_once
from .aerodynamics import (
    damping_rate,
    dynamic_pressure,
    lift_coefficient_per_sin,
    pitch_frequency_squared,
)
from .angular_motion import axis_acceleration, euler_angle_accelerations
from .parameters import PARAMETERS, symbolic_density

__all__ = ["STATES", "state_index", "StraightPathModel", "straight_path_model",
           "straight_path_sigma_derivatives", "straight_path_integrator"]


#: State names and scales (physical = scale × scaled) of each formulation.
STATES = {
    "complex": (("time", 1.0), ("speed", 1e3), ("zeta_re", 1.0), ("zeta_im", 1.0),
                ("zeta_re_rate", 1.0), ("zeta_im_rate", 1.0), ("v", 1.0), ("w", 1.0)),
    "euler": (("time", 1.0), ("speed", 1e3), ("theta", 1.0), ("theta_rate", 1.0),
              ("psi", 10.0), ("psi_rate", 1.0), ("v", 1.0), ("w", 1.0)),
}



def state_index(formulation: str, name: str) -> int:
    """The position of the state ``name`` in the state vector of ``formulation``.

    Parameters
    ----------
    formulation : {"complex", "euler"}
        The formulation (:data:`STATES`).
    name : str
        A state name of that formulation, e.g. ``"speed"`` or ``"v"``.

    Returns
    -------
    int
        Its row in the state vector (and in an integrator's ``xf``).
    """
    names = [n for n, _ in STATES[formulation]]
    try:
        return names.index(name)
    except ValueError:
        raise KeyError(f"{name!r} is not a state of the {formulation!r} formulation; "
                       f"its states are {', '.join(names)}") from None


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
    def state_scale(self) -> np.ndarray:
        """Physical state = scale × scaled state, each in its SI unit (s, m/s, rad, 1/s, ...)."""
        return np.array([scale for _, scale in STATES[self.formulation]])


def _straight_path_time_derivatives(formulation, atmosphere, x, p, altitude):
    """dx/dt of the straight-path model in physical states ``x`` at ``altitude``."""
    P = dict(zip(PARAMETERS, ca.vertsplit(p), strict=True))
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
        lift_over_sin = (lift_coefficient_per_sin(cos_theta, P["normal_force_slope"],
                                                  P["axial_force_coefficient"])
                         * q * P["reference_area"])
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


@built_once(maxsize=None)
def straight_path_model(formulation: str = "complex",
                        atmosphere: str = "us76") -> StraightPathModel:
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
    P = dict(zip(PARAMETERS, ca.vertsplit(p), strict=True))
    dxdsigma = straight_path_sigma_derivatives(time_rhs, xs, p, sigma, scale,
                                               P["entry_altitude"], P["altitude_drop"],
                                               P["flight_path_angle"])
    rhs = ca.Function("straight_path_rhs", [xs, p, sigma], [dxdsigma], ["x", "p", "sigma"],
                      ["dxdsigma"])
    return StraightPathModel(formulation, atmosphere, rhs, time_rhs)


@built_once(maxsize=32)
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
