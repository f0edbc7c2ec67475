"""The exact simulation against the paper's numbers, limits, a conservation law and scipy."""

import math
import warnings

import numpy as np
import pytest

import rvcomp
from rvcomp.errors import CaseError
from rvcomp.models import aerodynamics, parameters, straight_path
from rvcomp.units import FOOT as FT


def test_paper_case_mean_of_v_over_first_three_cycles(paper_result):
    mean = paper_result.mean_over_cycles(0, 3)
    assert mean.real / FT == pytest.approx(-2.60, abs=0.08)
    assert abs(mean.imag / FT) < 0.3


def test_paper_case_closed_form_and_k(paper_result):
    assert paper_result.closed_form_velocity / FT == pytest.approx(-2.90, abs=0.005)
    assert paper_result.K == pytest.approx(1.68, abs=0.05)
    assert paper_result.precession_mode == "negative"
    assert len(paper_result.cycles) >= 5


def test_net_dispersion_velocity_is_the_mean_over_complete_cycles(paper_result):
    # Independently: V resampled uniformly in the turned angle |ψ − ψ(0)| (monotone here) and
    # averaged over all complete cycles, (1/Σ|Δψ|) ∫ V |dψ|, without the per-cycle split.
    r = paper_result
    turned = np.abs(r.psi - r.psi[0])
    assert np.all(np.diff(turned) >= 0)
    grid = np.linspace(0.0, 2 * np.pi * len(r.cycles), 200_001)
    mean = complex(np.trapezoid(np.interp(grid, turned, r.v), grid),
                   np.trapezoid(np.interp(grid, turned, r.w), grid)) / grid[-1]
    # Measured: 9.5e-6 m/s apart (1.2e-5 of |V̄|, the linear resampling); margin 5x.
    assert abs(r.dispersion_velocity - mean) < 5e-5
    assert r.dispersion_velocity.real / FT == pytest.approx(-2.60, abs=0.08)


def test_cycle_means_are_the_lift_angle_average(paper_result):
    # Independent evaluation of (1/2π)∮V dψ for the first cycle on the raw samples.
    r = paper_result
    c = r.cycles[0]
    inside = r.altitude >= c.altitude_end
    psi = r.psi[inside]
    v = r.v[inside]
    manual = np.trapezoid(v, psi) / (psi[-1] - psi[0])
    assert manual == pytest.approx(c.mean_v, rel=2e-3)


def test_symmetric_coning_disperses_an_order_of_magnitude_less(paper_case, paper_result):
    sym = rvcomp.simulate(paper_case.with_entry(motion="symmetric-coning"))
    assert sym.precession_mode == "positive"
    assert abs(sym.dispersion_velocity) / FT < 0.3
    assert abs(sym.dispersion_velocity) < 0.1 * abs(paper_result.dispersion_velocity)


@pytest.mark.parametrize("change, expected", [
    ({"entry": {"roll_rate": 2.0}}, 2.0),
    ({"entry": {"angle_of_attack": 0.5}}, 0.5),
    ({"vehicle": {"static_margin": 2.0}}, 0.5),
])
def test_scaling_laws_of_eq23(paper_case, change, expected):
    base = paper_case.with_entry(angle_of_attack=math.radians(5))
    ((section, fields),) = change.items()
    ((name, factor),) = fields.items()
    obj = getattr(base, section)
    changed = (base.with_entry if section == "entry" else base.with_vehicle)(
        **{name: getattr(obj, name) * factor})
    ratio = rvcomp.simulate(changed).dispersion_velocity / rvcomp.simulate(base).dispersion_velocity
    assert ratio.real == pytest.approx(expected, rel=0.05)
    assert abs(ratio.imag) < 0.05


def test_eq6_is_conserved_without_damping(paper_case):
    drifts = []
    for tol in (1e-8, 1e-11):
        r = rvcomp.simulate(paper_case, rtol=tol, atol=tol)
        mu_p = paper_case.vehicle.inertia_ratio * paper_case.entry.roll_rate
        drifts.append(np.max(np.abs(r.eq6_constant - r.eq6_constant[0])) / mu_p)
    assert drifts[1] < 1e-7
    assert drifts[1] < drifts[0] / 10


