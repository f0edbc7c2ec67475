"""Seeded sampling: the draws follow their distributions, streams are per field, rows checked.

The statistical tolerances are four standard errors of the estimate (the seed
is fixed, so each check is deterministic; the measured deviation is in the
comment).
"""

import math
import zlib

import numpy as np
import pandas as pd
import pytest

from rvcomp import studies
from rvcomp.case.fields import STUDY_FIELDS, apply_values, nominal_value, rejected_rows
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


def test_samples_drawn_in_chunks_are_the_samples_drawn_at_once(paper_case):
    u = studies.parse_uncertainty_section({
        "angle_of_attack": {"dist": "rayleigh", "scale": "3 deg"},
        "roll_rate": {"dist": "normal", "std": "0.1 rev/s"},
        "density_scale": {"dist": "lognormal", "sigma": 0.1},
        "misalignment_orientation": {"dist": "uniform", "low": "0 deg", "high": "360 deg"}})
    source = studies.sample_source(paper_case, u, 1000, 4)
    whole = studies.draw_samples(paper_case, u, 1000, 4)
    chunks = list(source.chunks(77))
    assert [len(c) for c in chunks] == [77] * 12 + [76]
    pd.testing.assert_frame_equal(pd.concat(chunks), whole, check_exact=True)
    assert source.fingerprint() != studies.sample_source(paper_case, u, 1000, 5).fingerprint()


def test_rows_are_checked_without_a_case_per_row(paper_case, monkeypatch):
    # 20,000 rows, two fields: the column rules check them all; Cases are built only for
    # each column's extreme rows (at most 4 here). Before, one Case per row was built: 87 s
    # for a million samples.
    built = []
    real = sampling.apply_values
    monkeypatch.setattr(sampling, "apply_values", lambda c, v: built.append(1) or real(c, v))
    u = studies.parse_uncertainty_section({
        "angle_of_attack": {"dist": "rayleigh", "scale": "3 deg"},
        "static_margin": {"dist": "normal", "std": "0.01 ft"}})
    extremes = studies.sample_source(paper_case, u, N, 3).check(size=5000)
    assert len(built) <= 4 * 4          # four chunks of 5000 rows
    assert len(extremes) <= 4
    table = studies.draw_samples(paper_case, u, N, 3)
    for column in table.columns:
        assert table[column].max() in extremes[column].to_numpy()
        assert table[column].min() in extremes[column].to_numpy()


def _case_accepts(case, name, value):
    try:
        apply_values(case, {name: value})
    except CaseError:
        return False
    return True


def _paper_fields():
    from rvcomp.case import paper_case

    case = paper_case()
    return sorted(n for n in STUDY_FIELDS if _has_field(case, n))


def _has_field(case, name):
    try:
        nominal_value(case, name)
    except CaseError:
        return False
    return True


@pytest.mark.parametrize("name", _paper_fields())
def test_the_column_rules_are_the_cases_rules(paper_case, name):
    # Each field over values in and out of its range, compared with building the Case:
    # the column rules must reject exactly what the Case rejects.
    nominal = nominal_value(paper_case, name)
    scale = abs(nominal) or 1.0
    values = np.array([nominal, 0.0, -scale, 2 * scale, 1e-300, -1e-300, math.pi / 2,
                       math.pi / 2 - 1e-12, math.pi, 1e9, 1e-3 * scale, float("nan"),
                       float("inf"), -float("inf"), 2 * paper_case.vehicle.transverse_inertia,
                       1.999 * paper_case.vehicle.transverse_inertia,
                       paper_case.simulation.stop_altitude, 200e3, 200e3 + 1])
    expected = [not _case_accepts(paper_case, name, v) for v in values]
    np.testing.assert_array_equal(rejected_rows(paper_case, {name: values}), expected)


def test_a_rule_the_columns_miss_is_caught_at_the_extremes(paper_case, monkeypatch):
    # Were a Case check missing from the column rules, the extreme rows (built as Cases)
    # still catch it, naming the row.
    monkeypatch.setattr(sampling, "rejected_rows", lambda case, columns: np.zeros(
        len(next(iter(columns.values()))), dtype=bool))
    u = studies.parse_uncertainty_section({"static_margin": {"dist": "normal", "std": "1 ft"}})
    with pytest.raises(CaseError, match="row") as info:
        studies.draw_samples(paper_case, u, 100, 0)
    assert info.value.field == "uncertainty.vehicle.static_margin"
