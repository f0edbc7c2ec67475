"""The studies drawn: Monte Carlo impacts, parameter sweeps and the roll-rate trade.

The functions take the result objects of :mod:`rvcomp.studies` and read
only their attributes, tables and methods; nothing here imports the studies.
Every axis is in the unit system of ``units`` (a
:class:`rvcomp.display.DisplayUnits`, ``--units``), by default the case
file's own.
"""

from __future__ import annotations

import numpy as np

from ..display import SI_UNITS, axis_label, display_units
from ..models import aerodynamics
from ..reports.studies import field_to_display, field_unit, format_field_value
from ..units import FOOT
from ._style import legend_below, mark_origin, new_figure, plain_log_ticks

__all__ = ["plot_monte_carlo", "plot_roll_rate_trade", "plot_sweep", "roll_resonance_rate"]


# --- Monte Carlo ------------------------------------------------------------------------

#: Impact sets of a Monte Carlo: colour and legend label.
_IMPACT_STYLES = {"uncompensated": ("C0", "no compensation"),
                  "fixed": ("C1", "fixed compensation (nominal θ₀, plane)"),
                  "compensated": ("C2", "compensated (known θ₀, plane)")}
#: Half-width of the compensated panel's frame, in units of its ellipse's half-extent.
_FRAME_PER_ELLIPSE = 1.35
#: A CEP circle smaller than this fraction of its frame gets a zoom of its own.
_SMALL_CEP = 0.04
#: Half-width of that zoom, in CEPs.
_FRAME_PER_CEP = 3.0
#: Display units of the compensated panel in each unit system, largest first: (unit, metres).
_SMALL_UNITS = {"si": (("mm", 1e-3), ("µm", 1e-6), ("nm", 1e-9)),
                "english": (("in", 0.0254), ("mil", 2.54e-5), ("µin", 2.54e-8))}
#: Metres in each length unit a Monte Carlo panel may be drawn in.
_METRES = {"m": 1.0, "ft": FOOT, **{unit: metres for units in _SMALL_UNITS.values()
                                    for unit, metres in units}}


def _in(values, unit: str):
    """Lengths [m] in ``unit`` (a key of :data:`_METRES`)."""
    return np.asarray(values, dtype=float) / _METRES[unit]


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


def _compensated_frame(stats: dict) -> float:
    """Half-width [m] of a square frame about the target that holds the ellipse and CEP circle."""
    outline = _ellipse_outline(stats["ellipse"])
    reach = max(float(np.max(np.abs(outline))), stats["cep_m"])
    return _FRAME_PER_ELLIPSE * reach


def _compensated_unit(half_width: float, units) -> str:
    """The unit of ``units``' system in which a frame of ``half_width`` [m] reads as 1 to 1000.

    The compensated impacts are often µm apart; the system's length unit (m
    or ft) is kept when the frame already reads as 0.01 or more in it.
    """
    length_unit = units.unit("length")
    if _in(half_width, length_unit) >= 1e-2:
        return length_unit
    small = _SMALL_UNITS[units.system]
    for unit, metres in small:
        if half_width >= metres:
            return unit
    return small[-1][0]


def _draw_impacts(axis, result, kind: str, unit: str):
    """One impact set: its points, 50 % covariance ellipse and CEP circle about the target."""
    t = result.table
    color, _ = _IMPACT_STYLES[kind]
    stats = result.statistics(kind)
    x = _in(t[f"{kind}_downrange_m"], unit)
    y = _in(t[f"{kind}_crossrange_m"], unit)
    axis.scatter(x, y, s=8, color=color, alpha=0.5, lw=0)
    outline = _in(_ellipse_outline(stats["ellipse"]), unit)
    axis.plot(outline[0], outline[1], color=color, lw=1.4)
    circle = np.linspace(0.0, 2 * np.pi, 181)
    r = _in(stats["cep_m"], unit)
    axis.plot(r * np.cos(circle), r * np.sin(circle), color=color, lw=1.0, ls="--")


