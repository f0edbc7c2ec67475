"""plot_monte_carlo, plot_sweep and plot_roll_rate_trade draw what they are given."""

import math
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from rvcomp.plotting import plot_monte_carlo, plot_roll_rate_trade, plot_sweep

ELLIPSE = {"center_m": [10.0, -5.0], "semi_axes_m": [30.0, 10.0], "angle_rad": math.radians(30)}


def _monte_carlo(compensated_scale=1e-7):
    rng = np.random.default_rng(1)
    table = pd.DataFrame({f"{kind}_{axis}_m": rng.normal(0, scale, 20)
                          for kind, scale in (("uncompensated", 40.0), ("fixed", 20.0),
                                              ("compensated", compensated_scale))
                          for axis in ("downrange", "crossrange")})
    stats = {"uncompensated": {"cep_m": 35.0, "ellipse": ELLIPSE},
             "fixed": {"cep_m": 18.0, "ellipse": ELLIPSE},
             "compensated": {"cep_m": compensated_scale, "ellipse": {
                 "center_m": [0.0, 0.0], "semi_axes_m": [compensated_scale] * 2,
                 "angle_rad": 0.0}}}
    return SimpleNamespace(table=table, statistics=lambda kind: stats[kind], seed=7,
                           study=SimpleNamespace(case=SimpleNamespace(name="demo")))


def test_monte_carlo_ellipse_and_cep_circle():
    fig = plot_monte_carlo(_monte_carlo())
    ax, ax_c = fig.axes
    outline, circle = ax.get_lines()[0], ax.get_lines()[1]
    # The outline satisfies the ellipse's equation in its own axes.
    x = outline.get_xdata() - 10.0
    y = outline.get_ydata() + 5.0
    c, s = math.cos(math.radians(30)), math.sin(math.radians(30))
    u, v = c * x + s * y, -s * x + c * y
    np.testing.assert_allclose((u / 30.0) ** 2 + (v / 10.0) ** 2, 1.0, rtol=1e-12)
    # The CEP circle has the CEP as radius, about the target.
    np.testing.assert_allclose(np.hypot(circle.get_xdata(), circle.get_ydata()), 35.0,
                               rtol=1e-12)
    assert ax.get_xlabel() == "downrange miss [m]"


def test_compensated_panel_gets_its_own_unit():
    ax_c = plot_monte_carlo(_monte_carlo(1e-7)).axes[1]
    assert ax_c.get_xlabel() == "downrange miss [µm]"
    circle = ax_c.get_lines()[1]
    np.testing.assert_allclose(np.hypot(circle.get_xdata(), circle.get_ydata()), 0.1, rtol=1e-9)
    assert plot_monte_carlo(_monte_carlo(1e-3)).axes[1].get_xlabel() == "downrange miss [mm]"


def _sweep_table():
    rates = 2 * np.pi * np.array([1.0, 2.0])
    return pd.DataFrame({
        "entry.roll_rate": np.repeat(rates, 2),
        "entry.angle_of_attack": np.tile(np.radians([5.0, 10.0]), 2),
        "dispersion_speed_m_s": [0.3048, 0.6096, 0.6096, 1.2192],
        "eq23_m_s": [-0.3048, -0.6096, -0.6096, -1.2192],
        "eq26_m_s": [-0.3, -0.6, -0.6, -1.2],
        "deflection_altitude_m": [76200.0, 76200.0, 73152.0, 73152.0],
        "eq30_deflection_altitude_m": [76200.0, 76200.0, 73152.0, 73152.0],
    })


def test_sweep_panels_in_display_units():
    table = _sweep_table()
    fig = plot_sweep(table[table["entry.angle_of_attack"] < 0.1], ["entry.roll_rate"])
    assert len(fig.axes) == 2          # no miss column, no miss panel
    speed, altitude = fig.axes
    exact = speed.get_lines()[0]
    assert list(exact.get_xdata()) == pytest.approx([1.0, 2.0])      # rev/s
    assert list(exact.get_ydata()) == pytest.approx([1.0, 2.0])      # ft/s, |V̄|
    assert list(altitude.get_lines()[0].get_ydata()) == pytest.approx([250.0, 240.0])  # kft
    assert speed.get_xlabel() == "entry.roll_rate [rev/s]"


def test_two_parameter_sweep_has_a_line_per_value_of_the_second():
    fig = plot_sweep(_sweep_table(), ["entry.roll_rate", "entry.angle_of_attack"],
                     {"entry.angle_of_attack": "deg"})
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert "exact, angle_of_attack = 5 deg" in labels
    assert "closed form, angle_of_attack = 10 deg" in labels


def test_roll_rate_trade_in_rev_per_s():
    bounds = (2 * np.pi * 0.5, 2 * np.pi * 8)
    p = 2 * np.pi * np.array([0.5, 2.0, 8.0])
    a, b = 0.06, 3.0
    result = SimpleNamespace(
        sweep=pd.DataFrame({"misalignment_m_s": a * p, "trim_m_s": b / p,
                            "rss_m_s": np.hypot(a * p, b / p)}, index=p),
        bounds=bounds, a=a, b=b, theta0=math.radians(5), trim_angle=math.radians(0.01),
        roll_rate=math.sqrt(b / a), rss=math.hypot(math.sqrt(a * b), math.sqrt(a * b)),
        analytic_roll_rate=math.sqrt(b / a), window=SimpleNamespace(low=15e3, high=30e3))
    (ax,) = plot_roll_rate_trade(result).axes
    assert ax.get_xscale() == "log" and ax.get_yscale() == "log"
    assert list(ax.get_lines()[0].get_xdata()) == pytest.approx([0.5, 2.0, 8.0])
    assert ax.get_lines()[-1].get_xdata()[0] == pytest.approx(math.sqrt(b / a) / (2 * np.pi))
    assert "15-30 km" in ax.get_ylabel()
