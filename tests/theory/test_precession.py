"""The precession angle (rvcomp.theory.precession): Eqs. 18-20, their inverse and Eq. 29."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from rvcomp import theory

from .conftest import MOTION_X


@pytest.mark.parametrize("mode", ["negative", "positive"])
def test_precession_angle_derivative_is_eq18(mode):
    # Central differences of Eqs. 19-20 against Eq. 18 (measured 1e-9 relative).
    k, x, h = 1.7, np.array([1.3, 2.0, 6.0]), 1e-6
    numeric = (theory.precession_angle(x + h, k, mode) - theory.precession_angle(x - h, k, mode)
               ) / (2 * h)
    np.testing.assert_allclose(numeric, theory.precession_angle_derivative(x, k, mode),
                               rtol=1e-7)


def test_precession_angle_starts_at_zero():
    assert theory.precession_angle(1.0, 3.0) == pytest.approx(0.0, abs=1e-15)
    assert theory.precession_angle(1.0 + 1e-4, 3.0, "positive", epsilon=1e-4) == \
        pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("mode", ["negative", "positive"])
def test_precession_angle_follows_the_integrated_small_angle_motion(small_angle_motion, mode):
    # arg ζ of the linear Eqs. 2-3 integrated by scipy at K = 20, against Δψ±(x), the
    # positive mode referred to ε = the x − 1 where the integration starts. Measured
    # 6.0e-3 rad for either mode (0.12/K: the slow-density limit), bounded at 9e-3 rad.
    run = small_angle_motion[mode, 20.0, 0.0]
    closed = theory.precession_angle(np.asarray(MOTION_X), 20.0, mode, epsilon=run["epsilon"])
    gap = np.angle(run["zeta"] * np.exp(-1j * closed))
    assert np.max(np.abs(gap)) < 9e-3
    run_10 = small_angle_motion[mode, 10.0, 0.0]
    closed_10 = theory.precession_angle(np.asarray(MOTION_X), 10.0, mode,
                                        epsilon=run_10["epsilon"])
    gap_10 = np.angle(run_10["zeta"] * np.exp(-1j * closed_10))
    assert np.max(np.abs(gap)) < 0.6 * np.max(np.abs(gap_10))  # measured ratio 0.50


@pytest.mark.parametrize("mode", ["negative", "positive"])
def test_x_of_precession_angle_inverts_eqs_19_20(mode):
    k = np.array([0.5, 1.68, 8.0])
    # Positive mode: angles past x = 1.1, where Δψ+ evaluated from x keeps full precision
    # (near 1 + ε, x − 1 itself carries only ~1e-16/(x − 1) relative accuracy).
    angle = np.array([0.3, np.pi / 2, 40.0]) if mode == "negative" else \
        np.array([8.0, 20.0, 200.0])
    x = theory.x_of_precession_angle(angle, k, mode)
    np.testing.assert_allclose(np.abs(theory.precession_angle(x, k, mode)), angle, rtol=1e-12)


def test_quarter_cycle_solves_eq29_as_brentq_does():
    # Eq. 29 as printed, ln[(x_1 + 1)/2] − x_1 = −π/(2K) − 1, solved by scipy's brentq:
    # measured agreement 2.2e-16 relative.
    k = np.array([0.5, 1.0, 2.0, 4.0, 8.0])
    by_brentq = [brentq(lambda x, kk=kk: math.log((x + 1) / 2) - x + math.pi / (2 * kk) + 1,
                        1.0, 100.0, xtol=1e-14, rtol=1e-15) for kk in k]
    np.testing.assert_allclose(theory.quarter_cycle_x(k), by_brentq, rtol=1e-14)
    # x_1 falls towards 1 as K grows: the quarter cycle comes ever earlier (Table 1).
    assert np.all(np.diff(theory.quarter_cycle_x(k)) < 0)


@pytest.mark.parametrize("call", [
    lambda: theory.precession_angle(2.0, 1.0, "sideways"),
    lambda: theory.precession_angle(2.0, 1.0, "positive", epsilon=0.0),
    lambda: theory.x_of_precession_angle(-1.0, 1.0),
    lambda: theory.x_of_precession_angle(1.0, 0.0),
    lambda: theory.quarter_cycle_x(-1.0),
])
def test_bad_input_raises_value_error(call):
    with pytest.raises(ValueError):
        call()
