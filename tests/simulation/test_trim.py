"""Running the trim model for a case: its initial state, its options and its input errors."""

import math

import numpy as np
import pytest

from rvcomp.errors import CaseError
from rvcomp.models.trim import TRIM_STATE_NAMES
from rvcomp.simulation import initial_state
from rvcomp.simulation.trim import simulate_trim, trim_initial_state


def test_initial_state_is_the_core_one_with_e_normal_to_the_axis_at_its_roll_angle(paper_case):
    case = paper_case.with_entry(motion="symmetric-coning", misalignment_orientation=0.4)
    x0 = dict(zip(TRIM_STATE_NAMES, trim_initial_state(case, trim_orientation=1.1), strict=True))
    core = initial_state(case, "complex")
    assert [x0[name] for name in ("time", "speed", "zeta_re", "zeta_im", "zeta_re_rate",
                                  "zeta_im_rate", "v", "w")] == core.tolist()
    theta0, psi0 = case.entry.angle_of_attack, case.entry.misalignment_orientation
    axis = np.array([math.cos(theta0), math.sin(theta0) * math.cos(psi0),
                     math.sin(theta0) * math.sin(psi0)])
    e = np.array([x0["body_x"], x0["body_y"], x0["body_z"]])
    assert e @ e == pytest.approx(1.0, abs=1e-15)
    assert e @ axis == pytest.approx(0.0, abs=1e-15)
    # The unit vector normal to n nearest to the cross-plane direction r at 1.1 rad lies in
    # the plane of n and r, on the side of r.
    r = np.array([0.0, math.cos(1.1), math.sin(1.1)])
    assert np.linalg.det(np.vstack([axis, r, e])) == pytest.approx(0.0, abs=1e-15)
    assert e @ r > 0


def test_options_given_here_override_the_case(paper_case):
    t = simulate_trim(paper_case, 0.001, stop_altitude=60e3, output_points=101)
    assert t.altitude.size == t.v.size == t.body_direction.shape[1] == 101
    assert t.altitude[0] == paper_case.entry.altitude
    assert t.altitude[-1] == pytest.approx(60e3, abs=1e-9)
    assert t.trim_angle == 0.001


def test_bad_trim_input_is_a_case_error(paper_case):
    with pytest.raises(CaseError, match="trim_angle"):
        simulate_trim(paper_case, math.radians(45))
    with pytest.raises(CaseError, match="trim_orientation"):
        simulate_trim(paper_case, 0.001, trim_orientation=math.nan)


def test_the_trim_result_has_a_short_repr_a_summary_and_a_table(paper_case):
    t = simulate_trim(paper_case, 0.001, stop_altitude=60e3, output_points=101)
    assert len(repr(t)) < 300 and "\n" not in repr(t)
    assert t.to_dict()["trim_angle_rad"] == t.trim_angle
    frame = t.to_dataframe()
    assert len(frame) == 101 and frame["w_m_s"].to_numpy() == pytest.approx(t.w)
    assert "kft" in t.summary() and "km" in t.summary("si")
