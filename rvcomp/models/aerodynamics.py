"""Aerodynamic forces and moments of the vehicle, for CasADi expressions and numpy alike.

Dynamic pressure, the pitch frequency of the static moment (Eq. 5), the
damping rate of Appendix B (Eqs. B1-B2) and the lift and drag coefficients of
Eq. 24 with C_N = C_Nα sin θ. Every function is plain arithmetic, so it takes
CasADi symbols (the models) and floats or numpy arrays (the closed-form
theory) alike: this module is the one home of these coefficients.
"""

from __future__ import annotations

__all__ = ["dynamic_pressure", "pitch_frequency_squared", "damping_rate",
           "lift_coefficient_per_sin", "drag_coefficient"]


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

    ν ≈ (ρ u S / 2m) (C_Nα − (m d² / 2I)(C_mq + C_mα̇)).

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

