"""Seeded sampling: the draws follow their distributions, streams are per field, rows checked.

The statistical tolerances are four standard errors of the estimate (the seed
is fixed, so each check is deterministic; the measured deviation is in the
comment).
"""

import math
import zlib

import numpy as np
import pytest

from rvcomp import studies
from rvcomp.case.uncertainty import Distribution
from rvcomp.errors import CaseError
from rvcomp.studies import sampling

from ..conftest import FT

N = 20000


@pytest.fixture(scope="module")
def samples(paper_case):
    u = studies.parse_uncertainty_section({
        "angle_of_attack": {"dist": "rayleigh", "scale": "3 deg"},
        "misalignment_orientation": {"dist": "uniform", "low": "0 deg", "high": "360 deg"},
        "density_scale": {"dist": "lognormal", "sigma": 0.1},
        "static_margin": {"dist": "normal", "std": "0.01 ft"},
    })
    return studies.draw_samples(paper_case, u, N, 3)


def test_rayleigh_moments(samples):
    sigma = math.radians(3)
    theta = samples["entry.angle_of_attack"]
    # Mean σ sqrt(π/2); standard error of the mean 0.37 % of it (measured -0.33 %).
    assert theta.mean() == pytest.approx(sigma * math.sqrt(math.pi / 2), rel=0.015)
    # θ² is exponential with mean 2σ²; standard error 0.71 % (measured -0.27 %).
    assert (theta**2).mean() == pytest.approx(2 * sigma**2, rel=0.03)


def test_uniform_lognormal_and_normal_draws(samples):
    plane = samples["entry.misalignment_orientation"]
    assert 0 <= plane.min() < 0.001 and 2 * math.pi - 0.001 < plane.max() <= 2 * math.pi
    scale = samples["atmosphere.density_scale"]
    # The log's standard deviation: standard error 0.5 % (measured +0.10 %).
    assert np.log(scale).std() == pytest.approx(0.1, rel=0.02)
    # The median defaults to the case's value, 1: standard error 0.0009 (measured -5e-6).
    assert np.median(scale) == pytest.approx(1.0, abs=0.004)
    # The normal's mean defaults to the case's 0.2 ft: standard error 0.035 % (measured
    # +0.078 %).
    assert samples["vehicle.static_margin"].mean() == pytest.approx(0.2 * FT, rel=0.0015)
    # Its standard deviation: standard error 0.5 % (measured +0.48 %).
    assert samples["vehicle.static_margin"].std() == pytest.approx(0.01 * FT, rel=0.02)


def test_same_seed_same_samples_and_fields_do_not_share_streams(paper_case):
    one = studies.parse_uncertainty_section({"angle_of_attack": {"dist": "rayleigh",
                                                                 "scale": "3 deg"}})
    two = studies.parse_uncertainty_section({
        "misalignment_orientation": {"dist": "uniform", "low": "0 deg", "high": "360 deg"},
        "angle_of_attack": {"dist": "rayleigh", "scale": "3 deg"}})
    a = studies.draw_samples(paper_case, one, 50, 11)
    b = studies.draw_samples(paper_case, two, 50, 11)
    c = studies.draw_samples(paper_case, one, 50, 12)
    np.testing.assert_array_equal(a["entry.angle_of_attack"], b["entry.angle_of_attack"])
    assert not np.array_equal(a["entry.angle_of_attack"], c["entry.angle_of_attack"])
    # The documented seeding, pinned: numpy's generator on (seed, CRC-32 of the field name).
    # Changing it would change the samples of every stored study.
    expected = np.random.default_rng(np.random.SeedSequence(
        [11, zlib.crc32(b"entry.angle_of_attack")]))
    np.testing.assert_array_equal(a["entry.angle_of_attack"],
                                  expected.rayleigh(math.radians(3), 50))


def test_an_omitted_mean_is_the_case_value(paper_case):
    d = Distribution("entry.roll_rate", "normal", {"std": 1e-9})
    draws = sampling.sample_distribution(d, sampling.field_stream(0, d.field), 5,
                                         paper_case.entry.roll_rate)
    np.testing.assert_allclose(draws, paper_case.entry.roll_rate, atol=1e-8)


def test_a_sample_the_case_rejects_names_field_and_row(paper_case):
    u = studies.parse_uncertainty_section({"static_margin": {"dist": "normal", "std": "1 ft"}})
    with pytest.raises(CaseError, match="row") as info:
        studies.draw_samples(paper_case, u, 100, 0)
    assert info.value.field == "uncertainty.vehicle.static_margin"


def test_sampling_needs_distributions_and_a_count(paper_case):
    with pytest.raises(CaseError, match="uncertainty"):
        studies.draw_samples(paper_case, None, 10)
    u = studies.parse_uncertainty_section({"angle_of_attack": {"dist": "rayleigh",
                                                               "scale": "3 deg"}})
    with pytest.raises(CaseError, match="--samples"):
        studies.draw_samples(paper_case, u)
    with pytest.raises(CaseError, match="--samples"):
        studies.draw_samples(paper_case, u, 0)
    with pytest.raises(CaseError, match="--seed"):
        studies.draw_samples(paper_case, u, 3, -1)
