"""Statistics of impact points: CEP, the covariance ellipse and its χ² radius.

Every statistic is computed from chunks of the impact points, read one at a
time (:func:`streamed_impact_statistics`), so that a study of a million
samples needs no more memory than one chunk, and with arithmetic that does
not depend on how the points are chunked: sums are correctly rounded
(:func:`math.fsum`) and medians are exact order statistics, so the numbers are
the same, bit for bit, whatever the chunk size or backend of the study.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

__all__ = ["circular_error_probable", "chi2_2dof_radius", "covariance_ellipse",
           "impact_statistics", "streamed_median", "streamed_impact_statistics"]

#: Values a median gathers in memory at once, at most (the rest is counted in passes).
_MEDIAN_BUDGET = 1 << 16

#: Bins of each counting pass of :func:`streamed_median`.
_MEDIAN_BINS = 4096


def circular_error_probable(downrange, crossrange, center=(0.0, 0.0)) -> float:
    """CEP [m]: the radius about ``center`` (the target) holding half of the impacts.

    The sample median of the radial miss ``hypot(x − x_c, y − y_c)``.

    Parameters
    ----------
    downrange, crossrange : array_like
        Impact points [m].
    center : tuple of float
        (x_c, y_c), the point the radius is measured from [m].

    Returns
    -------
    float
        CEP [m].
    """
    x = np.asarray(downrange, dtype=float) - center[0]
    y = np.asarray(crossrange, dtype=float) - center[1]
    return streamed_median(lambda: iter([np.hypot(x, y)]))


def chi2_2dof_radius(probability: float) -> float:
    """The Mahalanobis radius k of a 2-D normal holding ``probability``: P(χ²₂ ≤ k²) [-].

    χ² with two degrees of freedom is exponential, P = 1 − exp(−k²/2), so
    k = sqrt(−2 ln(1 − P)).
    """
    if not 0 < probability < 1:
        raise ValueError("probability must be in (0, 1)")
    return math.sqrt(-2.0 * math.log1p(-probability))


def streamed_median(chunks) -> float:
    """The exact median of values read in chunks, holding at most a few chunks' worth.

    Counting passes narrow a window of values around the middle rank (a
    histogram of :data:`_MEDIAN_BINS` bins each) until it holds few enough
    values to sort: the result is ``numpy.median`` of all the values, exactly.

    Parameters
    ----------
    chunks : callable
        Returns a new iterator over the chunks (arrays) of the values each
        time it is called; the values must not be NaN.

    Returns
    -------
    float
        The median (NaN for no values).
    """
    count, low, high = 0, math.inf, -math.inf
    for chunk in chunks():
        chunk = np.asarray(chunk, dtype=float)
        if chunk.size:
            count += chunk.size
            low, high = min(low, float(chunk.min())), max(high, float(chunk.max()))
    if count == 0:
        return math.nan
    ranks = ((count - 1) // 2, count // 2)
    below, inside = 0, count            # values < low, and in [low, high]
    while inside > _MEDIAN_BUDGET and low < high:
        edges = np.linspace(low, high, _MEDIAN_BINS + 1)
        counts = np.zeros(_MEDIAN_BINS, dtype=np.int64)
        for chunk in map(np.asarray, chunks()):
            values = chunk[(chunk >= low) & (chunk <= high)]
            bins = np.clip(np.searchsorted(edges, values, side="right") - 1, 0, _MEDIAN_BINS - 1)
            counts += np.bincount(bins, minlength=_MEDIAN_BINS)
        cumulative = below + np.cumsum(counts)
        first = int(np.searchsorted(cumulative, ranks[0], side="right"))
        last = int(np.searchsorted(cumulative, ranks[1], side="right"))
        window = (float(edges[first]), float(edges[last + 1]))
        if window == (low, high):
            break                       # no narrower window in floats: gather it as it is
        # The window [edges[first], edges[last + 1]] holds bins first..last, and may hold
        # values equal to its upper edge from the next bin: counted when gathered.
        below = int(cumulative[first - 1]) if first else below
        inside = int(counts[first:last + 1].sum()) + (
            int(counts[last + 1]) if last + 1 < _MEDIAN_BINS else 0)
        low, high = window
    if low == high:
        middle = [low, low]
    else:
        gathered = np.sort(np.concatenate(
            [c[(c >= low) & (c <= high)] for c in map(np.asarray, chunks())]))
        middle = [gathered[ranks[0] - below], gathered[ranks[1] - below]]
    return float(np.mean(middle))


def _moments(chunks):
    """Count, correctly rounded mean and unbiased covariance of (x, y) chunks."""
    count = [0]

    def values(j, counted=False):
        for chunk in chunks():
            column = np.asarray(chunk[j], dtype=float)
            if counted:
                count[0] += column.size
            yield column

    def fsum(arrays):
        return math.fsum(itertools.chain.from_iterable(a.tolist() for a in arrays))

    sum_x = fsum(values(0, counted=True))
    n = count[0]
    mean = (sum_x / n, fsum(values(1)) / n)
    sums = {}
    for i, j in ((0, 0), (0, 1), (1, 1)):
        sums[i, j] = fsum((np.asarray(c[i], dtype=float) - mean[i])
                          * (np.asarray(c[j], dtype=float) - mean[j]) for c in chunks())
    denominator = n - 1 if n > 1 else math.nan
    cov = [[sums[0, 0] / denominator, sums[0, 1] / denominator],
           [sums[0, 1] / denominator, sums[1, 1] / denominator]]
    return n, mean, cov


def _ellipse(center, cov, probability: float) -> dict:
    """The covariance ellipse of a mean and covariance (see :func:`covariance_ellipse`)."""
    cov = np.asarray(cov, dtype=float)
    if not np.all(np.isfinite(cov)):
        return {"center_m": list(center), "covariance_m2": cov.tolist(),
                "semi_axes_m": [math.nan, math.nan], "angle_rad": math.nan,
                "probability": probability}
    eigenvalues, eigenvectors = np.linalg.eigh(cov)
    major = eigenvectors[:, 1]
    k = chi2_2dof_radius(probability)
    return {
        "center_m": list(center),
        "covariance_m2": cov.tolist(),
        "semi_axes_m": [k * math.sqrt(max(eigenvalues[1], 0.0)),
                        k * math.sqrt(max(eigenvalues[0], 0.0))],
        "angle_rad": float(math.atan2(major[1], major[0])),
        "probability": probability,
    }


def covariance_ellipse(downrange, crossrange, probability: float = 0.5) -> dict:
    """The covariance ellipse of the impact points.

    Parameters
    ----------
    downrange, crossrange : array_like
        Impact points [m].
    probability : float
        The ellipse holds this fraction of a bivariate normal with the sample
        mean and covariance: semi-axes k sqrt(λ_i), k² = −2 ln(1 − P).

    Returns
    -------
    dict
        ``center_m`` (mean point of impact), ``covariance_m2`` (2×2, unbiased),
        ``semi_axes_m`` (major, minor), ``angle_rad`` (major axis from the
        downrange axis toward crossrange), ``probability``.
    """
    points = (np.asarray(downrange, dtype=float), np.asarray(crossrange, dtype=float))
    _, center, cov = _moments(lambda: iter([points]))
    return _ellipse(center, cov, probability)


def impact_statistics(downrange, crossrange, probability: float = 0.5) -> dict:
    """CEP about the target and about the mean point of impact, mean miss, covariance ellipse.

    Parameters
    ----------
    downrange, crossrange : array_like
        Impact points relative to the target [m].
    probability : float
        Fraction held by the ellipse (:func:`covariance_ellipse`).

    Returns
    -------
    dict
        ``samples``, ``cep_m`` and ``cep_about_mean_m`` [m], ``mean_miss_m``
        (downrange, crossrange) [m], ``covariance_m2`` [m²] and ``ellipse``
        (:func:`covariance_ellipse`).
    """
    points = (np.asarray(downrange, dtype=float), np.asarray(crossrange, dtype=float))
    return streamed_impact_statistics(lambda: iter([points]), probability)


def streamed_impact_statistics(chunks, probability: float = 0.5) -> dict:
    """:func:`impact_statistics` of impact points read in chunks (a few passes, flat memory).

    Parameters
    ----------
    chunks : callable
        Returns a new iterator over ``(downrange, crossrange)`` array pairs
        [m, relative to the target] each time it is called.
    probability : float
        Fraction held by the ellipse.

    Returns
    -------
    dict
        As :func:`impact_statistics`; NaN statistics for no points.
    """
    count = sum(len(c[0]) for c in chunks())
    if count == 0:
        nan = math.nan
        ellipse = _ellipse((nan, nan), [[nan, nan], [nan, nan]], probability)
        return {"samples": 0, "cep_m": nan, "cep_about_mean_m": nan,
                "mean_miss_m": {"downrange": nan, "crossrange": nan},
                "covariance_m2": ellipse["covariance_m2"], "ellipse": ellipse}
    _, center, cov = _moments(chunks)
    ellipse = _ellipse(center, cov, probability)

    def radial(about):
        return lambda: (np.hypot(np.asarray(x, dtype=float) - about[0],
                                 np.asarray(y, dtype=float) - about[1]) for x, y in chunks())

    return {
        "samples": count,
        "cep_m": streamed_median(radial((0.0, 0.0))),
        "cep_about_mean_m": streamed_median(radial(center)),
        "mean_miss_m": {"downrange": center[0], "crossrange": center[1]},
        "covariance_m2": ellipse["covariance_m2"],
        "ellipse": ellipse,
    }
