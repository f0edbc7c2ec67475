"""The targeting drawn: the ground miss as the misalignment plane turns (``compensate --plot``)."""

from __future__ import annotations

import numpy as np

from ..display import axis_label, display_units
from ..targeting.orientation import miss_lead_angle
from ._style import legend_below, mark_origin, new_figure

__all__ = ["plot_orientation_sweep"]

#: The planes ψ_0 [deg] whose miss vectors are drawn as labelled arrows.
_ARROW_PLANES = (0, 90, 180, 270)


def _closed_loop(values):
    return np.append(values, values[0])


def _draw_arrows(ax, psi, down, cross):
    """Arrows from the target to the misses of the planes in :data:`_ARROW_PLANES`."""
    for quarter in _ARROW_PLANES:
        k = int(np.argmin(np.abs((psi - quarter + 180) % 360 - 180)))
        ax.annotate("", xy=(down[k], cross[k]), xytext=(0, 0),
                    arrowprops={"arrowstyle": "->", "color": "0.3", "lw": 1.0})
        direction = np.array([down[k], cross[k]]) / max(np.hypot(down[k], cross[k]), 1e-300)
        ax.annotate(f"ψ₀ = {quarter}°", xy=(down[k], cross[k]), xytext=tuple(22 * direction),
                    textcoords="offset points", fontsize=8, ha="center", va="center",
                    bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none",
                          "alpha": 0.8})


def _draw_ground(fig, ax, sweep, psi, down, cross, smooth, units):
    """Left panel: the miss vectors on the ground, downrange on x as in every miss plot."""
    ax.plot(_closed_loop(down), _closed_loop(cross), color="C0", lw=1.0, zorder=1)
    points = ax.scatter(down, cross, c=psi, cmap="twilight", vmin=0, vmax=360, s=28,
                        edgecolor="k", linewidth=0.4, zorder=3, label="3-D trajectory to impact")
    if smooth is not None:
        lead = np.degrees(miss_lead_angle(sweep.closed_form, sweep.orientations,
                                          sweep.case.entry.flight_path_angle))
        ax.plot(smooth[:, 0], smooth[:, 1], color="C3", ls="--", lw=1.3, zorder=2,
                label=f"closed form: Eq. 27, λ = {lead:+.1f}°, in-plane × 1/sin γ")
    _draw_arrows(ax, psi, down, cross)
    mark_origin(ax, "no misalignment (θ₀ = 0)")
    mean = units.convert(np.asarray(sweep.plane_independent_part), "length")
    ax.plot([mean[0]], [mean[1]], marker="x", color="C1", ms=8, mew=1.5, ls="none",
            label=f"mean over the plane (extra drag): {mean[0]:+.3g} {units.unit('length')} "
                  "downrange")
    ax.set_xlabel(axis_label("downrange miss", "length", units))
    ax.set_ylabel(axis_label("crossrange miss, + to the right", "length", units))
    ax.set_aspect("equal", adjustable="datalim")
    ax.margins(0.16)  # room for the ψ₀ labels outside the loop
    ax.grid(alpha=0.3)
    legend_below(ax, fontsize=7.5)
    ax.set_title("miss on the ground, relative to θ₀ = 0", fontsize=10)
    fig.colorbar(points, ax=ax, label="misalignment plane ψ₀ [deg]", shrink=0.8)


def _draw_components(ax, sweep, psi, down, cross, fine, smooth, units):
    """Right panel: downrange and crossrange against ψ_0, 3-D and closed form."""
    turn = np.append(psi, psi[0] + 360.0)
    ax.plot(turn, _closed_loop(down), color="C0", marker="o", ms=3, lw=1.2,
            label="downrange, 3-D")
    ax.plot(turn, _closed_loop(cross), color="C2", marker="o", ms=3, lw=1.2,
            label="crossrange, 3-D")
    if smooth is not None:
        ax.plot(np.degrees(fine), smooth[:, 0], color="C0", ls="--", lw=1.0,
                label="downrange, closed form")
        ax.plot(np.degrees(fine), smooth[:, 1], color="C2", ls="--", lw=1.0,
                label="crossrange, closed form")
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set_xlim(0, 360)
    ax.set_xticks(range(0, 361, 45))
    ax.set_xlabel("misalignment plane ψ₀, from up toward right [deg]")
    ax.set_ylabel(axis_label("miss component (signed)", "length", units))
    ax.grid(alpha=0.3)
    legend_below(ax, fontsize=7.5, ncol=2)
    lead = np.degrees(sweep.deflection_lead())
    ax.set_title(f"components; lead angle of the deflection λ = {lead:+.1f}° (from ψ₀, + "
                 "toward increasing ψ)", fontsize=10)


def plot_orientation_sweep(sweep, units=None):
    """The ground miss as the misalignment plane turns through 360 deg, with the closed form.

    Left: the miss vectors on the ground (downrange on x, crossrange, + to the
    right of the track, on y: as :func:`~rvcomp.plotting.plot_monte_carlo`
    draws them), one point per plane ψ_0, the arrows for ψ_0 = 0, 90, 180 and
    270 deg, and the closed-form loop (Eq. 27 with the lead angle λ of
    Eq. 23, −90 deg for p > 0, the in-plane part stretched by 1/sin γ).
    Right: both components against ψ_0, titled with the lead angle λ of the
    3-D misses (:meth:`~rvcomp.targeting.OrientationSweep.deflection_lead`,
    defined in docs/frames.md).

    Parameters
    ----------
    sweep : rvcomp.targeting.OrientationSweep
        The 3-D misses of every plane, with the closed form where known.
    units : DisplayUnits, optional
        The unit system of the axes (:func:`rvcomp.display.display_units`,
        ``--units``); default: the case file's own (ft for the paper's case).

    Returns
    -------
    matplotlib.figure.Figure
    """
    units = units or display_units(sweep.case)
    psi = np.degrees(sweep.orientations)
    down = units.convert(sweep.miss[:, 0], "length")
    cross = units.convert(sweep.miss[:, 1], "length")
    fine = np.linspace(0.0, 2 * np.pi, 361)
    smooth = (None if sweep.closed_form is None
              else units.convert(sweep.closed_form_at(fine), "length"))
    fig, (ax, ax_c) = new_figure((12.5, 5.6), 1, 2, gridspec_kw={"width_ratios": [1.0, 1.25]})
    _draw_ground(fig, ax, sweep, psi, down, cross, smooth, units)
    _draw_components(ax_c, sweep, psi, down, cross, fine, smooth, units)
    e = sweep.case.entry
    fig.suptitle(f"{sweep.case.name}: orientation sweep, θ₀ = {np.degrees(e.angle_of_attack):.3g}°,"
                 f" p = {e.roll_rate / (2 * np.pi):.3g} rev/s, γ = "
                 f"{np.degrees(e.flight_path_angle):.3g}°", fontsize=11)
    fig.tight_layout()
    return fig
