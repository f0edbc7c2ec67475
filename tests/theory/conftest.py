"""Fixtures of the theory tests: the independent small-angle motion, integrated once."""

import pytest

from ._small_angle_motion import integrate

#: The x at which the numerical motion is compared with the closed forms.
MOTION_X = (1.2, 1.5, 2.0, 3.0, 5.0)
#: b of Eq. B4 for the damped runs: large enough that exp(E) is far from 1 by x = 5.
MOTION_DAMPING_B = 0.1


@pytest.fixture(scope="package")
def small_angle_motion():
    """The small-angle motion for each mode at K = 10 and 20, undamped and (K = 20) damped."""
    runs = {}
    for mode in ("negative", "positive"):
        for k in (10.0, 20.0):
            runs[mode, k, 0.0] = integrate(mode, k, MOTION_X)
        runs[mode, 20.0, MOTION_DAMPING_B] = integrate(mode, 20.0, MOTION_X,
                                                       damping_b=MOTION_DAMPING_B)
    return runs
