"""The independent computations the derivations are checked against, and lambdify helpers.

* the CasADi Euler-angle model of :mod:`rvcomp.models.angular_motion`
  (Eqs. 2-3): its accelerations at arbitrary states
  (:func:`model_accelerations`), the eigenvalues of its linearised complex-angle
  form (:func:`mode_eigenvalues`), and a slow-ramp CVODES integration through
  a growing ξ (:func:`slow_ramp`);
* the paper's case in SI (:func:`paper_numbers`) and its exact simulation
  (:func:`paper_simulation`);
* :func:`lambdify_np`, :func:`lambdify_mp`: a sympy result as a numpy or mpmath function.

The CasADi Functions, the ramps and the simulation are built once per
process (``functools.lru_cache``), on first use: several derivations share them.
"""

from __future__ import annotations

import functools
import math

import casadi as ca
import numpy as np
import sympy as sp

from .. import theory
from ..case import paper_case
from ..models import angular_motion
from ..simulation import simulate
from ..units import FOOT

__all__ = ["model_accelerations", "mode_eigenvalues", "RAMP_TIME", "slow_ramp", "lambdify_np",
           "lambdify_mp", "paper_numbers", "paper_simulation"]


@functools.lru_cache(maxsize=None)
def _euler_accelerations() -> ca.Function:
    """θ̈, ψ̈ of :func:`rvcomp.models.angular_motion.euler_angle_accelerations` as a Function."""
    args = ca.SX.sym("theta"), ca.SX.sym("theta_dot"), ca.SX.sym("psi_dot"), \
        ca.SX.sym("omega2"), ca.SX.sym("nu"), ca.SX.sym("mu_p")
    return ca.Function("euler_angle_accelerations", list(args),
                       list(angular_motion.euler_angle_accelerations(*args)))


def model_accelerations(theta, theta_dot, psi_dot, omega2, nu, mu_p):
    """θ̈, ψ̈ of the CasADi Eqs. 2-3 at arrays of states (broadcast together).

    Parameters
    ----------
    theta, theta_dot : array_like
        Angle of attack [rad] and its rate [rad/s].
    psi_dot : array_like
        Precession rate [rad/s].
    omega2 : array_like
        ω² of Eq. 5 [rad²/s²].
    nu : array_like
        Damping rate ν of Eqs. B1-B2 [1/s].
    mu_p : array_like
        μp = (I_x/I) p [rad/s].

    Returns
    -------
    tuple of ndarray
        θ̈ and ψ̈ [rad/s²], in the broadcast shape.
    """
    arrays = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in
                                   (theta, theta_dot, psi_dot, omega2, nu, mu_p)))
    n = arrays[0].size
    out = _euler_accelerations().map(n)(*(a.reshape(1, -1) for a in arrays))
    return tuple(np.asarray(o).reshape(arrays[0].shape) for o in out)


@functools.lru_cache(maxsize=None)
def _linearised_modes() -> ca.Function:
    """The Jacobian of the complex-angle model (``axis_acceleration``) at ζ = 0.

    Returns a Function (ω², ν, μp) -> 4x4 matrix of d(ζ, ζ̇)/dt with respect to
    (Re ζ, Im ζ, Re ζ̇, Im ζ̇): its eigenvalues are the two precession modes.
    """
    state = ca.SX.sym("zeta", 4)
    omega2, nu_, mu_p = ca.SX.sym("omega2"), ca.SX.sym("nu"), ca.SX.sym("mu_p")
    zr, zi, zr_dot, zi_dot = ca.vertsplit(state)
    cos_theta = ca.sqrt(1 - zr**2 - zi**2)
    axis = ca.vertcat(cos_theta, zr, zi)
    axis_rate = ca.vertcat(-(zr * zr_dot + zi * zi_dot) / cos_theta, zr_dot, zi_dot)
    accel = angular_motion.axis_acceleration(axis, axis_rate, ca.DM([1, 0, 0]), omega2, nu_,
                                             mu_p)
    rhs = ca.vertcat(zr_dot, zi_dot, accel[1], accel[2])
    jac = ca.substitute(ca.jacobian(rhs, state), state, ca.DM.zeros(4))
    return ca.Function("linearised_modes", [omega2, nu_, mu_p], [jac])


def mode_eigenvalues(xi, nu=0.0):
    """Eigenvalues of the linearised CasADi model with p_r = 1 (μp = 2), ω² = ξ.

    Parameters
    ----------
    xi : float
        ξ = ω²/p_r² [-].
    nu : float
        Damping rate ν in units of p_r [-].

    Returns
    -------
    tuple of complex
        (positive mode, negative mode): the eigenvalue with the larger and the
        smaller |imaginary part|, i.e. |ψ̇+| = 1 + x and |ψ̇−| = x − 1.
    """
    values = np.linalg.eigvals(np.array(_linearised_modes()(xi, nu, 2.0)))
    values = values[np.argsort(-np.abs(values.imag))]
    return values[0], values[2]


_RAMP_START_XI = 1e-6
_RAMP_END_XI = 24.0         # x from 1 to 5
#: e-folding time of ξ in the slow ramp, in units of 1/p_r, so K = 2 p_r T = 40.
RAMP_TIME = 20.0


