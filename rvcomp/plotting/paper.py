"""The paper's figures: Fig. 4, Figs. 5-6, Figs. 7-8 and Fig. A1.

Each function draws one figure from the closed-form theory
(:mod:`rvcomp.theory`) or from a reproduction of the paper
(:func:`rvcomp.paper.reproduce_paper`); :func:`rvcomp.paper.write_paper`
calls them with the paper's values (θ_0 = 60 deg for Fig. 4, K = 0.5 … 8 for
Figs. 5-6, K = 1.68 for Fig. A1).
"""

from __future__ import annotations

import math

import numpy as np

from .. import theory
from ..display import ENGLISH_UNITS, DisplayUnits
from ._style import legend_below, new_figure
from .simulation import plot_transverse_velocity

__all__ = ["figure_4", "figure_5_6", "figure_7_8", "figure_a1"]


def figure_4(theta0: float):
    """Fig. 4: θ/θ_0 and ψ̇−/p_r against ξ, exact Eqs. 8-9 against small-angle Eqs. 10-11.

    Parameters
    ----------
    theta0 : float
        θ_0 [rad] (the paper's: 60 deg).

    Returns
    -------
    matplotlib.figure.Figure
    """
    xi = np.logspace(-2, 3, 600)
    exact = theory.angle_of_attack_exact(xi, theta0, "negative")
    small = theory.angle_of_attack_small_angle(xi, theta0)
    fig, (ax_t, ax_p) = new_figure((11, 4.6), 1, 2)
    ax_t.semilogx(xi, exact / theta0, "C0-", lw=1.6, label="exact, Eq. 9 (negative mode)")
    ax_t.semilogx(xi, small / theta0, "C3--", lw=1.4, label="small angle, Eq. 10")
    ax_t.set_ylabel("θ/θ₀ [-]")
    ax_t.set_title(f"angle-of-attack convergence, θ₀ = {math.degrees(theta0):g} deg")
    ax_p.semilogx(xi, theory.precession_rate_exact(xi, exact, 1.0, "negative"), "C0-", lw=1.6,
                  label="exact, Eq. 8 with θ from Eq. 9")
    ax_p.semilogx(xi, theory.precession_rate_small_angle(xi, 1.0, "negative"), "C3--", lw=1.4,
                  label="small angle, Eq. 11")
    ax_p.set_ylabel("ψ̇₋/p_r, negative precession rate [-]")
    ax_p.set_title("precession rate")
    for ax in (ax_t, ax_p):
        ax.set_xlabel("ξ = ω²/p_r² [-]")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=9, loc="lower left")
    fig.suptitle("Fig. 4: small-angle approximations against the exact large-angle values",
                 fontsize=11)
    fig.tight_layout()
    return fig


def _x_range(k: float, mode: str, cycles: float) -> np.ndarray:
    """The grid of x from the start of G (1, or 1 + ε for positive precession) over ``cycles``."""
    start = 1.0 if mode == "negative" else 1.0 + theory.DEFAULT_EPSILON
    turned = 2 * np.pi * cycles
    if mode == "positive":
        turned += float(theory.precession_angle(2.0, k, mode))
    x_max = float(theory.x_of_precession_angle(turned, k, mode))
    return np.linspace(start, x_max, 2500)


def _draw_g_part(ax, x, g, mean, part: str, k: float, mode: str, color: str, cycles: float):
    """Re G or Im G of one K against x, its mean level and (negative mode) inflection points."""
    ax.plot(x, getattr(g, part), color=color, lw=1.2, label="G(x)")
    level = getattr(mean, part)
    ax.axhline(level, color="k", ls="--", lw=1.0, label="mean level Ḡ")
    if mode == "negative":
        count = max(1, int(2 * cycles) - 1)
        xs, gs = theory.dispersion_integral_inflection_points(k, mode, count=count, part=part)
        ax.plot(xs, getattr(gs, part), "o", color="k", ms=3.5,
                label="values at the inflection points (Appendix A)")
    ax.grid(alpha=0.3)
    name = "Re" if part == "real" else "Im"
    shown = f"{level:+.3f}" if abs(level) >= 5e-4 else f"{level:+.1e}"
    ax.set_ylabel(f"{name} G, K = {k:g} [-]\n{name} Ḡ = {shown}", fontsize=9)


