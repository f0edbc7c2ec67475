"""Property-based tests (hypothesis) of the exact simulation over random valid cases.

The laws are those the paper states or that follow from the symmetry of the
equations of motion: V̄ linear in θ_0 (small θ_0), in p and in 1/x_st (Eq. 23);
a turn of the misalignment plane turns the deflection; reversing the roll
mirrors it; no misalignment, no dispersion; Eq. 6 conserved without damping.
"""

import cmath
import math

import numpy as np
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

import rvcomp
from rvcomp.theory import case_deflection_band

from .conftest import examples

BASE = rvcomp.paper_case()
KFT = 304.8


@st.composite
def small_angle_cases(draw):
    """Valid cases of the paper's kind: small θ_0, K of order 1, several precession cycles."""
    entry = dict(
        roll_rate=draw(st.floats(1.0, 4.0)) * 2 * math.pi,
        angle_of_attack=math.radians(draw(st.floats(0.5, 5.0))),
        flight_path_angle=math.radians(draw(st.floats(20.0, 60.0))),
        speed=draw(st.floats(18.0, 24.0)) * KFT,
        misalignment_orientation=math.radians(draw(st.floats(-180.0, 180.0))),
    )
    vehicle = dict(
        static_margin=draw(st.floats(0.1, 0.4)) * 0.3048,
        mass=draw(st.floats(6.0, 12.0)) * 14.593902937,
        roll_inertia=draw(st.floats(0.8, 1.5)) * 1.35581795,
    )
    return BASE.with_entry(**entry).with_vehicle(**vehicle)


PROPERTY = settings(max_examples=examples(25), deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])


def _v(case):
    return rvcomp.simulate(case).dispersion_velocity


@PROPERTY
@given(small_angle_cases(), st.sampled_from(["angle_of_attack", "roll_rate", "static_margin"]))
def test_dispersion_is_linear_as_eq23_says(case, name):
    factor = 2.0
    if name == "static_margin":
        changed, expected = case.with_vehicle(static_margin=case.vehicle.static_margin * factor), \
            1 / factor
    else:
        changed, expected = case.with_entry(**{name: getattr(case.entry, name) * factor}), factor
    # The average of G is independent of K only for K of order one and more (Figs. 5-6,
    # Appendix A); that is where Eq. 23's proportionality is claimed.
    assume(min(case_deflection_band(c)["K"] for c in (case, changed)) >= 1.0)
    ratio = _v(changed) / _v(case)
    assert abs(abs(ratio) - expected) < 0.02 * expected
    # Doubling p doubles K, and Im Ḡ vanishes only as K grows (Eq. A15): the deflection
    # may turn by a degree or two.
    assert abs(cmath.phase(ratio)) < math.radians(3)


@PROPERTY
@given(small_angle_cases(), st.floats(-math.pi, math.pi))
def test_turning_the_misalignment_plane_turns_the_deflection(case, alpha):
    turned = case.with_entry(misalignment_orientation=case.entry.misalignment_orientation + alpha)
    v0, v1 = _v(case), _v(turned)
    assert abs(v1 - v0 * cmath.exp(1j * alpha)) < 1e-6 * abs(v0)


@PROPERTY
@given(small_angle_cases())
def test_reversing_the_roll_mirrors_the_deflection(case):
    # A mirror about the plane of θ_0 (at ψ_0) maps ψ − ψ_0 to −(ψ − ψ_0) and p to −p;
    # with dV/dt = −(i/m) L e^{iψ}, V e^{−iψ_0} maps to −conj(V e^{−iψ_0}).
    rot = cmath.exp(-1j * case.entry.misalignment_orientation)
    v = _v(case) * rot
    mirrored = _v(case.with_entry(roll_rate=-case.entry.roll_rate)) * rot
    assert abs(mirrored + v.conjugate()) < 1e-6 * abs(v)


@PROPERTY
@given(small_angle_cases())
def test_no_misalignment_no_dispersion(case):
    r = rvcomp.simulate(case.with_entry(angle_of_attack=0.0))
    assert np.all(r.transverse_velocity == 0)
    assert r.precession_mode == "none"


@PROPERTY
@given(small_angle_cases())
def test_eq6_is_conserved_without_damping(case):
    r = rvcomp.simulate(case)
    mu_p = case.vehicle.inertia_ratio * case.entry.roll_rate
    assert np.max(np.abs(r.eq6_constant - r.eq6_constant[0])) < 1e-7 * abs(mu_p)
