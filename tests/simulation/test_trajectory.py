"""The 3-D entry-to-impact model: limits with closed forms, invariants, the straight-path
model, the paper's deflection geometry, and the AD sensitivities against finite differences."""

import math

import numpy as np
import pytest

import rvcomp
from rvcomp import simulation, theory
from rvcomp.case.atmosphere import ExponentialAtmosphere
from rvcomp.errors import CaseError, SolverError
from rvcomp.models import parameters, straight_path, trajectory
from rvcomp.models.earth import Earth, entry_frame
from rvcomp.models.integration import DEFAULT_INTEGRATOR, REFERENCE_INTEGRATOR, IntegratorSettings
from rvcomp.simulation.trajectory import (
    impact_point,
    impact_points,
    miss,
    miss_sensitivities,
    simulate_trajectory,
)
from rvcomp.theory.ground_miss import closed_form_miss

TIGHT = IntegratorSettings(method="bdf", rtol=1e-12, atol=1e-12)
#: Accurate sensitivities: Adams at 1e-13 (CVODES controls the sensitivity error too).
SENSITIVE = IntegratorSettings(method="adams", rtol=1e-13, atol=1e-13)
VACUUM = ExponentialAtmosphere(reference_density=1e-30, scale_height_m=7000.0)


@pytest.fixture(scope="module")
def paper_sweep_quarters(paper_case):
    """The miss for ψ_0 = 0, 90, 180, 270 deg (one mapped call)."""
    p = trajectory.trajectory_parameters(paper_case)
    columns = np.repeat(p[:, None], 4, axis=1)
    columns[trajectory.parameter_index("misalignment_orientation")] = np.radians([0, 90, 180,
                                                                                   270])
    out = trajectory.mapped_miss_function("flat", "us76", DEFAULT_INTEGRATOR, 4)(
        columns)
    return np.asarray(out[0]).T


def test_vacuum_flat_earth_is_a_parabola(paper_case):
    case = paper_case.with_atmosphere(VACUUM)
    e = case.entry
    point = impact_point(case, settings=TIGHT)
    g = rvcomp.case.atmosphere.STANDARD_GRAVITY
    vz, vx = e.speed * math.sin(e.flight_path_angle), e.speed * math.cos(e.flight_path_angle)
    t = (-vz + math.sqrt(vz**2 + 2 * g * e.altitude)) / g
    assert point.time_of_flight == pytest.approx(t, rel=1e-10)
    assert point.downrange == pytest.approx(vx * t, rel=1e-10)
    assert abs(point.crossrange) < 1e-6
    assert point.impact_speed == pytest.approx(math.hypot(vx, vz + g * t), rel=1e-10)


def test_vacuum_sphere_conserves_energy_and_angular_momentum(paper_case):
    case = paper_case.with_atmosphere(VACUUM)
    earth = Earth("spherical")
    traj = simulate_trajectory(case, earth, TIGHT, output_points=51, heading=0.3)
    mu = earth.surface_gravity * earth.radius**2
    r = traj.position + np.array([0.0, 0.0, -(earth.radius + case.entry.altitude)])
    energy = 0.5 * np.sum(traj.velocity**2, axis=1) - mu / np.linalg.norm(r, axis=1)
    momentum = np.cross(r, traj.velocity)
    assert np.max(np.abs(energy / energy[0] - 1)) < 1e-10
    assert np.max(np.linalg.norm(momentum - momentum[0], axis=1)) < 1e-10 * np.linalg.norm(
        momentum[0])
    # The altitude grid is the independent variable; the position must agree with it.
    assert np.max(np.abs(np.linalg.norm(r, axis=1) - earth.radius - traj.altitude)) < 1e-4


def test_without_gravity_or_misalignment_the_path_is_straight(paper_case):
    case = paper_case.with_entry(angle_of_attack=0.0)
    point = impact_point(case, Earth(surface_gravity=0.0), TIGHT)
    e = case.entry
    assert point.downrange == pytest.approx(e.altitude / math.tan(e.flight_path_angle),
                                            rel=1e-11)
    assert abs(point.crossrange) < 1e-9  # rounding, turned by the spin
    assert point.impact_flight_path_angle == pytest.approx(e.flight_path_angle, abs=1e-12)


