"""Quadrature of the oscillating dispersion integrand (private to :mod:`rvcomp.theory`).

The integrand G'(x) of Eq. 22 oscillates with the precession phase Δψ(x)
(Eq. 18) while its amplitude grows as sqrt(x). It is integrated by a
composite 10-point Gauss-Legendre rule on panels over which Δψ changes by at
most 0.5 rad, along the real axis (:func:`integral_to`) and along a ray into
the complex plane for its Abel limit (:func:`contour_limit`).

The integrand is an object with the attributes ``k`` (K), ``sign`` (+1
positive, −1 negative precession), ``mode``, ``epsilon`` (ε of Eq. 20, 0 for
the negative mode), ``start`` (1 + ε) and ``b`` (b of Eq. B4), called as
``integrand(x)`` or, near the positive mode's singular start,
``integrand(x, x_minus_1)``; :class:`rvcomp.theory.dispersion._Integrand` is
the one in use.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["integral_to", "contour_limit"]

#: Gauss-Legendre rule used on every panel of the dispersion integral.
_GL_NODES, _GL_WEIGHTS = np.polynomial.legendre.leggauss(10)
#: Largest change of precession angle on one quadrature panel [rad].
_PANEL_PHASE = 0.5
#: Largest panel width in the integration variable [-].
_PANEL_WIDTH = 0.25


def _unit_weight(x, x_minus_1=None):
    return 1.0


def _cumulative(edges, f):
    """∫ f dt from edges[0] to every edge, by 10-point Gauss-Legendre on each panel."""
    a, b = edges[:-1], edges[1:]
    half = 0.5 * (b - a)
    t = (0.5 * (a + b))[:, None] + half[:, None] * _GL_NODES[None, :]
    panels = half * (f(t) @ _GL_WEIGHTS)
    return np.concatenate([[0.0], np.cumsum(panels)])


def _panel_edges(lo, hi, width, targets):
    """Panels of at most ``width`` on [lo, hi], with an edge at every target inside."""
    n = max(1, int(math.ceil((hi - lo) / width)))
    grid = np.linspace(lo, hi, n + 1)
    return np.unique(np.concatenate([grid, targets[(targets > lo) & (targets < hi)]]))


def _integral_from_one(integrand, x, weight):
    """The negative mode: panels in x from 1, Δψ changing by at most 0.5 rad on each."""
    width = min(_PANEL_WIDTH, _PANEL_PHASE / integrand.k)
    edges = _panel_edges(1.0, float(x.max()), width, x)
    cumulative = _cumulative(edges, lambda t: integrand(t) * weight(t))
    return cumulative[np.searchsorted(edges, x)]


def _integral_from_one_plus_epsilon(integrand, x, weight):
    """The positive mode: s = ln(x − 1) on [ln ε, 0], then x from 2.

    The phase rate K x/(x − 1) is unbounded at x = 1, but dΔψ/ds = K (1 + e^s)
    ≤ 2K on the first part; beyond x = 2, dΔψ/dx ≤ 2K too.
    """
    k, eps, top = integrand.k, integrand.epsilon, float(x.max())
    width = min(_PANEL_WIDTH, _PANEL_PHASE / (2 * k))
    s_lo = math.log(eps)
    s_hi = min(0.0, math.log(top - 1.0)) if top > 1.0 + eps else s_lo
    near = x <= 2.0
    s_targets = np.log(np.maximum(x[near] - 1.0, eps))
    s_edges = _panel_edges(s_lo, max(s_hi, s_lo), width, s_targets)

    def in_s(s):
        x_minus_1 = np.exp(s)
        xx = 1.0 + x_minus_1
        return integrand(xx, x_minus_1) * weight(xx, x_minus_1) * x_minus_1

    cum_s = _cumulative(s_edges, in_s) if s_edges.size > 1 else np.zeros(1, dtype=complex)
    out = np.zeros(x.shape, dtype=complex)
    out[near] = cum_s[np.searchsorted(s_edges, s_targets)]
    if np.any(~near):
        far = x[~near]
        x_edges = _panel_edges(2.0, top, width, far)
        cum_x = _cumulative(x_edges, lambda t: integrand(t) * weight(t))
        out[~near] = cum_s[-1] + cum_x[np.searchsorted(x_edges, far)]
    return out


def integral_to(integrand, x, weight=None):
    """∫ from the start (1 or 1 + ε) to each x of integrand·weight dx (complex ndarray).

    Panels are sized so that Δψ changes by at most 0.5 rad on each, and the
    10-point Gauss-Legendre rule is then exact to rounding. The positive mode
    is integrated in s = ln(x − 1) up to x = 2, which removes its logarithmic
    singularity at x = 1.

    Parameters
    ----------
    integrand : _Integrand
        G'(x) for one K, mode and set of factors.
    x : array_like
        Upper limits [-], ≥ the integrand's start.
    weight : callable, optional
        ``weight(x)`` or ``weight(x, x_minus_1)``, a factor of the integrand
        (default 1).

    Returns
    -------
    ndarray of complex
        The integrals, shaped like ``x``.
    """
    x = np.asarray(x, dtype=float)
    flat = x.ravel()
    if flat.size == 0:
        return np.zeros(x.shape, dtype=complex)
    if not np.all(np.isfinite(flat)):
        raise ValueError("x must be finite")
    start = integrand.start
    if np.any(flat < start * (1.0 - 1e-15)):
        raise ValueError(f"x must be >= {start:g} for {integrand.mode} precession")
    flat = np.maximum(flat, start)
    weight = _unit_weight if weight is None else weight
    if integrand.sign < 0:
        out = _integral_from_one(integrand, flat, weight)
    else:
        out = _integral_from_one_plus_epsilon(integrand, flat, weight)
    return out.reshape(x.shape)


def _ray_panel_edges(k: float, r_top: float) -> np.ndarray:
    """Panel edges in r on [0, r_top] for the ray of :func:`contour_limit`.

    At most 0.5 rad of phase per panel, 0.25 wide near the start (the nearest
    singularities, of sqrt and log at x = 0 and −1, are about 1 away),
    widening with r where the amplitude varies ever more slowly.
    """
    widest = _PANEL_PHASE / k
    edges = [0.0]
    while edges[-1] < r_top:
        edges.append(edges[-1] + min(widest, _PANEL_WIDTH * (1.0 + 0.4 * edges[-1])))
    return np.array(edges)


def contour_limit(integrand) -> complex:
    """The mean value of G about which it oscillates: the Abel limit of G(X), X → ∞.

    lim_{δ→0+} of the integral with exp(−δx) is, by Cauchy's theorem, the
    integral along a ray into the half-plane where exp[iΔψ] decays
    (Δψ ≈ ∓Kx): x = x_a + r exp(∓iπ/8), from x_a = 1 (negative) or from 2
    after the real segment [1 + ε, 2] (positive). The ray stays inside
    |arg(x − x_a)| < π/4, where the damping factor exp(−b x²) decays too, so
    for b > 0 this is also the ordinary, convergent integral to infinity.

    Parameters
    ----------
    integrand : _Integrand
        G'(x) for one K, mode and set of factors.

    Returns
    -------
    complex
        Ḡ [-].
    """
    k = integrand.k
    direction = np.exp(integrand.sign * 1j * np.pi / 8)
    x_a = 1.0 if integrand.sign < 0 else 2.0
    decay = k * math.sin(math.pi / 8)
    # |integrand| ~ sqrt(r) exp(−decay·r): stop where it is below 1e-18 of its scale.
    r_top = (45.0 + math.log(1.0 + 1.0 / decay)) / decay
    if integrand.b > 0:
        r_top = min(r_top, 45.0 / math.sqrt(integrand.b * math.cos(math.pi / 4)) + 10.0)
    edges = _ray_panel_edges(k, r_top)
    ray = _cumulative(edges, lambda r: integrand(x_a + r * direction) * direction)[-1]
    head = 0.0 if integrand.sign < 0 else complex(integral_to(integrand, np.array([2.0]))[0])
    return complex(head + ray)
