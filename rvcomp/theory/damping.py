"""Aerodynamic damping of the convergence (Appendix B: Eqs. B3-B5).

With the damping moments of Eqs. B1-B2 (M_θ̇/I ≈ M_ψ̇/I = −ν, ν ∝ ρ ∝ ξ; ν is
:func:`rvcomp.models.aerodynamics.damping_rate`) the angle of attack of each
quasi-steady mode decays by a factor exp(E(x)). This module holds b of
Eq. B4, the exponent E of Eq. B3 (as derived and as printed) and the factor
exp(E) that Eq. B5 puts in the dispersion integral.
"""

from __future__ import annotations

import numpy as np

from .parameters import _mode_sign

__all__ = ["damping_exponent_b", "damping_exponent", "damping_factor"]

def damping_exponent_b(reduced_roll_rate_, transverse_inertia, scale_height, speed, mass,
                       static_margin, flight_path_angle, reference_diameter, pitch_damping_sum,
                       normal_force_slope):
    """B of the damped convergence θ/θ_0 = x^(-1/2) exp(−b(x² − 1)) [-] (Eq. B4).

    b ≈ (p_r² I H / (2 u² m x_st sin γ)) [1 − (m d²/2I)(C_mq + C_mα̇)/C_Nα].
    The paper's case with C_mq + C_mα̇ = −5 gives b = 2.05e-4.

    Parameters
    ----------
    reduced_roll_rate_ : float
        p_r [rad/s].
    transverse_inertia : float
        I [kg m²].
    scale_height : float
        H [m].
    speed : float
        u [m/s].
    mass : float
        m [kg].
    static_margin : float
        x_st [m].
    flight_path_angle : float
        γ [rad].
    reference_diameter : float
        d [m].
    pitch_damping_sum : float
        C_mq + C_mα̇ [1/rad].
    normal_force_slope : float
        C_Nα [1/rad].

    Returns
    -------
    ndarray
        b [-].
    """
    return (np.asarray(reduced_roll_rate_)**2 * transverse_inertia * np.asarray(scale_height)
            / (2.0 * np.asarray(speed)**2 * mass * static_margin * np.sin(flight_path_angle))
            * (1.0 - mass * reference_diameter**2 / (2.0 * transverse_inertia)
               * np.asarray(pitch_damping_sum) / normal_force_slope))


def _derived_exponent(x, damping_b: float, sign: float):
    """The derived exponent of :func:`damping_exponent`; complex x allowed (contour paths)."""
    if sign < 0:
        return -damping_b * (x - 1.0)**2
    return -damping_b * (x - 1.0) * (x + 3.0)


def _derived_exponent_slope(x, damping_b: float, sign: float):
    """d/dx of :func:`_derived_exponent`."""
    if sign < 0:
        return -2.0 * damping_b * (x - 1.0)
    return -2.0 * damping_b * (x + 1.0)


def damping_exponent(x, damping_b, mode: str = "negative", form: str = "derived"):
    """The exponent of the damping factor of θ/θ_0 (Eq. B3) [-].

    ``form="derived"`` (the default) is what Eqs. 2-3 with the damping of
    Eqs. B1-B2 give on the quasi-steady modes (see
    :func:`rvcomp.derivations.derive_appendix_b_damping`): the amplitude decays
    at (ν/2)(1 − 1/x) for negative precession and (ν/2)(1 + 1/x) for positive
    precession, which integrate with Eq. 13 to −b(x − 1)² and
    −b(x − 1)(x + 3). ``form="printed"`` is the paper's −b(x² − 1) = −bξ, the
    mean of the two (the spin-free rate ν/2). b is Eq. B4's either way.

    Parameters
    ----------
    x : array_like
        x = sqrt(1 + ξ) [-].
    damping_b : float
        b of Eq. B4 [-].
    mode : {"negative", "positive"}
        Precession mode (the derived exponent differs between them).
    form : {"derived", "printed"}
        Derived on the quasi-steady modes, or as printed in Eq. B3.

    Returns
    -------
    ndarray
        E [-].
    """
    x = np.asarray(x, dtype=float)
    b = float(damping_b)
    if form == "printed":
        return -b * (x * x - 1.0)
    if form != "derived":
        raise ValueError(f"form must be 'derived' or 'printed', got {form!r}")
    return _derived_exponent(x, b, _mode_sign(mode))


def damping_factor(x, damping_b=0.0, mode: str = "negative", form: str = "derived"):
    """exp(E) [-], the damping factor of θ and of the integrand of G (Eqs. B3, B5).

    E is :func:`damping_exponent`'s.

    Parameters
    ----------
    x : array_like
        x = sqrt(1 + ξ) [-].
    damping_b : float
        b of Eq. B4 [-]; 0 gives a factor of 1.
    mode : {"negative", "positive"}
        Precession mode.
    form : {"derived", "printed"}
        Exponent of :func:`damping_exponent`.

    Returns
    -------
    ndarray
        exp(E) [-].
    """
    return np.exp(damping_exponent(x, damping_b, mode, form))