def test_axis_stays_a_unit_vector_normal_to_its_rate(paper_case):
    traj = simulate_trajectory(paper_case, output_points=401)
    assert np.max(np.abs(np.linalg.norm(traj.axis, axis=1) - 1)) < 1e-6
    assert np.max(np.abs(np.einsum("ij,ij->i", traj.axis, traj.axis_rate))) < 1e-6
    assert traj.angle_of_attack[0] == pytest.approx(paper_case.entry.angle_of_attack, abs=1e-14)
    assert np.all(traj.descent_rate < 0) and np.all(np.diff(traj.time) > 0)


def test_entry_axis_is_in_the_documented_plane(paper_case):
    # ψ_0 = 90 deg tilts the axis from the velocity toward the right (e_3 = +y at χ = 0).
    case = paper_case.with_entry(misalignment_orientation=math.pi / 2)
    p = trajectory.trajectory_parameters(case)
    x0 = np.asarray(trajectory.trajectory_model().entry_state(p)).ravel()
    axis, gamma, theta = x0[7:10], case.entry.flight_path_angle, case.entry.angle_of_attack
    np.testing.assert_allclose(axis, [math.cos(theta) * math.cos(gamma), math.sin(theta),
                                      math.cos(theta) * math.sin(gamma)], atol=1e-15)
    # ψ_0 = 0 tilts it up in the vertical plane: a shallower axis than the velocity.
    p0 = trajectory.trajectory_parameters(paper_case)
    axis0 = np.asarray(trajectory.trajectory_model().entry_state(p0)).ravel()[7:10]
    assert axis0[1] == 0.0 and math.asin(axis0[2]) == pytest.approx(gamma - theta, abs=1e-14)


def test_transverse_velocity_matches_the_straight_path_model(paper_case):
    # Without gravity the nominal velocity keeps its direction, so the 3-D transverse velocity
    # in the entry cross plane, turned by -90 deg (V = -i ΔV_phys), is the straight-path
    # model's V (rvcomp.models.straight_path, also run without gravity). What separates them
    # is what the
    # straight path leaves out: the lift turning the velocity frame, and through it damping
    # the angle of attack; both are negligible above 200 kft, past the deflection.
    case = paper_case.with_entry(misalignment_orientation=0.7)
    stop, points = 60_960.0, 601
    traj = simulate_trajectory(case, Earth(surface_gravity=0.0), TIGHT,
                                          output_points=points, impact_altitude=stop)
    straight_case = case.with_simulation(stop_altitude=stop)
    params = parameters.case_parameters(straight_case)
    params[parameters.PARAMETERS.index("gravity")] = 0.0
    integrator = straight_path.straight_path_integrator("complex", "us76", points, 1e-12, 1e-12,
                                                   100_000)
    scale = straight_path.straight_path_model("complex", "us76").state_scale
    X = np.asarray(integrator(x0=simulation.initial_state(straight_case, "complex") / scale,
                              p=params)["xf"]) * scale[:, None]
    straight_v = X[6] + 1j * X[7]
    _, e_up, e_right = (np.asarray(v).ravel() for v in entry_frame(
        case.entry.flight_path_angle, 0.0))
    paper_v = -1j * (traj.velocity @ e_up + 1j * (traj.velocity @ e_right))
    assert np.max(np.abs(paper_v - straight_v)) < 5e-3 * np.max(np.abs(straight_v))
    assert np.max(np.abs(traj.angle_of_attack - np.arcsin(np.abs(X[2] + 1j * X[3])))) < 1e-3
    assert np.max(np.abs(traj.time - X[0])) < 5e-3


@pytest.mark.parametrize("earth", ["flat", "spherical"])
def test_paper_case_deflection_leads_the_plane_by_90_deg(paper_case, earth):
    gamma = paper_case.entry.flight_path_angle
    m0 = miss(paper_case, Earth(earth)).vector
    m180 = miss(paper_case.with_entry(misalignment_orientation=math.pi),
                           Earth(earth)).vector
    # The part of the miss that turns with the plane; the cross-plane direction undoes the
    # 1/sin γ stretch of its in-plane component on the ground.
    deflection = (m0 - m180) / 2
    direction = math.degrees(math.atan2(deflection[1], deflection[0] * math.sin(gamma)))
    # ψ_0 = 0: the closed form's deflection leads by 90 deg, ψ decreasing. Measured: 84.5 deg
    # (flat), 84.4 deg (spherical), 5.6 deg from it; allowed 7 deg.
    assert direction == pytest.approx(-90.0, abs=7.0)
    # For p < 0 the precession reverses and so does the lead.
    mirrored = miss(paper_case.with_entry(roll_rate=-paper_case.entry.roll_rate),
                               Earth(earth)).vector
    # The equations are mirror-symmetric: measured equal to the last bit.
    assert mirrored[1] == pytest.approx(-m0[1], rel=1e-9)


