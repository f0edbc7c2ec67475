"""The roll-rate trade: the p and 1/p laws against simulation, the design NLP, its pieces."""

import math

import numpy as np
import pytest

import rvcomp
from rvcomp.errors import CaseError
from rvcomp.models.trim import trim_state_index
from rvcomp.simulation.trim import trim_initial_state
from rvcomp.studies import trade
from rvcomp.units import FOOT

REV = 2 * math.pi


def eq26_by_hand(theta0: float, roll_rate: float) -> float:
    """|Eq. 26| [m/s] from the paper's parameter list in its own units (slug, ft)."""
    roll_inertia, mass, static_margin, axial, normal_slope = 1.15, 8.703, 0.2, 0.1, 1.9
    return (roll_inertia * roll_rate * theta0 * (1 - axial / normal_slope)
            / (mass * static_margin) * FOOT)


def test_trim_dispersion_falls_as_one_over_p_and_misalignment_grows_as_p(paper_case):
    case = paper_case.with_vehicle(pitch_damping_sum=-5.0)
    rates = REV * np.array([0.35, 0.5, 0.7, 1.0])
    sweep = trade.dispersion_sweep(case, math.radians(5), math.radians(0.05), rates)
    trim, mis = sweep["trim_m_s"].to_numpy(), sweep["misalignment_m_s"].to_numpy()
    # Slopes in log-log: measured −0.952 (the trim angle's growth toward roll resonance
    # steepens the fall) and 0.99934.
    assert np.polyfit(np.log(rates), np.log(trim), 1)[0] == pytest.approx(-1.0, abs=0.06)
    assert np.polyfit(np.log(rates), np.log(mis), 1)[0] == pytest.approx(1.0, abs=0.002)
    # Each against its closed form: lift nonaveraging A/p with the quasi-steady resonance
    # factor (measured 2.6 % at most) and Eq. 26 by hand (measured 0.26 % at most).
    np.testing.assert_allclose(trim, sweep["trim_quasi_steady_m_s"], rtol=0.035)
    np.testing.assert_allclose(mis, eq26_by_hand(math.radians(5), rates), rtol=0.004)
    np.testing.assert_allclose(sweep["eq26_m_s"], eq26_by_hand(math.radians(5), rates),
                               rtol=1e-12)


def test_toward_roll_resonance_the_trim_dispersion_exceeds_the_1_over_p_law(paper_case):
    sweep = trade.dispersion_sweep(paper_case, math.radians(5), math.radians(0.05),
                                   REV * np.array([0.5, 2.0]))
    ratio = (sweep["trim_m_s"] / sweep["trim_closed_form_m_s"]).to_numpy()
    # At 0.5 rev/s the 1/p law holds (measured 0.58 % above it), and the quasi-steady
    # amplification accounts for that (measured 1.3e-4).
    assert ratio[0] == pytest.approx(1.0, abs=0.01)
    assert sweep["trim_m_s"].iloc[0] == pytest.approx(sweep["trim_quasi_steady_m_s"].iloc[0],
                                                      rel=5e-4)
    # At 2 rev/s the window's top nears resonance (3.4 rev/s at 30 km): measured 1.87.
    assert ratio[1] > 1.5


def test_roll_rate_trade_nlp_against_the_analytic_optimum(paper_case):
    theta0 = math.radians(5)
    # The default lower bound, 0.25 rev/s, gives K = 0.2: below the paper's range, said so.
    with pytest.warns(rvcomp.PhysicsWarning, match="K = 0.201 is far outside"):
        result = trade.roll_rate_trade(paper_case, theta0, math.radians(0.01), sweep_points=7)
    assert result.solver["status"] == "Solve_Succeeded"
    assert result.solver["iterations"] <= 8   # measured 4
    assert result.bounds[0] < result.roll_rate < result.bounds[1]
    # a of the model a p is Eq. 26 per unit roll rate for θ_0 (not the case's 20 deg); the
    # paper prints 2.75 ft/s for θ_0 = 20 deg at 2 rev/s (3 digits).
    assert result.a == pytest.approx(eq26_by_hand(theta0, 1.0), rel=1e-12)
    assert result.a * 4 * math.pi * 4 / FOOT == pytest.approx(2.75, rel=2e-3)
    # p* = sqrt(b/a) of the model a p + b/p, 2.7 % above the NLP (measured): the simulated
    # trim dispersion rises above b/p toward resonance and pulls the optimum down.
    assert result.roll_rate == pytest.approx(math.sqrt(result.b / result.a), rel=0.04)
    # The NLP's optimum is the least simulated RSS: no sweep point and not the analytic
    # p* does better (measured margins 3.4e-4 and 1.1e-4 m/s).
    assert result.rss <= result.rss_at_analytic + 1e-9
    assert result.rss <= result.sweep["rss_m_s"].min() + 1e-9
    # The model's least RSS sqrt(2ab) lies measured 4.6 % below the simulated one.
    assert result.rss == pytest.approx(result.analytic_rss, rel=0.06)
    # a, b fitted to the sweep: measured 1.1 % from the NLP.
    assert result.fitted_roll_rate == pytest.approx(result.roll_rate, rel=0.02)


