"""What every figure of rvcomp shares: a figure without pyplot, unit conversion, legends.

Figures are built with the object-oriented API (:class:`matplotlib.figure.Figure`),
never through :mod:`matplotlib.pyplot`: no backend is chosen or switched and no
global figure registry is touched, so importing or using :mod:`rvcomp.plotting`
changes nothing for a Jupyter session or a GUI program. ``Figure.savefig``
attaches the canvas that the file format needs (Agg for PNG).
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

from ..units import convert

__all__ = ["in_unit", "legend_below", "mark_origin", "new_figure", "plain_log_ticks"]


def new_figure(figsize, nrows: int = 1, ncols: int = 1, **subplots_kw):
    """A new figure and its grid of axes, without pyplot.

    Parameters
    ----------
    figsize : tuple of float
        Width and height [inch].
    nrows, ncols : int
        Rows and columns of axes.
    **subplots_kw
        Passed to :meth:`matplotlib.figure.Figure.subplots` (``sharey``,
        ``squeeze``, ``gridspec_kw``, ...).

    Returns
    -------
    (matplotlib.figure.Figure, axes)
        The figure and what ``Figure.subplots`` returns for it.
    """
    figure = Figure(figsize=figsize)
    return figure, figure.subplots(nrows, ncols, **subplots_kw)


def in_unit(values, unit_from: str, unit_to: str):
    """``values`` given in ``unit_from`` expressed in ``unit_to``.

    Parameters
    ----------
    values : array_like
        The values.
    unit_from, unit_to : str
        pint unit names (``"m"``, ``"kft"``, ``"m/s"``, ``"ft/s"``, ...).

    Returns
    -------
    numpy.ndarray or float
        The converted magnitudes.
    """
    return convert(np.asarray(values, dtype=float), unit_from, unit_to)


def legend_below(ax, fontsize: float = 8, ncol: int = 1, offset: float = -0.13):
    """A legend centred under the axes, where it covers no curve.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The axes whose artists are listed.
    fontsize : float
        Font size [pt].
    ncol : int
        Columns of entries.
    offset : float
        Top of the legend, in axes fractions below the axes' bottom edge.

    Returns
    -------
    matplotlib.legend.Legend
    """
    return ax.legend(fontsize=fontsize, loc="upper center", bbox_to_anchor=(0.5, offset),
                     ncol=ncol)


def mark_origin(ax, label: str, x: float = 0.0, y: float = 0.0):
    """A black cross at (``x``, ``y``), the target or the zero miss, listed in the legend.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The axes drawn on.
    label : str
        Its legend entry.
    x, y : float
        Where, in data coordinates.
    """
    ax.plot([x], [y], marker="+", color="k", ms=12, mew=2, ls="none", label=label)


def plain_log_ticks(axis):
    """Plain numbers (0.3, 1, 2, 5) on a log axis instead of 3×10⁻¹ and its kin.

    Parameters
    ----------
    axis : matplotlib.axis.Axis
        ``ax.xaxis`` or ``ax.yaxis`` of a log-scaled axes.
    """
    axis.set_major_locator(LogLocator(base=10.0, subs=(1.0, 2.0, 3.0, 5.0)))
    axis.set_major_formatter(FuncFormatter(lambda value, _: f"{value:g}"))
    axis.set_minor_locator(LogLocator(base=10.0, subs=np.arange(1.0, 10.0)))
    axis.set_minor_formatter(NullFormatter())
