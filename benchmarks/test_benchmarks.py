"""pytest-benchmark suite: ``pytest benchmarks/ --benchmark-only`` (needs the ``bench`` extra).

The same operations as the ``bench_*.py`` scripts, timed by pytest-benchmark's
calibrated rounds; each group has a baseline run in the same process so that
the report's ratios (``--benchmark-compare`` or the ``ops`` column) are
meaningful on any machine.
"""

import pathlib
import sys

import numpy as np
import pytest

import rvcomp
from rvcomp import targeting
from rvcomp.models import trajectory as tr
from rvcomp.models.integration import IntegratorSettings

sys.path.insert(0, str(pathlib.Path(__file__).parent))

pytest.importorskip("pytest_benchmark")


@pytest.fixture(scope="module")
def case():
    return rvcomp.paper_case()


@pytest.mark.benchmark(group="straight path to 30 km")
def test_simulate_rvcomp(benchmark, case):
    c = case.with_simulation(stop_altitude=30e3)
    benchmark(rvcomp.simulate, c)


@pytest.mark.benchmark(group="straight path to 30 km")
def test_simulate_scipy_dop853(benchmark, case):
    from scipy.integrate import solve_ivp
    from straight_path_numpy import make_rhs
    c = case.with_simulation(stop_altitude=30e3)
    rhs, y0 = make_rhs(c)

    def reached(t, y):
        return y[0] - 30e3
    reached.terminal = True
    benchmark.pedantic(solve_ivp, args=(rhs, (0.0, 1e3), y0), kwargs=dict(
        method="DOP853", rtol=1e-8, atol=1e-8, events=reached), rounds=3)


@pytest.mark.benchmark(group="trajectory to impact")
@pytest.mark.parametrize("jit", [False, True])
def test_impact_rvcomp(benchmark, case, jit):
    settings = IntegratorSettings(rtol=1e-8, atol=1e-8, jit=jit)
    f = tr.impact_function("flat", "us76", settings)
    p = tr.trajectory_parameters(case)
    f(p)
    benchmark(f, p)


@pytest.mark.benchmark(group="trajectory to impact")
def test_impact_scipy_dop853(benchmark, case):
    from scipy.integrate import solve_ivp
    from trajectory_numpy import make_problem
    rhs, y0, impact = make_problem(case)
    benchmark.pedantic(solve_ivp, args=(rhs, (0.0, 1e3), y0), kwargs=dict(
        method="DOP853", rtol=1e-8, atol=1e-8, events=impact), rounds=2)


@pytest.mark.benchmark(group="compensation NLP")
def test_compensate_once_built(benchmark, case):
    targeting.compensate(case)
    result = benchmark(targeting.compensate, case)
    assert result.residual_miss < 0.01
    assert np.isfinite(result.solver.wall_time)
