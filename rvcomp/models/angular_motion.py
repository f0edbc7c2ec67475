"""The angular motion of the spinning axis: Eqs. 2-4 in Euler angles and in vector form.

Both forms take the static moment of Eq. 5 as ``M(θ)/I = −ω² sin θ`` and the
damping moments of Appendix B as ``−ν`` times the angular rates.
"""

from __future__ import annotations

import casadi as ca

__all__ = ["euler_angle_accelerations", "axis_acceleration"]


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
