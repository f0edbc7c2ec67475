"""One CVODES pass for the impact and its Jacobian, and the NLP constraints built on it."""

import casadi as ca
import numpy as np
import pytest

from rvcomp import targeting
from rvcomp.models import sensitivities, trajectory
from rvcomp.models.integration import DEFAULT_INTEGRATOR

WRT = ("flight_path_angle", "heading")


def seeds(names):
    s = np.zeros((len(trajectory.TRAJECTORY_PARAMETERS), len(names)))
    for j, name in enumerate(names):
        s[trajectory.parameter_index(name), j] = 1.0
    return s


def casadi_jacobian(p, names):
    """The impact and its Jacobian as CasADi differentiates the impact Function itself."""
    impact = trajectory.impact_function("flat", "us76", DEFAULT_INTEGRATOR)
    q, z = ca.MX.sym("q", len(p)), ca.MX.sym("z", len(names))
    out = impact(p=q + ca.mtimes(ca.DM(seeds(names)), z))["impact"]
    value, jacobian = ca.Function("j", [q, z], [out, ca.jacobian(out, z)])(p, np.zeros(len(names)))
    return np.asarray(value).ravel(), np.asarray(jacobian)


@pytest.mark.parametrize("names", [WRT, ("speed", "roll_rate", "angle_of_attack")])
def test_one_pass_equals_casadis_jacobian(paper_case, names):
    p = trajectory.trajectory_parameters(paper_case)
    function = sensitivities.impact_sensitivity_function("flat", "us76", DEFAULT_INTEGRATOR,
                                                         len(names))
    impact, jacobian = (np.asarray(v) for v in function(p, seeds(names)))
    reference_impact, reference_jacobian = casadi_jacobian(p, names)
    # The same augmented integration: measured equal to the bit, for two and three directions.
    np.testing.assert_allclose(jacobian, reference_jacobian, rtol=1e-12,
                               atol=1e-12 * np.abs(reference_jacobian).max())
    # Its impact is the plain integration's within the sensitivities' effect on the step
    # sizes: measured 2.1e-6 m and 1.5e-6 m (Adams at 1e-10).
    np.testing.assert_allclose(impact.ravel(), reference_impact, rtol=0, atol=2e-5)


def test_jacobian_at_the_evaluated_point_costs_no_integration(paper_case):
    shared = sensitivities.SharedSensitivityImpact("shared_test", "flat", "us76",
                                                  DEFAULT_INTEGRATOR, WRT)
    p = trajectory.trajectory_parameters(paper_case)
    q, z = ca.MX.sym("q", len(p)), ca.MX.sym("z", 2)
    out = shared(q + ca.mtimes(ca.DM(seeds(WRT)), z))
    both = ca.Function("both", [q, z], [out, ca.jacobian(out, z)])
    value, jacobian = both(p, np.zeros(2))
    assert shared.integrations == {"shared": 1, "other": 0}
    _, reference = casadi_jacobian(p, WRT)
    np.testing.assert_allclose(np.asarray(jacobian), reference, rtol=1e-12,
                               atol=1e-12 * np.abs(reference).max())
    # A direction outside the kept parameters is integrated, and right: 26 directions at once
    # against one, measured 1.7e-9 of the column's largest entry apart (the sensitivities take
    # part in the corrector's convergence test, so the iterations differ).
    full = ca.Function("full", [q], [ca.jacobian(shared(q), q)])(p)
    assert shared.integrations == {"shared": 1, "other": 1}
    _, speed = casadi_jacobian(p, ("speed",))
    np.testing.assert_allclose(np.asarray(full)[:, [trajectory.parameter_index("speed")]],
                               speed, rtol=0, atol=1e-8 * np.abs(speed).max())


def test_compensation_integrates_once_per_iterate(paper_case):
    case = paper_case.with_entry(misalignment_orientation=0.7)
    settings = targeting.compensation.case_targeting_settings(case)
    shared = sensitivities.shared_sensitivity_impact("flat", "us76", settings.integrator,
                                                     settings.variables)
    before = dict(shared.integrations)
    result = targeting.compensate(case)
    solver = targeting.compensation_solver("flat", "us76", settings.integrator,
                                           settings.variables, False)
    stats = solver.stats()
    passes = shared.integrations["shared"] - before["shared"]
    # IPOPT evaluated the constraints and their Jacobian at each iterate; each pair cost one
    # pass (measured: 2 iterations, 3 evaluations of each, 3 passes).
    assert stats["n_call_nlp_jac_g"] == stats["n_call_nlp_g"]
    assert passes == stats["n_call_nlp_g"] == result.solver.iterations + 1
    assert shared.integrations["other"] == before["other"]
    assert result.residual_miss < 1e-3