def test_paper_case_crossrange_is_eq27(paper_case, paper_sweep_quarters):
    # ψ_0 = 0 makes the deflection horizontal (to the left for p > 0).
    m0, m180 = paper_sweep_quarters[0], paper_sweep_quarters[2]
    deflection = (m0 - m180) / 2
    e, v = paper_case.entry, paper_case.vehicle
    h1 = theory.case_deflection_altitude(paper_case)
    eq27 = (v.roll_inertia * e.roll_rate * e.angle_of_attack * h1
            / (v.mass * v.static_margin * e.speed * math.sin(e.flight_path_angle)))
    assert 70e3 < h1 < 77e3  # the paper's 220-300 kft band, Table 1 at K = 1.68
    # Measured: 5.3 % (the turning part) and 5.7 % (ψ_0 = 0 alone) below Eq. 27; allowed 7 %.
    assert abs(deflection[1]) == pytest.approx(eq27, rel=0.07)
    assert abs(m0[1]) == pytest.approx(eq27, rel=0.07)
    assert m0[1] < 0


def test_paper_case_vertical_deflection_is_stretched_by_1_over_sin_gamma(paper_case,
                                                                        paper_sweep_quarters):
    gamma = paper_case.entry.flight_path_angle
    horizontal = (paper_sweep_quarters[0] - paper_sweep_quarters[2]) / 2
    vertical = (paper_sweep_quarters[1] - paper_sweep_quarters[3]) / 2  # ψ_0 = 90: deflection up
    assert vertical[0] > 0  # up: a shallower path lands long
    assert vertical[0] / abs(horizontal[1]) == pytest.approx(1 / math.sin(gamma), rel=0.20)
    # The plane-independent part: extra drag of the misaligned vehicle, a shortfall.
    drag = paper_sweep_quarters.mean(axis=0)
    assert drag[0] < 0 and abs(drag[1]) < 0.1 * abs(drag[0])


def test_closed_form_miss_directions(paper_case):
    cf = closed_form_miss(paper_case)
    assert cf.deflection_direction == pytest.approx(-math.pi / 2)
    assert cf.crossrange == pytest.approx(-cf.magnitude) and abs(cf.downrange) < 1e-12
    up = closed_form_miss(paper_case, orientation=math.pi / 2)
    assert up.downrange == pytest.approx(cf.magnitude / math.sin(
        paper_case.entry.flight_path_angle))
    assert cf.dispersion_velocity == pytest.approx(-2.898 * 0.3048, rel=1e-3)  # Eq. 23
    with pytest.raises(CaseError, match="zero-coning"):
        closed_form_miss(paper_case.with_entry(motion="symmetric-coning"))


@pytest.mark.slow
def test_sensitivities_match_central_differences(paper_case):
    case = paper_case.with_entry(misalignment_orientation=0.4)
    wrt = trajectory.SENSITIVITY_PARAMETERS
    sens = miss_sensitivities(case, settings=SENSITIVE, wrt=wrt)
    p = trajectory.trajectory_parameters(case)
    # Fourth-order central differences (steps ±h, ±2h) of the same integrator in one
    # mapped call; relative steps of 1e-3 balance truncation (~h⁴) and integration noise.
    steps = {"angle_of_attack": 1e-3 * p[trajectory.parameter_index("angle_of_attack")],
             "misalignment_orientation": 1e-3, "roll_rate": 1e-3 * case.entry.roll_rate,
             "static_margin": 1e-3 * case.vehicle.static_margin,
             "speed": 1e-3 * case.entry.speed, "flight_path_angle": 1e-3}
    columns = []
    for name in wrt:
        for k in (1, -1, 2, -2):
            q = p.copy()
            q[trajectory.parameter_index(name)] += k * steps[name]
            columns.append(q)
    mapped = trajectory.mapped_miss_function("flat", "us76", SENSITIVE, len(columns))
    misses = np.asarray(mapped(np.column_stack(columns))[0])
    for j, name in enumerate(wrt):
        f1, fm1, f2, fm2 = (misses[:, 4 * j + i] for i in range(4))
        fd = (8 * (f1 - fm1) - (f2 - fm2)) / (12 * steps[name])
        ad = sens.jacobian[:, j]
        assert np.max(np.abs(fd - ad)) < 1e-5 * np.max(np.abs(ad)), name
    np.testing.assert_allclose(sens.miss, miss(case, settings=SENSITIVE).vector,
                               atol=1e-9)
    assert sens.to_dict()["roll_rate"] == {"downrange": sens.jacobian[0, 2],
                                           "crossrange": sens.jacobian[1, 2],
                                           "unit": "m/(rad/s)"}


