"""The studies drawn: Monte Carlo impacts, parameter sweeps and the roll-rate trade.

The functions take the result objects of :mod:`rvcomp.studies` and read
only their attributes, tables and methods; nothing here imports the studies.
"""

from __future__ import annotations

import numpy as np

from ..case.fields import STUDY_FIELDS
from ..units import KINDS
from ._style import in_unit, legend_below, mark_origin, new_figure

__all__ = ["plot_monte_carlo", "plot_roll_rate_trade", "plot_sweep"]


# --- Monte Carlo ------------------------------------------------------------------------

#: Impact sets of a Monte Carlo: colour and legend label.
_IMPACT_STYLES = {"uncompensated": ("C0", "no compensation"),
                  "fixed": ("C1", "fixed compensation (nominal θ0, plane)"),
                  "compensated": ("C2", "compensated (known θ0, plane)")}


def _ellipse_outline(ellipse: dict, points: int = 181) -> np.ndarray:
    """(x, y) [m] of a covariance ellipse (``center_m``, ``semi_axes_m``, ``angle_rad``).

    The ellipse is the ``"ellipse"`` entry of a Monte Carlo result's
    statistics; its angle is that of the major axis from the x (downrange)
    axis toward y (crossrange).
    """
    t = np.linspace(0.0, 2 * np.pi, points)
    a, b = ellipse["semi_axes_m"]
    c, s = np.cos(ellipse["angle_rad"]), np.sin(ellipse["angle_rad"])
    x, y = a * np.cos(t), b * np.sin(t)
    cx, cy = ellipse["center_m"]
    return np.vstack([cx + c * x - s * y, cy + s * x + c * y])


def _compensated_unit(table, length_unit: str) -> str:
    """A unit in which the compensated impacts (often µm apart) are readable."""
    spread = np.max(np.hypot(table["compensated_downrange_m"], table["compensated_crossrange_m"]))
    return length_unit if spread > 1e-2 else ("mm" if spread > 1e-5 else "µm")


def _draw_impacts(axis, result, kind: str, unit: str):
    """One impact set: its points, 50 % covariance ellipse and CEP circle about the target."""
    t = result.table
    color, label = _IMPACT_STYLES[kind]
    stats = result.statistics(kind)
    x = in_unit(t[f"{kind}_downrange_m"], "m", unit)
    y = in_unit(t[f"{kind}_crossrange_m"], "m", unit)
    axis.scatter(x, y, s=8, color=color, alpha=0.5, lw=0,
                 label=f"{label}: CEP {in_unit(stats['cep_m'], 'm', unit):.3g} {unit}")
    outline = in_unit(_ellipse_outline(stats["ellipse"]), "m", unit)
    axis.plot(outline[0], outline[1], color=color, lw=1.4, label=f"{label}: 50 % ellipse")
    circle = np.linspace(0.0, 2 * np.pi, 181)
    r = in_unit(stats["cep_m"], "m", unit)
    axis.plot(r * np.cos(circle), r * np.sin(circle), color=color, lw=1.0, ls="--",
              label=f"{label}: CEP circle about the target")


def _draw_miss_panel(axis, result, kinds, unit: str, title: str):
    """A panel of impact sets, downrange against crossrange, with the target."""
    for kind in kinds:
        _draw_impacts(axis, result, kind, unit)
    mark_origin(axis, "target")
    axis.set_xlabel(f"downrange miss [{unit}]")
    axis.set_ylabel(f"crossrange miss [{unit}]")
    axis.set_aspect("equal", adjustable="datalim")
    axis.grid(alpha=0.3)
    legend_below(axis, fontsize=7.5, offset=-0.12)
    axis.set_title(title)


