"""Robust compensation and the orientation sweep on a WGS-84 rotating Earth with Mach tables
and a wind, against the same entries flown one by one."""

import numpy as np
import pytest

from rvcomp.case import loads_case
from rvcomp.case.targeting import RobustSettings, case_targeting_settings
from rvcomp.models.integration import REFERENCE_INTEGRATOR
from rvcomp.simulation.trajectory import miss, resolve_ground_frame
from rvcomp.targeting import compensate, orientation_sweep, robust_compensate
from tests.studies.test_real_earth_studies import real_earth_text


@pytest.fixture(scope="module")
def case():
    return loads_case(real_earth_text(), name="real-earth")


def test_the_orientation_sweep_is_each_planes_miss(case):
    sweep = orientation_sweep(case, points=4)
    section = case_targeting_settings(case)
    frame = resolve_ground_frame(case, section.earth, REFERENCE_INTEGRATOR,
                                 target=section.target_geodetic)
    for psi, got in zip(sweep.orientations, sweep.miss, strict=True):
        m = miss(case.with_entry(misalignment_orientation=float(psi)), frame,
                 REFERENCE_INTEGRATOR)
        # Adams 1e-10 in the sweep against BDF 1e-11 here: 2.4 µm measured, 25 µm allowed.
        np.testing.assert_allclose(got, [m.downrange, m.crossrange], atol=2.5e-5)


@pytest.mark.slow
def test_robust_compensation_runs_on_wgs84_with_tables_and_wind(case):
    deterministic = compensate(case)
    robust = robust_compensate(case, samples=4, deterministic=deterministic)
    assert robust.solver.success
    assert set(robust.correction) == set(deterministic.correction)
    # The robust correction stays near the deterministic one for a 30 deg plane spread.
    for name, value in robust.correction.items():
        assert abs(value - deterministic.correction[name]) < 0.01
    assert RobustSettings().validation_samples == robust.validation_samples
