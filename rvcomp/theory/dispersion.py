"""The dispersion velocity and the dispersion integral G (Eqs. 15-17, 22-26, Appendix A).

The lift of the converging, precessing vehicle (Eq. 14) changes the
transverse velocity by V = l p_r θ_0 G (Eqs. 15-17 with Eq. 21), where
G(X) = −iK ∫₁^X sqrt(x) F(x) exp[iΔψ(x)] dx (Eq. 22) with the optional
factor F of the lift curve (Eqs. 24-25) and of the damping (Eq. B5). G
oscillates about a mean level Ḡ, about −2 for negative precession
(Appendix A, Eq. A15, Figs. 5-6), which gives the net dispersion velocity
of Eq. 23 (Eq. 26 with the small-angle lift curve).
"""

from __future__ import annotations

import math

import numpy as np

from . import _quadrature
from .damping import _derived_exponent, _derived_exponent_slope
from .parameters import _check_k, _mode_sign
from .precession import (
    DEFAULT_EPSILON,
    _check_epsilon,
    _turned_angle,
    precession_angle_derivative,
    x_of_precession_angle,
)

__all__ = ["AVERAGE_METHODS", "dispersion_velocity_eq23", "dispersion_velocity_eq26",
           "dispersion_velocity_from_integral", "lift_curve_factor", "dispersion_integral",
           "dispersion_integral_inflection_points", "dispersion_integral_cycle_means",
           "dispersion_integral_average"]

AVERAGE_METHODS = ("limit", "inflection", "cycle")
"""Estimates of Ḡ offered by :func:`dispersion_integral_average`."""


# --- the net dispersion velocity in closed form (Eqs. 17, 23, 26) ------------------------


def dispersion_velocity_eq23(roll_inertia, roll_rate, angle_of_attack, mass, static_margin):
    """Net dispersion velocity V̄− = −I_x p θ_0 / (m x_st) (Eq. 23), negative precession.

    Parameters
    ----------
    roll_inertia : array_like
        I_x [kg m²].
    roll_rate : array_like
        p [rad/s].
    angle_of_attack : array_like
        Entry angle of attack θ_0 [rad].
    mass : array_like
        m [kg].
    static_margin : array_like
        x_st [m].

    Returns
    -------
    ndarray
        V̄− [m/s].
    """
    return (-np.asarray(roll_inertia) * np.asarray(roll_rate) * np.asarray(angle_of_attack)
            / (np.asarray(mass) * np.asarray(static_margin)))


def dispersion_velocity_eq26(roll_inertia, roll_rate, angle_of_attack, mass, static_margin,
                             axial_force_coefficient, normal_force_slope):
    """V̄− = −(I_x p θ_0 / m x_st)(1 − C_A / C_Nα) (Eq. 26): Eq. 23 with Eq. 24's lift.

    Parameters
    ----------
    roll_inertia, roll_rate, angle_of_attack, mass, static_margin : array_like
        I_x [kg m²], p [rad/s], θ_0 [rad], m [kg], x_st [m], as in
        :func:`dispersion_velocity_eq23`.
    axial_force_coefficient : array_like
        C_A [-].
    normal_force_slope : array_like
        C_Nα [1/rad].

    Returns
    -------
    ndarray
        V̄− [m/s].
    """
    return dispersion_velocity_eq23(roll_inertia, roll_rate, angle_of_attack, mass,
                                    static_margin) * (
        1.0 - np.asarray(axial_force_coefficient) / np.asarray(normal_force_slope))


def dispersion_velocity_from_integral(g, roll_inertia, roll_rate, angle_of_attack, mass,
                                      static_margin):
    """V = l p_r θ_0 G = I_x p θ_0 G / (2 m x_st) [m/s] (Eq. 17 with Eqs. 21-22).

    With Ḡ = −2 this is Eq. 23; with the average of G including the Eq. 25
    factor it is the paper's corrected value (−1.78 → −2.59 ft/s).

    Parameters
    ----------
    g : complex or array_like
        G or its average Ḡ [-].
    roll_inertia : float
        I_x [kg m²].
    roll_rate : float
        p [rad/s].
    angle_of_attack : float
        θ_0 [rad].
    mass : float
        m [kg].
    static_margin : float
        x_st [m].

    Returns
    -------
    ndarray
        V = v + i w [m/s], complex when G is.
    """
    return (np.asarray(g) * np.asarray(roll_inertia) * np.asarray(roll_rate)
            * np.asarray(angle_of_attack) / (2.0 * np.asarray(mass) * np.asarray(static_margin)))