def figure_5_6(mode: str, k_values, cycles: float = 3.0):
    """Fig. 5 (positive) or Fig. 6 (negative): Re G and Im G against x, one row per K.

    Each row spans ``cycles`` precession cycles of its K. The mean levels Ḡ
    (:func:`rvcomp.theory.dispersion_integral_average`) are drawn dashed;
    for the negative mode the values of v and w at their inflection points
    (Appendix A) are drawn as dots.

    Parameters
    ----------
    mode : {"positive", "negative"}
        Precession mode: Fig. 5 or Fig. 6.
    k_values : sequence of float
        K of each row [-] (the paper's: 0.5, 1, 2, 4, 8).
    cycles : float
        Precession cycles shown per row.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = new_figure((12, 2.3 * len(k_values) + 0.8), len(k_values), 2, squeeze=False)
    for row, k in enumerate(k_values):
        x = _x_range(k, mode, cycles)
        g = theory.dispersion_integral(x, k, mode)
        mean = theory.dispersion_integral_average(k, mode)
        for col, part in enumerate(("real", "imag")):
            _draw_g_part(axes[row, col], x, g, mean, part, k, mode, f"C{row}", cycles)
            if row == len(k_values) - 1:
                axes[row, col].set_xlabel("x = sqrt(1 + ξ) [-]")
    axes[0, 0].set_title("real part: v = l p_r θ₀ Re G")
    axes[0, 1].set_title("imaginary part: w = l p_r θ₀ Im G")
    title = "Fig. 5: positive precession" if mode == "positive" else "Fig. 6: negative precession"
    extra = (f" (Eq. 20 from x = 1 + ε, ε = {theory.DEFAULT_EPSILON:g})"
             if mode == "positive" else "")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper center", ncol=3, fontsize=9,
               bbox_to_anchor=(0.5, 0.975), frameon=False)
    fig.suptitle(f"{title}: the dispersion integral G of Eq. 22 over {cycles:g} precession "
                 f"cycles{extra}", fontsize=11, y=0.995)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    return fig


def figure_a1(k: float, theta0: float | None = None, axial_over_normal=None,
              x_max: float = 14.0):
    """Fig. A1: v = Re G against y = x − 1, with its inflection points and the mean level.

    Parameters
    ----------
    k : float
        K [-] (the paper's: 1.68).
    theta0 : float, optional
        θ_0 [rad] for the Eq. 25 factor; None plots Eq. A3.
    axial_over_normal : float, optional
        C_A / C_Nα [-] for the Eq. 25 factor.
    x_max : float
        Largest x = 1 + y shown [-].

    Returns
    -------
    matplotlib.figure.Figure
    """
    x = np.linspace(1.0, x_max, 2500)
    kw = dict(theta0=theta0, axial_over_normal=axial_over_normal)
    g = theory.dispersion_integral(x, k, "negative", **kw)
    count = max(3, int((float(theory.precession_angle(x_max, k)) / -np.pi)) - 1)
    xs, gs = theory.dispersion_integral_inflection_points(k, "negative", count=count, **kw)
    mean = theory.dispersion_integral_average(k, "negative", **kw)
    fig, ax = new_figure((8.5, 5.4))
    ax.plot(x - 1.0, g.real, "C0-", lw=1.3, label="v(y) = Re G")
    ax.plot(xs - 1.0, gs.real, "ko", ms=4, label="inflection points, v″ = 0 (Eq. A5)")
    ax.axhline(mean.real, color="C3", ls="--", lw=1.2,
               label=f"mean level v̄ = {mean.real:.3f}")
    ax.axhline(-2.0, color="0.5", ls=":", lw=1.0, label="Eq. A13: −2")
    ax.axvline(math.pi / k, color="C2", ls="-.", lw=1.0, label=f"Eq. A12: y₁ = π/K = "
               f"{math.pi / k:.2f}")
    ax.set_xlabel("y = x − 1 [-]")
    ax.set_ylabel("v = Re G [-]")
    what = "with the Eq. 25 factor" if theta0 is not None else "Eq. A3"
    ax.set_title(f"Fig. A1: average value of v(y), K = {k:g}, {what}")
    ax.grid(alpha=0.3)
    legend_below(ax, ncol=3)
    fig.tight_layout()
    return fig


def figure_7_8(reproduction, units: DisplayUnits = ENGLISH_UNITS):
    """Figs. 7 and 8: v and w of the exact solution, with Eqs. 23, 26 and the corrected level.

    The only paper figures with dimensional axes (altitude, v and w); the others
    are drawn in the paper's dimensionless variables.

    Parameters
    ----------
    reproduction : rvcomp.paper.PaperReproduction
        Its exact solution and its corrected closed-form V̄− are drawn.
    units : rvcomp.display.DisplayUnits
        The unit system of the axes (default English: kft and ft/s, as in the paper).

    Returns
    -------
    matplotlib.figure.Figure
    """
    return plot_transverse_velocity(reproduction.result, units=units,
                                    corrected_velocity=reproduction.number(
                                        "V̄− from the corrected").rvcomp)
