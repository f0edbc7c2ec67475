"""Targeting compensation: the [targeting] section, the compensation NLP checked by
independent re-simulation, robust compensation out of sample, the orientation sweep."""

import math

import numpy as np
import pytest

import rvcomp
from rvcomp import targeting
from rvcomp.case import paper_case_path
from rvcomp.errors import CaseError, SolverError
from rvcomp.models import trajectory
from rvcomp.models.earth import Earth
from rvcomp.models.integration import DEFAULT_INTEGRATOR, IntegratorSettings
from rvcomp.simulation.trajectory import impact_point, miss
from rvcomp.targeting import RobustSettings, TargetingSettings

#: A third integrator, neither the NLP's nor the result's, to check the residuals.
CHECK = IntegratorSettings(method="bdf", rtol=1e-12, atol=1e-12)


@pytest.fixture(scope="module")
def paper_compensation(paper_case):
    return targeting.compensate(paper_case)


def _landing(case, result, settings=CHECK):
    """Where the corrected misaligned entry lands, by a separate impact_point call."""
    c = result.correction
    corrected = case.with_entry(
        flight_path_angle=case.entry.flight_path_angle + c.get("flight_path_angle", 0.0),
        speed=case.entry.speed + c.get("speed", 0.0))
    return impact_point(corrected, result.settings.earth, settings,
                                   heading=c.get("heading", 0.0)).vector


def _correction_size(case, correction):
    """|Δv|/u_0 squared: the NLP's objective in physical units."""
    gamma = case.entry.flight_path_angle
    return (correction.get("flight_path_angle", 0.0)**2
            + (math.cos(gamma) * correction.get("heading", 0.0))**2
            + (correction.get("speed", 0.0) / case.entry.speed)**2)


TOML_SECTION = """
[targeting]
earth = "spherical"
earth_radius = "6378.137 km"
surface_gravity = "9.81 m/s**2"
target_downrange = "150 km"
target_crossrange = "-20 m"
impact_altitude = "1 km"
vary = ["flight_path_angle", "heading", "speed"]
flight_path_angle_bounds = ["-2 deg", "3 deg"]
speed_bounds = ["-100 ft/s", "100 ft/s"]
residual_tolerance = "5 mm"

[targeting.robust]
distribution = "normal"
orientation_spread = "15 deg"
angle_of_attack_spread = "2 deg"
roll_rate_spread = "0.1 rev/s"
samples = 12
validation_samples = 40
seed = 7
"""


def test_targeting_section_is_parsed_in_si():
    case = rvcomp.loads_case(paper_case_path().read_text() + TOML_SECTION)
    s = case.sections["targeting"]
    assert s.earth == Earth("spherical", 6_378_137.0, 9.81)
    assert s.target == pytest.approx((150e3, -20.0))
    assert s.impact_altitude == pytest.approx(1000.0)
    assert s.variables == ("flight_path_angle", "heading", "speed")
    assert s.bounds["flight_path_angle"] == pytest.approx((math.radians(-2), math.radians(3)))
    assert s.bounds["speed"] == pytest.approx((-30.48, 30.48))
    assert "heading" not in s.bounds
    assert s.residual_tolerance == pytest.approx(0.005)
    assert s.robust == RobustSettings("normal", math.radians(15), math.radians(2),
                                      0.2 * math.pi, 12, 40, 7)


@pytest.mark.parametrize("text, field", [
    ('[targeting]\nearth = "oblate"\n', "targeting.earth"),
    ('[targeting]\ntarget = "1 km"\n', "targeting.target"),
    ('[targeting]\ntarget_downrange = "1 km"\n', "targeting.target_crossrange"),
    ('[targeting]\nvary = ["roll_rate"]\n', "targeting.vary"),
    ('[targeting]\nvary = []\n', "targeting.vary"),
    ('[targeting]\nheading_bounds = ["1 deg", "2 deg"]\n', "targeting.heading_bounds"),
    ('[targeting]\nheading_bounds = ["-1 m", "2 m"]\n', "targeting.heading_bounds"),
    ('[targeting]\nspeed_bounds = ["-1 m/s"]\n', "targeting.speed_bounds"),
    ('[targeting]\nsurface_gravity = "9.8 m/s"\n', "targeting.surface_gravity"),
    ('[targeting]\nearth_radius = "-1 km"\n', "targeting.earth_radius"),
    ('[targeting.robust]\nsamples = 1\n', "targeting.robust.samples"),
    ('[targeting.robust]\ndistribution = "cauchy"\n', "targeting.robust.distribution"),
    ('[targeting.robust]\norientation_spread = "-3 deg"\n', "targeting.robust.orientation_spread"),
    ('[targeting.robust]\nwobble = 1\n', "targeting.robust.wobble"),
])
def test_bad_targeting_input_names_the_field(text, field):
    with pytest.raises(CaseError) as info:
        rvcomp.loads_case(paper_case_path().read_text() + text)
    assert info.value.field == field


