"""The quasi-steady modes: precession rate and angle-of-attack convergence (Eqs. 8-11, B3).

With θ̈ = θ̇ = 0 in Eq. 2, the axis precesses at ψ̇± (Eq. 8, small-angle
Eq. 11) while the angular-momentum integral (Eqs. 6-7) makes θ converge as
the density grows (Eq. 9, small-angle Eq. 10). Eq. B3 adds the damping of
Appendix B to the convergence (:mod:`rvcomp.theory.damping`). Fig. 4 compares
the exact and small-angle forms.
"""

from __future__ import annotations

import numpy as np

from .damping import damping_exponent
from .parameters import _mode_sign

__all__ = ["precession_rate_exact", "precession_rate_small_angle", "angle_of_attack_exact",
           "angle_of_attack_small_angle", "angle_of_attack_damped"]

#: Bisection steps in cos θ: 64 halvings of an interval ≤ 1 reach machine precision.
_BISECTION_STEPS = 64


def precession_rate_exact(xi, theta, reduced_roll_rate_, mode: str = "negative"):
    """Quasi-steady precession rate, exact for large angles (Eq. 8) [rad/s].

    ψ̇± = (p_r / cos θ)(1 ± sqrt(1 + ξ cos θ)), from Eq. 2 with θ̈ = θ̇ = 0 and
    the static moment of Eq. 5.

    Parameters
    ----------
    xi : array_like
        ξ = ω²/p_r² [-], ξ ≥ 0.
    theta : array_like
        Total angle of attack θ [rad], |θ| < π/2.
    reduced_roll_rate_ : array_like
        p_r = μp/2 [rad/s].
    mode : {"negative", "positive"}
        Precession mode (upper sign: positive).

    Returns
    -------
    ndarray
        ψ̇± [rad/s].
    """
    sign = _mode_sign(mode)
    cos_theta = np.cos(np.asarray(theta, dtype=float))
    return (np.asarray(reduced_roll_rate_) / cos_theta
            * (1.0 + sign * np.sqrt(1.0 + np.asarray(xi, dtype=float) * cos_theta)))


def precession_rate_small_angle(xi, reduced_roll_rate_, mode: str = "negative"):
    """Quasi-steady precession rate, small-angle form (Eq. 11) [rad/s].

    ψ̇± = p_r (1 ± sqrt(1 + ξ)).

    Parameters
    ----------
    xi : array_like
        ξ = ω²/p_r² [-], ξ ≥ 0.
    reduced_roll_rate_ : array_like
        p_r = μp/2 [rad/s].
    mode : {"negative", "positive"}
        Precession mode (upper sign: positive).

    Returns
    -------
    ndarray
        ψ̇± [rad/s].
    """
    sign = _mode_sign(mode)
    return np.asarray(reduced_roll_rate_) * (1.0 + sign * np.sqrt(1.0 + np.asarray(xi,
                                                                                  dtype=float)))


def _eq9_residual(cos_theta, xi, cos_theta0, sign):
    """Eq. 9 as a residual in c = cos θ: 1 + c² ± sqrt(1 + ξc)(1 − c²) − 2c (cos θ_0)^(∓1)."""
    factor = cos_theta0 if sign < 0 else 1.0 / cos_theta0
    c = cos_theta
    return 1.0 + c * c + sign * np.sqrt(1.0 + xi * c) * (1.0 - c * c) - 2.0 * c * factor


def _bisect_cos_theta(xi, cos_theta0, sign):
    """The root c ∈ [cos θ_0, 1] of :func:`_eq9_residual`, by bisection to machine precision."""
    lo, hi = cos_theta0.copy(), np.ones_like(cos_theta0)
    # The residual is ≤ 0 at cos θ_0 and > 0 at 1 for the negative mode; for the
    # positive mode its sign at cos θ_0 is read off.
    lo_sign = (np.sign(_eq9_residual(lo, xi, cos_theta0, sign)) if sign > 0
               else -np.ones_like(cos_theta0))
    for _ in range(_BISECTION_STEPS):
        mid = 0.5 * (lo + hi)
        same = np.sign(_eq9_residual(mid, xi, cos_theta0, sign)) == lo_sign
        lo = np.where(same, mid, lo)
        hi = np.where(same, hi, mid)
    return 0.5 * (lo + hi)


def angle_of_attack_exact(xi, theta0, mode: str = "negative"):
    """Quasi-steady angle of attack θ(ξ), exact for large angles (Eq. 9 solved for θ) [rad].

    Eq. 9, 2 cos θ (cos θ_0)^(∓1) = 1 + cos²θ ± sqrt(1 + ξ cos θ) sin²θ, is
    Eq. 8 substituted in the angular-momentum integral (Eq. 7). Its root
    θ ∈ [0, θ_0] is found by bisection in cos θ on [cos θ_0, 1], where the
    residual changes sign (it is ≤ 0 at cos θ_0 and > 0 at 1 for the negative
    mode, the reverse for the positive mode), to machine precision.

    Parameters
    ----------
    xi : array_like
        ξ ≥ 0 [-].
    theta0 : array_like
        Entry angle of attack θ_0 [rad], 0 ≤ θ_0 < π/2.
    mode : {"negative", "positive"}
        Precession mode (upper sign: positive).

    Returns
    -------
    ndarray
        θ [rad].
    """
    sign = _mode_sign(mode)
    xi, theta0 = np.broadcast_arrays(np.asarray(xi, dtype=float), np.asarray(theta0, dtype=float))
    if np.any(~(xi >= 0)) or not np.all(np.isfinite(xi)):
        raise ValueError("xi must be finite and >= 0")
    if np.any(~((theta0 >= 0) & (theta0 < np.pi / 2))):
        raise ValueError("theta0 must be in [0, pi/2) rad")
    cos_theta = _bisect_cos_theta(xi, np.cos(theta0), sign)
    return np.arccos(np.clip(cos_theta, -1.0, 1.0))


def angle_of_attack_small_angle(xi, theta0):
    """Quasi-steady angle-of-attack convergence, small-angle form (Eq. 10) [rad].

    θ = θ_0 (1 + ξ)^(-1/4), the same for both precession modes.

    Parameters
    ----------
    xi : array_like
        ξ = ω²/p_r² [-], ξ ≥ 0.
    theta0 : array_like
        Entry angle of attack θ_0 [rad].

    Returns
    -------
    ndarray
        θ [rad].
    """
    return np.asarray(theta0, dtype=float) * (1.0 + np.asarray(xi, dtype=float))**-0.25


def angle_of_attack_damped(x, theta0, damping_b, mode: str = "negative", form: str = "derived"):
    """Angle-of-attack convergence with damping (Eq. B3) [rad].

    θ = θ_0 x^(-1/2) exp(E) with E from
    :func:`~rvcomp.theory.damping.damping_exponent`; the printed B3 has
    (1 + ξ)^(−1/2) where x^(-1/2) = (1 + ξ)^(−1/4) is right.

    Parameters
    ----------
    x : array_like
        x = sqrt(1 + ξ) [-].
    theta0 : array_like
        Entry angle of attack θ_0 [rad].
    damping_b : float
        b of Eq. B4 [-].
    mode : {"negative", "positive"}
        Precession mode (the derived exponent differs between them).
    form : {"derived", "printed"}
        Exponent of :func:`~rvcomp.theory.damping.damping_exponent`.

    Returns
    -------
    ndarray
        θ [rad].
    """
    x = np.asarray(x, dtype=float)
    return np.asarray(theta0) * x**-0.5 * np.exp(damping_exponent(x, damping_b, mode, form))
