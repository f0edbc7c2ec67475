"""The validation of a correction model: its residual miss over the domain (``--plot``)."""

from __future__ import annotations

import numpy as np
from matplotlib.colors import LogNorm

from ..display import SI_UNITS, axis_label, format_quantity
from ._style import new_figure

__all__ = ["plot_correction_validation"]

_THETA, _PLANE = "entry.angle_of_attack", "entry.misalignment_orientation"


def _shown(field: str, values, units):
    """A study field's values in the display system, and the axis label."""
    from ..reports.studies import field_to_display, field_unit

    unit = field_unit(field, units)
    shown = np.asarray(field_to_display(field, np.asarray(values, dtype=float), units))
    return shown, f"{field} [{unit}]" if unit else field


def _domain_map(ax, validation, grid_points, norm, units):
    """The residual at each validation point over the grid's domain (θ_0, ψ_0 as a disc)."""
    fields = list(validation.fields)
    residuals = units.convert(validation.residuals, "length")
    if _THETA in fields and _PLANE in fields:
        theta = np.degrees(validation.points[:, fields.index(_THETA)])
        plane = validation.points[:, fields.index(_PLANE)]
        x, y = theta * np.cos(plane), theta * np.sin(plane)
        labels = ("θ₀ cos ψ₀ [deg]", "θ₀ sin ψ₀ [deg]")
        if grid_points is not None:
            gt = np.degrees(grid_points[:, fields.index(_THETA)])
            gp = grid_points[:, fields.index(_PLANE)]
            ax.plot(gt * np.cos(gp), gt * np.sin(gp), "k+", ms=6, label="grid (exact solves)")
        ax.set_aspect("equal")
    elif len(fields) >= 2:
        x, xlabel = _shown(fields[0], validation.points[:, 0], units)
        y, ylabel = _shown(fields[1], validation.points[:, 1], units)
        labels = (xlabel, ylabel)
    else:
        x, xlabel = _shown(fields[0], validation.points[:, 0], units)
        y, labels = residuals, (xlabel, axis_label("residual miss", "length", units))
    points = ax.scatter(x, y, c=np.maximum(residuals, norm.vmin), norm=norm,
                        cmap="viridis", s=22, label="validation points")
    ax.set(xlabel=labels[0], ylabel=labels[1], title="residual miss over the domain")
    ax.legend(loc="upper right", fontsize=8)
    return points


def _against_theta(ax, validation, norm, units):
    """Residual and 1 % of the uncompensated miss against θ_0 (or the first field)."""
    fields = list(validation.fields)
    column = fields.index(_THETA) if _THETA in fields else 0
    x, label = _shown(fields[column], validation.points[:, column], units)
    order = np.argsort(x)
    residuals = units.convert(validation.residuals, "length")
    uncompensated = units.convert(validation.uncompensated, "length")
    ax.semilogy(x[order], np.maximum(residuals[order], norm.vmin), "o", ms=4,
                label="residual miss (re-simulated)")
    ax.semilogy(x[order], 0.01 * uncompensated[order], "-", color="0.5", lw=1,
                label="1 % of the uncompensated miss")
    largest = format_quantity(validation.max_residual_m, "length", units, digits=3)
    ax.set(xlabel=label, ylabel=axis_label("miss", "length", units),
           title=f"max {largest}, "
                 f"{100 * validation.max_fraction_of_uncompensated:.3g} % of the miss")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="lower right", fontsize=8)


def plot_correction_validation(validation, grid_points=None, title: str | None = None,
                               units=None):
    """The residual miss of a correction model at its validation points.

    Left: the validation points over the domain, coloured by their residual
    miss (θ_0 and ψ_0 drawn as the disc (θ_0 cos ψ_0, θ_0 sin ψ_0), with the
    grid's exact solves marked); right: the residual and 1 % of the
    uncompensated miss against θ_0.

    Parameters
    ----------
    validation : ModelValidation
        :func:`rvcomp.targeting.validate_correction_model`'s result.
    grid_points : ndarray, shape (points, fields), optional
        The grid points of the table [SI], marked on the map.
    title : str, optional
        The figure's title.
    units : rvcomp.display.DisplayUnits, optional
        The unit system of the axes; default SI.

    Returns
    -------
    matplotlib.figure.Figure
    """
    units = units or SI_UNITS
    fig, (ax_map, ax_theta) = new_figure((12.0, 5.2), 1, 2,
                                         gridspec_kw={"width_ratios": [1.1, 1.0]})
    residuals = units.convert(validation.residuals, "length")
    positive = residuals[residuals > 0]
    low = float(positive.min()) if positive.size else 1e-9
    norm = LogNorm(vmin=low, vmax=max(float(residuals.max()), 10 * low))
    points = _domain_map(ax_map, validation, grid_points, norm, units)
    fig.colorbar(points, ax=ax_map, label=axis_label("residual miss", "length", units),
                 shrink=0.85)
    _against_theta(ax_theta, validation, norm, units)
    fig.suptitle(title or f"correction model validated at {validation.samples} random points")
    fig.tight_layout()
    return fig
