"""The exact simulation drawn: v and w of the dispersion velocity against altitude (Figs. 7-8)."""

from __future__ import annotations

from ..display import axis_label, display_units, significant
from ._style import legend_below, new_figure

__all__ = ["plot_transverse_velocity"]

#: Where the zoom on the levels of v sits in the Fig. 7 axes (axes fractions x0, y0, w, h):
#: the upper left, which the exact v leaves empty (it starts at 0 and swings later).
_LEVELS_INSET = (0.03, 0.56, 0.40, 0.36)
#: Margin of the zoom on each side of the levels, as a fraction of their spread.
_LEVELS_MARGIN = 0.22


def _velocity_levels(result, corrected_velocity):
    """The closed-form and simulated levels of v [m/s]: (value, label, colour, line style)."""
    levels = [(result.closed_form_velocity, "Eq. 23", "C3", "--"),
              (result.closed_form_velocity_eq26, "Eq. 26", "C2", "-.")]
    if corrected_velocity is not None:
        levels.append((corrected_velocity, "averaged G with Eq. 25 factor", "C4", ":"))
    levels.append((result.dispersion_velocity.real, "mean over complete cycles", "k", "-"))
    return levels


def _short_label(label: str) -> str:
    """A level's label short enough for the zoom: "Eq. 23", "Eq. 25 factor", "exact mean"."""
    return {"averaged G with Eq. 25 factor": "Eq. 25 factor",
            "mean over complete cycles": "exact mean"}.get(label, label)


def _zoom_on_levels(ax, levels, units):
    """An inset that spreads the levels of v (often within 0.3 ft/s) so each can be read.

    Each level is a segment in its own row, labelled with its value: two
    levels 0.01 ft/s apart (the corrected closed form and the exact mean of
    the paper's case) can neither hide each other nor share a label.
    """
    velocity_unit = units.unit("velocity")
    values = [units.convert(value, "velocity") for value, *_ in levels]
    low, high = min(values), max(values)
    margin = _LEVELS_MARGIN * max(high - low, 1e-3 * max(abs(high), 1.0))
    inset = ax.inset_axes(_LEVELS_INSET)
    rows = len(levels)
    for row, (shown, (_, label, color, style)) in enumerate(zip(values, levels, strict=True)):
        top = 1.0 - row / rows
        inset.axvline(shown, ymin=top - 0.95 / rows, ymax=top - 0.05 / rows, color=color, ls=style,
                      lw=1.6)
        right_half = shown > 0.5 * (low + high)
        inset.annotate(f"{_short_label(label)}: {significant(shown, 3)}",
                       xy=(shown, top - 0.5 / rows),
                       xycoords=("data", "axes fraction"), xytext=(-4 if right_half else 4, 0),
                       textcoords="offset points", fontsize=7, color=color, va="center",
                       ha="right" if right_half else "left")
    inset.set_xlim(low - margin, high + margin)
    inset.set_ylim(0.0, 1.0)
    inset.set_yticks([])
    inset.tick_params(labelsize=7)
    inset.set_title(f"the levels of v, zoomed [{velocity_unit}]", fontsize=7.5, pad=2)
    inset.grid(alpha=0.3, axis="x")
    return inset


def _draw_v(ax, result, h, units, corrected_velocity):
    """Fig. 7: v against altitude with its levels, and a zoom on the levels."""
    velocity_unit = units.unit("velocity")
    ax.plot(units.convert(result.v, "velocity"), h, color="C0", lw=1.0,
            label="exact solution, v")
    levels = _velocity_levels(result, corrected_velocity)
    for value, label, color, style in levels:
        shown = units.convert(value, "velocity")
        # The exact mean under the closed forms, which can lie 0.01 ft/s from it.
        ax.axvline(shown, color=color, ls=style, lw=1.2, zorder=1.5 if color == "k" else 2.5,
                   label=f"{label}: {significant(shown, 3)} {velocity_unit}")
    ax.set_xlabel(axis_label("v, real part of dispersion velocity", "velocity", units))
    ax.set_ylabel(axis_label("altitude", "altitude", units))
    ax.set_title("Fig. 7: v against altitude")
    # Below the axes: inside, the legend would cover the levels and the start of v.
    legend_below(ax, ncol=2)
    _zoom_on_levels(ax, levels, units)


def _draw_w(ax, result, h, units):
    """Fig. 8: w against altitude with its mean."""
    velocity_unit = units.unit("velocity")
    ax.plot(units.convert(result.w, "velocity"), h, color="C1", lw=1.0,
            label="exact solution, w")
    mean = units.convert(result.dispersion_velocity.imag, "velocity")
    ax.axvline(mean, color="k", lw=1.2,
               label=f"mean over complete cycles: {significant(mean, 3)} {velocity_unit}")
    ax.axvline(0.0, color="0.6", lw=0.8)
    ax.set_xlabel(axis_label("w, imaginary part of dispersion velocity", "velocity", units))
    ax.set_title("Fig. 8: w against altitude")
    legend_below(ax)


def plot_transverse_velocity(result, units=None, corrected_velocity: float | None = None):
    """Figs. 7 and 8: v and w of the exact solution against altitude.

    The closed-form levels of v (Eqs. 23 and 26, and the corrected one) lie
    within a few tenths of a ft/s of the exact mean: an inset of the Fig. 7
    axes zooms on them.

    Parameters
    ----------
    result : SimulationResult
        The exact solution (:func:`rvcomp.simulate`).
    units : DisplayUnits, optional
        The unit system of the axes (:func:`rvcomp.display.display_units`,
        ``--units``); default: the case file's own (kft and ft/s for the paper's case).
    corrected_velocity : float, optional
        The corrected closed-form value [m/s] (the averaged integral with the
        lift-curve factor of Eq. 25) to draw as a third level.

    Returns
    -------
    matplotlib.figure.Figure
        Its axes: Fig. 7, Fig. 8, then the inset of Fig. 7.
    """
    units = units or display_units(result.case)
    h = units.convert(result.altitude, "altitude")
    fig, (ax_v, ax_w) = new_figure((11, 5.2), 1, 2, sharey=True)
    _draw_v(ax_v, result, h, units, corrected_velocity)
    _draw_w(ax_w, result, h, units)
    for ax in (ax_v, ax_w):
        ax.grid(alpha=0.3)
    fig.suptitle(f"{result.case.name}: K = {result.K:.2f}, {result.precession_mode} precession",
                 fontsize=11)
    fig.tight_layout()
    return fig
