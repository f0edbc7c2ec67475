"""The correction model meets the issue's goal on the paper's case, and a coarse grid fails it.

The goal: over θ0 0-20 deg and every plane, the model's largest residual miss is under 1 % of
the uncompensated miss, with at most about 100 exact solves. The residual is measured by
re-simulating the corrected misaligned entry (DOP853), independently of the NLP and the fit.
"""

import casadi as ca
import numpy as np
import pytest

import rvcomp
from rvcomp import targeting
from rvcomp.simulation.trajectory import miss

PAPER_GRID = ["angle_of_attack=0:20 deg:5", "misalignment_orientation=0:360 deg:13"]
COARSE_GRID = ["angle_of_attack=0:20 deg:3", "misalignment_orientation=0:360 deg:7"]
GOAL = 0.01


@pytest.fixture(scope="module")
def case():
    return rvcomp.paper_case()


@pytest.fixture(scope="module")
def paper_table(case):
    """65 exact solves (about 10 s on 2 shared cores)."""
    return targeting.correction_table(case, PAPER_GRID)


def test_paper_grid_meets_the_goal(case, paper_table):
    model = targeting.correction_model(paper_table)
    assert targeting.harmonic_degree(paper_table) == 5
    check = targeting.validate_correction_model(case, model, paper_table, samples=200, seed=1)
    assert paper_table["solver_status"].size <= 100
    # Measured: max 1.3e-5 m, RMS 4.4e-6 m, at most 1.9e-6 of the uncompensated miss (the
    # exact solves' own residuals are ~3e-6 m). The goal is 1 %; the bound here is 1e-4, which
    # a model of one degree less (4: 3.9e-4) already fails.
    assert check.max_fraction_of_uncompensated < 1e-4
    assert check.max_residual_m < 1e-4
    assert check.samples == 200 and check.rms_residual_m <= check.p95_residual_m * 2
    assert set(check.to_dict()) >= {"samples", "max_residual_m", "rms_residual_m",
                                    "p95_residual_m", "max_fraction_of_uncompensated"}


def test_bspline_model_meets_the_goal_less_well(case, paper_table):
    model = targeting.correction_model(paper_table, "bspline")
    check = targeting.validate_correction_model(case, model, paper_table, samples=100, seed=2)
    # Measured at 200 points: max 0.046 m, 0.28 % of the uncompensated miss.
    assert 1e-4 < check.max_fraction_of_uncompensated < GOAL


def test_a_coarse_grid_fails_the_goal(case):
    table = targeting.correction_table(case, COARSE_GRID)
    model = targeting.correction_model(table)
    check = targeting.validate_correction_model(case, model, table, samples=100, seed=1)
    # Measured: 6.3 % (21 solves, degree 2).
    assert check.max_fraction_of_uncompensated > GOAL


def test_a_zero_model_leaves_the_whole_miss(case, paper_table):
    """The validation measures the miss itself: no correction leaves a residual = the miss."""
    inputs = [ca.SX.sym(f"x{i}") for i in range(2)]
    zero = ca.Function("zero", inputs, [0 * inputs[0]] * 4)
    check = targeting.validate_correction_model(case, zero, paper_table, samples=8, seed=3)
    np.testing.assert_allclose(check.residuals, check.uncompensated, rtol=1e-12)
    direct = miss(
        case.with_entry(angle_of_attack=check.points[0, 0],
                        misalignment_orientation=check.points[0, 1]),
        settings=targeting.case_targeting_settings(case).reference_integrator)
    assert check.uncompensated[0] == pytest.approx(direct.magnitude, rel=1e-12)


def test_the_model_is_a_vectorised_differentiable_casadi_function(paper_table):
    model = targeting.correction_model(paper_table)
    assert isinstance(model, ca.Function)
    assert model.n_in() == 2 and model.name_out() == targeting.model_outputs(paper_table)
    theta, plane = np.array([0.1, 0.2, 0.3]), np.array([0.5, 2.0, 4.0])
    mapped = np.vstack([np.asarray(v).ravel() for v in model.map(3)(theta, plane)])
    single = np.array([[float(v) for v in model(t, p)] for t, p in zip(theta, plane,
                                                                      strict=True)]).T
    np.testing.assert_allclose(mapped, single, rtol=1e-14)
    # The Jacobian against central differences of the model (step 1e-6 rad: truncation
    # ~1e-12 relative).
    x = ca.SX.sym("x", 2)
    jacobian = ca.Function("j", [x], [ca.jacobian(ca.vertcat(*model(x[0], x[1])), x)])
    analytic = np.asarray(jacobian([0.2, 1.0]))
    h = 1e-6
    numeric = np.column_stack([
        (np.array([float(v) for v in model(*(np.array([0.2, 1.0]) + h * e))])
         - np.array([float(v) for v in model(*(np.array([0.2, 1.0]) - h * e))])) / (2 * h)
        for e in np.eye(2)])
    np.testing.assert_allclose(analytic, numeric, rtol=1e-6, atol=1e-9)


def test_the_table_corrections_follow_the_deflection(paper_table):
    """The correction turns once with the plane: its first harmonic dominates (Eq. 27)."""
    heading = paper_table["delta_heading"].values[-1, :-1]  # θ0 = 20 deg, 12 planes
    spectrum = np.abs(np.fft.rfft(heading))
    assert spectrum[1] > 5 * max(spectrum[0], *spectrum[2:])


def test_a_plane_axis_alone_gets_a_periodic_basis(case):
    """θ0 fixed at the case's 20 deg, 8 planes: harmonics in ψ0 up to the third."""
    table = targeting.correction_table(case, ["misalignment_orientation=0:360 deg:9"])
    assert targeting.harmonic_degree(table) == 3
    model = targeting.correction_model(table)
    check = targeting.validate_correction_model(case, model, table, samples=30, seed=1)
    # Measured at 50 points: 7e-8 of the miss, 1.3e-6 m.
    assert check.max_fraction_of_uncompensated < 1e-5
    # Periodic: the same correction at 0 and 360 deg, to rounding.
    np.testing.assert_allclose([float(v) for v in model(0.0)],
                               [float(v) for v in model(2 * np.pi)], rtol=1e-12, atol=1e-15)


@pytest.mark.slow
def test_a_third_axis_gets_legendre_polynomials(case):
    """θ0 x ψ0 x roll rate, 108 solves: the harmonic model meets the goal, the bspline not."""
    table = targeting.correction_table(case, ["angle_of_attack=0:20 deg:4",
                                              "misalignment_orientation=0:360 deg:9",
                                              "roll_rate=1.5:2.5 rev/s:3"], workers=2)
    assert targeting.harmonic_degree(table) == 3
    model = targeting.correction_model(table)
    assert model.n_in() == 3
    check = targeting.validate_correction_model(case, model, table, samples=100, seed=1)
    # Measured: 0.16 % (0.019 m) for the harmonic model, 1.5 % (0.28 m) for the bspline.
    assert check.max_fraction_of_uncompensated < GOAL
    spline = targeting.correction_model(table, "bspline")
    assert targeting.validate_correction_model(
        case, spline, table, samples=100, seed=1).max_fraction_of_uncompensated > GOAL
