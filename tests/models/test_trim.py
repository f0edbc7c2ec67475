"""The body-fixed trim model: its θ_T = 0 limit, Eq. 4, its invariants and the trimmed state.

Each check runs the model through :func:`rvcomp.simulation.trim.simulate_trim`
and compares it with something computed another way: the core straight-path
model, Eq. 4 integrated by quadrature, exact invariants, the quasi-steady trim
response.
"""

import math

import numpy as np
import pytest
from scipy.integrate import cumulative_trapezoid

from rvcomp.errors import CaseError
from rvcomp.models import aerodynamics
from rvcomp.models.trim import (
    TRIM_PARAMETERS,
    TRIM_STATE_NAMES,
    check_trim,
    trim_parameters,
    trim_state_index,
)
from rvcomp.simulation.trim import simulate_trim
from rvcomp.studies.trim_response import trim_amplification

REV = 2 * math.pi


def test_zero_trim_is_the_core_model(paper_case, paper_result):
    # Two models with different state vectors and right-hand sides, each to its own CVODES
    # error control: measured 5.9e-8 m/s in v, 1.1e-7 m/s in w (|V| up to 3.5 m/s) and
    # 6.0e-9 rad in θ; bounds about 3 times that.
    t = simulate_trim(paper_case, 0.0)
    np.testing.assert_allclose(t.v, paper_result.v, rtol=0, atol=3e-7)
    np.testing.assert_allclose(t.w, paper_result.w, rtol=0, atol=3e-7)
    np.testing.assert_allclose(t.theta, paper_result.theta, rtol=0, atol=2e-8)


def test_body_direction_turns_with_the_roll_angle_of_eq4(paper_case, paper_result):
    t = simulate_trim(paper_case, 0.0, trim_orientation=0.3)
    phi = t.roll_angle()
    # Eq. 4: φ̇ = p − ψ̇ cos θ, integrated by the trapezoidal rule on the core model's own ψ̇
    # and θ at its 4001 outputs.
    rate = paper_case.entry.roll_rate - paper_result.psi_rate * np.cos(paper_result.theta)
    expected = phi[0] + cumulative_trapezoid(rate, paper_result.time, initial=0.0)
    assert phi[-1] - phi[0] > 250  # some forty roll cycles (measured 288 rad)
    # Measured 1.4e-4 rad after 288 rad, the trapezoidal rule's error; bound twice that.
    np.testing.assert_allclose(phi, expected, rtol=0, atol=3e-4)


def test_body_direction_stays_a_unit_vector_normal_to_the_axis(paper_case):
    # ė = p n × e − (ṅ · e) n keeps |e| = 1 and e · n = 0 exactly; the integration drifts
    # by measured 1.2e-6 in |e|² and 2.5e-9 in e · n (bounds about 3 times that).
    t = simulate_trim(paper_case, math.radians(2.0), trim_orientation=1.0)
    e = t.body_direction
    axis = np.vstack([np.cos(t.theta), t.zeta.real, t.zeta.imag])
    assert np.max(np.abs(np.sum(e * e, axis=0) - 1)) < 3e-6
    assert np.max(np.abs(np.sum(e * axis, axis=0))) < 1e-8


def test_a_slowly_rolling_damped_vehicle_trims_at_its_trim_angle(paper_case):
    # Well below roll resonance (ω² ≫ (1 − μ)p²) the axis trims at
    # θ_T ω²/(ω² − (1 − μ)p²) ≈ θ_T; the free motion left from the resonance passage
    # (damped by Appendix B's moments) swings about it.
    case = paper_case.with_vehicle(pitch_damping_sum=-5.0).with_entry(
        angle_of_attack=0.0, roll_rate=0.5 * REV)
    trim = math.radians(1.0)
    t = simulate_trim(case, trim, stop_altitude=15e3, output_points=3001)
    low = t.altitude < 20e3
    omega2 = aerodynamics.pitch_frequency_squared(
        case.atmosphere.density(t.altitude[low]), t.speed[low], case.vehicle.normal_force_slope,
        case.vehicle.reference_area, case.vehicle.static_margin, case.vehicle.transverse_inertia)
    expected = trim * trim_amplification(omega2, case.entry.roll_rate,
                                         case.vehicle.inertia_ratio)
    # The mean over 15-20 km: measured 0.35 % above the quasi-steady trim; bound twice that.
    assert np.mean(t.theta[low]) == pytest.approx(np.mean(expected), rel=0.007)
    # The residual free swing about it: measured 0.174 θ_T at most.
    assert np.max(np.abs(t.theta[low] - expected)) < 0.2 * trim


def test_states_and_parameters_by_name(paper_case):
    assert TRIM_STATE_NAMES[trim_state_index("body_y")] == "body_y"
    with pytest.raises(KeyError, match="body_w"):
        trim_state_index("body_w")
    p = trim_parameters(paper_case, 0.01)
    assert p[TRIM_PARAMETERS.index("trim_angle")] == 0.01
    assert p[TRIM_PARAMETERS.index("roll_rate")] == paper_case.entry.roll_rate


def test_trim_angle_and_plane_are_checked():
    check_trim(math.radians(29.9), 1e3)
    for angle in (-1e-3, math.radians(30), math.nan):
        with pytest.raises(CaseError, match="trim_angle"):
            check_trim(angle)
    with pytest.raises(CaseError, match="trim_orientation"):
        check_trim(0.01, math.inf)
