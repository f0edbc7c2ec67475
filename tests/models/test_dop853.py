"""The compiled DOP853 integrator against closed forms, CVODES and its accuracy promise."""

import math

import numpy as np
import pytest

import rvcomp
from rvcomp.errors import SolverError
from rvcomp.models import jit, trajectory
from rvcomp.models.earth import Earth
from rvcomp.models.integration import IMPACT_INTEGRATOR, IntegratorSettings
from rvcomp.simulation.trajectory import impact_point, impact_points, simulate_trajectory

pytestmark = pytest.mark.skipif(jit.c_compiler() is None, reason="needs a C compiler")

TIGHT = IntegratorSettings(method="bdf", rtol=1e-12, atol=1e-12, jit=False)
VACUUM = rvcomp.case.atmosphere.ExponentialAtmosphere(1e-30, 7000.0)


def test_default_impact_point_is_compiled_dop853(paper_case):
    function = trajectory.impact_function("flat", "us76", IMPACT_INTEGRATOR)
    assert any(f.name().endswith("_dop853") and f.class_name() == "External"
               for f in function.find_functions())


@pytest.mark.parametrize("earth", ["flat", "spherical"])
@pytest.mark.parametrize("theta_deg, plane_deg, roll_rev_s",
                         [(20, 0, 2), (0, 0, 2), (40, 90, 1), (10, 270, 4), (30, 180, 3)])
def test_default_impact_point_within_a_millimetre(paper_case, earth, theta_deg, plane_deg,
                                                  roll_rev_s):
    case = paper_case.with_entry(angle_of_attack=math.radians(theta_deg),
                                 misalignment_orientation=math.radians(plane_deg),
                                 roll_rate=2 * math.pi * roll_rev_s)
    ours = impact_point(case, Earth(earth))
    reference = impact_point(case, Earth(earth), TIGHT)
    # The promise of IMPACT_INTEGRATOR: 1 mm. Measured at most 0.30 mm over 192 such
    # variations (these ten included).
    assert np.hypot(*(ours.vector - reference.vector)) < 1e-3
    assert ours.time_of_flight == pytest.approx(reference.time_of_flight, rel=1e-7)


def test_tight_dop853_converges_to_bdf(paper_case):
    # Two independent methods at tight tolerances: measured 2.4e-7 m apart (4.8e-7 m at most
    # over the 96 flat-Earth variations).
    tight_dop853 = IntegratorSettings(method="dop853", rtol=1e-13, atol=1e-13)
    ours = impact_point(paper_case, settings=tight_dop853)
    reference = impact_point(paper_case, settings=TIGHT)
    assert np.hypot(*(ours.vector - reference.vector)) < 2e-6


def test_vacuum_flat_earth_is_a_parabola(paper_case):
    case = paper_case.with_atmosphere(VACUUM)
    e = case.entry
    point = impact_point(case, settings=IntegratorSettings(method="dop853", rtol=1e-12,
                                                           atol=1e-12))
    g = rvcomp.case.atmosphere.STANDARD_GRAVITY
    vz, vx = e.speed * math.sin(e.flight_path_angle), e.speed * math.cos(e.flight_path_angle)
    t = (-vz + math.sqrt(vz**2 + 2 * g * e.altitude)) / g
    # An eighth-order method on a quadratic in time: exact but for rounding (measured 2.4e-15).
    assert point.time_of_flight == pytest.approx(t, rel=1e-12)
    assert point.downrange == pytest.approx(vx * t, rel=1e-12)


def test_output_grid_matches_cvodes(paper_case):
    dop853 = simulate_trajectory(paper_case, settings=IntegratorSettings(
        method="dop853", rtol=1e-11, atol=1e-11), output_points=9)
    bdf = simulate_trajectory(paper_case, settings=TIGHT, output_points=9)
    np.testing.assert_array_equal(dop853.altitude, bdf.altitude)
    # Measured 6.5e-8 m and 3.0e-7 m/s at most along the path (BDF's own error).
    np.testing.assert_allclose(dop853.position, bdf.position, rtol=0, atol=1e-6)
    np.testing.assert_allclose(dop853.velocity, bdf.velocity, rtol=0, atol=1e-6)


def test_thread_map_equals_single_calls_to_the_bit(paper_case):
    base = trajectory.trajectory_parameters(paper_case)
    rows = np.repeat(base[None, :], 5, axis=0)
    rows[:, trajectory.parameter_index("angle_of_attack")] = np.radians([0, 5, 10, 20, 40])
    batch = impact_points(rows, workers=2)
    single = trajectory.impact_function("flat", "us76", IMPACT_INTEGRATOR)
    for k in range(5):
        np.testing.assert_array_equal(batch["impact"][k],
                                      np.asarray(single(rows[k])[0], dtype=float).ravel())


def test_exhausted_step_budget_is_a_dop853_solver_error(paper_case):
    with pytest.raises(SolverError, match="dop853 failed.*step budget"):
        impact_point(paper_case, settings=IntegratorSettings(method="dop853", rtol=1e-7,
                                                             atol=1e-7, max_steps=10))


def test_dop853_has_no_sensitivities(paper_case):
    from rvcomp.models.sensitivities import impact_sensitivity_function

    with pytest.raises(ValueError, match="no sensitivities"):
        impact_sensitivity_function("flat", "us76", IMPACT_INTEGRATOR, 2)
