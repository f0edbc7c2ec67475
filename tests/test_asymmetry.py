"""The body-fixed trim model: limits, Eq. 4, invariants, the 1/p and p laws, the trade NLP."""

import math

import numpy as np
import pytest
from scipy.integrate import cumulative_trapezoid

import rvcomp
from rvcomp import theory
from rvcomp.errors import CaseError
from rvcomp.simulation.trim import simulate_trim
from rvcomp.studies import trade
from rvcomp.studies.trim_response import trim_amplification

REV = 2 * math.pi


def test_zero_trim_is_the_core_model(paper_case, paper_result):
    t = simulate_trim(paper_case, 0.0)
    np.testing.assert_allclose(t.v, paper_result.v, atol=1e-6)
    np.testing.assert_allclose(t.w, paper_result.w, atol=1e-6)
    np.testing.assert_allclose(t.theta, paper_result.theta, atol=1e-8)


def test_body_direction_turns_with_the_roll_angle_of_eq4(paper_case, paper_result):
    t = simulate_trim(paper_case, 0.0, trim_orientation=0.3)
    phi = t.roll_angle()
    # Eq. 4: φ̇ = p − ψ̇ cos θ, integrated on the core model's own ψ̇ and θ.
    rate = paper_case.entry.roll_rate - paper_result.psi_rate * np.cos(paper_result.theta)
    expected = phi[0] + cumulative_trapezoid(rate, paper_result.time, initial=0.0)
    assert phi[-1] - phi[0] > 250  # some forty roll cycles
    np.testing.assert_allclose(phi, expected, atol=1e-3)


def test_body_direction_stays_a_unit_vector_normal_to_the_axis(paper_case):
    t = simulate_trim(paper_case, math.radians(2.0), trim_orientation=1.0)
    e = t.body_direction
    axis = np.vstack([np.cos(t.theta), t.zeta.real, t.zeta.imag])
    assert np.max(np.abs(np.sum(e * e, axis=0) - 1)) < 1e-4
    assert np.max(np.abs(np.sum(e * axis, axis=0))) < 1e-4


def test_a_slowly_rolling_damped_vehicle_trims_at_its_trim_angle(paper_case):
    # Well below roll resonance (ω² ≫ (1 − μ)p²) the axis trims at
    # θ_T ω²/(ω² − (1 − μ)p²) ≈ θ_T; the free motion left from the resonance passage
    # (damped by Appendix B's moments) swings about it.
    case = paper_case.with_vehicle(pitch_damping_sum=-5.0).with_entry(
        angle_of_attack=0.0, roll_rate=0.5 * REV)
    trim = math.radians(1.0)
    t = simulate_trim(case, trim, stop_altitude=15e3, output_points=3001)
    low = t.altitude < 20e3
    omega2 = rvcomp.models.aerodynamics.pitch_frequency_squared(
        case.atmosphere.density(t.altitude[low]), t.speed[low], case.vehicle.normal_force_slope,
        case.vehicle.reference_area, case.vehicle.static_margin, case.vehicle.transverse_inertia)
    expected = trim * trim_amplification(omega2, case.entry.roll_rate,
                                                   case.vehicle.inertia_ratio)
    assert np.mean(t.theta[low]) == pytest.approx(np.mean(expected), rel=0.02)
    assert np.max(np.abs(t.theta[low] - expected)) < 0.25 * trim


def test_trim_dispersion_falls_as_one_over_p_and_misalignment_grows_as_p(paper_case):
    case = paper_case.with_vehicle(pitch_damping_sum=-5.0)
    rates = REV * np.array([0.35, 0.5, 0.7, 1.0])
    sweep = trade.dispersion_sweep(case, math.radians(5), math.radians(0.05), rates)
    trim, mis = sweep["trim_m_s"].to_numpy(), sweep["misalignment_m_s"].to_numpy()
    trim_slope = np.polyfit(np.log(rates), np.log(trim), 1)[0]
    mis_slope = np.polyfit(np.log(rates), np.log(mis), 1)[0]
    assert trim_slope == pytest.approx(-1.0, abs=0.08)
    assert mis_slope == pytest.approx(1.0, abs=0.01)
    # Each against its closed form: lift nonaveraging A/p (with the quasi-steady resonance
    # factor) and Eq. 26.
    np.testing.assert_allclose(trim, sweep["trim_quasi_steady_m_s"], rtol=0.05)
    np.testing.assert_allclose(mis, sweep["eq26_m_s"], rtol=0.01)