def test_batched_impacts_equal_single_calls(paper_case):
    base = trajectory.trajectory_parameters(paper_case)
    rows = np.repeat(base[None, :], 3, axis=0)
    rows[:, trajectory.parameter_index("angle_of_attack")] = [0.0, 0.2, 0.4]
    batch = impact_points(rows)
    for k, theta in enumerate((0.0, 0.2, 0.4)):
        single = impact_point(paper_case.with_entry(angle_of_attack=theta))
        np.testing.assert_allclose(batch["impact"][k], single.vector, rtol=0, atol=1e-9)
        assert batch["time_of_flight"][k] == pytest.approx(single.time_of_flight, rel=1e-12)


def test_models_and_integrators_are_cached():
    assert trajectory.trajectory_model("flat", "us76") is trajectory.trajectory_model("flat",
                                                                                      "us76")
    assert trajectory.impact_function() is trajectory.impact_function()
    assert trajectory.miss_function("spherical") is trajectory.miss_function("spherical")


def test_a_path_that_does_not_descend_is_a_solver_error(paper_case):
    # Faster than escape speed at a grazing angle, on a sphere: the altitude grows again.
    case = paper_case.with_entry(speed=12_000.0, flight_path_angle=math.radians(1.0),
                                 angle_of_attack=0.0).with_atmosphere(VACUUM)
    with pytest.raises(SolverError, match="descend|decrease"):
        impact_point(case, Earth("spherical"))


def test_bad_inputs_name_the_field(paper_case):
    with pytest.raises(CaseError, match="targeting.earth"):
        Earth("round")
    with pytest.raises(CaseError, match="impact_altitude"):
        trajectory.trajectory_parameters(paper_case, impact_altitude=200e3)
    with pytest.raises(ValueError, match="unknown trajectory parameter"):
        miss_sensitivities(paper_case, wrt=("mass_flow",))


def test_impact_agrees_with_scipy_dop853_on_an_independent_numpy_model(paper_case):
    # A second integrator (scipy's DOP853, time as the independent variable, impact as a
    # terminal event) on the same equations written by hand in numpy
    # (benchmarks/trajectory_numpy.py): a check of both the model and the fixed-end
    # altitude formulation.
    import pathlib
    import sys

    from scipy.integrate import solve_ivp
    sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "benchmarks"))
    from trajectory_numpy import make_problem

    rhs, y0, impact = make_problem(paper_case)
    sol = solve_ivp(rhs, (0.0, 1e3), y0, method="DOP853", rtol=1e-9, atol=1e-9, events=impact)
    ground = sol.y_events[0][0][:2]
    impact_of = trajectory.impact_function("flat", "us76", REFERENCE_INTEGRATOR)
    out = impact_of(trajectory.trajectory_parameters(paper_case))
    np.testing.assert_allclose(ground, np.asarray(out[0]).ravel(), atol=1e-4)
    # 0.1 mm at the impact descent rate (about 3.5 km/s) is 3e-8 s.
    assert sol.t_events[0][0] == pytest.approx(float(out[1]), abs=5e-8)


def test_results_have_short_reprs_summaries_and_attribute_named_keys(paper_case):
    m = miss(paper_case)
    assert len(repr(m)) < 300
    assert m.to_dict()["downrange_m"] == m.downrange and m.to_dict()["magnitude_m"] == m.magnitude
    assert "ft" in m.summary("english") and "ft" not in m.summary("si")
    assert "|miss|" in m.summary("si")
    cf = closed_form_miss(paper_case)
    assert len(repr(cf)) < 300 and cf.to_dict()["crossrange_m"] == cf.crossrange
    path = simulate_trajectory(paper_case, output_points=200)
    text = repr(path)
    assert len(text) < 300 and "\n" not in text
    assert path.to_dict()["time_of_flight_s"] == path.time[-1]
    assert path.to_dict()["impact_m"]["downrange"] == path.downrange[-1]
    assert "km" in path.summary("si") and "km" not in path.summary("english")
    assert len(path.to_dataframe()) == path.time.size
    s = miss_sensitivities(paper_case)
    assert len(repr(s)) < 300
    assert "m/deg" in s.summary("si") and "ft/deg" in s.summary("english")
