"""plot_orientation_sweep: the miss on the ground as the misalignment plane turns."""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from rvcomp.display import ENGLISH_UNITS, SI_UNITS
from rvcomp.plotting import plot_monte_carlo, plot_orientation_sweep

from .display import covered_points
from .test_studies import _monte_carlo


def _sweep(closed_form=True):
    psi = np.radians(np.arange(0, 360, 30))
    # A miss of 20 m leading the plane by 90 deg, with 1 m of extra downrange drag.
    miss = np.column_stack([1.0 + 20 * np.cos(psi + np.pi / 2), 20 * np.sin(psi + np.pi / 2)])

    def closed_form_at(orientations):
        return np.column_stack([20 * np.cos(orientations + np.pi / 2),
                                20 * np.sin(orientations + np.pi / 2)])

    entry = SimpleNamespace(angle_of_attack=math.radians(20), roll_rate=4 * math.pi,
                            flight_path_angle=math.radians(30))
    return SimpleNamespace(orientations=psi, miss=miss,
                           closed_form=closed_form_at(psi) if closed_form else None,
                           closed_form_at=closed_form_at, plane_independent_part=np.array([1.0,
                                                                                           0.0]),
                           deflection_lead=lambda: math.pi / 2,
                           case=SimpleNamespace(name="demo", entry=entry, units={}))


def test_ground_panel_has_downrange_on_x_like_the_monte_carlo():
    fig = plot_orientation_sweep(_sweep())
    ground, components, colorbar = fig.axes
    loop = ground.get_lines()[0]
    # Downrange on x, crossrange on y; the loop closes.
    assert loop.get_xdata()[0] == pytest.approx(1.0 + 20 * math.cos(math.pi / 2))
    assert loop.get_ydata()[0] == pytest.approx(20 * math.sin(math.pi / 2))
    assert loop.get_xdata()[-1] == loop.get_xdata()[0]
    monte_carlo = plot_monte_carlo(_monte_carlo())
    for ax in (ground, *monte_carlo.axes):
        assert ax.get_xlabel().startswith("downrange miss [")
        assert ax.get_ylabel().startswith("crossrange miss, + to the right [")
    arrows = [t for t in ground.texts if t.get_text().startswith("ψ₀ = ")]
    assert [t.get_text() for t in arrows] == ["ψ₀ = 0°", "ψ₀ = 90°", "ψ₀ = 180°", "ψ₀ = 270°"]
    # The ψ_0 = 90 deg arrow points at the miss of that plane, (downrange, crossrange).
    tip = [t for t in ground.texts if t.get_text() == ""][1].xy
    assert tip == pytest.approx((1.0 + 20 * math.cos(math.pi), 20 * math.sin(math.pi)))
    assert colorbar.get_ylabel() == "misalignment plane ψ₀ [deg]"


def test_lead_angles_are_printed_as_defined():
    # λ from the plane to the deflection, + toward increasing ψ (docs/frames.md): the sweep's
    # method gives +90 deg here, and the closed form's misses lead by +90 deg too.
    fig = plot_orientation_sweep(_sweep())
    ground, components = fig.axes[:2]
    assert "λ = +90.0° (from ψ₀, + toward increasing ψ)" in components.get_title()
    labels = [t.get_text() for t in ground.get_legend().get_texts()]
    assert "closed form: Eq. 27, λ = +90.0°, in-plane × 1/sin γ" in labels
    assert covered_points(fig) == {}


def test_without_closed_form_and_in_feet():
    fig = plot_orientation_sweep(_sweep(closed_form=False), units=ENGLISH_UNITS)
    ground, components = fig.axes[:2]
    assert len(components.get_lines()) == 3        # downrange, crossrange, the zero line
    assert ground.get_lines()[0].get_ydata()[0] == pytest.approx(20 / 0.3048)
    assert ground.get_xlabel() == "downrange miss [ft]"
    assert ground.get_ylabel() == "crossrange miss, + to the right [ft]"
    assert components.get_ylabel() == "miss component (signed) [ft]"


@pytest.mark.parametrize(("written", "unit"), [("kft", "ft"), ("km", "m")])
def test_the_default_axes_follow_the_case_file(written, unit):
    sweep = _sweep()
    sweep.case.units["entry.altitude"] = written
    ground, components = plot_orientation_sweep(sweep).axes[:2]
    assert ground.get_xlabel() == f"downrange miss [{unit}]"
    assert components.get_ylabel().endswith(f"[{unit}]")
    assert plot_orientation_sweep(sweep, units=SI_UNITS).axes[0].get_xlabel() == \
        "downrange miss [m]"
