"""The validation of a correction model: its residual miss over the domain (``--plot``)."""

from __future__ import annotations

import numpy as np
from matplotlib.colors import LogNorm

from ._style import new_figure

__all__ = ["plot_correction_validation"]

_THETA, _PLANE = "entry.angle_of_attack", "entry.misalignment_orientation"


def _shown(field: str, values):
    """Angles in degrees, other fields in SI, and the axis label."""
    from ..case.fields import STUDY_FIELDS
    from ..units import KINDS

    kind = STUDY_FIELDS[field]
    if kind == "angle":
        return np.degrees(values), f"{field} [deg]"
    unit = KINDS[kind][0]
    return np.asarray(values, dtype=float), f"{field} [{unit}]" if unit else field


def _domain_map(ax, validation, grid_points, norm):
    """The residual at each validation point over the grid's domain (θ_0, ψ_0 as a disc)."""
    fields = list(validation.fields)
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
        x, xlabel = _shown(fields[0], validation.points[:, 0])
        y, ylabel = _shown(fields[1], validation.points[:, 1])
        labels = (xlabel, ylabel)
    else:
        x, xlabel = _shown(fields[0], validation.points[:, 0])
        y, labels = validation.residuals, (xlabel, "residual miss [m]")
    points = ax.scatter(x, y, c=np.maximum(validation.residuals, norm.vmin), norm=norm,
                        cmap="viridis", s=22, label="validation points")
    ax.set(xlabel=labels[0], ylabel=labels[1], title="residual miss over the domain")
    ax.legend(loc="upper right", fontsize=8)
    return points


def _against_theta(ax, validation, norm):
    """Residual and 1 % of the uncompensated miss against θ_0 (or the first field)."""
    fields = list(validation.fields)
    column = fields.index(_THETA) if _THETA in fields else 0
    x, label = _shown(fields[column], validation.points[:, column])
    order = np.argsort(x)
    ax.semilogy(x[order], np.maximum(validation.residuals[order], norm.vmin), "o", ms=4,
                label="residual miss (re-simulated)")
    ax.semilogy(x[order], 0.01 * validation.uncompensated[order], "-", color="0.5", lw=1,
                label="1 % of the uncompensated miss")
    ax.set(xlabel=label, ylabel="miss [m]",
           title=f"max {validation.max_residual_m:.3g} m, "
                 f"{100 * validation.max_fraction_of_uncompensated:.3g} % of the miss")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="lower right", fontsize=8)


def plot_correction_validation(validation, grid_points=None, title: str | None = None):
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

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, (ax_map, ax_theta) = new_figure((12.0, 5.2), 1, 2,
                                         gridspec_kw={"width_ratios": [1.1, 1.0]})
    positive = validation.residuals[validation.residuals > 0]
    low = float(positive.min()) if positive.size else 1e-9
    norm = LogNorm(vmin=low, vmax=max(float(validation.residuals.max()), 10 * low))
    points = _domain_map(ax_map, validation, grid_points, norm)
    fig.colorbar(points, ax=ax_map, label="residual miss [m]", shrink=0.85)
    _against_theta(ax_theta, validation, norm)
    fig.suptitle(title or f"correction model validated at {validation.samples} random points")
    fig.tight_layout()
    return fig