def plot_monte_carlo(result, length_unit: str = "m"):
    """Monte Carlo impact points, their 50 % covariance ellipses and CEP circles.

    Left: the uncompensated impacts and those with the fixed (nominal)
    compensation, relative to the target, crossrange against downrange.
    Right: the deterministically compensated impacts, on their own (much
    smaller) scale.

    Parameters
    ----------
    result : rvcomp.studies.MonteCarloResult
        The Monte Carlo: its ``table`` of impacts, ``statistics(kind)``,
        ``study.case`` and ``seed`` are used.
    length_unit : str
        Display unit of both axes.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, (ax, ax_c) = new_figure((12, 5.6), 1, 2)
    _draw_miss_panel(ax, result, ("uncompensated", "fixed"), length_unit,
                     "impact points relative to the target")
    _draw_miss_panel(ax_c, result, ("compensated",), _compensated_unit(result.table, length_unit),
                     "with deterministic compensation")
    fig.suptitle(f"{result.study.case.name}: Monte Carlo of {len(result.table)} samples (seed "
                 f"{result.seed})", fontsize=11)
    fig.tight_layout()
    return fig


# --- sweeps -----------------------------------------------------------------------------

#: Sweep outputs drawn by :func:`plot_sweep`: (exact column, closed-form column, label, kind).
_SWEEP_PANELS = (
    ("dispersion_speed_m_s", "eq23_m_s", "|V̄|, net dispersion velocity", "speed"),
    ("miss_m", "closed_form_miss_m", "ground miss", "length"),
    ("deflection_altitude_m", "eq30_deflection_altitude_m", "deflection altitude h₁", "altitude"),
)
#: Display unit of each kind of sweep output.
_SWEEP_OUTPUT_UNITS = {"speed": "ft/s", "length": "m", "altitude": "kft"}
#: The closed form each kind of sweep output is compared with.
_SWEEP_CLOSED_FORMS = {"speed": "Eq. 23", "length": "Eq. 27 with Eq. 30", "altitude": "Eq. 30"}
#: Default display unit of a swept field, by its kind.
_SWEPT_FIELD_UNITS = {"angle": "deg", "angular_rate": "rev/s", "length": "ft", "speed": "ft/s"}


def _swept_field_unit(name: str, units: dict):
    """Kind and display unit of a swept field (the user's choice, else the paper's)."""
    kind = STUDY_FIELDS[name]
    return kind, units.get(name) or _SWEPT_FIELD_UNITS.get(kind, KINDS[kind][0] or "")


def _swept_values(values, name: str, units: dict):
    """Values of a swept field (SI) in its display unit."""
    kind, unit = _swept_field_unit(name, units)
    return in_unit(values, KINDS[kind][0] or "dimensionless", unit) if unit else values


def _group_suffix(value, parameters, units: dict) -> str:
    """Legend suffix naming the second swept field's value of a line ('' for one field)."""
    if value is None:
        return ""
    _, unit = _swept_field_unit(parameters[1], units)
    shown = _swept_values(value, parameters[1], units)
    return f", {parameters[1].split('.', 1)[1]} = {shown:.4g} {unit}"


def _draw_sweep_panel(ax, panel, groups, parameters, units: dict):
    """One output against the first swept field: exact (dots), closed form (dashed)."""
    exact, closed, label, what = panel
    first = parameters[0]
    unit = _SWEEP_OUTPUT_UNITS[what]
    si_unit = "m/s" if what == "speed" else "m"
    for j, (value, group) in enumerate(groups):
        color = f"C{j % 10}"
        suffix = _group_suffix(value, parameters, units)
        x = _swept_values(group[first], first, units)
        y_exact = np.abs(group[exact]) if what != "altitude" else group[exact]
        ax.plot(x, in_unit(y_exact, si_unit, unit), "o-", color=color, ms=4,
                label=f"exact{suffix}")
        ax.plot(x, in_unit(np.abs(group[closed]), si_unit, unit), "--", color=color,
                label=f"closed form{suffix}")
        if what == "speed" and "eq26_m_s" in group:
            ax.plot(x, in_unit(np.abs(group["eq26_m_s"]), "m/s", unit), ":", color=color,
                    label=f"Eq. 26{suffix}")
    ax.set_xlabel(f"{first} [{_swept_field_unit(first, units)[1]}]")
    ax.set_ylabel(f"{label} [{unit}]")
    ax.set_title(f"{label}: exact and {_SWEEP_CLOSED_FORMS[what]}", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7.5)


