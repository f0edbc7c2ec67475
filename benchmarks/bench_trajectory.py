"""Benchmark: one paper-case trajectory to impact, rvcomp's integrators against scipy's.

Both sides run in this process, on the same equations (rvcomp's CasADi model;
an independent numpy right-hand side for scipy, ``trajectory_numpy.py``) and
the same atmosphere table.

Matched accuracy: the reference impact point is rvcomp's BDF integrator at
rtol = atol = 1e-11 (an independent check of it: scipy's DOP853 at 1e-10
lands within 1e-6 m). For each method the loosest tolerance from 1e-6 to 1e-11
whose impact point is within ``TARGET_M`` (1 mm) of the reference is chosen,
and the method is timed there (best of several runs, model build excluded).

scipy's rows call a Python right-hand side, so they show what a user of
``solve_ivp`` with numpy code gets, not a floor: the compiled floor (the same
equations in numba with an adaptive DOP853) is ``bench_floor.py``.

Run: ``python benchmarks/bench_trajectory.py`` (prints Markdown tables).
"""

from __future__ import annotations

import pathlib
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

import rvcomp
from rvcomp.models import trajectory as tr
from rvcomp.models.integration import IMPACT_INTEGRATOR, REFERENCE_INTEGRATOR, IntegratorSettings

sys.path.insert(0, str(pathlib.Path(__file__).parent))
from trajectory_numpy import make_problem  # noqa: E402

TARGET_M = 1e-3
TOLERANCES = [10.0**-k for k in range(6, 12)]


def best_time(func, repeats=5):
    func()
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        func()
        best = min(best, time.perf_counter() - t0)
    return best


def rvcomp_integrator(settings):
    model = tr.trajectory_model("flat", "us76")
    integrator = tr.trajectory_integrator("flat", "us76", settings, 2)
    return model, integrator


def rvcomp_impact(case, settings):
    p = tr.trajectory_parameters(case)
    model, integrator = rvcomp_integrator(settings)
    x0 = np.array(model.entry_state(p)).ravel() / tr.STATE_SCALE

    def run():
        xf = np.array(integrator(x0=x0, p=p)["xf"]).ravel() * tr.STATE_SCALE
        return np.array(model.ground_point(xf, p)).ravel()
    return run, integrator


def scipy_impact(case, method, tol):
    rhs, y0, impact = make_problem(case)

    def run():
        sol = solve_ivp(rhs, (0.0, 1e3), y0, method=method, rtol=tol, atol=tol, events=impact)
        return sol.y_events[0][0][:2], sol.nfev
    return run


def main():
    case = rvcomp.paper_case()
    ref = np.array(tr.impact_function("flat", "us76", REFERENCE_INTEGRATOR)(
        tr.trajectory_parameters(case))[0]).ravel()
    rows = []
    for jit in (False, True):
        chosen = None
        for tol in TOLERANCES:
            settings = IntegratorSettings(rtol=tol, atol=tol, jit=jit)
            run, integrator = rvcomp_impact(case, settings)
            if np.max(np.abs(run() - ref)) <= TARGET_M:
                chosen = (tol, settings, run, integrator)
                break
        tol, settings, run, integrator = chosen
        seconds = best_time(run)
        nfevals = integrator.stats()["nfevals"]
        rows.append((f"rvcomp CVODES Adams{' + JIT' if jit else ''}", tol,
                     np.max(np.abs(run() - ref)), seconds, nfevals))
    for method in ("DOP853", "LSODA"):
        for tol in TOLERANCES:
            run = scipy_impact(case, method, tol)
            point, nfev = run()
            if np.max(np.abs(point - ref)) <= TARGET_M:
                break
        seconds = best_time(run, repeats=2)
        rows.append((f"scipy solve_ivp {method}", tol, np.max(np.abs(point - ref)), seconds,
                     nfev))
    impact = tr.impact_function("flat", "us76", IMPACT_INTEGRATOR)
    p = tr.trajectory_parameters(case)
    point = np.array(impact(p)[0]).ravel()
    rows.insert(0, ("rvcomp default (compiled DOP853, impact_point)", IMPACT_INTEGRATOR.rtol,
                    np.max(np.abs(point - ref)), best_time(lambda: impact(p)), "-"))
    base = rows[0][3]
    print(f"Paper case, entry to impact (flat Earth), impact point matched to "
          f"{TARGET_M * 1e3:g} mm\n")
    print("| method | tolerance | impact error [m] | time [ms] | RHS evaluations | time / rvcomp |")
    print("|---|---|---|---|---|---|")
    for name, tol, err, seconds, nfev in rows:
        print(f"| {name} | {tol:.0e} | {err:.1e} | {seconds * 1e3:.2f} | {nfev} | "
              f"{seconds / base:.2f} |")


if __name__ == "__main__":
    main()