def _draw_miss_panel(axis, result, kinds, unit: str, title: str):
    """A panel of impact sets, downrange against crossrange, with the target."""
    for kind in kinds:
        _draw_impacts(axis, result, kind, unit)
    mark_origin(axis, "target")
    axis.set_xlabel(f"downrange miss [{unit}]")
    axis.set_ylabel(f"crossrange miss, + to the right [{unit}]")
    axis.grid(alpha=0.3)
    axis.set_title(title, fontsize=10)


def _frame_compensated(axis, result, half_width: float, unit: str):
    """Frame the compensated panel on its ellipse and say how many impacts lie outside."""
    limit = _in(half_width, unit)
    axis.set_xlim(-limit, limit)
    axis.set_ylim(-limit, limit)
    axis.set_aspect("equal", adjustable="box")
    t = result.table
    outside = int(np.sum(np.maximum(np.abs(t["compensated_downrange_m"]),
                                    np.abs(t["compensated_crossrange_m"])) > half_width))
    if outside:
        farthest = _in(np.max(np.hypot(t["compensated_downrange_m"],
                                       t["compensated_crossrange_m"])), unit)
        axis.text(0.02, 0.02, f"{outside} of {len(t)} impacts outside the frame (farthest "
                  f"{farthest:.3g} {unit})", transform=axis.transAxes, fontsize=7.5,
                  va="bottom", bbox={"fc": "white", "ec": "none", "alpha": 0.8})


def _zoom_on_cep(axis, result, unit: str):
    """An inset about the target, at the CEP's scale, when the circle is too small to see."""
    stats = result.statistics("compensated")
    radius = _in(stats["cep_m"], unit)
    if radius >= _SMALL_CEP * axis.get_xlim()[1]:
        return None
    inset = axis.inset_axes((0.62, 0.58, 0.34, 0.34))
    _draw_impacts(inset, result, "compensated", unit)
    mark_origin(inset, "target")
    inset.set_xlim(-_FRAME_PER_CEP * radius, _FRAME_PER_CEP * radius)
    inset.set_ylim(-_FRAME_PER_CEP * radius, _FRAME_PER_CEP * radius)
    inset.set_aspect("equal", adjustable="box")
    inset.tick_params(labelsize=6.5)
    inset.set_title(f"about the target, ±{_FRAME_PER_CEP * radius:.2g} {unit}", fontsize=7,
                    pad=2)
    axis.indicate_inset_zoom(inset, edgecolor="0.4")
    return inset


def _monte_carlo_legend(fig, result, unit_c: str, length_unit: str):
    """One short legend under both panels: the impact sets with their CEP, then the key."""
    from matplotlib.lines import Line2D

    handles = []
    for kind, (color, label) in _IMPACT_STYLES.items():
        unit = unit_c if kind == "compensated" else length_unit
        cep = _in(result.statistics(kind)["cep_m"], unit)
        handles.append(Line2D([], [], ls="none", marker="o", ms=5, color=color, alpha=0.7,
                              label=f"{label}: CEP {cep:.3g} {unit}"))
    handles += [Line2D([], [], color="0.3", lw=1.4, label="50 % covariance ellipse"),
                Line2D([], [], color="0.3", lw=1.0, ls="--", label="CEP circle about the target"),
                Line2D([], [], color="k", marker="+", ms=10, mew=2, ls="none", label="target")]
    return fig.legend(handles=handles, loc="lower center", ncol=3, fontsize=8, frameon=False,
                      bbox_to_anchor=(0.5, 0.0))


