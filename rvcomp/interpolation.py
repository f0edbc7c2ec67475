"""Tables on a uniform grid as CasADi expressions, looked up in constant time.

A cubic spline through a uniformly spaced table is, on interval k, the cubic
c_0[k] + c_1[k] t + c_2[k] t² + c_3[k] t³ with t = x − x_k. Its interval is
found by index arithmetic, k = floor((x − x_0)/Δx), instead of a search over
the knots, and its four coefficients are fetched from a constant table with
one CasADi ``"linear"`` interpolant (``lookup_mode = "exact"``, the floored
division) evaluated exactly at the knot x_k, where linear interpolation
returns the tabulated row itself. Everything else is plain SX arithmetic, so
the lookup costs the same few operations whatever the size of the table, in
CasADi's virtual machine and in generated C alike, and is differentiated by
CasADi's AD: the knot x_k is piecewise constant in x (floor has zero
derivative), so d/dx is the derivative of the interval's cubic.

The coefficients are those of the not-a-knot interpolating cubic spline (C²,
the spline CasADi's ``"bspline"`` interpolant fits to the same data),
computed once in numpy (:func:`not_a_knot_coefficients`).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

__all__ = ["not_a_knot_coefficients", "evaluate_cubic", "UniformCubicSpline"]


def _solve_141(rhs: np.ndarray) -> np.ndarray:
    """Solve the tridiagonal [1, 4, 1] system for each column of ``rhs`` (Thomas algorithm).

    The recurrences run on Python floats: numpy's per-element overhead made
    the 2,000-row atmosphere tables cost 20 ms of every start-up. The
    arithmetic, and so every bit of the result, is that of the numpy loop.
    """
    size = rhs.shape[0]
    diagonal = [4.0] * size
    ratios = [0.0] * size
    for k in range(1, size):
        ratios[k] = 1.0 / diagonal[k - 1]
        diagonal[k] -= ratios[k]
    solution = np.empty_like(rhs)
    for column in range(rhs.shape[1]):
        x = rhs[:, column].tolist()
        for k in range(1, size):
            x[k] -= ratios[k] * x[k - 1]
        x[-1] /= diagonal[-1]
        for k in range(size - 2, -1, -1):
            x[k] = (x[k] - x[k + 1]) / diagonal[k]
        solution[:, column] = x
    return solution


def not_a_knot_coefficients(step: float, values) -> np.ndarray:
    """Coefficients of the not-a-knot cubic spline through values on a uniform grid.

    Parameters
    ----------
    step : float
        Grid spacing Δx > 0.
    values : array_like, shape (n,) or (n, m)
        y_k at x_k = x_0 + k Δx, n ≥ 4 (m curves on one grid: one column each).

    Returns
    -------
    ndarray, shape (n - 1, 4) or (n - 1, 4, m)
        Row k: (c_0, c_1, c_2, c_3) of the cubic on [x_k, x_{k+1}] in powers
        of t = x − x_k.

    Notes
    -----
    With M_k = S''(x_k), the interior conditions are
    M_{k−1} + 4 M_k + M_{k+1} = 6 (y_{k+1} − 2 y_k + y_{k−1}) / Δx², and
    not-a-knot (S''' continuous at x_1 and x_{n−2}) eliminates M_0 and
    M_{n−1}: on a uniform grid it leaves 6 M_1 and 6 M_{n−2} equal to their
    right-hand sides, and the [1, 4, 1] system between them is solved by
    forward elimination and back substitution.
    """
    y = np.asarray(values, dtype=float)
    if y.ndim == 1:
        return not_a_knot_coefficients(step, y[:, None])[:, :, 0]
    if y.ndim != 2:
        raise ValueError("values must have shape (n,) or (n, m)")
    n = y.shape[0]
    if n < 4:
        raise ValueError("a not-a-knot cubic spline needs at least 4 values")
    if not step > 0:
        raise ValueError("step must be positive")
    rhs = 6.0 * (y[2:] - 2.0 * y[1:-1] + y[:-2]) / step**2   # rows k = 1 .. n-2
    m = np.empty_like(y)
    m[1], m[n - 2] = rhs[0] / 6.0, rhs[-1] / 6.0
    inner = rhs[1:-1].copy()                                  # unknowns M_2 .. M_{n-3}
    if len(inner):
        inner[0] -= m[1]
        inner[-1] -= m[n - 2]
        m[2:n - 2] = _solve_141(inner)
    m[0] = 2.0 * m[1] - m[2]
    m[n - 1] = 2.0 * m[n - 2] - m[n - 3]
    slope = (y[1:] - y[:-1]) / step - step * (2.0 * m[:-1] + m[1:]) / 6.0
    return np.stack([y[:-1], slope, 0.5 * m[:-1], (m[1:] - m[:-1]) / (6.0 * step)], axis=1)


def evaluate_cubic(start: float, step: float, coefficients, x, slope: bool = False):
    """The spline of :func:`not_a_knot_coefficients` at ``x``, in numpy (one curve).

    The same interval arithmetic as :class:`UniformCubicSpline` in the CasADi
    graph; beyond the table the end cubics extrapolate.

    Parameters
    ----------
    start, step : float
        x_0 and Δx of the grid.
    coefficients : ndarray, shape (n - 1, 4)
        The per-interval coefficients.
    x : array_like
        Where to evaluate.
    slope : bool
        Also return the derivative.

    Returns
    -------
    ndarray, or tuple of ndarray
        S(x), and with ``slope`` S'(x).
    """
    x = np.asarray(x, dtype=float)
    index = np.clip(np.floor((x - start) / step).astype(int), 0, len(coefficients) - 1)
    t = x - (start + index * step)
    c0, c1, c2, c3 = coefficients[index].T if x.ndim else coefficients[index]
    value = c0 + t * (c1 + t * (c2 + t * c3))
    if not slope:
        return value
    return value, c1 + t * (2.0 * c2 + 3.0 * t * c3)


@dataclass(frozen=True, eq=False)
class UniformCubicSpline:
    """Cubic splines on a uniform grid, evaluated on CasADi expressions in O(1).

    Outside the grid the first or last interval's cubic is extrapolated.

    Parameters
    ----------
    name : str
        Name of the CasADi interpolant holding the coefficient table.
    start : float
        x_0, the first knot.
    step : float
        Δx, the knot spacing.
    coefficients : ndarray, shape (n - 1, 4) or (n - 1, 4, m)
        Row k: the cubic on interval k in powers of x − x_k, of one curve or
        of m curves (:func:`not_a_knot_coefficients`).
    """

    name: str
    start: float
    step: float
    coefficients: np.ndarray

    @classmethod
    def through(cls, name: str, start: float, step: float, values) -> "UniformCubicSpline":
        """The not-a-knot spline through ``values`` at x_0 + k Δx.

        Parameters
        ----------
        name : str
            Name of the CasADi interpolant.
        start : float
            x_0.
        step : float
            Δx.
        values : array_like, shape (n,) or (n, m)
            y_k, one column per curve.

        Returns
        -------
        UniformCubicSpline
        """
        return cls(name, float(start), float(step), not_a_knot_coefficients(step, values))

    def __post_init__(self):
        rows = np.asarray(self.coefficients, dtype=float)
        if rows.ndim == 2:
            rows = rows[:, :, None]
        if rows.ndim != 3 or rows.shape[1] != 4 or rows.shape[0] < 2:
            raise ValueError("coefficients must have shape (intervals, 4) or (intervals, 4, m), "
                             "at least 2 intervals")
        knots = [self.start + k * self.step for k in range(rows.shape[0])]
        # Row k of the table: c_0 .. c_3 of every curve, c_j of curve i at j m + i.
        table = ca.interpolant(self.name, "linear", [knots], rows.ravel().tolist(),
                               {"lookup_mode": ["exact"]})
        object.__setattr__(self, "_table", table)
        object.__setattr__(self, "_curves", rows.shape[2])

    @property
    def intervals(self) -> int:
        """Number of intervals n − 1."""
        return int(np.asarray(self.coefficients).shape[0])

    def __call__(self, x):
        """The spline(s) at ``x``.

        Parameters
        ----------
        x : casadi.SX, casadi.MX or float
            Abscissa (a scalar).

        Returns
        -------
        casadi.SX or casadi.MX (casadi.DM for a float)
            S(x): a scalar, or a column of the m curves.
        """
        index = ca.fmin(ca.fmax(ca.floor((x - self.start) / self.step), 0), self.intervals - 1)
        knot = self.start + index * self.step
        c = self._table(knot)
        m = self._curves
        t = x - knot
        return ((c[3 * m:4 * m] * t + c[2 * m:3 * m]) * t + c[m:2 * m]) * t + c[0:m]
