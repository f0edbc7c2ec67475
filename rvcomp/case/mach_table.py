"""Monotone C¹ cubic interpolation of aerodynamic tables in Mach number, numpy and CasADi.

A coefficient tabulated at Mach numbers x_0 < ... < x_{N−1} is the cubic
Hermite interpolant of its values y_k with the slopes d_k of Fritsch and
Carlson (F. N. Fritsch and R. E. Carlson, "Monotone piecewise cubic
interpolation", SIAM J. Numer. Anal. 17, 1980) in the weighted harmonic-mean
form of Fritsch and Butland that scipy's ``PchipInterpolator`` also uses:

    d_k = 0 where the neighbouring secants δ_{k−1}, δ_k differ in sign or one is 0,
    d_k = (w_1 + w_2) / (w_1/δ_{k−1} + w_2/δ_k), w_1 = 2h_k + h_{k−1}, w_2 = h_k + 2h_{k−1},

so the interpolant is monotone wherever the data are, never overshoots a
table entry, and has a continuous first derivative. Beyond the ends the
coefficient is held at the end values; the end slopes are set to zero so that
the hold joins with a continuous derivative too (IPOPT and CVODES see a C¹
function of Mach everywhere). Zero end slopes keep the interpolant monotone
(they lie inside the Fritsch-Carlson region).

The slopes are computed in numpy when a case is read
(:func:`pchip_slopes`). The CasADi evaluation (:func:`casadi_tables`) needs
no interval lookup (SX graphs have no table-lookup node): a C¹ piecewise
cubic is the first interval's cubic plus, at each interior knot x_i, the
change of the cubic there, which for a C¹ join is A_i (x − x_i)² + B_i
(x − x_i)³ only; so with the Mach number clamped to the table,

    y(x) = c_0 + c_1 t + c_2 t² + c_3 t³ + Σ_i (x − x_i)₊² (A_i + B_i (x − x_i)₊),

t = x − x_0 and u₊ = max(u, 0) (the truncated power basis). The ramps
(x − x_i)₊ are shared by every column, each column costs four operations per
knot, and the value is the same Hermite cubic to rounding (1e-12 relative of
the table's values for the issue's tables; the ramps' cancellation grows with
the number of knots to the right of x). :func:`evaluate_tables` evaluates the
same interpolant in numpy, in the local power form of each interval.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

__all__ = ["pchip_slopes", "hermite_power_coefficients", "truncated_power_coefficients",
           "evaluate_tables", "casadi_tables"]


def pchip_slopes(knots, values) -> np.ndarray:
    """Fritsch-Carlson (Fritsch-Butland) slopes of a monotone cubic, zero at both ends.

    Parameters
    ----------
    knots : array_like, shape (N,)
        Strictly increasing abscissae (Mach numbers) [-], N ≥ 2.
    values : array_like, shape (N,)
        The tabulated values.

    Returns
    -------
    ndarray, shape (N,)
        d_k, the derivative of the interpolant at each knot [value per unit Mach].
    """
    x = np.asarray(knots, dtype=float)
    y = np.asarray(values, dtype=float)
    slopes = np.zeros_like(y)
    if x.size < 3:
        return slopes
    h = np.diff(x)
    secant = np.diff(y) / h
    w1 = 2.0 * h[1:] + h[:-1]
    w2 = h[1:] + 2.0 * h[:-1]
    same_sign = secant[:-1] * secant[1:] > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        harmonic = (w1 + w2) / (w1 / secant[:-1] + w2 / secant[1:])
    slopes[1:-1] = np.where(same_sign, harmonic, 0.0)
    return slopes


def hermite_power_coefficients(knots, values, slopes) -> np.ndarray:
    """The cubic of each interval in powers of t = x − x_i.

    Parameters
    ----------
    knots, values, slopes : array_like, shape (N,)
        x_k, y_k and d_k of the Hermite interpolant.

    Returns
    -------
    ndarray, shape (N − 1, 4)
        (c_0, c_1, c_2, c_3) per interval: y = c_0 + c_1 t + c_2 t² + c_3 t³.
    """
    x = np.asarray(knots, dtype=float)
    y = np.asarray(values, dtype=float)
    d = np.asarray(slopes, dtype=float)
    h = np.diff(x)
    secant = np.diff(y) / h
    c2 = (3.0 * secant - 2.0 * d[:-1] - d[1:]) / h
    c3 = (d[:-1] + d[1:] - 2.0 * secant) / h**2
    return np.column_stack([y[:-1], d[:-1], c2, c3])


def evaluate_tables(mach, knots, table_values, table_slopes) -> np.ndarray:
    """The interpolated columns at ``mach`` (numpy), held constant beyond the ends.

    Parameters
    ----------
    mach : array_like
        Mach numbers [-].
    knots : array_like, shape (N,)
        The table's Mach numbers.
    table_values, table_slopes : array_like, shape (columns, N)
        Values and slopes (:func:`pchip_slopes`) of each column.

    Returns
    -------
    ndarray, shape (columns,) + shape of ``mach``
        Each column's value.
    """
    x = np.asarray(knots, dtype=float)
    m = np.clip(np.asarray(mach, dtype=float), x[0], x[-1])
    interval = np.clip(np.searchsorted(x, m, side="right") - 1, 0, x.size - 2)
    t = m - x[interval]
    out = []
    for values, slopes in zip(np.atleast_2d(table_values), np.atleast_2d(table_slopes),
                              strict=True):
        c = hermite_power_coefficients(x, values, slopes)[interval]
        out.append(c[..., 0] + t * (c[..., 1] + t * (c[..., 2] + t * c[..., 3])))
    return np.array(out)


def truncated_power_coefficients(knots, values, slopes) -> tuple:
    """The interpolant in the truncated power basis: the first cubic and the knots' jumps.

    Parameters
    ----------
    knots, values, slopes : array_like, shape (N,)
        x_k, y_k and d_k of the C¹ Hermite interpolant.

    Returns
    -------
    first : ndarray, shape (4,)
        (c_0, c_1, c_2, c_3) of the first interval, in powers of x − x_0.
    quadratic, cubic : ndarray, shape (N − 2,)
        A_i and B_i: the jumps of the coefficients of (x − x_i)² and (x − x_i)³
        at the interior knots.
    """
    x = np.asarray(knots, dtype=float)
    c = hermite_power_coefficients(x, values, slopes)
    h = np.diff(x)
    # The previous interval's cubic re-expanded about x_i keeps its cubic coefficient and
    # has the quadratic one c_2 + 3 c_3 h; C¹ leaves only these two to jump.
    quadratic = c[1:, 2] - (c[:-1, 2] + 3.0 * c[:-1, 3] * h[:-1])
    cubic = c[1:, 3] - c[:-1, 3]
    return c[0], quadratic, cubic


def casadi_tables(mach, knots, table_values, table_slopes) -> list:
    """The interpolated columns as CasADi expressions of ``mach``, held constant beyond the ends.

    Parameters
    ----------
    mach : casadi.SX or casadi.MX
        The Mach number, a scalar expression [-].
    knots : sequence of float, length N
        The table's Mach numbers (constants of the graph).
    table_values, table_slopes : sequence of sequences, shape (columns, N)
        Values and slopes of each column (constants of the graph).

    Returns
    -------
    list of casadi expressions
        One per column.
    """
    x = np.asarray(knots, dtype=float)
    clamped = ca.fmin(ca.fmax(mach, x[0]), x[-1])
    t = clamped - x[0]
    ramps = [ca.fmax(clamped - knot, 0.0) for knot in x[1:-1]]
    squares = [ramp * ramp for ramp in ramps]
    columns = []
    for values, slopes in zip(table_values, table_slopes, strict=True):
        first, quadratic, cubic = truncated_power_coefficients(x, values, slopes)
        expression = first[0] + t * (first[1] + t * (first[2] + t * first[3]))
        for ramp, square, a, b in zip(ramps, squares, quadratic, cubic, strict=True):
            if a != 0.0 or b != 0.0:
                expression = expression + square * (a + b * ramp)
        columns.append(expression)
    return columns
