"""Statistics of impact points: CEP, the covariance ellipse and its χ² radius."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["circular_error_probable", "chi2_2dof_radius", "covariance_ellipse",
           "impact_statistics"]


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
    return float(np.median(np.hypot(x, y)))


def chi2_2dof_radius(probability: float) -> float:
    """The Mahalanobis radius k of a 2-D normal holding ``probability``: P(χ²₂ ≤ k²) [-].

    χ² with two degrees of freedom is exponential, P = 1 − exp(−k²/2), so
    k = sqrt(−2 ln(1 − P)).
    """
    if not 0 < probability < 1:
        raise ValueError("probability must be in (0, 1)")
    return math.sqrt(-2.0 * math.log1p(-probability))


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
    points = np.vstack([np.asarray(downrange, dtype=float), np.asarray(crossrange, dtype=float)])
    center = points.mean(axis=1)
    cov = np.cov(points, ddof=1)
    eigenvalues, eigenvectors = np.linalg.eigh(cov)
    major = eigenvectors[:, 1]
    k = chi2_2dof_radius(probability)
    return {
        "center_m": center.tolist(),
        "covariance_m2": cov.tolist(),
        "semi_axes_m": [k * math.sqrt(max(eigenvalues[1], 0.0)),
                        k * math.sqrt(max(eigenvalues[0], 0.0))],
        "angle_rad": float(math.atan2(major[1], major[0])),
        "probability": probability,
    }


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
        ``cep_m`` and ``cep_about_mean_m`` [m], ``mean_miss_m`` (downrange,
        crossrange) [m], ``covariance_m2`` [m²] and ``ellipse``
        (:func:`covariance_ellipse`).
    """
    ellipse = covariance_ellipse(downrange, crossrange, probability)
    return {
        "cep_m": circular_error_probable(downrange, crossrange),
        "cep_about_mean_m": circular_error_probable(downrange, crossrange,
                                                    tuple(ellipse["center_m"])),
        "mean_miss_m": {"downrange": ellipse["center_m"][0],
                        "crossrange": ellipse["center_m"][1]},
        "covariance_m2": ellipse["covariance_m2"],
        "ellipse": ellipse,
    }