# --- the integrand of G (Eqs. 22, 24-25, B5) ---------------------------------------------


def lift_curve_factor(x, theta0=None, axial_over_normal=None):
    """C_L/C_N per unit angle along the convergence (Eqs. 24-25) [-].

    cos(θ_0/sqrt(x)) − C_A/C_Nα, with θ = θ_0/sqrt(x) from Eqs. 10 and 16.
    With ``theta0=None`` the cosine is 1 (Eq. 26: 1 − C_A/C_Nα); with both
    None the factor is 1 (Eq. 22 as printed).

    Parameters
    ----------
    x : array_like
        x = sqrt(1 + ξ) [-].
    theta0 : float, optional
        Entry angle of attack θ_0 [rad].
    axial_over_normal : float, optional
        C_A / C_Nα [-] (C_Nα per radian); None means 0.

    Returns
    -------
    ndarray
        The factor [-], shaped like ``x``.
    """
    x = np.asarray(x)
    a = 0.0 if axial_over_normal is None else float(axial_over_normal)
    if theta0 is None:
        return np.full(np.shape(x), 1.0 - a)
    return np.cos(float(theta0) / np.sqrt(x)) - a


def _lift_curve_factor_log_derivative(x, theta0, axial_over_normal):
    """D ln(lift_curve_factor)/dx."""
    if theta0 is None:
        return np.zeros(np.shape(x))
    a = 0.0 if axial_over_normal is None else float(axial_over_normal)
    arg = float(theta0) / np.sqrt(x)
    return np.sin(arg) * 0.5 * arg / x / (np.cos(arg) - a)


class _Integrand:
    """G'(x) = −iK sqrt(x) F(x) exp[iΔψ(x)] and its pieces for one (K, mode, factors)."""

    def __init__(self, k, mode, theta0, axial_over_normal, damping_b, epsilon):
        self.k = float(_check_k(k))
        self.sign = _mode_sign(mode)
        self.mode = mode
        self.theta0 = None if theta0 is None else float(theta0)
        self.a = None if axial_over_normal is None else float(axial_over_normal)
        self.b = float(damping_b)
        if not math.isfinite(self.b):
            raise ValueError("damping_b must be finite")
        self.epsilon = _check_epsilon(epsilon) if self.sign > 0 else 0.0
        self.start = 1.0 + self.epsilon

    def phase(self, x, x_minus_1=None):
        """Δψ at x (Eqs. 19-20; complex x allowed), x − 1 given exactly near the start."""
        return _turned_angle(x, self.k, self.sign, self.epsilon, x_minus_1)

    def amplitude(self, x):
        """q(x) = K sqrt(x) F(x): G' = −i q e^{iΔψ}."""
        return (self.k * np.sqrt(x) * lift_curve_factor(x, self.theta0, self.a)
                * np.exp(_derived_exponent(x, self.b, self.sign)))

    def __call__(self, x, x_minus_1=None):
        return -1j * self.amplitude(x) * np.exp(1j * self.phase(x, x_minus_1))

    def amplitude_log_derivative(self, x):
        """q'/q (real x)."""
        return (0.5 / x + _lift_curve_factor_log_derivative(x, self.theta0, self.a)
                + _derived_exponent_slope(x, self.b, self.sign))

    def phase_derivative(self, x):
        """dΔψ/dx (Eq. 18, real x)."""
        return precession_angle_derivative(x, self.k, self.mode)