def test_eq6_is_not_conserved_with_damping(paper_case):
    damped = paper_case.with_vehicle(pitch_damping_sum=-5.0)
    r = rvcomp.simulate(damped)
    mu_p = paper_case.vehicle.inertia_ratio * paper_case.entry.roll_rate
    assert np.max(np.abs(r.eq6_constant - r.eq6_constant[0])) / mu_p > 1e-4


def test_complex_and_euler_formulations_agree(paper_case, paper_result):
    euler = rvcomp.simulate(paper_case, formulation="euler")
    np.testing.assert_allclose(euler.theta, paper_result.theta, atol=1e-6)
    np.testing.assert_allclose(euler.psi, paper_result.psi, atol=1e-5)
    np.testing.assert_allclose(euler.v, paper_result.v, atol=1e-6)
    np.testing.assert_allclose(euler.w, paper_result.w, atol=1e-6)


def test_zero_misalignment_gives_no_dispersion(paper_case):
    r = rvcomp.simulate(paper_case.with_entry(angle_of_attack=0.0))
    assert r.precession_mode == "none"
    assert np.all(r.transverse_velocity == 0)
    assert np.all(np.isfinite(r.psi_rate))
    with pytest.raises(CaseError, match="singular"):
        rvcomp.simulate(paper_case.with_entry(angle_of_attack=0.0), formulation="euler")


def test_motion_through_zero_angle_of_attack(paper_case):
    # No spin, no initial angle, a pitch rate: a planar oscillation through θ = 0,
    # where Eq. 3 is singular. The lift stays in one plane, so V stays on one line.
    planar = paper_case.with_entry(roll_rate=0.0, angle_of_attack=0.0, motion="rates",
                                   pitch_rate=math.radians(5), precession_rate=0.0,
                                   misalignment_orientation=math.radians(30))
    with pytest.warns(rvcomp.PhysicsWarning, match="non-spinning"):
        r = rvcomp.simulate(planar)
    assert np.max(r.theta) > math.radians(1)
    signed = np.sin(r.theta) * np.cos(r.psi - r.psi[0])  # ζ projected on the initial plane
    assert np.count_nonzero(np.diff(np.sign(signed)) != 0) > 2
    V = r.transverse_velocity
    direction = np.exp(1j * (math.radians(30) - math.pi / 2))  # −i e^{iψ}
    assert np.max(np.abs((V / direction).imag)) < 1e-9 * max(1.0, np.max(np.abs(V)))


def test_second_integrator_scipy_dop853_agrees(paper_case, paper_result):
    from scipy.integrate import solve_ivp

    model = straight_path.straight_path_model("complex", "us76")
    p = parameters.case_parameters(paper_case)
    gamma = paper_case.entry.flight_path_angle
    f = model.time_rhs

    def rhs(t, y):
        h = y[-1]
        xdot = np.array(f(y[:-1], p, h)).ravel()
        return np.append(xdot, -y[1] * math.sin(gamma))

    from rvcomp.simulation import initial_state
    y0 = np.append(initial_state(paper_case, "complex"), paper_case.entry.altitude)
    stop = paper_case.simulation.stop_altitude

    def reached(t, y):
        return y[-1] - stop
    reached.terminal = True
    sol = solve_ivp(rhs, (0, 100), y0, method="DOP853", rtol=1e-11, atol=1e-11, events=reached)
    y_end = sol.y_events[0][0]
    assert y_end[6] == pytest.approx(paper_result.v[-1], abs=1e-5)
    assert y_end[7] == pytest.approx(paper_result.w[-1], abs=1e-5)
    assert sol.t_events[0][0] == pytest.approx(paper_result.time[-1], rel=1e-9)


def test_result_dictionary_has_the_documented_keys(paper_result):
    d = paper_result.to_dict()
    for key in ("K", "precession_mode", "cycles", "dispersion_velocity_m_s",
                "closed_form_velocity_m_s"):
        assert key in d
    assert set(d["cycles"][0]) >= {"altitude_start_m", "altitude_end_m", "mean_v_m_s",
                                   "mean_w_m_s"}


def test_step_budget_exhausted_is_a_solver_error(paper_case):
    from rvcomp.errors import SolverError
    with pytest.raises(SolverError) as info:
        rvcomp.simulate(paper_case.with_simulation(max_steps=2))
    assert info.value.solver == "cvodes"
    assert "CV_TOO_MUCH_WORK" in info.value.status and "max_steps" in str(info.value)
    assert "simulate(paper_case)" in info.value.where


