"""plot_monte_carlo, plot_sweep and plot_roll_rate_trade draw what they are given."""

import math
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

import rvcomp
from rvcomp.display import ENGLISH_UNITS, SI_UNITS
from rvcomp.plotting import plot_monte_carlo, plot_roll_rate_trade, plot_sweep
from rvcomp.units import FOOT

from .display import covered_points, draw, legends, tick_texts

ELLIPSE = {"center_m": [10.0, -5.0], "semi_axes_m": [30.0, 10.0], "angle_rad": math.radians(30)}


def _monte_carlo(compensated_scale=1e-7, cep=None, semi_axes=None, outlier=None):
    rng = np.random.default_rng(1)
    table = pd.DataFrame({f"{kind}_{axis}_m": rng.normal(0, scale, 20)
                          for kind, scale in (("uncompensated", 40.0), ("fixed", 20.0),
                                              ("compensated", compensated_scale))
                          for axis in ("downrange", "crossrange")})
    if outlier is not None:
        table.loc[0, "compensated_downrange_m"] = outlier
    stats = {"uncompensated": {"cep_m": 35.0, "ellipse": ELLIPSE},
             "fixed": {"cep_m": 18.0, "ellipse": ELLIPSE},
             "compensated": {"cep_m": cep or compensated_scale, "ellipse": {
                 "center_m": [0.0, 0.0], "semi_axes_m": semi_axes or [compensated_scale] * 2,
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
    # The frame (1.35 times the ellipse's reach) reads from 1 to 1000 in the unit chosen.
    ax_c = plot_monte_carlo(_monte_carlo(1e-7)).axes[1]
    assert ax_c.get_xlabel() == "downrange miss [nm]"
    assert ax_c.get_title().endswith("its own scale, in nm")
    circle = ax_c.get_lines()[1]
    np.testing.assert_allclose(np.hypot(circle.get_xdata(), circle.get_ydata()), 100.0,
                               rtol=1e-9)
    assert plot_monte_carlo(_monte_carlo(1e-5)).axes[1].get_xlabel() == "downrange miss [µm]"
    assert plot_monte_carlo(_monte_carlo(1e-3)).axes[1].get_xlabel() == "downrange miss [mm]"


def test_monte_carlo_axes_in_english_units():
    result = _monte_carlo(1e-7)
    fig = plot_monte_carlo(result, units=ENGLISH_UNITS)
    ax, ax_c = fig.axes[:2]
    assert ax.get_xlabel() == "downrange miss [ft]"
    assert ax.get_ylabel() == "crossrange miss, + to the right [ft]"
    np.testing.assert_allclose(ax.get_lines()[1].get_xdata()[0], 35.0 / FOOT, rtol=1e-12)
    # The compensated panel keeps a scale of its own, stated, in English units: 1e-7 m
    # frames as 1.35 * 1e-7 m = 5.3 µin.
    assert ax_c.get_xlabel() == "downrange miss [µin]"
    assert ax_c.get_title().endswith("its own scale, in µin")
    circle = ax_c.get_lines()[1]
    np.testing.assert_allclose(np.hypot(circle.get_xdata(), circle.get_ydata()),
                               1e-7 / 2.54e-8, rtol=1e-9)


def test_compensated_panel_is_framed_on_its_ellipse_not_on_an_outlier():
    # As the paper's case gives them: most residuals below 1 µm, an ellipse 82 x 1.8 µm
    # stretched by a few larger residuals, the largest 0.9 mm; CEP 0.26 µm.
    fig = draw(plot_monte_carlo(_monte_carlo(3e-7, cep=2.6e-7, semi_axes=[8.2e-5, 1.8e-6],
                                             outlier=9.06e-4)))
    ax_c = fig.axes[1]
    assert ax_c.get_xlabel() == "downrange miss [µm]"
    # The ellipse reaches ±82 µm along x: the frame is within a factor 2 of it.
    for low, high in (ax_c.get_xlim(), ax_c.get_ylim()):
        assert 82.0 < high < 2 * 82.0 and -2 * 82.0 < low < -82.0
    assert "1 of 20 impacts outside the frame (farthest 906 µm)" in [t.get_text()
                                                                      for t in ax_c.texts]
    # The CEP circle, 300 times smaller, gets a zoom within a small factor of it.
    (zoom,) = ax_c.child_axes
    for low, high in (zoom.get_xlim(), zoom.get_ylim()):
        assert 0.26 < high < 5 * 0.26 and -5 * 0.26 < low < -0.26
    circle = zoom.get_lines()[1]
    np.testing.assert_allclose(np.hypot(circle.get_xdata(), circle.get_ydata()), 0.26,
                               rtol=1e-9)


def test_monte_carlo_has_one_short_legend_over_no_data():
    fig = plot_monte_carlo(_monte_carlo(3e-7, cep=2.6e-7, semi_axes=[8.2e-5, 1.8e-6],
                                        outlier=9.06e-4))
    (legend,) = legends(fig)
    texts = [t.get_text() for t in legend.get_texts()]
    assert len(texts) <= 6
    assert "no compensation: CEP 35 m" in texts
    assert "compensated (known θ₀, plane): CEP 0.26 µm" in texts
    assert covered_points(fig) == {}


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


def _paper_like_sweep():
    """rvcomp sweep --param "roll_rate=1:4 rev/s:4" --param "angle_of_attack=5:20 deg:3",
    as printed for the paper's case (V̄ and the miss grow as p θ_0, h_1 falls with p)."""
    rates = np.repeat([1.0, 2.0, 3.0, 4.0], 3)
    angles = np.tile([5.0, 12.5, 20.0], 4)
    speed = 0.0171 * rates * angles * FOOT
    return pd.DataFrame({
        "entry.roll_rate": 2 * np.pi * rates, "entry.angle_of_attack": np.radians(angles),
        "dispersion_speed_m_s": -speed, "eq23_m_s": -1.115 * speed, "eq26_m_s": -1.056 * speed,
        "miss_magnitude_m": 0.44 * rates * angles,
        "closed_form_miss_magnitude_m": 0.46 * rates * angles,
        "deflection_altitude_m": (259.0 - 11.0 * rates) * 1e3 * FOOT,
        "eq30_deflection_altitude_m": (260.0 - 11.0 * rates) * 1e3 * FOOT})


def test_sweep_panels_in_display_units():
    table = _sweep_table()
    fig = plot_sweep(table[table["entry.angle_of_attack"] < 0.1], ["entry.roll_rate"],
                     units=ENGLISH_UNITS)
    assert len(fig.axes) == 2          # no miss column, no miss panel
    speed, altitude = fig.axes
    exact = speed.get_lines()[0]
    assert list(exact.get_xdata()) == pytest.approx([1.0, 2.0])      # rev/s
    assert list(exact.get_ydata()) == pytest.approx([1.0, 2.0])      # ft/s, |V̄|
    assert list(altitude.get_lines()[0].get_ydata()) == pytest.approx([250.0, 240.0])  # kft
    assert speed.get_xlabel() == "entry.roll_rate [rev/s]"
    assert speed.get_ylabel().endswith("[ft/s]") and altitude.get_ylabel().endswith("[kft]")


def test_sweep_axes_follow_the_unit_system():
    table = _paper_like_sweep()
    table["entry.altitude"] = 91440.0
    si = plot_sweep(table, ["entry.roll_rate", "entry.angle_of_attack"], units=SI_UNITS)
    assert [ax.get_ylabel().rsplit(" ", 1)[1] for ax in si.axes] == ["[m/s]", "[m]", "[km]"]
    assert si.axes[1].get_ylabel() == "|ground miss| [m]"
    # |miss| in m: the magnitude column, not the signed components.
    miss = si.axes[1].get_lines()[0]
    assert list(miss.get_ydata()) == pytest.approx(list(table["miss_magnitude_m"][::3]))
    english = plot_sweep(table, ["entry.altitude", "entry.angle_of_attack"],
                         units=ENGLISH_UNITS)
    assert english.axes[0].get_xlabel() == "entry.altitude [kft]"
    assert list(english.axes[0].get_lines()[0].get_xdata())[0] == pytest.approx(300.0)
    assert [ax.get_ylabel().rsplit(" ", 1)[1] for ax in english.axes] == ["[ft/s]", "[ft]",
                                                                         "[kft]"]


def test_two_parameter_sweep_has_a_colour_per_value_of_the_second():
    fig = plot_sweep(_sweep_table(), ["entry.roll_rate", "entry.angle_of_attack"],
                     units=SI_UNITS)
    (key,) = fig.legends
    assert [t.get_text() for t in key.get_texts()] == ["angle_of_attack = 5 deg",
                                                      "angle_of_attack = 10 deg"]
    speed = fig.axes[0]
    colours = {line.get_color() for line in speed.get_lines()}
    assert colours == {"C0", "C1"}
    # Each panel names its closed forms by their equations, never "closed form".
    assert [t.get_text() for t in speed.get_legend().get_texts()] == [
        "exact: mean of v over complete cycles", "Eq. 23", "Eq. 26"]
    assert [t.get_text() for t in fig.axes[1].get_legend().get_texts()] == [
        "exact: the first quarter cycle", "Eq. 30"]


def test_sweep_legends_cover_no_curve():
    fig = plot_sweep(_paper_like_sweep(), ["entry.roll_rate", "entry.angle_of_attack"])
    assert len(fig.axes) == 3
    texts = [t.get_text() for legend in legends(fig) for t in legend.get_texts()]
    assert not [t for t in texts if "closed form" in t]
    assert "Eq. 27 with Eq. 30" in texts
    assert covered_points(fig) == {}
    one = plot_sweep(_paper_like_sweep().query("`entry.angle_of_attack` > 0.3"),
                     ["entry.roll_rate"])
    assert covered_points(one) == {}


def _trade(bounds=(2 * np.pi * 0.5, 2 * np.pi * 8)):
    p = np.geomspace(*bounds, 5)
    a, b = 0.06, 3.0
    return SimpleNamespace(
        sweep=pd.DataFrame({"misalignment_m_s": a * p, "trim_m_s": b / p,
                            "rss_m_s": np.hypot(a * p, b / p)}, index=p),
        bounds=bounds, a=a, b=b, theta0=math.radians(20), trim_angle=math.radians(0.05),
        roll_rate=math.sqrt(b / a), rss=math.sqrt(2 * a * b),
        analytic_roll_rate=math.sqrt(b / a), window=SimpleNamespace(low=15e3, high=30e3))


def test_roll_rate_trade_ticks_are_plain_numbers():
    fig = draw(plot_roll_rate_trade(_trade((2 * np.pi * 0.25, 2 * np.pi * 4))))
    (ax,) = fig.axes
    texts = tick_texts(ax)
    assert texts and not [t for t in texts if "10^" in t or "×" in t or "$" in t]
    assert {"0.3", "0.5", "1", "2", "3"} <= set(t.replace("\u2212", "-") for t in texts)


def test_roll_rate_trade_marks_the_roll_resonance():
    case = rvcomp.paper_case()
    fig = plot_roll_rate_trade(_trade((2 * np.pi * 0.25, 2 * np.pi * 4)), case=case)
    (ax,) = fig.axes
    # ω² = C_Nα q S x_st / I (Eq. 5) at 30 km and the entry speed; resonance at
    # p² = ω²/(1 − μ) with μ = I_x / I.
    v = case.vehicle
    q = 0.5 * case.atmosphere.density(30e3) * case.entry.speed ** 2
    omega2 = v.normal_force_slope * q * v.reference_area * v.static_margin / v.transverse_inertia
    resonance = math.sqrt(omega2 / (1 - v.roll_inertia / v.transverse_inertia)) / (2 * np.pi)
    assert resonance == pytest.approx(3.41, abs=0.005)     # the paper's vehicle
    (line,) = [ln for ln in ax.get_lines() if ln.get_label().startswith("roll resonance")]
    assert line.get_xdata()[0] == pytest.approx(resonance, rel=1e-9)
    assert line.get_label().endswith(f"{resonance:.3g} rev/s")
    assert covered_points(fig) == {}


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
    assert "15-30 km" in ax.get_ylabel() and ax.get_ylabel().endswith("[m/s]")
    assert ax.get_xlabel() == "roll rate p [rev/s]"


def test_roll_rate_trade_in_english_units():
    result = _trade()
    (ax,) = plot_roll_rate_trade(result, units=ENGLISH_UNITS).axes
    assert "49.21-98.43 kft" in ax.get_ylabel() and ax.get_ylabel().endswith("[ft/s]")
    # The simulated misalignment dispersion, a p, in ft/s.
    np.testing.assert_allclose(ax.get_lines()[0].get_ydata(),
                               result.sweep["misalignment_m_s"] / FOOT, rtol=1e-12)