def dispersion_integral(x, k, mode: str = "negative", theta0=None, axial_over_normal=None,
                        damping_b: float = 0.0, epsilon: float = DEFAULT_EPSILON):
    """The dispersion integral G as a function of its upper limit [-] (Eqs. 22, 25, B5).

    G(X) = −iK ∫ sqrt(x) F(x) exp[iΔψ±(x)] dx from 1 (negative mode) or
    1 + ε (positive mode, Eq. 20) to X, with the optional factor
    F(x) = [cos(θ_0/sqrt x) − C_A/C_Nα] exp(E(x)) (Eqs. 25 and B5, E the
    derived exponent of :func:`~rvcomp.theory.damping.damping_exponent`).
    The transverse velocity is V = l p_r θ_0 G (Eq. 17 with Eq. 21); see
    :func:`dispersion_velocity_from_integral`.

    The integrand oscillates ever faster in ψ while its amplitude grows as
    sqrt(x); it is integrated by a composite 10-point Gauss-Legendre rule on
    panels over which Δψ changes by at most 0.5 rad (accurate to about 1e-13),
    with the positive mode's logarithmic singularity at x = 1 removed by the
    substitution s = ln(x − 1).

    Parameters
    ----------
    x : array_like
        Upper limits X [-], ≥ 1 (≥ 1 + ε for the positive mode).
    k : float or array_like
        K (Eq. 21) [-], broadcast against ``x``.
    mode : {"negative", "positive"}
        Precession mode.
    theta0 : float, optional
        θ_0 [rad] for the lift-curve factor of Eq. 25.
    axial_over_normal : float, optional
        C_A / C_Nα [-] for Eq. 25 (or Eq. 26 when ``theta0`` is None).
    damping_b : float
        b of Eq. B4 [-]; 0 for no damping.
    epsilon : float
        ε of Eq. 20 (positive mode only).

    Returns
    -------
    ndarray of complex
        G [-], shaped like the broadcast of ``x`` and ``k``.
    """
    x, k = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(k, dtype=float))
    out = np.zeros(x.shape, dtype=complex)
    for kk in np.unique(k):
        sel = k == kk
        out[sel] = _quadrature.integral_to(
            _Integrand(kk, mode, theta0, axial_over_normal, damping_b, epsilon), x[sel])
    return out


# --- the average of G (Appendix A) ------------------------------------------------------


def _inflection_curvature(integrand: _Integrand, part: str):
    """A function of x with the sign of v'' (part "real") or w'' (part "imag")."""
    # With G' = −i q e^{iψ}: v' = q sin ψ, w' = −q cos ψ, so
    # v'' ∝ (q'/q) sin ψ + ψ' cos ψ and w'' ∝ −(q'/q) cos ψ + ψ' sin ψ.
    def curvature(x):
        psi = integrand.phase(x)
        log_slope = integrand.amplitude_log_derivative(x)
        dpsi = integrand.phase_derivative(x)
        if part == "real":
            return log_slope * np.sin(psi) + dpsi * np.cos(psi)
        return -log_slope * np.cos(psi) + dpsi * np.sin(psi)

    return curvature


def _inflection_search_range(integrand: _Integrand, count: int) -> tuple[float, float]:
    """An interval of x holding the first ``count`` inflection points, with margin.

    The positive mode's phase spins without bound as x → 1 (Eq. 20); its
    inflection points are counted from x = 2, past that singular region.
    """
    lo = 1.0 if integrand.sign < 0 else 2.0
    turned_lo = abs(float(integrand.phase(lo))) if integrand.sign > 0 else 0.0
    hi = float(x_of_precession_angle(turned_lo + (count + 2) * np.pi, integrand.k,
                                     integrand.mode, integrand.epsilon or DEFAULT_EPSILON))
    return lo, hi