def test_paper_case_compensation(paper_case, paper_compensation):
    r = paper_compensation
    assert r.solver.status == "Solve_Succeeded" and r.solver.iterations < 20
    assert r.residual_miss < 0.01
    # A third, separate integration of the corrected entry lands on the target too.
    assert np.hypot(*(_landing(paper_case, r) - r.target)) < 0.01
    # The default target is where the uncorrected entry would land without misalignment.
    np.testing.assert_allclose(r.target, r.miss.nominal_impact)
    # To first order the aim point moves opposite to the miss.
    np.testing.assert_allclose(r.aim_offset, -r.miss.vector, rtol=0.02, atol=0.05)
    assert 15.0 < r.miss.magnitude < 20.0
    # Eq. 27 with the h_1 of Eq. 30 against the exact miss: measured 6.0 % apart; allowed 8 %.
    assert r.closed_form.crossrange == pytest.approx(r.miss.crossrange, rel=0.08)
    d = r.to_dict()
    assert set(d["entry_correction"]) == {"flight_path_angle_rad", "heading_rad"}
    assert d["solver"]["status"] == "Solve_Succeeded" and d["residual_miss_m"] == r.residual_miss


@pytest.mark.parametrize("theta0_deg, plane_deg", [(45, 0), (45, 120), (45, 240), (30, 300),
                                                   (10, 60)])
def test_large_misalignments_in_any_plane_are_compensated(paper_case, theta0_deg, plane_deg):
    case = paper_case.with_entry(angle_of_attack=math.radians(theta0_deg),
                                 misalignment_orientation=math.radians(plane_deg))
    r = targeting.compensate(case)
    assert r.solver.iterations < 20
    assert r.residual_miss < 0.01
    assert np.hypot(*(_landing(case, r) - r.target)) < 0.01
    assert r.miss.magnitude > 1.0  # there was something to compensate


def test_spherical_earth_and_a_given_target(paper_case):
    nominal = impact_point(paper_case.with_entry(angle_of_attack=0.0),
                                      Earth("spherical"))
    target = (nominal.downrange + 500.0, nominal.crossrange - 200.0)
    settings = TargetingSettings(earth=Earth("spherical"), target=target)
    r = targeting.compensate(paper_case, settings)
    assert r.residual_miss < 0.01
    assert np.hypot(*(_landing(paper_case, r) - np.array(target))) < 0.01
    # The aim offset is measured from the target: the corrected entry without misalignment.
    np.testing.assert_allclose(r.aim_offset, -r.miss.vector, rtol=0.05, atol=0.2)


def test_adding_the_speed_gives_a_smaller_correction(paper_case, paper_compensation):
    settings = TargetingSettings(variables=("flight_path_angle", "heading", "speed"))
    r = targeting.compensate(paper_case, settings)
    assert r.residual_miss < 0.01 and r.solver.iterations < 20
    assert np.hypot(*(_landing(paper_case, r) - r.target)) < 0.01
    assert _correction_size(paper_case, r.correction) <= _correction_size(
        paper_case, paper_compensation.correction) * (1 + 1e-6)
    assert set(r.to_dict()["entry_correction"]) == {"flight_path_angle_rad", "heading_rad",
                                                    "speed_m_s"}


def test_unreachable_target_is_a_solver_error_with_ipopt_reason(paper_case):
    settings = TargetingSettings(target=(600e3, 0.0))
    with pytest.raises(SolverError) as info:
        targeting.compensate(paper_case, settings)
    message = str(info.value)
    assert info.value.solver == "ipopt"
    assert "Infeasible" in message or "Restoration" in message or "Iterations" in message
    assert "unreachable" in message


def test_bounds_that_exclude_the_solution_are_a_solver_error(paper_case):
    settings = TargetingSettings(bounds={"heading": (-1e-5, 1e-5)})
    with pytest.raises(SolverError, match="ipopt failed.*(Infeasible|Restoration)"):
        targeting.compensate(paper_case, settings)


def test_bounds_that_would_climb_are_a_case_error(paper_case):
    settings = TargetingSettings(bounds={"flight_path_angle": (math.radians(-40), 0.1)})
    with pytest.raises(CaseError, match="targeting.flight_path_angle_bounds"):
        targeting.compensate(paper_case, settings)


def test_warm_start_and_the_cached_solver(paper_case):
    near = paper_case.with_entry(angle_of_attack=math.radians(19.0))
    cold = targeting.compensate(paper_case)
    first = targeting.compensate(near)
    warm = targeting.compensate(paper_case, warm_start=first)
    assert warm.solver.iterations <= cold.solver.iterations
    assert warm.residual_miss < 0.01
    for name in cold.correction:
        assert warm.correction[name] == pytest.approx(cold.correction[name], rel=1e-4)
    key = ("flat", "us76", DEFAULT_INTEGRATOR, ("flight_path_angle", "heading"))
    assert targeting.compensation_solver(*key) is targeting.compensation_solver(*key)