def test_toward_roll_resonance_the_trim_dispersion_exceeds_the_1_over_p_law(paper_case):
    sweep = trade.dispersion_sweep(paper_case, math.radians(5), math.radians(0.05),
                                       REV * np.array([0.5, 2.0]))
    ratio = sweep["trim_m_s"] / sweep["trim_closed_form_m_s"]
    assert ratio.iloc[0] == pytest.approx(1.0, abs=0.03)
    assert ratio.iloc[1] > 1.5


def test_roll_rate_trade_nlp_against_the_analytic_optimum(paper_case):
    result = trade.roll_rate_trade(paper_case, math.radians(5), math.radians(0.01),
                                       sweep_points=7)
    assert result.solver["status"] == "Solve_Succeeded"
    assert result.solver["iterations"] < 20
    assert result.bounds[0] < result.roll_rate < result.bounds[1]
    # p* = sqrt(b/a) of the model a p + b/p (and of its RSS) within 5 % of the NLP.
    assert result.roll_rate == pytest.approx(math.sqrt(result.b / result.a), rel=0.05)
    assert result.a == pytest.approx(
        abs(theory.case_dispersion_velocity_eq26(
            paper_case.with_entry(angle_of_attack=math.radians(5), roll_rate=1.0))), rel=1e-12)
    # The NLP's optimum is the least simulated RSS: no sweep point and not the analytic
    # p* does better.
    assert result.rss <= result.rss_at_analytic + 1e-9
    assert result.rss <= result.sweep["rss_m_s"].min() + 1e-9
    assert result.rss == pytest.approx(result.analytic_rss, rel=0.1)
    assert result.fitted_roll_rate == pytest.approx(result.roll_rate, rel=0.05)


def test_bad_trade_input_is_a_case_error(paper_case):
    with pytest.raises(CaseError, match="trim_angle"):
        simulate_trim(paper_case, math.radians(45))
    with pytest.raises(CaseError, match="--bounds"):
        trade.roll_rate_trade(paper_case, 0.1, 0.001, bounds=(2.0, 1.0))
    with pytest.raises(CaseError, match="--theta0"):
        trade.roll_rate_trade(paper_case, 0.0, 0.001)
    with pytest.raises(CaseError, match="--window"):
        trade.dispersion_sweep(paper_case, 0.1, 0.001, [6.0],
                                   window=trade.TradeWindow(50e3, 40e3))


@pytest.mark.parametrize("theta0_deg, trim_deg", [(5, 0.02), (20, 0.2)])
def test_roll_rate_trade_converges_to_the_least_simulated_rss(paper_case, theta0_deg,
                                                             trim_deg):
    # Both stalled in IPOPT's line search with a 1e-6 tolerance under the objective's
    # integration noise (50 iterations, 30-50 s). The second lies toward roll resonance,
    # where the simulated optimum falls well below the analytic sqrt(b/a).
    theta0, trim = math.radians(theta0_deg), math.radians(trim_deg)
    result = trade.roll_rate_trade(paper_case, theta0, trim, sweep_points=7)
    assert result.solver["status"] == "Solve_Succeeded"
    assert result.solver["iterations"] < 15
    low, high = result.solver["bracket_rad_s"]
    assert result.bounds[0] <= low < result.roll_rate < high <= result.bounds[1]
    # A least simulated RSS within 0.2 %: both neighbours, integrated independently of the
    # NLP, are worse (the RSS rises by ~4e-6 there, 40 times its integration noise).
    neighbours = trade.dispersion_sweep(paper_case, theta0, trim,
                                            result.roll_rate * np.exp([-2e-3, 2e-3]))
    assert np.all(neighbours["rss_m_s"].to_numpy() > result.rss)
    assert result.rss <= result.sweep["rss_m_s"].min()