def test_bad_trade_input_is_a_case_error(paper_case):
    with pytest.raises(CaseError, match="--bounds"):
        trade.roll_rate_trade(paper_case, 0.1, 0.001, bounds=(2.0, 1.0))
    with pytest.raises(CaseError, match="--theta0"):
        trade.roll_rate_trade(paper_case, 0.0, 0.001)
    with pytest.raises(CaseError, match="--trim"):
        trade.roll_rate_trade(paper_case, 0.1, 0.0)
    with pytest.raises(CaseError, match="--window"):
        trade.dispersion_sweep(paper_case, 0.1, 0.001, [6.0],
                               window=trade.TradeWindow(50e3, 40e3))
    with pytest.raises(CaseError, match="--window-points"):
        trade.dispersion_sweep(paper_case, 0.1, 0.001, [6.0], window=trade.TradeWindow(points=5))
    with pytest.raises(CaseError, match="roll_rates"):
        trade.dispersion_sweep(paper_case, 0.1, 0.001, [6.0, -1.0])
    with pytest.raises(CaseError, match="trim_angle"):
        trade.dispersion_sweep(paper_case, 0.1, math.radians(45), [6.0])


@pytest.mark.slow
@pytest.mark.parametrize("theta0_deg, trim_deg", [(5, 0.02), (20, 0.2)])
def test_roll_rate_trade_converges_to_the_least_simulated_rss(paper_case, theta0_deg,
                                                             trim_deg):
    # Both stalled in IPOPT's line search with a 1e-6 tolerance under the objective's
    # integration noise (50 iterations, 30-50 s). The second lies toward roll resonance,
    # where the simulated optimum falls well below the analytic sqrt(b/a).
    theta0, trim = math.radians(theta0_deg), math.radians(trim_deg)
    with pytest.warns(rvcomp.PhysicsWarning, match="K = 0.201 is far outside"):   # 0.25 rev/s
        result = trade.roll_rate_trade(paper_case, theta0, trim, sweep_points=7)
    assert result.solver["status"] == "Solve_Succeeded"
    assert result.solver["iterations"] <= 10   # measured 5 for both
    low, high = result.solver["bracket_rad_s"]
    assert result.bounds[0] <= low < result.roll_rate < high <= result.bounds[1]
    # A least simulated RSS within 0.2 %: both neighbours, integrated independently of the
    # NLP, are worse (the RSS rises there by measured 3e-6 and 6e-6 relative, some 15 and
    # 30 times its 2e-7 integration noise).
    neighbours = trade.dispersion_sweep(paper_case, theta0, trim,
                                        result.roll_rate * np.exp([-2e-3, 2e-3]))
    assert np.all(neighbours["rss_m_s"].to_numpy() > result.rss)
    assert result.rss <= result.sweep["rss_m_s"].min()


def test_window_outputs_and_taper(paper_case):
    window = trade.TradeWindow(15e3, 30e3, points=101)
    h = window.altitudes(paper_case)
    assert h[0] == pytest.approx(30e3, abs=1e-9) and h[-1] == pytest.approx(15e3, abs=1e-9)
    np.testing.assert_allclose(np.diff(h), -150.0, rtol=1e-9)
    w = window.weights()
    assert w.sum() == pytest.approx(1.0, abs=1e-15)
    assert w[0] == 0.0 and w[-1] == pytest.approx(0.0, abs=1e-30) and w[50] == w.max()


def test_fit_recovers_the_power_laws_and_the_bracket_holds_the_least_rss():
    p = np.geomspace(1.0, 30.0, 9)
    a, b = trade.fit_inverse_and_linear(p, 0.02 * p, 0.6 / p)
    assert (a, b) == (pytest.approx(0.02, rel=1e-14), pytest.approx(0.6, rel=1e-14))
    rss = np.hypot(0.02 * p, 0.6 / p)
    (low, high), start = trade.trade_bracket(p, rss, math.sqrt(0.6 / 0.02))
    assert low < math.sqrt(30.0) < high and start == math.sqrt(30.0)
    (low, high), start = trade.trade_bracket(p, rss, 100.0)
    assert start == p[np.argmin(rss)]


def test_symmetric_coning_sweep_starts_every_rate_from_its_own_coning_rate(paper_case):
    # The sweep extrapolates the initial state linearly in p; compare with the state built
    # for each roll rate from Fig. 3's ψ̇(0) = μ p / cos θ_0.
    case = paper_case.with_entry(motion="symmetric-coning")
    x0, p = trade._sources(case, math.radians(5), 0.001, 0.2)
    X0, _ = trade._with_roll_rate(case, x0, p, [3.0, 20.0])
    for column, rate in zip((0, 2), (3.0, 20.0), strict=True):
        expected = trim_initial_state(
            case.with_entry(angle_of_attack=math.radians(5), roll_rate=rate), 0.2)
        np.testing.assert_allclose(X0[:, column], expected, rtol=1e-13, atol=1e-16)
    assert X0[trim_state_index("zeta_im_rate"), 2] != 0