def plot_sweep(table, parameters, units: dict | None = None):
    """Sweep results against the first swept field, one line per value of the second.

    Exact simulation (solid, dots) beside the closed form (dashed): |V̄| with
    Eqs. 23 and 26, the ground miss with Eq. 27, the deflection altitude with
    Eq. 30.

    Parameters
    ----------
    table : pandas.DataFrame
        :func:`rvcomp.studies.sweep`.
    parameters : list of str
        The swept fields, in order.
    units : dict, optional
        Display unit per swept field (e.g. ``{"entry.roll_rate": "rev/s"}``).

    Returns
    -------
    matplotlib.figure.Figure
    """
    units = units or {}
    panels = [p for p in _SWEEP_PANELS if p[0] in table.columns]
    fig, axes = new_figure((5 * len(panels), 4.6), 1, len(panels))
    groups = [(None, table)] if len(parameters) == 1 else list(table.groupby(parameters[1]))
    for ax, panel in zip(np.atleast_1d(axes), panels, strict=True):
        _draw_sweep_panel(ax, panel, groups, parameters, units)
    fig.tight_layout()
    return fig


# --- the roll-rate trade ----------------------------------------------------------------


def plot_roll_rate_trade(result, rate_unit: str = "rev/s", velocity_unit: str = "ft/s"):
    """The roll-rate trade: both dispersion velocities and their RSS against p (log-log).

    Simulated (solid, dots) beside the analytic model a p and b/p (dashed),
    with the NLP's optimum and the analytic sqrt(b/a).

    Parameters
    ----------
    result : rvcomp.studies.trade.TradeResult
        The trade: its ``sweep`` table, the fitted ``a`` and ``b``, the
        optimum and the window are used.
    rate_unit, velocity_unit : str
        Display units of the roll rate and of the dispersion velocities.

    Returns
    -------
    matplotlib.figure.Figure
    """
    s = result.sweep
    p = s.index.to_numpy()
    fine = np.geomspace(result.bounds[0], result.bounds[1], 200)
    x, xf = in_unit(p, "rad/s", rate_unit), in_unit(fine, "rad/s", rate_unit)
    fig, ax = new_figure((8.5, 5.6))

    def v(values):
        return in_unit(values, "m/s", velocity_unit)

    ax.plot(x, v(s["misalignment_m_s"]), "o-", color="C0",
            label=f"misalignment θ0 = {np.degrees(result.theta0):.3g} deg, simulated")
    ax.plot(xf, v(result.a * fine), "--", color="C0", label="a p (Eq. 26)")
    ax.plot(x, v(s["trim_m_s"]), "o-", color="C1",
            label=f"trim θT = {np.degrees(result.trim_angle):.3g} deg, simulated")
    ax.plot(xf, v(result.b / fine), "--", color="C1", label="b / p (lift nonaveraging)")
    ax.plot(x, v(s["rss_m_s"]), "o-", color="k", label="RSS, simulated")
    ax.plot(xf, v(np.hypot(result.a * fine, result.b / fine)), "--", color="k",
            label="RSS of the analytic model")
    optimum = in_unit(result.roll_rate, "rad/s", rate_unit)
    ax.plot([optimum], [v(result.rss)], "*", color="C3", ms=14,
            label=f"NLP optimum p* = {optimum:.3g} {rate_unit}")
    analytic = in_unit(result.analytic_roll_rate, "rad/s", rate_unit)
    ax.axvline(analytic, color="C3", ls=":", label=f"sqrt(b/a) = {analytic:.3g} {rate_unit}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(f"roll rate p [{rate_unit}]")
    ax.set_ylabel(f"dispersion velocity over {result.window.low / 1e3:.0f}-"
                  f"{result.window.high / 1e3:.0f} km [{velocity_unit}]")
    ax.set_title("roll-rate trade: misalignment grows as p, trim falls as 1/p below "
                 "roll resonance", fontsize=10)
    ax.grid(alpha=0.3, which="both")
    legend_below(ax, ncol=2)
    fig.tight_layout()
    return fig
