"""plot_transverse_velocity: Figs. 7 and 8 in the paper's units."""

from types import SimpleNamespace

import numpy as np
import pytest

from rvcomp.display import ENGLISH_UNITS, SI_UNITS
from rvcomp.plotting import plot_transverse_velocity

from .display import covered_points, draw


def _result():
    altitude = np.linspace(91440.0, 30480.0, 40)       # 300 to 100 kft
    return SimpleNamespace(
        altitude=altitude, v=-0.3048 * np.linspace(0, 2.6, 40),
        w=0.3048 * np.sin(np.linspace(0, 6, 40)), closed_form_velocity=-0.3048 * 2.9,
        closed_form_velocity_eq26=-0.3048 * 2.75, dispersion_velocity=complex(-0.3048 * 2.6,
                                                                             0.3048 * 0.1),
        case=SimpleNamespace(name="demo", units={"entry.altitude": "kft"}), K=1.68,
        precession_mode="negative")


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
    assert ax_v.get_xlabel() == "v, real part of dispersion velocity [ft/s]"


@pytest.mark.parametrize(("written", "altitude", "velocity"),
                         [("kft", "kft", "ft/s"), ("km", "km", "m/s")])
def test_the_default_axes_follow_the_case_file(written, altitude, velocity):
    result = _result()
    result.case.units["entry.altitude"] = written
    ax_v, ax_w = plot_transverse_velocity(result).axes[:2]
    assert ax_v.get_ylabel() == f"altitude [{altitude}]"
    assert ax_w.get_xlabel().endswith(f"[{velocity}]")
    assert plot_transverse_velocity(result, units=ENGLISH_UNITS).axes[0].get_ylabel() == \
        "altitude [kft]"


def test_other_units_and_the_corrected_level():
    fig = plot_transverse_velocity(_result(), units=SI_UNITS, corrected_velocity=-0.79)
    ax_v = fig.axes[0]
    assert ax_v.get_ylabel() == "altitude [km]"
    assert ax_v.get_xlabel() == "v, real part of dispersion velocity [m/s]"
    assert fig.axes[1].get_xlabel() == "w, imaginary part of dispersion velocity [m/s]"
    assert "[m/s]" in ax_v.child_axes[0].get_title()
    assert ax_v.get_lines()[0].get_ydata()[0] == pytest.approx(91.44)
    assert [line.get_xdata()[0] for line in ax_v.get_lines()[1:]] == pytest.approx(
        [-0.88392, -0.8382, -0.79, -0.79248])


def _level_segments(inset):
    """(x [px], y0 [px], y1 [px], width [px]) of each level drawn in the zoom."""
    segments = []
    for line in inset.get_lines():
        (x0, y0), (x1, y1) = line.get_transform().transform(line.get_xydata()[:2])
        assert x0 == pytest.approx(x1)                  # vertical
        width = line.get_linewidth() * inset.figure.dpi / 72.0
        segments.append((x0, min(y0, y1), max(y0, y1), width))
    return segments


def test_a_zoom_tells_the_four_levels_apart():
    # The paper's case: Eq. 23 -2.90, Eq. 26 -2.75, the corrected -2.59 and the exact mean
    # -2.60 ft/s, within 0.31 ft/s of each other on an axis 20 ft/s wide.
    fig = draw(plot_transverse_velocity(_result(), corrected_velocity=-0.3048 * 2.59))
    ax_v, _ = fig.axes
    (inset,) = ax_v.child_axes
    low, high = inset.get_xlim()
    assert low < -2.9 and high > -2.59 and high - low < 0.6   # the levels fill the zoom
    segments = _level_segments(inset)
    assert len(segments) == 4
    # No level hides another: any two are apart by more than their half widths, or they lie
    # in different rows (display y ranges that do not overlap).
    for i, (x, y0, y1, w) in enumerate(segments):
        for x2, z0, z1, w2 in segments[i + 1:]:
            assert abs(x - x2) > (w + w2) / 2 or y1 <= z0 or z1 <= y0
    # -2.59 and -2.60 (0.01 ft/s apart) are in separate rows, each with its own value.
    labels = [t.get_text() for t in inset.texts]
    assert any(t.endswith(": -2.59") for t in labels) and any(t.endswith(": -2.60")
                                                             for t in labels)
    # The zoom sits where the exact v does not pass (its upper left: v starts at 0).
    box = inset.get_window_extent()
    xy = ax_v.get_lines()[0].get_transform().transform(ax_v.get_lines()[0].get_xydata())
    assert not np.any((xy[:, 0] > box.x0) & (xy[:, 0] < box.x1) & (xy[:, 1] > box.y0)
                      & (xy[:, 1] < box.y1))


def test_legends_cover_no_curve():
    fig = plot_transverse_velocity(_result(), corrected_velocity=-0.3048 * 2.59)
    assert covered_points(fig) == {}


def test_in_si_the_zoom_still_tells_the_corrected_level_from_the_mean():
    # In m/s the corrected -2.59 ft/s and the mean -2.60 ft/s are -0.789 and -0.792: two
    # decimals would print both as -0.79 (the foot applied by hand: 0.3048 m).
    from rvcomp.display import SI_UNITS

    fig = draw(plot_transverse_velocity(_result(), units=SI_UNITS,
                                        corrected_velocity=-0.3048 * 2.59))
    (inset,) = fig.axes[0].child_axes
    values = sorted({t.get_text().rsplit(": ", 1)[1] for t in inset.texts})
    assert len(values) == 4, values
    assert "-0.789" in values and "-0.792" in values