def _inflection_points(integrand: _Integrand, count: int, part: str):
    """The first ``count`` x where the real (or imaginary) part of G has v'' = 0 (Eqs. A4-A5).

    The sign changes of v'' are bracketed on a grid of 0.05/K and each root
    refined by 60 bisections.
    """
    if part not in ("real", "imag"):
        raise ValueError(f"part = {part!r}: must be 'real' or 'imag'")
    curvature = _inflection_curvature(integrand, part)
    lo, hi = _inflection_search_range(integrand, count)
    n = int(math.ceil((hi - lo) * max(integrand.k, 1.0) / 0.05)) + 2
    grid = np.linspace(lo, hi, n)
    values = curvature(grid)
    idx = np.nonzero(np.sign(values[:-1]) * np.sign(values[1:]) < 0)[0][:count]
    if idx.size < count:
        raise ValueError(f"found only {idx.size} inflection points up to x = {hi:g}")
    a, b, fa = grid[idx], grid[idx + 1], values[idx]
    for _ in range(60):
        m = 0.5 * (a + b)
        fm = curvature(m)
        left = np.sign(fm) == np.sign(fa)
        a, fa = np.where(left, m, a), np.where(left, fm, fa)
        b = np.where(left, b, m)
    return 0.5 * (a + b)


def dispersion_integral_inflection_points(k, mode: str = "negative", count: int = 12,
                                          part: str = "real", theta0=None,
                                          axial_over_normal=None, damping_b: float = 0.0,
                                          epsilon: float = DEFAULT_EPSILON):
    """Appendix A's average points: where v = Re G (or w = Im G) has an inflection.

    Appendix A defines the average value of v as occurring where v''(y) = 0
    (Eqs. A4-A5, Fig. A1): with v' = f sin ψ, at tan ψ(y_n) = −f ψ'/f'. The
    roots are bracketed on a fine grid and refined by bisection.

    Parameters
    ----------
    k : float
        K [-].
    mode : {"negative", "positive"}
        Appendix A treats the negative mode; for the positive mode the points
        are counted from x = 2, past the singular start of Eq. 20.
    count : int
        Number of inflection points.
    part : {"real", "imag"}
        Inflection points of v (real) or of w (imaginary part).
    theta0, axial_over_normal, damping_b, epsilon
        As in :func:`dispersion_integral`.

    Returns
    -------
    x : ndarray
        x_n = 1 + y_n [-].
    g : ndarray of complex
        G(x_n) [-]; its real (or imaginary) part is the sequence of Fig. A1.
    """
    integrand = _Integrand(k, mode, theta0, axial_over_normal, damping_b, epsilon)
    if not (isinstance(count, (int, np.integer)) and count >= 1):
        raise ValueError(f"count = {count!r}: must be a positive integer")
    x = _inflection_points(integrand, int(count), part)
    return x, _quadrature.integral_to(integrand, x)


def dispersion_integral_cycle_means(k, mode: str = "negative", cycles: int = 10, theta0=None,
                                    axial_over_normal=None, damping_b: float = 0.0,
                                    epsilon: float = DEFAULT_EPSILON):
    """Mean of G over each precession cycle, (1/Δψ) ∫ G dψ over |Δψ| = 2π [-].

    The same lift-angle average as the exact simulation's per-cycle means
    (:mod:`rvcomp.simulation`). Cycle n runs from |Δψ| = 2π(n − 1) to 2πn
    (Eqs. 19-20); the integral is evaluated by parts,
    ∫ G dψ = [G Δψ] − ∫ Δψ G'(x) dx, with the quadrature of
    :func:`dispersion_integral`.

    Parameters
    ----------
    k : float
        K (Eq. 21) [-].
    mode : {"negative", "positive"}
        Precession mode.
    cycles : int
        Number of precession cycles, ≥ 1.
    theta0, axial_over_normal, damping_b, epsilon
        θ_0 [rad], C_A/C_Nα [-], b of Eq. B4 [-] and ε of Eq. 20 [-], as in
        :func:`dispersion_integral`.

    Returns
    -------
    edges : ndarray
        x at the cycle ends, ``cycles + 1`` values [-].
    means : ndarray of complex
        The per-cycle means [-].
    """
    integrand = _Integrand(k, mode, theta0, axial_over_normal, damping_b, epsilon)
    if not (isinstance(cycles, (int, np.integer)) and cycles >= 1):
        raise ValueError(f"cycles = {cycles!r}: must be a positive integer")
    turns = 2.0 * np.pi * np.arange(cycles + 1)
    edges = x_of_precession_angle(turns, integrand.k, mode, epsilon)
    edges[0] = integrand.start
    g = _quadrature.integral_to(integrand, edges)
    psi_g = _quadrature.integral_to(integrand, edges, weight=integrand.phase)
    psi = integrand.sign * turns
    # ∫ G dψ over cycle n = G ψ |  − ∫ ψ G' dx
    integral = (g[1:] * psi[1:] - g[:-1] * psi[:-1]) - (psi_g[1:] - psi_g[:-1])
    return edges, integral / (psi[1:] - psi[:-1])