def test_intractable_case_is_refused_with_a_reason(paper_case):
    with pytest.raises(CaseError, match="angular oscillations") as info:
        rvcomp.simulate(paper_case.with_entry(roll_rate=1e5))
    assert info.value.field == "simulation.stop_altitude"


@pytest.mark.parametrize("change, fragment", [
    ({"angle_of_attack": math.radians(70)}, "Eqs. 10-11"),
    ({"static_margin": 1e-4}, "neutrally stable"),
])
def test_doubtful_but_valid_input_warns(paper_case, change, fragment):
    case = (paper_case.with_vehicle(**change) if "static_margin" in change
            else paper_case.with_entry(**change))
    with pytest.warns(rvcomp.PhysicsWarning, match=fragment):
        rvcomp.simulate(case)


def test_roll_resonance_at_the_deflection_altitude_warns(paper_case):
    from rvcomp import theory
    band = theory.case_deflection_band(paper_case)
    v, e = paper_case.vehicle, paper_case.entry
    rho = float(paper_case.atmosphere.density(band["deflection_altitude_m"]))
    omega = math.sqrt(aerodynamics.pitch_frequency_squared(rho, e.speed, v.normal_force_slope,
                                                       v.reference_area, v.static_margin,
                                                       v.transverse_inertia))
    # K, and so h_1, depend on p: search a roll rate whose own h_1 sits at resonance.
    # (Near resonance K is small too, 0.07: that is warned as well.)
    for factor in np.linspace(0.5, 1.5, 41):
        case = paper_case.with_entry(roll_rate=omega * factor)
        if any("resonance" in m for m in _physics_warnings(rvcomp.simulate, case)):
            return
    pytest.fail("no roll rate near the deflection-altitude pitch frequency warned")


def test_the_paper_case_raises_no_warning(paper_case):
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        rvcomp.simulate(paper_case)


def test_the_precession_mode_is_named_relative_to_the_roll(paper_case, paper_result):
    # A negative roll rate mirrors the motion: the same negative mode, V̄ mirrored in v.
    mirrored = rvcomp.simulate(paper_case.with_entry(roll_rate=-paper_case.entry.roll_rate))
    assert paper_result.precession_mode == mirrored.precession_mode == "negative"
    assert mirrored.dispersion_velocity.real == pytest.approx(
        -paper_result.dispersion_velocity.real, rel=1e-6)
    coning = paper_case.with_entry(motion="symmetric-coning", roll_rate=-paper_case.entry.roll_rate)
    assert rvcomp.simulate(coning).precession_mode == "positive"


def _physics_warnings(function, *args) -> list:
    """The messages of the PhysicsWarnings ``function(*args)`` gives."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        function(*args)
    return [str(w.message) for w in caught if issubclass(w.category, rvcomp.PhysicsWarning)]


@pytest.mark.parametrize("change, words", [
    ({"roll_rate": 0.0}, "non-spinning"),
    ({"speed": 100 * FT}, "not hypersonic"),
    ({"roll_rate": 2 * math.pi * 40}, "far outside the paper's range"),
])
def test_leaving_the_theorys_range_is_warned_in_simulate_and_compensate(paper_case, change,
                                                                       words):
    from rvcomp import targeting

    case = paper_case.with_entry(**change)
    # Leaving one range may leave another (at 100 ft/s K is 460): each is named.
    assert any(words in m for m in _physics_warnings(rvcomp.simulation.warn_on_approximations,
                                                     case))
    if "roll_rate" in change and change["roll_rate"] == 0.0:
        assert any(words in m for m in _physics_warnings(targeting.compensate, case))


def test_the_paper_case_is_inside_every_range(paper_case, recwarn):
    rvcomp.simulation.warn_on_approximations(paper_case)
    assert not [w for w in recwarn if issubclass(w.category, rvcomp.PhysicsWarning)]


def test_the_stop_altitude_may_be_a_quantity(paper_case):
    result = rvcomp.simulate(paper_case, stop_altitude="150 kft", output_points=11)
    assert result.altitude[-1] == pytest.approx(150_000 * 0.3048, rel=1e-12)  # by hand
    with pytest.raises(rvcomp.CaseError, match='stop_altitude = "150 kg"'):
        rvcomp.simulate(paper_case, stop_altitude="150 kg")