def plot_monte_carlo(result, units=None):
    """Monte Carlo impact points, their 50 % covariance ellipses and CEP circles.

    Left: the uncompensated impacts and those with the fixed (nominal)
    compensation, relative to the target, downrange against crossrange.
    Right: the deterministically compensated impacts, framed on their own
    (much smaller) ellipse in a unit that the panel's title states, with a
    zoom about the target when their CEP circle is too small for that frame.

    Parameters
    ----------
    result : rvcomp.studies.MonteCarloResult
        The Monte Carlo: its ``table`` of impacts, ``statistics(kind)``,
        ``study.case`` and ``seed`` are used.
    units : rvcomp.display.DisplayUnits, optional
        The unit system: the left panel in its length unit (ft or m), the
        right one in it too if its spread reads in it, else in the system's
        smaller unit (in, mil, µin or mm, µm, nm). Default: the case file's own.

    Returns
    -------
    matplotlib.figure.Figure
        Its axes: the two panels, then the zoom if drawn.
    """
    units = units or display_units(result.study.case, "case")
    length_unit = units.unit("length")
    fig, (ax, ax_c) = new_figure((12, 6.0), 1, 2)
    _draw_miss_panel(ax, result, ("uncompensated", "fixed"), length_unit,
                     "impact points relative to the target")
    ax.set_aspect("equal", adjustable="datalim")
    half_width = _compensated_frame(result.statistics("compensated"))
    unit_c = _compensated_unit(half_width, units)
    _draw_miss_panel(ax_c, result, ("compensated",), unit_c,
                     f"with deterministic compensation: its own scale, in {unit_c}")
    _frame_compensated(ax_c, result, half_width, unit_c)
    _zoom_on_cep(ax_c, result, unit_c)
    fig.suptitle(f"{result.study.case.name}: Monte Carlo of {len(result.table)} samples (seed "
                 f"{result.seed})", fontsize=11)
    fig.tight_layout(rect=(0, 0.09, 1, 1))
    _monte_carlo_legend(fig, result, unit_c, length_unit)
    return fig


# --- sweeps -----------------------------------------------------------------------------

#: Sweep outputs drawn by :func:`plot_sweep`: (exact column, closed-form column, label, kind).
_SWEEP_PANELS = (
    ("dispersion_speed_m_s", "eq23_m_s", "|V̄|, net dispersion velocity", "velocity"),
    ("miss_magnitude_m", "closed_form_miss_magnitude_m", "|ground miss|", "length"),
    ("deflection_altitude_m", "eq30_deflection_altitude_m", "deflection altitude h₁", "altitude"),
)
#: The closed form each kind of sweep output is compared with.
_SWEEP_CLOSED_FORMS = {"velocity": "Eq. 23", "length": "Eq. 27 with Eq. 30",
                       "altitude": "Eq. 30"}
#: What the exact value of each kind of sweep output is.
_SWEEP_EXACT = {"velocity": "exact: mean of v over complete cycles",
                "length": "exact: 3-D trajectory to impact",
                "altitude": "exact: the first quarter cycle"}


def _field_label(name: str, units) -> str:
    unit = field_unit(name, units)
    return f"{name} [{unit}]" if unit else name


def _group_label(value, parameters, units) -> str:
    """The colour key's entry naming the second swept field's value of a line."""
    return f"{parameters[1].split('.', 1)[1]} = {format_field_value(parameters[1], value, units)}"


def _sweep_styles(what: str, group) -> list:
    """(column, line style, label) of each curve of a panel: the exact value, its closed forms."""
    exact, closed = next((p[0], p[1]) for p in _SWEEP_PANELS if p[3] == what)
    styles = [(exact, "o-", _SWEEP_EXACT[what])]
    if closed in group:
        styles.append((closed, "--", _SWEEP_CLOSED_FORMS[what]))
    if what == "velocity" and "eq26_m_s" in group:
        styles.append(("eq26_m_s", ":", "Eq. 26"))
    return styles


