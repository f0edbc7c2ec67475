"""The exact simulation drawn: v and w of the dispersion velocity against altitude (Figs. 7-8)."""

from __future__ import annotations

from ._style import in_unit, legend_below, new_figure

__all__ = ["plot_transverse_velocity"]


def _velocity_levels(result, corrected_velocity):
    """The closed-form and simulated levels of v [m/s]: (value, label, colour, line style)."""
    levels = [(result.closed_form_velocity, "Eq. 23", "C3", "--"),
              (result.closed_form_velocity_eq26, "Eq. 26", "C2", "-.")]
    if corrected_velocity is not None:
        levels.append((corrected_velocity, "averaged G with Eq. 25 factor", "C4", ":"))
    levels.append((result.dispersion_velocity.real, "mean over complete cycles", "k", "-"))
    return levels


def _draw_v(ax, result, h, velocity_unit, altitude_unit, corrected_velocity):
    """Fig. 7: v against altitude with its levels."""
    ax.plot(in_unit(result.v, "m/s", velocity_unit), h, color="C0", lw=1.0,
            label="exact solution, v")
    for value, label, color, style in _velocity_levels(result, corrected_velocity):
        shown = in_unit(value, "m/s", velocity_unit)
        ax.axvline(shown, color=color, ls=style, lw=1.2,
                   label=f"{label}: {shown:.2f} {velocity_unit}")
    ax.set_xlabel(f"v, real part of dispersion velocity [{velocity_unit}]")
    ax.set_ylabel(f"altitude [{altitude_unit}]")
    ax.set_title("Fig. 7: v against altitude")
    # Below the axes: inside, the legend would cover the levels and the start of v.
    legend_below(ax, ncol=2)


def _draw_w(ax, result, h, velocity_unit):
    """Fig. 8: w against altitude with its mean."""
    ax.plot(in_unit(result.w, "m/s", velocity_unit), h, color="C1", lw=1.0,
            label="exact solution, w")
    mean = in_unit(result.dispersion_velocity.imag, "m/s", velocity_unit)
    ax.axvline(mean, color="k", lw=1.2,
               label=f"mean over complete cycles: {mean:.2f} {velocity_unit}")
    ax.axvline(0.0, color="0.6", lw=0.8)
    ax.set_xlabel(f"w, imaginary part of dispersion velocity [{velocity_unit}]")
    ax.set_title("Fig. 8: w against altitude")
    legend_below(ax)


def plot_transverse_velocity(result, altitude_unit: str = "kft", velocity_unit: str = "ft/s",
                             corrected_velocity: float | None = None):
    """Figs. 7 and 8: v and w of the exact solution against altitude.

    Parameters
    ----------
    result : SimulationResult
        The exact solution (:func:`rvcomp.simulate`).
    altitude_unit, velocity_unit : str
        Display units (the paper's are kft and ft/s).
    corrected_velocity : float, optional
        The corrected closed-form value [m/s] (the averaged integral with the
        lift-curve factor of Eq. 25) to draw as a third level.

    Returns
    -------
    matplotlib.figure.Figure
    """
    h = in_unit(result.altitude, "m", altitude_unit)
    fig, (ax_v, ax_w) = new_figure((11, 5.2), 1, 2, sharey=True)
    _draw_v(ax_v, result, h, velocity_unit, altitude_unit, corrected_velocity)
    _draw_w(ax_w, result, h, velocity_unit)
    for ax in (ax_v, ax_w):
        ax.grid(alpha=0.3)
    fig.suptitle(f"{result.case.name}: K = {result.K:.2f}, {result.precession_mode} precession",
                 fontsize=11)
    fig.tight_layout()
    return fig
