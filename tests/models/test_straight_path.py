"""The symbolic model: the vector (complex) form against Eqs. 2-3, and limits."""

import casadi as ca
import numpy as np
import pytest

from rvcomp.models import angular_motion, parameters, straight_path


def _euler_second_derivative_of_axis():
    """n(θ, ψ) and its second time derivative in terms of θ, ψ, rates and accelerations."""
    th, ps, thd, psd, thdd, psdd = (ca.SX.sym(n) for n in ("th", "ps", "thd", "psd", "thdd",
                                                           "psdd"))
    n = ca.vertcat(ca.cos(th), ca.sin(th) * ca.cos(ps), ca.sin(th) * ca.sin(ps))
    q, qd, qdd = ca.vertcat(th, ps), ca.vertcat(thd, psd), ca.vertcat(thdd, psdd)
    nd = ca.jtimes(n, q, qd)
    ndd = ca.jtimes(nd, ca.vertcat(q, qd), ca.vertcat(qd, qdd))
    return ca.Function("n", [th, ps, thd, psd, thdd, psdd], [n, nd, ndd])


@pytest.mark.parametrize("seed", range(5))
def test_vector_form_equals_euler_angle_form(seed):
    rng = np.random.default_rng(seed)
    th, ps = rng.uniform(0.05, 1.4), rng.uniform(-3, 3)
    thd, psd = rng.normal(size=2)
    omega2, nu, mu_p = rng.uniform(0.1, 50), rng.uniform(0, 0.5), rng.normal() * 2
    thdd, psdd = (float(v) for v in angular_motion.euler_angle_accelerations(
        th, thd, psd, omega2, nu, mu_p))
    n, nd, ndd = (np.array(v).ravel() for v in _euler_second_derivative_of_axis()(
        th, ps, thd, psd, thdd, psdd))
    vector = np.array(angular_motion.axis_acceleration(ca.DM(n), ca.DM(nd), ca.DM([1, 0, 0]),
                                                       omega2, nu, mu_p)).ravel()
    np.testing.assert_allclose(vector, ndd, rtol=1e-10, atol=1e-10)


@pytest.mark.parametrize("sign", [+1, -1])
def test_quasi_steady_coning_of_eq8_has_no_pitch_acceleration(sign):
    # Eq. 8: ψ̇± = (p_r / cos θ)(1 ± sqrt(1 + ξ cos θ)) makes θ̈ = 0 in Eq. 2.
    mu_p, omega2, theta = 0.96, 30.0, 0.3
    pr = mu_p / 2
    xi = omega2 / pr**2
    psi_dot = pr / np.cos(theta) * (1 + sign * np.sqrt(1 + xi * np.cos(theta)))
    theta_ddot, _ = angular_motion.euler_angle_accelerations(theta, 0.0, psi_dot, omega2, 0.0, mu_p)
    assert abs(float(theta_ddot)) < 1e-12


def test_models_are_built_once():
    first = straight_path.straight_path_model("complex", "us76")
    assert straight_path.straight_path_model("complex", "us76") is first


def test_lift_vanishes_with_the_angle_of_attack(paper_case):
    model = straight_path.straight_path_model("complex", "us76")
    p = parameters.case_parameters(paper_case)
    x = np.array([0.0, 7000.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    xdot = np.array(model.time_rhs(x, p, 70e3)).ravel()
    assert np.all(xdot[2:] == 0.0)
