"""plot_transverse_velocity: Figs. 7 and 8 in the paper's units."""

from types import SimpleNamespace

import numpy as np
import pytest

from rvcomp.plotting import plot_transverse_velocity


def _result():
    altitude = np.linspace(91440.0, 30480.0, 40)       # 300 to 100 kft
    return SimpleNamespace(
        altitude=altitude, v=-0.3048 * np.linspace(0, 2.6, 40),
        w=0.3048 * np.sin(np.linspace(0, 6, 40)), closed_form_velocity=-0.3048 * 2.9,
        closed_form_velocity_eq26=-0.3048 * 2.75, dispersion_velocity=complex(-0.3048 * 2.6,
                                                                             0.3048 * 0.1),
        case=SimpleNamespace(name="demo"), K=1.68, precession_mode="negative")


def test_levels_and_axes_in_ft_per_s_and_kft():
    fig = plot_transverse_velocity(_result())
    ax_v, ax_w = fig.axes
    curve, *levels = ax_v.get_lines()
    assert curve.get_ydata()[0] == pytest.approx(300.0) and curve.get_ydata()[-1] == \
        pytest.approx(100.0)
    assert curve.get_xdata()[-1] == pytest.approx(-2.6)
    assert [line.get_xdata()[0] for line in levels] == pytest.approx([-2.9, -2.75, -2.6])
    assert [t.get_text() for t in ax_v.get_legend().get_texts()][1:] == [
        "Eq. 23: -2.90 ft/s", "Eq. 26: -2.75 ft/s", "mean over complete cycles: -2.60 ft/s"]
    assert ax_w.get_lines()[1].get_xdata()[0] == pytest.approx(0.1)
    assert ax_v.get_ylabel() == "altitude [kft]"


def test_other_units_and_the_corrected_level():
    fig = plot_transverse_velocity(_result(), altitude_unit="km", velocity_unit="m/s",
                                   corrected_velocity=-0.79)
    ax_v = fig.axes[0]
    assert ax_v.get_lines()[0].get_ydata()[0] == pytest.approx(91.44)
    assert [line.get_xdata()[0] for line in ax_v.get_lines()[1:]] == pytest.approx(
        [-0.88392, -0.8382, -0.79, -0.79248])