@pytest.mark.slow
def test_robust_compensation_beats_both_alternatives_out_of_sample(paper_case,
                                                                   paper_compensation):
    # The plane of θ_0 known only within ±30 deg (uniform).
    settings = TargetingSettings(robust=RobustSettings(orientation_spread=math.radians(30.0),
                                                       samples=8, validation_samples=32))
    r = targeting.robust_compensate(paper_case, settings, deterministic=paper_compensation)
    stats = r.statistics
    assert r.solver.iterations < 20
    assert stats["robust"].rms_miss < stats["deterministic"].rms_miss < stats["none"].rms_miss
    # It hedges: the expected miss vector, not the nominal one, is cancelled.
    assert np.hypot(*stats["robust"].mean_miss_vector) < np.hypot(
        *stats["deterministic"].mean_miss_vector)
    assert r.correction["heading"] != pytest.approx(paper_compensation.correction["heading"],
                                                    rel=1e-3)
    d = r.to_dict()
    assert set(d["out_of_sample"]) == {"none", "deterministic", "robust"}
    assert d["entry_correction"] == r.correction.to_dict()
    assert len(repr(r)) < 300 and "RMS |miss|" in r.summary()


def test_scenarios_are_stratified_and_reproducible(paper_case):
    robust = RobustSettings(orientation_spread=math.radians(30.0),
                            roll_rate_spread=1.0, samples=10)
    a = targeting.sample_scenarios(paper_case, robust, 10, seed=3)
    b = targeting.sample_scenarios(paper_case, robust, 10, seed=3)
    np.testing.assert_array_equal(a["parameters"], b["parameters"])
    u = (a["misalignment_orientation"] - paper_case.entry.misalignment_orientation
         + robust.orientation_spread) / (2 * robust.orientation_spread)
    assert sorted(np.floor(u * 10).astype(int)) == list(range(10))  # one per stratum
    assert np.all(a["angle_of_attack"] == paper_case.entry.angle_of_attack)
    k = trajectory.parameter_index("roll_rate")
    np.testing.assert_array_equal(a["parameters"][:, k], a["roll_rate"])


def test_orientation_sweep_leads_by_90_deg_like_the_closed_form(paper_case):
    sweep = targeting.orientation_sweep(paper_case, points=12)
    # Measured 84.1 deg against the closed form's 90; allowed 7 deg.
    assert math.degrees(sweep.deflection_lead()) == pytest.approx(-90.0, abs=7.0)
    assert sweep.plane_independent_part[0] < 0  # the extra drag shortens the range
    # The part that turns with the plane has the closed form's size: measured 5.2 % smaller
    # in crossrange; allowed 7 %.
    turning = sweep.miss - sweep.plane_independent_part
    assert np.max(np.abs(turning[:, 1])) == pytest.approx(np.max(np.abs(sweep.closed_form[:, 1])),
                                                          rel=0.07)
    np.testing.assert_allclose(sweep.miss[0], miss(paper_case).vector, atol=1e-6)


def test_the_sweep_has_a_table_a_summary_and_its_json(paper_case):
    sweep = targeting.orientation_sweep(paper_case, points=6)
    assert len(repr(sweep)) < 300
    frame = sweep.to_dataframe()
    assert len(frame) == 6
    np.testing.assert_allclose(frame[["miss_downrange_m", "miss_crossrange_m"]], sweep.miss)
    assert set(sweep.to_dict()) == {"orientations_rad", "miss_m", "closed_form_miss_m",
                                    "deflection_lead_rad", "plane_independent_miss_m"}
    assert "ft" in sweep.summary() and "ft" not in sweep.summary("si")


def test_the_correction_and_offsets_keep_their_old_forms(paper_compensation):
    from rvcomp.results import GroundOffset

    r = paper_compensation
    assert isinstance(r.target, GroundOffset) and isinstance(r.corrected_impact, GroundOffset)
    np.testing.assert_array_equal(np.asarray(r.aim_offset), [r.aim_offset.downrange,
                                                             r.aim_offset.crossrange])
    assert r.aim_offset.magnitude == pytest.approx(np.hypot(*r.aim_offset))
    assert dict(r.correction.items()) == {"flight_path_angle": r.correction.flight_path_angle,
                                          "heading": r.correction.heading}
    assert tuple(r.correction) == ("flight_path_angle", "heading")
    assert r.correction.get("speed", 0.0) == 0.0
    with pytest.raises(KeyError):
        r.correction["speed"]
    assert r.solver.summary() == (f"{r.solver.status} in {r.solver.iterations} iterations, "
                                  f"{r.solver.wall_time:.3f} s")
