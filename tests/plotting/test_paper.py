"""The paper's figures draw what the paper's equations give (solved again here)."""

import math
from types import SimpleNamespace

import numpy as np
import pytest
from matplotlib.figure import Figure

from rvcomp import plotting
from rvcomp.display import ENGLISH_UNITS, SI_UNITS

from ..paper.printed import first_inflection_value, theta_exact_negative

THETA0 = math.radians(60.0)


def test_figure_4_draws_eqs_9_and_10():
    fig = plotting.figure_4(THETA0)
    assert isinstance(fig, Figure) and len(fig.axes) == 2
    exact, small = fig.axes[0].get_lines()
    xi = exact.get_xdata()
    # Eq. 10 in closed form, and Eq. 9 solved by bisection at a few ξ (measured 1e-15).
    np.testing.assert_allclose(small.get_ydata(), (1 + xi) ** -0.25, rtol=1e-12)
    for i in (0, 150, 300, 450, 599):
        assert exact.get_ydata()[i] == pytest.approx(
            theta_exact_negative(xi[i], THETA0) / THETA0, rel=1e-9)
    # Eq. 11: ψ̇−/p_r = 1 − sqrt(1 + ξ).
    rate_small = fig.axes[1].get_lines()[1]
    np.testing.assert_allclose(rate_small.get_ydata(), 1 - np.sqrt(1 + xi), rtol=1e-12)


@pytest.mark.parametrize("mode", ["positive", "negative"])
def test_figure_5_6_has_a_row_per_k(mode):
    k_values = (0.5, 2.0)
    fig = plotting.figure_5_6(mode, k_values, cycles=1.0)
    assert len(fig.axes) == 2 * len(k_values)
    for ax in fig.axes:
        curve = ax.get_lines()[0]
        # G starts at 0: the integral of Eq. 22 from x = 1 (1 + ε for positive precession).
        assert abs(curve.get_ydata()[0]) < 1e-3
    title = "Fig. 5" if mode == "positive" else "Fig. 6"
    assert any(t.get_text().startswith(title) for t in fig.texts)    # the suptitle


def test_figure_a1_marks_the_first_inflection_point():
    fig = plotting.figure_a1(1.68)
    (ax,) = fig.axes
    curve, points = ax.get_lines()[:2]
    # Appendix A's first zero of v″, found and integrated here with scipy (measured 1e-15).
    y1, value = first_inflection_value(1.68)
    assert points.get_xdata()[0] == pytest.approx(y1, rel=1e-9)
    assert points.get_ydata()[0] == pytest.approx(value, rel=1e-9)
    # The inflection points lie on the curve drawn (2500 points: linear interpolation, 1e-3).
    np.testing.assert_allclose(np.interp(points.get_xdata(), curve.get_xdata(),
                                         curve.get_ydata()), points.get_ydata(), atol=1e-3)
    # Eq. A12's y_1 = π/K is drawn where it belongs.
    assert ax.get_lines()[-1].get_xdata()[0] == pytest.approx(math.pi / 1.68)


def test_figure_7_8_draws_the_reproductions_corrected_level():
    result = SimpleNamespace(
        altitude=np.linspace(91440.0, 30480.0, 50), v=np.full(50, -0.8), w=np.zeros(50),
        closed_form_velocity=-0.88392, closed_form_velocity_eq26=-0.8382,
        dispersion_velocity=complex(-0.79248, 0.1), case=SimpleNamespace(name="paper"),
        K=1.68, precession_mode="negative")
    corrected = SimpleNamespace(rvcomp=-2.59 * 0.3048)
    reproduction = SimpleNamespace(result=result,
                                   number=lambda name: {"V̄− from the corrected": corrected}[name])
    fig = plotting.figure_7_8(reproduction)
    levels = [line.get_xdata()[0] for line in fig.axes[0].get_lines()[1:]]
    assert levels == pytest.approx([-2.90, -2.75, -2.59, -2.60], abs=1e-12)


def _reproduction_stub():
    """The parts of a reproduction figure_7_8 draws, in SI (the paper's case, roughly)."""
    result = SimpleNamespace(
        altitude=np.linspace(91440.0, 30480.0, 50), v=np.full(50, -0.8), w=np.zeros(50),
        closed_form_velocity=-0.88392, closed_form_velocity_eq26=-0.8382,
        dispersion_velocity=complex(-0.79248, 0.1), case=SimpleNamespace(name="paper"),
        K=1.68, precession_mode="negative")
    corrected = SimpleNamespace(rvcomp=-2.59 * 0.3048)
    return SimpleNamespace(result=result,
                           number=lambda name: {"V̄− from the corrected": corrected}[name])


@pytest.mark.parametrize(("units", "altitude", "velocity", "scale"), [
    (ENGLISH_UNITS, "[kft]", "[ft/s]", 0.3048),
    (SI_UNITS, "[km]", "[m/s]", 1.0)])
def test_figure_7_8_axes_in_the_chosen_units(units, altitude, velocity, scale):
    fig = plotting.figure_7_8(_reproduction_stub(), units)
    ax_v, ax_w = fig.axes[:2]
    assert ax_v.get_ylabel().endswith(altitude) and ax_v.get_xlabel().endswith(velocity)
    assert ax_w.get_xlabel().endswith(velocity)
    # The levels in the axis unit: Eq. 23, Eq. 26, corrected, exact mean (SI / 0.3048 m/ft).
    levels = [line.get_xdata()[0] for line in ax_v.get_lines()[1:]]
    assert levels == pytest.approx(np.array([-0.88392, -0.8382, -2.59 * 0.3048, -0.79248])
                                   / scale, abs=1e-12)
    # Altitudes: 91.44 km = 300 kft at the top.
    top = max(ax_v.get_lines()[0].get_ydata())
    assert top == pytest.approx(91.44 if units is SI_UNITS else 300.0, rel=1e-12)
