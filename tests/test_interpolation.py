"""The O(1) uniform-grid spline lookup, against scipy, CasADi's B-spline and ussa1976."""

import casadi as ca
import numpy as np
import pytest
import ussa1976
from scipy.interpolate import CubicSpline

from rvcomp.case.atmosphere import US76Atmosphere, us76_table
from rvcomp.interpolation import UniformCubicSpline, not_a_knot_coefficients
from rvcomp.models import trajectory
from rvcomp.models.integration import IntegratorSettings


def evaluate(spline, x):
    """Value and first derivative (CasADi AD) of ``spline`` at the points ``x``."""
    h = ca.SX.sym("h")
    value = spline(h)
    f = ca.Function("f", [h], [value, ca.jacobian(value, h)])
    out = f.map(len(x))(np.asarray(x, dtype=float)[None, :])
    return np.asarray(out[0]).T.squeeze(), np.asarray(out[1]).T.squeeze()


@pytest.fixture(scope="module")
def us76():
    altitude, density = us76_table()
    return altitude, np.log(density)


def test_coefficients_are_scipys_not_a_knot_spline(us76):
    altitude, log_rho = us76
    ours = not_a_knot_coefficients(altitude[1] - altitude[0], log_rho)
    theirs = CubicSpline(altitude, log_rho, bc_type="not-a-knot").c[::-1].T
    # Measured 5e-20 (ln ρ is of order 10; the cubic terms of order 1e-13).
    np.testing.assert_allclose(ours, theirs, rtol=1e-9, atol=1e-16)


def test_lookup_equals_scipy_in_value_and_slope_everywhere(us76):
    altitude, log_rho = us76
    spline = UniformCubicSpline.through("t", altitude[0], altitude[1] - altitude[0], log_rho)
    reference = CubicSpline(altitude, log_rho, bc_type="not-a-knot")
    # Below, between and above the knots, and beyond both ends (extrapolated by the end cubics).
    x = np.concatenate([np.linspace(-300.0, 200_300.0, 40_001), altitude])
    value, slope = evaluate(spline, x)
    # Measured 3.6e-15 in value, 1.1e-19 in slope (ln ρ ~ 10, d ln ρ/dh ~ 1e-4 /m).
    np.testing.assert_allclose(value, reference(x), rtol=0, atol=5e-14)
    np.testing.assert_allclose(slope, reference(x, 1), rtol=0, atol=1e-17)


def test_lookup_equals_casadis_bspline(us76):
    # CasADi's own 2001-knot B-spline, what the density used before: measured 1.2e-12 in ln ρ.
    altitude, log_rho = us76
    bspline = ca.interpolant("b", "bspline", [altitude.tolist()], log_rho.tolist())
    h = np.linspace(0.0, 200_000.0, 100_003)
    ours = np.log(US76Atmosphere().density(h))
    theirs = np.asarray(bspline(h[None, :])).ravel()
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-11)


def test_density_keeps_the_tables_accuracy_against_ussa1976():
    # Midpoints between knots are where interpolation is worst: measured 1.8e-4 (the kinks of
    # the temperature profile at 11 and 86 km), 8.1e-5 between 60 and 120 km.
    altitude, _ = us76_table()
    mid = 0.5 * (altitude[:-1] + altitude[1:])
    reference = ussa1976.compute(z=mid, variables=["rho"])["rho"].values
    relative = np.abs(US76Atmosphere().density(mid) / reference - 1)
    assert relative.max() < 2e-4
    assert relative[(mid > 60e3) & (mid < 120e3)].max() < 1e-4


def test_spline_is_c2_at_every_knot(us76):
    altitude, log_rho = us76
    step = altitude[1] - altitude[0]
    c = not_a_knot_coefficients(step, log_rho)
    left = c[:-1]
    # The left interval's cubic and its two derivatives at its right end = the next one's.
    value = ((left[:, 3] * step + left[:, 2]) * step + left[:, 1]) * step + left[:, 0]
    slope = (3 * left[:, 3] * step + 2 * left[:, 2]) * step + left[:, 1]
    curvature = 6 * left[:, 3] * step + 2 * left[:, 2]
    # Measured 3.6e-15, 1.1e-19 and 1.7e-22 (values ~10, slopes ~1e-4, curvatures ~1e-8).
    np.testing.assert_allclose(value, c[1:, 0], rtol=0, atol=1e-13)
    np.testing.assert_allclose(slope, c[1:, 1], rtol=0, atol=1e-17)
    np.testing.assert_allclose(curvature, 2 * c[1:, 2], rtol=0, atol=1e-20)


def test_casadi_derivative_is_continuous_across_knots(us76):
    altitude, log_rho = us76
    spline = UniformCubicSpline.through("t", altitude[0], altitude[1] - altitude[0], log_rho)
    knots = altitude[1:-1]
    eps = 1e-8
    _, below = evaluate(spline, knots - eps)
    _, above = evaluate(spline, knots + eps)
    _, at = evaluate(spline, knots)
    # Across 20 nm the slope changes by |S''| 2e-8 <= 1e-14 (S'' peaks at 4e-7 /m² at the
    # kinks of 11 and 86 km; measured 7.9e-15); taking a neighbouring interval's cubic would
    # be off by S'' Δh ~ 1e-8 (4e-5 at the kinks).
    np.testing.assert_allclose(below, above, rtol=0, atol=5e-14)
    np.testing.assert_allclose(at, above, rtol=0, atol=5e-14)


def test_several_curves_on_one_grid():
    x = 1.0 + 2.0 * np.arange(50)
    values = np.column_stack([np.sin(x / 10), np.cos(x / 7), x**3 / 1e4])
    spline = UniformCubicSpline.through("curves", 1.0, 2.0, values)
    reference = CubicSpline(x, values, bc_type="not-a-knot")
    q = np.linspace(0.0, 100.0, 1001)
    h = ca.SX.sym("h")
    out = np.asarray(ca.Function("f", [h], [spline(h)]).map(q.size)(q[None, :])).T
    # Measured 2.2e-16 (x³/1e4 is reproduced exactly by any cubic spline).
    np.testing.assert_allclose(out, reference(q), rtol=0, atol=1e-12)


def test_impact_point_barely_moves_from_the_bspline_density(paper_case, monkeypatch):
    # The same trajectory with CasADi's B-spline density: measured 2.6e-9 m apart with DOP853
    # at 1e-11 (2.8e-8 m with BDF at 1e-12, its own noise), far below any accuracy promised.
    from rvcomp.case import atmosphere

    altitude, density = us76_table()
    settings = IntegratorSettings(method="dop853", rtol=1e-11, atol=1e-11)
    p = trajectory.trajectory_parameters(paper_case)
    ours = np.asarray(trajectory.impact_function("flat", "us76", settings)(p)[0]).ravel()
    trajectory.clear_caches()
    monkeypatch.setattr(atmosphere, "_us76_log_density_spline", lambda: ca.interpolant(
        "us76_log_density", "bspline", [altitude.tolist()], np.log(density).tolist()))
    try:
        theirs = np.asarray(trajectory.impact_function("flat", "us76", settings)(p)[0]).ravel()
    finally:
        monkeypatch.undo()
        trajectory.clear_caches()
    assert np.hypot(*(ours - theirs)) < 1e-7


def test_bad_tables_are_refused():
    with pytest.raises(ValueError, match="at least 4"):
        not_a_knot_coefficients(1.0, [1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="positive"):
        not_a_knot_coefficients(0.0, np.arange(5.0))
    with pytest.raises(ValueError, match="intervals"):
        UniformCubicSpline("t", 0.0, 1.0, np.zeros((1, 4)))
