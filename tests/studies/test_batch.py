"""Batches: one mapped call equals the rows one by one; a bad row is named."""

import math

import numpy as np
import pytest

from rvcomp import simulation
from rvcomp.case.atmosphere import ExponentialAtmosphere
from rvcomp.errors import SolverError
from rvcomp.models import parameters, straight_path, trajectory
from rvcomp.models.earth import Earth
from rvcomp.models.integration import IntegratorSettings
from rvcomp.studies import batch

#: No air: the path is a Kepler orbit.
VACUUM = ExponentialAtmosphere(reference_density=1e-30, scale_height_m=7000.0)


@pytest.fixture(scope="module")
def impact():
    return trajectory.impact_function("spherical", "exponential",
                                      IntegratorSettings(rtol=1e-8, atol=1e-8))


def _entries(paper_case, speeds):
    earth = Earth("spherical")
    return np.column_stack([trajectory.trajectory_parameters(
        paper_case.with_entry(speed=u, flight_path_angle=math.radians(1.0), angle_of_attack=0.0)
        .with_atmosphere(VACUUM), earth) for u in speeds])


def test_the_mapped_call_is_the_rows_one_by_one(paper_case, impact):
    params = _entries(paper_case, [7000.0, 7100.0, 7200.0])
    mapped = batch.impact_batch(impact, params, 1, ["a", "b", "c"], "test")
    for j in range(3):
        one = np.asarray(impact(p=params[:, j])["impact"], dtype=float).ravel()
        np.testing.assert_array_equal(mapped[:, j], one)
    assert batch.mapped_function(impact, 3, 1) is batch.mapped_function(impact, 3, 1)


def test_a_path_that_climbs_names_its_row(paper_case, impact):
    # Faster than escape speed at a grazing angle: the altitude grows again, and the
    # ascent measure (the altitude is the independent variable) is not zero.
    params = _entries(paper_case, [7000.0, 12_000.0, 7200.0])
    with pytest.raises(SolverError, match=r"test, row b.*does not descend"):
        batch.impact_batch(impact, params, 1, ["a", "b", "c"], "test")


def test_a_failed_integration_names_the_first_failing_row(paper_case):
    opts = paper_case.simulation
    kind = parameters.atmosphere_kind(paper_case.atmosphere)
    # A step budget far too small: CVODES stops with "too much work".
    integrator = straight_path.straight_path_integrator(opts.formulation, kind, 11, opts.rtol,
                                                        opts.atol, 5)
    scale = straight_path.straight_path_model(opts.formulation, kind).state_scale
    cases = [paper_case, paper_case.with_entry(roll_rate=6.0)]
    x0 = np.column_stack([simulation.initial_state(c, opts.formulation) / scale for c in cases])
    params = np.column_stack([parameters.case_parameters(c) for c in cases])
    with pytest.raises(SolverError, match="straight-path test, row first"):
        batch.integrate_batch(integrator, x0, params, 1, ["first", "second"],
                              "straight-path test")
