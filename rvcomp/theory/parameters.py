"""The parameters of the motion: p_r, ξ, x, l and K (nomenclature, Eqs. 14, 16 and 21).

The paper reduces the vehicle, its entry and the atmosphere to a few
dimensionless groups: the reduced roll rate p_r = μp/2, ξ = ω²/p_r² (with
ω² of Eq. 5, :func:`rvcomp.models.aerodynamics.pitch_frequency_squared`),
x = sqrt(1 + ξ) (Eq. 16), the characteristic length l = I/(m x_st) (Eq. 14)
and K = 2 H p_r/(u sin γ) (Eq. 21). The precession mode names of Eqs. 7-11
and 18-20 are :data:`MODES`.
"""

from __future__ import annotations

import numpy as np

__all__ = ["MODES", "reduced_roll_rate", "xi_parameter", "x_variable", "characteristic_length",
           "k_parameter"]

MODES = ("positive", "negative")
"""The two quasi-steady precession modes (Eqs. 7-11; upper sign: positive)."""


def _mode_sign(mode: str) -> float:
    """+1 for the positive precession mode, −1 for the negative one (the ± of Eqs. 7-11)."""
    if mode == "positive":
        return 1.0
    if mode == "negative":
        return -1.0
    raise ValueError(f"mode = {mode!r}: must be 'positive' or 'negative' precession")


def _check_k(k) -> np.ndarray:
    """K as a float array, after checking that it is positive and finite (Eq. 21)."""
    k = np.asarray(k, dtype=float)
    if np.any(~(k > 0)) or not np.all(np.isfinite(k)):
        raise ValueError(f"K = {k!r}: must be positive and finite (Eq. 21)")
    return k


def reduced_roll_rate(roll_rate, roll_inertia, transverse_inertia):
    """Reduced roll rate p_r = μ p / 2 with μ = I_x / I [rad/s] (nomenclature).

    Parameters
    ----------
    roll_rate : array_like
        p [rad/s].
    roll_inertia : array_like
        I_x [kg m²].
    transverse_inertia : array_like
        I, the pitch (= yaw) moment of inertia [kg m²].

    Returns
    -------
    ndarray
        p_r [rad/s].
    """
    return 0.5 * np.asarray(roll_inertia) / np.asarray(transverse_inertia) * np.asarray(roll_rate)


def xi_parameter(omega_squared, reduced_roll_rate_):
    """ξ = ω² / p_r² [-] (nomenclature).

    Parameters
    ----------
    omega_squared : array_like
        ω² [rad²/s²] (Eq. 5, :func:`~rvcomp.models.aerodynamics.pitch_frequency_squared`).
    reduced_roll_rate_ : array_like
        p_r [rad/s], non-zero.

    Returns
    -------
    ndarray
        ξ [-].
    """
    return np.asarray(omega_squared) / np.asarray(reduced_roll_rate_)**2


def x_variable(xi):
    """X = sqrt(1 + ξ) [-] (Eq. 16)."""
    return np.sqrt(1.0 + np.asarray(xi))


def characteristic_length(transverse_inertia, mass, static_margin):
    """Characteristic length l = I / (m x_st) [m] (Eq. 14).

    Parameters
    ----------
    transverse_inertia : array_like
        I [kg m²].
    mass : array_like
        m [kg].
    static_margin : array_like
        x_st [m].

    Returns
    -------
    ndarray
        l [m].
    """
    return np.asarray(transverse_inertia) / (np.asarray(mass) * np.asarray(static_margin))


def k_parameter(scale_height, reduced_roll_rate_, speed, flight_path_angle):
    """K = 2 H p_r / (u sin γ) [-] (Eq. 21).

    Parameters
    ----------
    scale_height : array_like
        H [m].
    reduced_roll_rate_ : array_like
        p_r [rad/s].
    speed : array_like
        u [m/s].
    flight_path_angle : array_like
        γ, below the horizontal [rad].

    Returns
    -------
    ndarray
        K [-].
    """
    return (2.0 * np.asarray(scale_height) * np.asarray(reduced_roll_rate_)
            / (np.asarray(speed) * np.sin(flight_path_angle)))