def _inflection_average(integrand: _Integrand, count: int) -> complex:
    """The centred (1/4, 1/2, 1/4) mean of G at the last three of ``count`` inflection points."""
    if count < 3:
        raise ValueError("the inflection average needs count >= 3 points")
    parts = []
    for part in ("real", "imag"):
        xs = _inflection_points(integrand, int(count), part)
        values = getattr(_quadrature.integral_to(integrand, xs), part)
        parts.append(0.25 * values[-3] + 0.5 * values[-2] + 0.25 * values[-1])
    return complex(parts[0], parts[1])


def dispersion_integral_average(k, mode: str = "negative", method: str = "limit", theta0=None,
                                axial_over_normal=None, damping_b: float = 0.0,
                                epsilon: float = DEFAULT_EPSILON, count: int = 12):
    """The average value Ḡ of the oscillating dispersion integral [-] (Appendix A, Figs. 5-6).

    G(X) oscillates about a mean level with an amplitude growing as sqrt(X);
    the paper's Ḡ = −2.0 (negative precession, Eq. A15) and −1.78 (with the
    Eq. 25 factor at K = 1.68) are that level. Three estimates are offered;
    all converge to the same value:

    ``"limit"`` (default)
        The level itself: the Abel limit of G(X) as X → ∞, evaluated exactly
        by a contour integral (for b > 0 it is G(∞)).
    ``"inflection"``
        Appendix A's definition: the values of v (w) at the inflection points
        of v (w) (Eqs. A4-A5, Fig. A1). Successive values alternate about the
        mean with a slowly decaying residual (A13 keeps only the first,
        which tends to −2 for large K only); the mean line through them is
        the centred (1/4, 1/2, 1/4) average of the last three of ``count``
        points, which cancels the alternating residual and its slope.
    ``"cycle"``
        The mean of the per-cycle means (1/2π)∫G dψ over the first ``count``
        precession cycles (:func:`dispersion_integral_cycle_means`): the
        quantity the exact simulation reports as the net dispersion velocity.

    Parameters
    ----------
    k : float or array_like
        K (Eq. 21) [-]; an array gives an array of averages.
    mode : {"negative", "positive"}
        Precession mode.
    method : {"limit", "inflection", "cycle"}
        Estimate of the average.
    theta0, axial_over_normal, damping_b, epsilon
        As in :func:`dispersion_integral`.
    count : int
        Inflection points or cycles used (methods "inflection", "cycle").

    Returns
    -------
    complex or ndarray of complex
        Ḡ = v̄ + i w̄ [-].
    """
    if method not in AVERAGE_METHODS:
        raise ValueError(f"method = {method!r}: must be one of {', '.join(AVERAGE_METHODS)}")
    if float(damping_b) < 0:
        raise ValueError("damping_b must be >= 0: with b < 0 the oscillation grows without "
                         "bound and G has no average")
    k_arr = np.asarray(k, dtype=float)
    out = np.empty(k_arr.shape, dtype=complex)
    for idx, kk in np.ndenumerate(k_arr):
        integrand = _Integrand(kk, mode, theta0, axial_over_normal, damping_b, epsilon)
        if method == "limit":
            out[idx] = _quadrature.contour_limit(integrand)
        elif method == "cycle":
            out[idx] = np.mean(dispersion_integral_cycle_means(
                kk, mode, count, theta0, axial_over_normal, damping_b, epsilon)[1])
        else:
            out[idx] = _inflection_average(integrand, count)
    return complex(out) if out.ndim == 0 else out
