"""CEP and the covariance ellipse, against explicit sums, closed forms and coverage."""

import math

import numpy as np
import pytest

from rvcomp import studies


def test_cep_holds_half_the_points_about_the_target():
    rng = np.random.default_rng(5)
    x, y = rng.normal(3.0, 2.0, 2001), rng.normal(-1.0, 1.0, 2001)
    cep = studies.circular_error_probable(x, y)
    radii = np.sort(np.sqrt(x**2 + y**2))
    assert cep == pytest.approx(radii[1000], rel=1e-15)
    assert np.count_nonzero(np.hypot(x, y) <= cep) == 1001
    about_mean = studies.circular_error_probable(x, y, (x.mean(), y.mean()))
    assert about_mean == pytest.approx(np.sort(np.hypot(x - x.mean(), y - y.mean()))[1000])


def test_chi2_radius_of_a_circular_normal():
    # For a circular normal the radius is Rayleigh: P(r ≤ kσ) = 1 − exp(−k²/2), so the
    # 50 % radius is the Rayleigh median σ sqrt(2 ln 2) ≈ 1.1774 σ.
    assert studies.chi2_2dof_radius(0.5) == pytest.approx(1.1774100225154747, rel=1e-15)
    for k in (0.3, 1.0, 2.5):
        assert studies.chi2_2dof_radius(1 - math.exp(-k**2 / 2)) == pytest.approx(k, rel=1e-12)
    for bad in (0.0, 1.0, -0.1):
        with pytest.raises(ValueError):
            studies.chi2_2dof_radius(bad)


@pytest.fixture(scope="module")
def rotated_points():
    rng = np.random.default_rng(9)
    angle = 0.6
    rotation = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
    points = rotation @ (np.array([[5.0], [1.5]]) * rng.standard_normal((2, 40000)))
    return angle, points + np.array([[10.0], [-4.0]])


def test_covariance_ellipse_against_explicit_sums(rotated_points):
    angle, (x, y) = rotated_points
    e = studies.covariance_ellipse(x, y, 0.5)
    n = x.size
    mx, my = x.sum() / n, y.sum() / n
    sxx = ((x - mx)**2).sum() / (n - 1)
    syy = ((y - my)**2).sum() / (n - 1)
    sxy = ((x - mx) * (y - my)).sum() / (n - 1)
    np.testing.assert_allclose(e["covariance_m2"], [[sxx, sxy], [sxy, syy]], rtol=1e-12)
    np.testing.assert_allclose(e["center_m"], [mx, my], rtol=1e-12)
    # Semi-axes: k sqrt(λ), λ of the 2×2 matrix in closed form; k² = 2 ln 2 for P = 0.5.
    half_trace, det = (sxx + syy) / 2, sxx * syy - sxy**2
    lam = half_trace + np.array([1, -1]) * math.sqrt(half_trace**2 - det)
    np.testing.assert_allclose(e["semi_axes_m"], math.sqrt(2 * math.log(2)) * np.sqrt(lam),
                               rtol=1e-10)
    # The major axis's direction (either sense): standard error of tan about 0.0024
    # (measured +0.0020).
    assert math.tan(e["angle_rad"]) == pytest.approx(math.tan(angle), abs=0.01)


@pytest.mark.parametrize("probability, tolerance", [
    (0.5, 0.01),     # 4 standard errors, sqrt(P(1 − P)/n) = 0.0025 (measured -0.0021)
    (0.95, 0.0045),  # 4 × 0.0011 (measured +0.00008)
])
def test_the_ellipse_holds_its_probability(rotated_points, probability, tolerance):
    _, (x, y) = rotated_points
    ell = studies.covariance_ellipse(x, y, probability)
    mx, my = ell["center_m"]
    c, s = math.cos(ell["angle_rad"]), math.sin(ell["angle_rad"])
    u = (x - mx) * c + (y - my) * s
    v = -(x - mx) * s + (y - my) * c
    inside = (u / ell["semi_axes_m"][0])**2 + (v / ell["semi_axes_m"][1])**2 <= 1
    assert inside.mean() == pytest.approx(probability, abs=tolerance)


def test_impact_statistics_collects_them():
    x, y = np.array([1.0, 2.0, 4.0, -3.0]), np.array([0.5, -1.0, 2.0, 0.0])
    s = studies.impact_statistics(x, y)
    assert s["cep_m"] == pytest.approx(np.median(np.hypot(x, y)), rel=1e-15)
    assert s["cep_about_mean_m"] == pytest.approx(np.median(np.hypot(x - 1.0, y - 0.375)))
    assert s["mean_miss_m"] == pytest.approx({"downrange": 1.0, "crossrange": 0.375})
    np.testing.assert_allclose(s["covariance_m2"], np.cov(x, y), rtol=1e-14)


@pytest.mark.parametrize("count", [1, 2, 5, 16, 1001, 70000])
def test_streamed_median_is_numpys_median_for_any_chunking(count, monkeypatch):
    from rvcomp.studies import statistics
    # A small budget makes the counting passes run on a few thousand values.
    monkeypatch.setattr(statistics, "_MEDIAN_BUDGET", 64)
    rng = np.random.default_rng(count)
    values = np.abs(rng.normal(0.0, 20.0, count))
    values[::7] = values[0]                  # ties
    expected = float(np.median(values))
    for size in ((1, 3, 999, count) if count < 2000 else (97, 999, count)):
        chunks = [values[i:i + size] for i in range(0, count, size)]
        assert statistics.streamed_median(lambda c=chunks: iter(c)) == expected


def test_streamed_median_of_equal_values_and_of_nothing():
    from rvcomp.studies import statistics
    values = np.zeros(200000)
    assert statistics.streamed_median(lambda: iter([values[:7], values[7:]])) == 0.0
    assert math.isnan(statistics.streamed_median(lambda: iter([])))


def test_streamed_statistics_do_not_depend_on_the_chunking():
    # Correctly rounded sums and exact medians: the same numbers, bit for bit, whatever the
    # chunk size (the chunk size follows the worker count), and the moments agree with
    # numpy's to its rounding.
    from rvcomp.studies import statistics
    rng = np.random.default_rng(2)
    x, y = rng.normal(-7.0, 30.0, 5003), rng.normal(1.7, 12.0, 5003)
    results = []
    for size in (5003, 64, 1000, 4999):
        chunks = [(x[i:i + size], y[i:i + size]) for i in range(0, len(x), size)]
        results.append(statistics.streamed_impact_statistics(lambda c=chunks: iter(c)))
    assert all(r == results[0] for r in results[1:])
    r = results[0]
    assert r["samples"] == 5003
    assert r["mean_miss_m"]["downrange"] == pytest.approx(x.mean(), rel=1e-14)
    np.testing.assert_allclose(r["covariance_m2"], np.cov(x, y), rtol=1e-12)
    assert r["cep_m"] == float(np.median(np.hypot(x, y)))
