"""The quasi-steady modes (rvcomp.theory.quasi_steady): Eqs. 7-11 and the small-angle motion."""

import math

import numpy as np
import pytest

from rvcomp import theory

from .conftest import MOTION_X


@pytest.mark.parametrize("mode", ["negative", "positive"])
def test_exact_convergence_satisfies_eq7_with_eq8(mode):
    # Eq. 9 is Eq. 8 substituted in Eq. 7: check Eq. 7 with the solved θ (μp = 2 p_r).
    # Measured residual 8e-15.
    theta0 = math.radians(60)
    xi = np.logspace(-3, 3, 50)
    theta = theory.angle_of_attack_exact(xi, theta0, mode)
    rate = theory.precession_rate_exact(xi, theta, 1.0, mode)
    power = -1.0 if mode == "positive" else 1.0
    np.testing.assert_allclose(rate * np.sin(theta)**2,
                               2.0 * (math.cos(theta0)**power - np.cos(theta)), atol=1e-12)
    assert np.all(np.diff(theta) < 0) and np.all(theta < theta0)


def test_exact_forms_reduce_to_small_angle_ones():
    # At θ_0 = 0.5 deg the large-angle Eqs. 8-9 differ from Eqs. 10-11 by O(θ²):
    # measured 1.6e-5 (θ) and 3.8e-5 (ψ̇), positive mode.
    xi = np.logspace(-2, 2, 30)
    theta0 = math.radians(0.5)
    for mode in ("negative", "positive"):
        exact = theory.angle_of_attack_exact(xi, theta0, mode)
        np.testing.assert_allclose(exact, theory.angle_of_attack_small_angle(xi, theta0),
                                   rtol=1e-4)
        np.testing.assert_allclose(theory.precession_rate_exact(xi, exact, 0.4, mode),
                                   theory.precession_rate_small_angle(xi, 0.4, mode), rtol=1e-4)
    assert np.all(theory.angle_of_attack_exact(xi, 0.0) == 0.0)
    # Without air the positive mode keeps its exoatmospheric coning angle (Eq. 7).
    assert theory.angle_of_attack_exact(0.0, 0.7, "positive") == pytest.approx(0.7, rel=1e-12)
    assert theory.angle_of_attack_exact(0.0, 0.7, "negative") == pytest.approx(0.7, rel=1e-12)


def test_figure4_small_angle_agreement_at_60_deg():
    # "good approximations, even for very large angles of attack" (Fig. 4, θ_0 = 60 deg):
    # measured 1.49 % of θ_0 for θ and 6.8 % for ψ̇−, bounded here with a 10 % margin.
    xi = np.logspace(-3, 3, 2000)
    theta0 = math.radians(60)
    exact = theory.angle_of_attack_exact(xi, theta0, "negative")
    small = theory.angle_of_attack_small_angle(xi, theta0)
    assert np.max(np.abs(small - exact)) / theta0 < 0.0165
    rate_exact = theory.precession_rate_exact(xi, exact, 1.0, "negative")
    rate_small = theory.precession_rate_small_angle(xi, 1.0, "negative")
    assert np.max(np.abs(rate_small / rate_exact - 1)) < 0.075


def _gaps(run, mode):
    xi = np.asarray(MOTION_X)**2 - 1
    amplitude = np.abs(run["zeta"])  # θ/θ_0, θ_0 = 1
    rate = (run["zeta_dot"] / run["zeta"]).imag  # ψ̇ with p_r = 1
    return (np.max(np.abs(amplitude / theory.angle_of_attack_small_angle(xi, 1.0) - 1)),
            np.max(np.abs(rate / theory.precession_rate_small_angle(xi, 1.0, mode) - 1)))


@pytest.mark.parametrize("mode", ["negative", "positive"])
def test_eqs_10_11_follow_the_integrated_small_angle_motion(small_angle_motion, mode):
    # The linear Eqs. 2-3 integrated by scipy (tests/theory/_small_angle_motion.py) from one
    # mode at K = 20. Measured: θ/θ_0 within 8.2e-5 of Eq. 10 (both modes), ψ̇ within 9.9e-4
    # (negative) and 9.0e-5 (positive) of Eq. 11. Bounds: 1.5 times those.
    amplitude_gap, rate_gap = _gaps(small_angle_motion[mode, 20.0, 0.0], mode)
    assert amplitude_gap < 1.2e-4
    assert rate_gap < (1.5e-3 if mode == "negative" else 1.4e-4)
    # The quasi-steady forms are the slow-density limit: the gaps shrink as K grows
    # (measured ratio 0.25 from K = 10 to 20 for θ, 0.25 for ψ̇).
    amplitude_gap_10, rate_gap_10 = _gaps(small_angle_motion[mode, 10.0, 0.0], mode)
    assert amplitude_gap < 0.3 * amplitude_gap_10
    assert rate_gap < 0.3 * rate_gap_10


@pytest.mark.parametrize("call", [
    lambda: theory.angle_of_attack_exact(-1.0, 0.3),
    lambda: theory.angle_of_attack_exact(1.0, 2.0),
    lambda: theory.angle_of_attack_exact(np.inf, 0.3),
    lambda: theory.precession_rate_small_angle(1.0, 1.0, "sideways"),
])
def test_bad_input_raises_value_error(call):
    with pytest.raises(ValueError):
        call()
