"""The dispersion integral G of Eq. 22 and Appendix A, independently, by mpmath quadrature.

Negative precession in y = x − 1 (Eqs. A1 to A3):
G(Y) = −iK ∫_0^Y F(y) e^{iψ(y)} dy with ψ(y) = K[ln(1 + y/2) − y] and
F(y) = sqrt(1 + y) times optional factors (Eq. 25, Eq. B6). Appendix A
defines the average Ḡ by the values of v = Re G at the inflection points of v.
This is a second route to G beside the Gauss-Legendre quadrature of
:func:`rvcomp.theory.dispersion_integral`; the derivations compare the two.
"""

from __future__ import annotations

import math

import mpmath
import numpy as np
import sympy as sp

from .numerics import lambdify_mp
from .symbols import K, psi_of_y, y

__all__ = ["psi_negative", "dispersion_integral", "inflection_points", "average_g"]


def psi_negative(K_, y_):
    """ψ(y) = K[ln(1 + y/2) − y] (A2) in mpmath.

    Parameters
    ----------
    K_ : mpmath number or float
        K of Eq. 21 [-].
    y_ : mpmath number or float
        y = x − 1 [-].
    """
    return K_ * (mpmath.log(1 + y_ / 2) - y_)


def dispersion_integral(K_: float, upper: float, amplitude=None) -> complex:
    """G(Y) of Eq. A1 at Y = ``upper``, by mpmath quadrature.

    Parameters
    ----------
    K_ : float
        K of Eq. 21 [-].
    upper : float
        Upper limit Y of y = x − 1 [-].
    amplitude : callable, optional
        F(y) of mpmath numbers (default sqrt(1 + y)).

    Returns
    -------
    complex
        G(Y) = v + iw [-].
    """
    K_, upper = mpmath.mpf(K_), mpmath.mpf(upper)
    F = amplitude or (lambda y_: mpmath.sqrt(1 + y_))
    # Nodes every quarter oscillation keep each panel free of sign changes.
    panels = max(2, int(float(K_ * upper) / (math.pi / 2)) + 2)
    nodes = mpmath.linspace(0, upper, panels)
    real = mpmath.quad(lambda y_: F(y_) * mpmath.sin(psi_negative(K_, y_)), nodes)
    imag = mpmath.quad(lambda y_: F(y_) * mpmath.cos(psi_negative(K_, y_)), nodes)
    # −iK e^{iψ} = K sin ψ − iK cos ψ.
    return complex(K_ * real, -K_ * imag)


def _solve_psi(K_, target):
    """Y ≥ 0 where ψ(y) = target (ψ decreases monotonically from 0)."""
    return mpmath.findroot(lambda y_: psi_negative(K_, y_) - target,
                           (0, 4 * abs(target) / K_ + 4), solver="illinois")


def inflection_points(K_: float, count: int, part: str = "v", amplitude_sym=None) -> list:
    """The first ``count`` points y_n where v'' = 0 (``part="v"``) or w'' = 0 (``"w"``).

    v' = K F sin ψ and w' = −K F cos ψ (Eq. A4), differentiated by sympy;
    each root is bracketed between ψ = −(2n−1)π/2 and ψ = −nπ (v) or between
    ψ = −nπ and −nπ − π/2 (w), where Eq. A5 puts it.

    Parameters
    ----------
    K_ : float
        K of Eq. 21 [-].
    count : int
        How many points.
    part : {"v", "w"}
        The real or the imaginary part of G.
    amplitude_sym : sympy expression in y, optional
        F(y) (default sqrt(1 + y)).

    Returns
    -------
    list of float
        y_1 … y_count [-].
    """
    amplitude_sym = sp.sqrt(1 + y) if amplitude_sym is None else amplitude_sym
    trig = sp.sin if part == "v" else sp.cos
    second = sp.diff(amplitude_sym * trig(psi_of_y), y)
    f2 = lambdify_mp(second.subs(K, K_), y)
    points = []
    for n in range(1, count + 1):
        start = -(2 * n - 1) * mpmath.pi / 2 if part == "v" else -n * mpmath.pi
        lo, hi = _solve_psi(K_, start), _solve_psi(K_, start - mpmath.pi / 2)
        points.append(float(mpmath.findroot(f2, (lo, hi), solver="illinois")))
    return points


def _average_over_inflections(values) -> tuple[float, float]:
    """The centre of the oscillation of v from its values at successive inflection points.

    Successive inflection values straddle the mean (Fig. A1); the [1, 2, 1]/4
    filter over the last three cancels the alternation to second order. The
    spread is the change of that estimate from the previous triple.
    """
    v = np.asarray(values, dtype=float)
    last = 0.25 * (v[-3] + 2 * v[-2] + v[-1])
    previous = 0.25 * (v[-4] + 2 * v[-3] + v[-2])
    return float(last), float(abs(last - previous))


def average_g(K_: float, amplitude_sym=None, count: int = 8) -> tuple[float, float]:
    """Re Ḡ as Appendix A defines it (values of v at the inflection points of v), by mpmath.

    Parameters
    ----------
    K_ : float
        K of Eq. 21 [-].
    amplitude_sym : sympy expression in y, optional
        F(y) (default sqrt(1 + y)).
    count : int
        How many inflection points; the average uses the last three.

    Returns
    -------
    tuple of float
        The average and its spread (the change from the previous three points) [-].
    """
    amplitude_sym = sp.sqrt(1 + y) if amplitude_sym is None else amplitude_sym
    F = lambdify_mp(amplitude_sym, y)
    ys = inflection_points(K_, count, "v", amplitude_sym)
    return _average_over_inflections([dispersion_integral(K_, yn, F).real for yn in ys])
