"""Figures (matplotlib, drawn off-screen and saved as PNG).

Each function returns the :class:`matplotlib.figure.Figure` it drew so that
scripts can restyle it; :func:`rvcomp.io.save_figure` writes it atomically.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ..units import ureg  # noqa: E402


def _in(values, unit_from: str, unit_to: str):
    return ureg.Quantity(np.asarray(values), unit_from).to(unit_to).magnitude


def plot_transverse_velocity(result, altitude_unit: str = "kft", velocity_unit: str = "ft/s",
                             corrected_velocity: float | None = None):
    """Figs. 7 and 8: v and w of the exact solution against altitude.

    Parameters
    ----------
    result : SimulationResult
    altitude_unit, velocity_unit : str
        Display units (the paper's are kft and ft/s).
    corrected_velocity : float, optional
        The corrected closed-form value [m/s] (the averaged integral with the
        lift-curve factor of Eq. 25) to draw as a third level.

    Returns
    -------
    matplotlib.figure.Figure
    """
    h = _in(result.altitude, "m", altitude_unit)
    fig, (ax_v, ax_w) = plt.subplots(1, 2, figsize=(11, 5.2), sharey=True)
    ax_v.plot(_in(result.v, "m/s", velocity_unit), h, color="C0", lw=1.0,
              label="exact solution, v")
    levels = [(result.closed_form_velocity, "Eq. 23", "C3", "--"),
              (result.closed_form_velocity_eq26, "Eq. 26", "C2", "-.")]
    if corrected_velocity is not None:
        levels.append((corrected_velocity, "averaged G with Eq. 25 factor", "C4", ":"))
    levels.append((result.dispersion_velocity.real, "mean over complete cycles", "k", "-"))
    for value, label, color, style in levels:
        ax_v.axvline(_in(value, "m/s", velocity_unit), color=color, ls=style, lw=1.2,
                     label=f"{label}: {_in(value, 'm/s', velocity_unit):.2f} {velocity_unit}")
    ax_v.set_xlabel(f"v, real part of dispersion velocity [{velocity_unit}]")
    ax_v.set_ylabel(f"altitude [{altitude_unit}]")
    ax_v.set_title("Fig. 7: v against altitude")
    # Below the axes: inside, the legend would cover the levels and the start of v.
    ax_v.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2)
    ax_w.plot(_in(result.w, "m/s", velocity_unit), h, color="C1", lw=1.0,
              label="exact solution, w")
    ax_w.axvline(_in(result.dispersion_velocity.imag, "m/s", velocity_unit), color="k", lw=1.2,
                 label="mean over complete cycles: "
                       f"{_in(result.dispersion_velocity.imag, 'm/s', velocity_unit):.2f} "
                       f"{velocity_unit}")
    ax_w.axvline(0.0, color="0.6", lw=0.8)
    ax_w.set_xlabel(f"w, imaginary part of dispersion velocity [{velocity_unit}]")
    ax_w.set_title("Fig. 8: w against altitude")
    ax_w.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.13))
    for ax in (ax_v, ax_w):
        ax.grid(alpha=0.3)
    fig.suptitle(f"{result.case.name}: K = {result.K:.2f}, {result.precession_mode} precession",
                 fontsize=11)
    fig.tight_layout()
    return fig


def _ellipse_outline(ellipse: dict, points: int = 181) -> np.ndarray:
    """(x, y) of a covariance ellipse from :func:`rvcomp.studies.covariance_ellipse`."""
    t = np.linspace(0.0, 2 * np.pi, points)
    a, b = ellipse["semi_axes_m"]
    c, s = np.cos(ellipse["angle_rad"]), np.sin(ellipse["angle_rad"])
    x, y = a * np.cos(t), b * np.sin(t)
    cx, cy = ellipse["center_m"]
    return np.vstack([cx + c * x - s * y, cy + s * x + c * y])


def plot_monte_carlo(result, length_unit: str = "m"):
    """Monte Carlo impact points, their 50 % covariance ellipses and CEP circles.

    Left: the uncompensated impacts and those with the fixed (nominal)
    compensation, relative to the target, crossrange against downrange.
    Right: the deterministically compensated impacts, on their own (much
    smaller) scale.

    Parameters
    ----------
    result : rvcomp.studies.MonteCarloResult
    length_unit : str
        Display unit of both axes.

    Returns
    -------
    matplotlib.figure.Figure
    """
    t = result.table
    fig, (ax, ax_c) = plt.subplots(1, 2, figsize=(12, 5.6))
    styles = {"uncompensated": ("C0", "no compensation"),
              "fixed": ("C1", "fixed compensation (nominal θ0, plane)"),
              "compensated": ("C2", "compensated (known θ0, plane)")}
    for axis, kinds in ((ax, ("uncompensated", "fixed")), (ax_c, ("compensated",))):
        if axis is ax_c:
            spread = np.max(np.hypot(t["compensated_downrange_m"], t["compensated_crossrange_m"]))
            unit = length_unit if spread > 1e-2 else ("mm" if spread > 1e-5 else "µm")
        else:
            unit = length_unit
        for kind in kinds:
            color, label = styles[kind]
            stats = result.statistics(kind)
            x = _in(t[f"{kind}_downrange_m"], "m", unit)
            y = _in(t[f"{kind}_crossrange_m"], "m", unit)
            axis.scatter(x, y, s=8, color=color, alpha=0.5, lw=0,
                         label=f"{label}: CEP {_in(stats['cep_m'], 'm', unit):.3g} {unit}")
            outline = _in(_ellipse_outline(stats["ellipse"]), "m", unit)
            axis.plot(outline[0], outline[1], color=color, lw=1.4,
                      label=f"{label}: 50 % ellipse")
            circle = np.linspace(0.0, 2 * np.pi, 181)
            r = _in(stats["cep_m"], "m", unit)
            axis.plot(r * np.cos(circle), r * np.sin(circle), color=color, lw=1.0, ls="--",
                      label=f"{label}: CEP circle about the target")
        axis.plot([0], [0], marker="+", color="k", ms=12, mew=2, ls="none", label="target")
        axis.set_xlabel(f"downrange miss [{unit}]")
        axis.set_ylabel(f"crossrange miss [{unit}]")
        axis.set_aspect("equal", adjustable="datalim")
        axis.grid(alpha=0.3)
        axis.legend(fontsize=7.5, loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=1)
    ax.set_title("impact points relative to the target")
    ax_c.set_title("with deterministic compensation")
    fig.suptitle(f"{result.study.case.name}: Monte Carlo of {len(t)} samples (seed "
                 f"{result.seed})", fontsize=11)
    fig.tight_layout()
    return fig


#: Sweep outputs drawn by :func:`plot_sweep`: (exact column, closed-form column, label, kind).
_SWEEP_PANELS = (
    ("dispersion_speed_m_s", "eq23_m_s", "|V̄|, net dispersion velocity", "speed"),
    ("miss_m", "closed_form_miss_m", "ground miss", "length"),
    ("deflection_altitude_m", "eq30_deflection_altitude_m", "deflection altitude h₁", "altitude"),
)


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
    from ..units import KINDS
    from ..case.fields import STUDY_FIELDS

    units = units or {}
    first = parameters[0]

    def display_unit(name):
        kind = STUDY_FIELDS[name]
        return kind, units.get(name) or {"angle": "deg", "angular_rate": "rev/s", "length": "ft",
                                         "speed": "ft/s"}.get(kind, KINDS[kind][0] or "")

    kind, x_unit = display_unit(first)
    panels = [p for p in _SWEEP_PANELS if p[0] in table.columns]
    fig, axes = plt.subplots(1, len(panels), figsize=(5 * len(panels), 4.6))
    axes = np.atleast_1d(axes)
    groups = [(None, table)] if len(parameters) == 1 else list(table.groupby(parameters[1]))
    display = {"speed": "ft/s", "length": "m", "altitude": "kft"}
    for ax, (exact, closed, label, what) in zip(axes, panels):
        unit = display[what]
        for j, (value, group) in enumerate(groups):
            color = f"C{j % 10}"
            if value is None:
                suffix = ""
            else:
                kind2, unit2 = display_unit(parameters[1])
                shown = _in(value, KINDS[kind2][0] or "dimensionless", unit2) if unit2 else value
                suffix = f", {parameters[1].split('.', 1)[1]} = {shown:.4g} {unit2}"
            x = _in(group[first], KINDS[kind][0] or "dimensionless", x_unit) if x_unit else \
                group[first]
            y_exact = np.abs(group[exact]) if what != "altitude" else group[exact]
            ax.plot(x, _in(y_exact, "m/s" if what == "speed" else "m", unit), "o-",
                    color=color, ms=4, label=f"exact{suffix}")
            ax.plot(x, _in(np.abs(group[closed]), "m/s" if what == "speed" else "m", unit), "--",
                    color=color, label=f"closed form{suffix}")
            if what == "speed" and "eq26_m_s" in group:
                ax.plot(x, _in(np.abs(group["eq26_m_s"]), "m/s", unit), ":", color=color,
                        label=f"Eq. 26{suffix}")
        ax.set_xlabel(f"{first} [{x_unit}]")
        ax.set_ylabel(f"{label} [{unit}]")
        closed_name = {"speed": "Eq. 23", "length": "Eq. 27 with Eq. 30",
                       "altitude": "Eq. 30"}[what]
        ax.set_title(f"{label}: exact and {closed_name}", fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7.5)
    fig.tight_layout()
    return fig


def plot_roll_rate_trade(result, rate_unit: str = "rev/s", velocity_unit: str = "ft/s"):
    """The roll-rate trade: both dispersion velocities and their RSS against p (log-log).

    Simulated (solid, dots) beside the analytic model a p and b/p (dashed),
    with the NLP's optimum and the analytic sqrt(b/a).

    Parameters
    ----------
    result : rvcomp.studies.trade.TradeResult

    Returns
    -------
    matplotlib.figure.Figure
    """
    s = result.sweep
    p = s.index.to_numpy()
    fine = np.geomspace(result.bounds[0], result.bounds[1], 200)
    x, xf = _in(p, "rad/s", rate_unit), _in(fine, "rad/s", rate_unit)
    fig, ax = plt.subplots(figsize=(8.5, 5.6))

    def v(values):
        return _in(values, "m/s", velocity_unit)

    ax.plot(x, v(s["misalignment_m_s"]), "o-", color="C0",
            label=f"misalignment θ0 = {np.degrees(result.theta0):.3g} deg, simulated")
    ax.plot(xf, v(result.a * fine), "--", color="C0", label="a p (Eq. 26)")
    ax.plot(x, v(s["trim_m_s"]), "o-", color="C1",
            label=f"trim θT = {np.degrees(result.trim_angle):.3g} deg, simulated")
    ax.plot(xf, v(result.b / fine), "--", color="C1", label="b / p (lift nonaveraging)")
    ax.plot(x, v(s["rss_m_s"]), "o-", color="k", label="RSS, simulated")
    ax.plot(xf, v(np.hypot(result.a * fine, result.b / fine)), "--", color="k",
            label="RSS of the analytic model")
    ax.plot([_in(result.roll_rate, "rad/s", rate_unit)], [v(result.rss)], "*", color="C3",
            ms=14, label=f"NLP optimum p* = {_in(result.roll_rate, 'rad/s', rate_unit):.3g} "
                        f"{rate_unit}")
    ax.axvline(_in(result.analytic_roll_rate, "rad/s", rate_unit), color="C3", ls=":",
               label=f"sqrt(b/a) = {_in(result.analytic_roll_rate, 'rad/s', rate_unit):.3g} "
                     f"{rate_unit}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(f"roll rate p [{rate_unit}]")
    ax.set_ylabel(f"dispersion velocity over {result.window.low / 1e3:.0f}-"
                  f"{result.window.high / 1e3:.0f} km [{velocity_unit}]")
    ax.set_title("roll-rate trade: misalignment grows as p, trim falls as 1/p below "
                 "roll resonance", fontsize=10)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2)
    fig.tight_layout()
    return fig


def plot_orientation_sweep(sweep, length_unit: str = "m"):
    """The ground miss as the misalignment plane turns through 360 deg, with the closed form.

    Left: the miss vectors on the ground (downrange up, crossrange to the
    right, seen from above), one point per plane ψ_0, the arrows for
    ψ_0 = 0, 90, 180 and 270 deg, and the closed-form loop (Eq. 27 with the
    deflection leading the plane by 90 deg, the in-plane part stretched by
    1/sin γ). Right: both components against ψ_0.

    Parameters
    ----------
    sweep : rvcomp.targeting.OrientationSweep
    length_unit : str
        Display unit of the miss.

    Returns
    -------
    matplotlib.figure.Figure
    """
    psi = np.degrees(sweep.orientations)
    down = _in(sweep.miss[:, 0], "m", length_unit)
    cross = _in(sweep.miss[:, 1], "m", length_unit)
    closed = None if sweep.closed_form is None else _in(sweep.closed_form, "m", length_unit)
    fig, (ax, ax_c) = plt.subplots(1, 2, figsize=(12.5, 5.6),
                                   gridspec_kw={"width_ratios": [1.0, 1.25]})

    def loop(values):
        return np.append(values, values[0])

    ax.plot(loop(cross), loop(down), color="C0", lw=1.0, zorder=1)
    points = ax.scatter(cross, down, c=psi, cmap="twilight", vmin=0, vmax=360, s=28,
                        edgecolor="k", linewidth=0.4, zorder=3, label="3-D trajectory to impact")
    fine = np.linspace(0.0, 2 * np.pi, 361)
    smooth = None if closed is None else _in(sweep.closed_form_at(fine), "m", length_unit)
    if closed is not None:
        ax.plot(smooth[:, 1], smooth[:, 0], color="C3", ls="--", lw=1.3, zorder=2,
                label="closed form: Eq. 27, lead 90°, in-plane × 1/sin γ")
    for quarter in (0, 90, 180, 270):
        k = int(np.argmin(np.abs((psi - quarter + 180) % 360 - 180)))
        ax.annotate("", xy=(cross[k], down[k]), xytext=(0, 0),
                    arrowprops={"arrowstyle": "->", "color": "0.3", "lw": 1.0})
        direction = np.array([cross[k], down[k]]) / max(np.hypot(cross[k], down[k]), 1e-300)
        ax.annotate(f"ψ₀ = {quarter}°", xy=(cross[k], down[k]), xytext=tuple(22 * direction),
                    textcoords="offset points", fontsize=8, ha="center", va="center",
                    bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none",
                          "alpha": 0.8})
    ax.plot([0], [0], marker="+", color="k", ms=12, mew=2, ls="none",
            label="no misalignment (θ₀ = 0)")
    mean = _in(sweep.plane_independent_part, "m", length_unit)
    ax.plot([mean[1]], [mean[0]], marker="x", color="C1", ms=8, mew=1.5, ls="none",
            label=f"mean over the plane (extra drag): {mean[0]:.3g} {length_unit} downrange")
    ax.set_xlabel(f"crossrange miss, to the right [{length_unit}]")
    ax.set_ylabel(f"downrange miss [{length_unit}]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.margins(0.16)  # room for the ψ₀ labels outside the loop
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7.5, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=1)
    ax.set_title("miss on the ground (seen from above)", fontsize=10)
    fig.colorbar(points, ax=ax, label="misalignment plane ψ₀ [deg]", shrink=0.8)

    turn = np.append(psi, psi[0] + 360.0)
    ax_c.plot(turn, loop(down), color="C0", marker="o", ms=3, lw=1.2, label="downrange, 3-D")
    ax_c.plot(turn, loop(cross), color="C2", marker="o", ms=3, lw=1.2, label="crossrange, 3-D")
    if closed is not None:
        ax_c.plot(np.degrees(fine), smooth[:, 0], color="C0", ls="--", lw=1.0,
                  label="downrange, closed form")
        ax_c.plot(np.degrees(fine), smooth[:, 1], color="C2", ls="--", lw=1.0,
                  label="crossrange, closed form")
    ax_c.axhline(0.0, color="0.6", lw=0.8)
    ax_c.set_xlim(0, 360)
    ax_c.set_xticks(range(0, 361, 45))
    ax_c.set_xlabel("misalignment plane ψ₀, from up toward right [deg]")
    ax_c.set_ylabel(f"miss [{length_unit}]")
    ax_c.grid(alpha=0.3)
    ax_c.legend(fontsize=7.5, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2)
    lead = np.degrees(sweep.deflection_lead())
    sense = "ψ decreasing" if lead < 0 else "ψ increasing"
    ax_c.set_title(f"components; the deflection leads the plane by {abs(lead):.1f}° ({sense})",
                   fontsize=10)
    e = sweep.case.entry
    fig.suptitle(f"{sweep.case.name}: orientation sweep, θ₀ = {np.degrees(e.angle_of_attack):.3g}°,"
                 f" p = {e.roll_rate / (2 * np.pi):.3g} rev/s, γ = "
                 f"{np.degrees(e.flight_path_angle):.3g}°", fontsize=11)
    fig.tight_layout()
    return fig
