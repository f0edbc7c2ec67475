"""Figures (matplotlib, drawn off-screen and saved as PNG).

Each function returns the :class:`matplotlib.figure.Figure` it drew so that
scripts can restyle it; :func:`rvcomp.io.save_figure` writes it atomically.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .units import ureg  # noqa: E402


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