@functools.lru_cache(maxsize=None)
def _slow_ramp_integrator(points: int = 401) -> ca.Function:
    """CVODES over Eqs. 2-3 (the CasADi Euler-angle model) while ξ grows as exp(t/T).

    Units p_r = 1, so μp = 2, ω² = ξ, and Eq. 13's dξ/ξ = dt/T with
    T = H/(u sin γ), i.e. K = 2T. The damping of Eqs. B1-B2 is ν = ν_1 ξ (ν
    is proportional to density, as ξ is). States θ, θ̇, ψ, ψ̇, ln ξ; time
    scaled to [0, 1]; parameters T, ν_1, the final time.
    """
    state = ca.SX.sym("state", 5)
    ramp_time, nu1, final_time = ca.SX.sym("T"), ca.SX.sym("nu1"), ca.SX.sym("tf")
    xi_ = ca.exp(state[4])
    theta_ddot, psi_ddot = angular_motion.euler_angle_accelerations(
        state[0], state[1], state[3], xi_, nu1 * xi_, 2.0)
    rhs = ca.vertcat(state[1], theta_ddot, state[3], psi_ddot, 1 / ramp_time) * final_time
    dae = {"x": state, "p": ca.vertcat(ramp_time, nu1, final_time), "ode": rhs}
    grid = np.linspace(0.0, 1.0, points).tolist()
    return ca.integrator("slow_ramp", "cvodes", dae, 0.0, grid,
                         {"reltol": 1e-10, "abstol": 1e-12, "max_num_steps": 200000})


@functools.lru_cache(maxsize=None)
def slow_ramp(theta0: float, mode: str, damping_b: float = 0.0) -> dict:
    """The exact motion through a slow growth of ξ, from exoatmospheric rest or coning.

    ξ grows as exp(t/T) from 1e-6 to 24 (x from 1 to 5), T = :data:`RAMP_TIME`,
    in units p_r = 1 (so K = 2T = 40).

    Parameters
    ----------
    theta0 : float
        Exoatmospheric angle of attack θ_0 [rad].
    mode : {"negative", "positive"}
        ``"negative"``: zero coning, θ̇ = ψ̇ = 0 (Fig. 3c); ``"positive"``:
        symmetric coning at ψ̇ = μp/cos θ_0 (Fig. 3d).
    damping_b : float
        The b of Eq. B4 [-]; the damping is ν = ν_1 ξ with ν_1 = 2b/T.

    Returns
    -------
    dict
        Arrays ``xi``, ``x``, ``theta``, ``theta_rate``, ``psi``, ``psi_rate``
        on 401 output points, and the floats ``K`` and ``x_start``.
    """
    psi_rate0 = 0.0 if mode == "negative" else 2.0 / math.cos(theta0)
    final_time = RAMP_TIME * math.log(_RAMP_END_XI / _RAMP_START_XI)
    out = _slow_ramp_integrator()(
        x0=[theta0, 0.0, 0.0, psi_rate0, math.log(_RAMP_START_XI)],
        p=[RAMP_TIME, 2.0 * damping_b / RAMP_TIME, final_time])
    states = np.array(out["xf"])
    xi_ = np.exp(states[4])
    return {"xi": xi_, "x": np.sqrt(1 + xi_), "theta": states[0], "theta_rate": states[1],
            "psi": states[2], "psi_rate": states[3], "K": 2.0 * RAMP_TIME,
            "x_start": math.sqrt(1 + _RAMP_START_XI)}


def lambdify_mp(expr, *args):
    """A sympy expression as an mpmath function of ``args``.

    Parameters
    ----------
    expr : sympy expression
    *args : sympy.Symbol
        The arguments, in call order.
    """
    return sp.lambdify(args, expr, modules="mpmath")


def lambdify_np(expr, *args):
    """A sympy expression as a numpy function of ``args``.

    Parameters
    ----------
    expr : sympy expression
    *args : sympy.Symbol
        The arguments, in call order.
    """
    return sp.lambdify(args, expr, modules="numpy")


def paper_numbers() -> dict:
    """The paper's case in SI, with H = 20 kft as the paper takes it.

    Returns
    -------
    dict
        ``case`` (the :class:`~rvcomp.case.Case`) and the floats ``m``, ``I``,
        ``I_x``, ``x_st``, ``S``, ``d``, ``C_A``, ``C_N_alpha``, ``u``,
        ``gamma``, ``p``, ``theta_0``, ``h_0``, ``H``, ``p_r`` [SI].
    """
    case = paper_case()
    v, e = case.vehicle, case.entry
    return {
        "case": case, "m": v.mass, "I": v.transverse_inertia, "I_x": v.roll_inertia,
        "x_st": v.static_margin, "S": v.reference_area, "d": v.reference_diameter,
        "C_A": v.axial_force_coefficient, "C_N_alpha": v.normal_force_slope,
        "u": e.speed, "gamma": e.flight_path_angle, "p": e.roll_rate,
        "theta_0": e.angle_of_attack, "h_0": e.altitude, "H": 20e3 * FOOT,
        "p_r": float(theory.reduced_roll_rate(e.roll_rate, v.roll_inertia,
                                              v.transverse_inertia)),
    }


@functools.lru_cache(maxsize=1)
def paper_simulation():
    """The exact :func:`rvcomp.simulate` solution of the paper's case (computed once)."""
    return simulate(paper_case())