def _draw_sweep_panel(ax, panel, groups, parameters, units):
    """One output against the first swept field: exact (dots), closed forms (dashed, dotted).

    Colours tell the second field's values apart (a key under the figure);
    the legend under the panel says which line style is which.
    """
    from matplotlib.lines import Line2D

    _, _, label, what = panel
    first = parameters[0]
    styles = _sweep_styles(what, groups[0][1])
    for j, (_, group) in enumerate(groups):
        x = field_to_display(first, group[first].to_numpy(dtype=float), units)
        for column, style, _ in styles:
            y = group[column].to_numpy(dtype=float)
            y = y if what == "altitude" else np.abs(y)
            ax.plot(x, units.convert(y, what), style, color=f"C{j % 10}", ms=4)
    key_color = "C0" if len(groups) == 1 else "0.3"
    ax.legend(handles=[Line2D([], [], ls=style[1:] if style.startswith("o") else style,
                              marker="o" if style.startswith("o") else None, ms=4,
                              color=key_color, label=name) for _, style, name in styles],
              fontsize=7.5, loc="upper center", bbox_to_anchor=(0.5, -0.16), frameon=False)
    ax.set_xlabel(_field_label(first, units))
    ax.set_ylabel(axis_label(label, what, units))
    ax.set_title(f"{label}: exact and {_SWEEP_CLOSED_FORMS[what]}", fontsize=10)
    ax.grid(alpha=0.3)


def _colour_key(fig, groups, parameters, units):
    """The figure's key of the second swept field's values, one colour each."""
    from matplotlib.lines import Line2D

    handles = [Line2D([], [], color=f"C{j % 10}", lw=2.5,
                      label=_group_label(value, parameters, units))
               for j, (value, _) in enumerate(groups)]
    return fig.legend(handles=handles, loc="lower center", ncol=min(len(handles), 6),
                      fontsize=8, frameon=False, bbox_to_anchor=(0.5, 0.0))


def plot_sweep(table, parameters, units=None):
    """Sweep results against the first swept field, one colour per value of the second.

    Exact simulation (solid, dots) beside the closed form (dashed): |V̄| with
    Eqs. 23 and 26, the ground miss's magnitude with Eq. 27, the deflection
    altitude with Eq. 30. Each panel's legend, under it, names its line
    styles; a key under the figure names the colours. No legend lies on the
    curves.

    Parameters
    ----------
    table : pandas.DataFrame
        :func:`rvcomp.studies.sweep` (or :attr:`rvcomp.studies.SweepResult.table`).
    parameters : list of str
        The swept fields, in order.
    units : rvcomp.display.DisplayUnits, optional
        The unit system of every axis, the swept fields' too (default SI).

    Returns
    -------
    matplotlib.figure.Figure
    """
    units = units or SI_UNITS
    panels = [p for p in _SWEEP_PANELS if p[0] in table.columns]
    two = len(parameters) > 1
    fig, axes = new_figure((5 * len(panels), 5.4 if two else 5.0), 1, len(panels))
    groups = list(table.groupby(parameters[1])) if two else [(None, table)]
    for ax, panel in zip(np.atleast_1d(axes), panels, strict=True):
        _draw_sweep_panel(ax, panel, groups, parameters, units)
    fig.tight_layout(rect=(0, 0.07 if two else 0.0, 1, 1))
    if two:
        _colour_key(fig, groups, parameters, units)
    return fig


# --- the roll-rate trade ----------------------------------------------------------------


def roll_resonance_rate(case, altitude: float) -> float:
    """The roll rate [rad/s] of roll resonance at an altitude, ω² = (1 − μ) p², at entry speed.

    ω² of Eq. 5 is taken at the case atmosphere's density there and the entry
    speed: a ballistic entry has lost little speed above the trade's window
    (the paper's case 0.5 % at 30 km), and p at resonance scales as the speed.

    Parameters
    ----------
    case : Case
        Vehicle, entry and atmosphere.
    altitude : float
        h [m].

    Returns
    -------
    float
        p [rad/s] with ω² = (1 − μ) p².
    """
    v = case.vehicle
    omega_squared = aerodynamics.pitch_frequency_squared(
        case.atmosphere.density(altitude), case.entry.speed, v.normal_force_slope,
        v.reference_area, v.static_margin, v.transverse_inertia)
    return float(np.sqrt(omega_squared / (1.0 - v.inertia_ratio)))


