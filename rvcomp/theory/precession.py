"""The precession angle against x and its inverse (Eqs. 18-20, 29).

With Eq. 11's rate and Eq. 13's growth of ξ with time, the angle through
which the lift vector has turned since entry is a function of x alone
(Eq. 18, integrated in Eqs. 19-20). Its inverse gives the x where the
precession reaches a given angle; Eq. 29, the quarter cycle that completes
the trajectory deflection, is one case of it.
"""

from __future__ import annotations

import math

import numpy as np

from .parameters import _check_k, _mode_sign

__all__ = ["DEFAULT_EPSILON", "precession_angle_derivative", "precession_angle",
           "x_of_precession_angle", "quarter_cycle_x"]

DEFAULT_EPSILON = 1e-6
"""Default ε of Eq. 20: the positive mode is integrated from x = 1 + ε."""

#: Largest number of Newton steps; the monotone iterations converge in far fewer.
_NEWTON_STEPS = 200


def _check_epsilon(epsilon: float) -> float:
    """ε of Eq. 20 as a float, after checking that it is positive and finite."""
    epsilon = float(epsilon)
    if not (epsilon > 0 and math.isfinite(epsilon)):
        raise ValueError(f"epsilon = {epsilon!r}: must be a positive, finite number "
                         "(the positive mode starts at x = 1 + epsilon, Eq. 20)")
    return epsilon


def _turned_angle(x, k, sign: float, epsilon: float, x_minus_1=None):
    """Δψ±(x) of Eqs. 19-20 for real or complex x, without argument checks.

    ``x_minus_1`` is x − 1 given exactly (positive mode near its singular
    start at x = 1, where x − 1 computed from x would lose digits).
    """
    if sign < 0:
        return -k * (math.log(2.0) - 1.0 + x - np.log1p(x))
    x_minus_1 = x - 1.0 if x_minus_1 is None else x_minus_1
    return k * (x_minus_1 + np.log(x_minus_1) - epsilon - math.log(epsilon))


def precession_angle_derivative(x, k, mode: str = "negative"):
    """dψ±/dx = ±K x / (x ∓ 1) [rad] (Eq. 18, from Eqs. 11, 13 and 16).

    The positive mode is singular at x = 1: the exoatmospheric coning lasts an
    infinite time before ξ grows from 0.

    Parameters
    ----------
    x : array_like
        x = sqrt(1 + ξ) [-]; x ≠ 1 for the positive mode.
    k : array_like
        K (Eq. 21) [-].
    mode : {"negative", "positive"}
        Precession mode (upper sign: positive).

    Returns
    -------
    ndarray
        dψ±/dx [rad] per unit x.
    """
    sign = _mode_sign(mode)
    x = np.asarray(x, dtype=float)
    return sign * np.asarray(k) * x / (x - sign)


def precession_angle(x, k, mode: str = "negative", epsilon: float = DEFAULT_EPSILON):
    """Precession angle turned since entry, Δψ±(x) [rad] (Eqs. 19-20).

    Negative mode (Eq. 19), from x = 1:
    Δψ−(x) = −K [ln 2 − 1 + x − ln(1 + x)].
    Positive mode (Eq. 20), from x = 1 + ε because of the singularity at 1:
    Δψ+(x) = K [x − 1 + ln(x − 1) − ε − ln ε].

    Parameters
    ----------
    x : array_like
        x = sqrt(1 + ξ) [-]; x ≥ 1 (negative), x > 1 (positive).
    k : array_like
        K (Eq. 21) [-].
    mode : {"negative", "positive"}
        Precession mode (upper sign: positive).
    epsilon : float
        ε of Eq. 20 [-] (positive mode only).

    Returns
    -------
    ndarray
        Δψ± [rad]: negative for negative precession (p_r > 0).
    """
    sign = _mode_sign(mode)
    if sign > 0:
        epsilon = _check_epsilon(epsilon)
    return _turned_angle(np.asarray(x, dtype=float), np.asarray(k, dtype=float), sign, epsilon)


def _x_negative_mode(c):
    """X ≥ 1 with x − 1 − ln((1 + x)/2) = c (Eq. 19 with |Δψ−| = cK), by Newton's method."""
    # The left side is convex and increasing on x ≥ 1: Newton from the right
    # of the root converges monotonically.
    x = 3.0 + 2.0 * c
    for _ in range(_NEWTON_STEPS):
        step = (x - 1.0 - np.log((1.0 + x) / 2.0) - c) / (1.0 - 1.0 / (1.0 + x))
        x = x - step
        if np.all(np.abs(step) <= 1e-15 * x):
            break
    return x


def _x_positive_mode(c, epsilon: float):
    """X > 1 with Δψ+(x) = cK (Eq. 20), by Newton's method in u = ln(x − 1)."""
    # e^u + u = ε + ln ε + c is convex and increasing in u.
    target = epsilon + math.log(epsilon) + c
    u = np.where(target > 1.0, np.log(np.maximum(target, 1.0)), 1.0)
    for _ in range(_NEWTON_STEPS):
        step = (np.exp(u) + u - target) / (np.exp(u) + 1.0)
        u = u - step
        if np.all(np.abs(step) <= 1e-15 * np.maximum(1.0, np.abs(u))):
            break
    return 1.0 + np.exp(u)


def x_of_precession_angle(angle, k, mode: str = "negative", epsilon: float = DEFAULT_EPSILON):
    """The x at which the lift vector has turned through ``angle`` [rad] (inverse of Eqs. 19-20).

    Solves |Δψ±(x)| = angle for x by Newton's method. Eq. 29 is the negative
    mode with angle = π/2 (:func:`quarter_cycle_x`); the precession cycles of
    :func:`~rvcomp.theory.dispersion.dispersion_integral_cycle_means` end at
    angle = 2πn.

    Parameters
    ----------
    angle : array_like
        Precession angle turned, ≥ 0 [rad].
    k : array_like
        K > 0 [-].
    mode : {"negative", "positive"}
        Precession mode (upper sign: positive).
    epsilon : float
        ε of Eq. 20 (positive mode).

    Returns
    -------
    ndarray
        x [-].
    """
    sign = _mode_sign(mode)
    angle, k = np.broadcast_arrays(np.asarray(angle, dtype=float), _check_k(k))
    if np.any(~(angle >= 0)) or not np.all(np.isfinite(angle)):
        raise ValueError("angle must be finite and >= 0 rad")
    if sign < 0:
        return _x_negative_mode(angle / k)
    return _x_positive_mode(angle / k, _check_epsilon(epsilon))


def quarter_cycle_x(k):
    """x_1 where the lift vector has precessed through its first quarter cycle (Eq. 29).

    Solves ``ln[(x_1 + 1)/2] − x_1 = −π/(2K) − 1``, i.e. Δψ−(x_1) = −π/2 with
    Eq. 19, for x_1 > 1 (:func:`x_of_precession_angle` with angle π/2).

    Parameters
    ----------
    k : array_like
        K > 0 (Eq. 21).

    Returns
    -------
    ndarray
        x_1 [-].
    """
    k = np.asarray(k, dtype=float)
    if np.any(~(k > 0)):
        raise ValueError("K must be positive")
    return x_of_precession_angle(np.pi / 2, k, "negative")