def _mark_resonance(ax, case, result, units):
    """The roll rate of resonance at the top of the window, and the rates beyond it shaded."""
    from ..display import format_quantity

    rate_unit = units.unit("angular_rate")
    resonance = units.convert(roll_resonance_rate(case, result.window.high), "angular_rate")
    right = units.convert(result.bounds[1], "angular_rate")
    top = format_quantity(result.window.high, "altitude", units, digits=3)
    ax.axvline(resonance, color="0.35", ls="-.", lw=1.2,
               label=f"roll resonance at {top}, ω² = (1 − μ)p²: {resonance:.3g} {rate_unit}")
    if resonance < right:
        ax.axvspan(resonance, right * 1.2, color="0.5", alpha=0.12, lw=0,
                   label="resonance inside the window")


def plot_roll_rate_trade(result, case=None, units=None):
    """The roll-rate trade: both dispersion velocities and their RSS against p (log-log).

    Simulated (solid, dots) beside the analytic model a p and b/p (dashed),
    with the NLP's optimum, the analytic sqrt(b/a) and, given the case, the
    roll resonance at the top of the window (:func:`roll_resonance_rate`),
    where the trim stops falling as 1/p. Tick labels are plain numbers.

    Parameters
    ----------
    result : rvcomp.studies.trade.TradeResult
        The trade: its ``sweep`` table, the fitted ``a`` and ``b``, the
        optimum and the window are used.
    case : Case, optional
        The case traded, for the roll resonance; without it (and without
        ``result.case``) none is drawn.
    units : rvcomp.display.DisplayUnits, optional
        The unit system: roll rates in rev/s, dispersion velocities in ft/s
        or m/s, the window in kft or km. Default: the case file's own.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from ..display import format_quantity

    case = case if case is not None else getattr(result, "case", None)
    units = units or display_units(case, "case")
    rate_unit = units.unit("angular_rate")
    s = result.sweep
    p = s.index.to_numpy()
    fine = np.geomspace(result.bounds[0], result.bounds[1], 200)
    x, xf = units.convert(p, "angular_rate"), units.convert(fine, "angular_rate")
    fig, ax = new_figure((8.5, 6.0))

    def v(values):
        return units.convert(np.asarray(values, dtype=float), "velocity")

    ax.plot(x, v(s["misalignment_m_s"]), "o-", color="C0",
            label=f"misalignment θ0 = {np.degrees(result.theta0):.3g} deg, simulated")
    ax.plot(xf, v(result.a * fine), "--", color="C0", label="a p (Eq. 26)")
    ax.plot(x, v(s["trim_m_s"]), "o-", color="C1",
            label=f"trim θT = {np.degrees(result.trim_angle):.3g} deg, simulated")
    ax.plot(xf, v(result.b / fine), "--", color="C1", label="b / p (lift nonaveraging)")
    ax.plot(x, v(s["rss_m_s"]), "o-", color="k", label="RSS, simulated")
    ax.plot(xf, v(np.hypot(result.a * fine, result.b / fine)), "--", color="k",
            label="RSS of the analytic model")
    optimum = units.convert(result.roll_rate, "angular_rate")
    ax.plot([optimum], [v(result.rss)], "*", color="C3", ms=14,
            label=f"NLP optimum p* = {optimum:.3g} {rate_unit}")
    analytic = units.convert(result.analytic_roll_rate, "angular_rate")
    ax.axvline(analytic, color="C3", ls=":", label=f"sqrt(b/a) = {analytic:.3g} {rate_unit}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    if case is not None:
        _mark_resonance(ax, case, result, units)
    ax.set_xlim(x.min() / 1.1, x.max() * 1.1)
    for axis in (ax.xaxis, ax.yaxis):
        plain_log_ticks(axis)
    window = result.window
    band = (f"{units.convert(window.low, 'altitude'):.4g}-"
            f"{format_quantity(window.high, 'altitude', units)}")
    ax.set_xlabel(axis_label("roll rate p", "angular_rate", units))
    ax.set_ylabel(axis_label(f"dispersion velocity over {band}", "velocity", units))
    ax.set_title("roll-rate trade: misalignment grows as p, trim falls as 1/p below "
                 "roll resonance", fontsize=10)
    ax.grid(alpha=0.3, which="both")
    legend_below(ax, ncol=2)
    fig.tight_layout()
    return fig
