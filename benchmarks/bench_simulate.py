"""Benchmark: ``simulate(paper_case())`` against its own integration; rvcomp against scipy.

Goal 4 of issue 14: ``rvcomp.simulate(paper_case())`` at most 1.3 times its
integration call (the cached CVODES integrator on ready inputs). Both are
timed in one process, taking turns, with medians and spreads; ``simulate`` is
timed twice: as a repeated call (its deflection band remembered from the
first) and with the remembered bands cleared before each call (what the
first simulation of a case costs).

Then the paper case to 30 km, rvcomp (CasADi CVODES) against scipy's
solve_ivp, both sides in the same process. Accuracy is matched: for each method the
loosest tolerance (from 1e-6 down to 1e-12) whose final transverse velocity
is within ``TARGET`` of a tight reference (rvcomp at 1e-13) is chosen, and the
method is timed at that tolerance (best of several repeats, build excluded).

Run: ``python benchmarks/bench_simulate.py [--goal4]`` (prints Markdown tables; ``--goal4``
only the first).
"""

from __future__ import annotations

import os
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp
from straight_path_numpy import make_rhs

import rvcomp
from rvcomp import simulation
from rvcomp.models import parameters, straight_path
from rvcomp.theory import case as theory_case

#: Required agreement of the final V = v + i w with the reference [m/s].
TARGET = 1e-5
TOLERANCES = [10.0**-k for k in range(6, 13)]


def best_time(func, repeats: int = 7) -> float:
    func()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        func()
        times.append(time.perf_counter() - t0)
    return min(times)


def rvcomp_run(case, tol, points):
    return rvcomp.simulate(case, rtol=tol, atol=tol, output_points=points)


def scipy_run(case, method, tol):
    rhs, y0 = make_rhs(case)
    stop = case.simulation.stop_altitude

    def reached(t, y):
        return y[0] - stop
    reached.terminal = True
    sol = solve_ivp(rhs, (0.0, 1e3), y0, method=method, rtol=tol, atol=tol, events=reached)
    return sol


def goal4(repeats: int = 40) -> None:
    """simulate(paper_case()) against its integration call, interleaved (goal 4)."""
    case = rvcomp.paper_case()
    opts = case.simulation
    kind = parameters.atmosphere_kind(case.atmosphere)
    integrator = straight_path.straight_path_integrator(opts.formulation, kind,
                                                        opts.output_points, opts.rtol,
                                                        opts.atol, opts.max_steps)
    scale = straight_path.straight_path_model(opts.formulation, kind).state_scale
    x0 = simulation.initial_state(case, opts.formulation) / scale
    p = parameters.case_parameters(case)

    def cold():
        theory_case._BAND_MEMO.clear()
        rvcomp.simulate(case)

    methods = {"integration call": lambda: integrator(x0=x0, p=p),
               "simulate(case), repeated": lambda: rvcomp.simulate(case),
               "simulate(case), band not remembered": cold}
    for f in methods.values():
        f()
    times = {name: [] for name in methods}
    load = os.getloadavg()
    for r in range(repeats):
        names = list(methods)
        names = names[r % 3:] + names[:r % 3]
        for name in names:
            t0 = time.perf_counter()
            methods[name]()
            times[name].append(time.perf_counter() - t0)
    base = np.median(times["integration call"])
    print(f"simulate(paper_case()) against its integration call, {repeats} rounds "
          "interleaved\n")
    print("| call | median [ms] | IQR [ms] | min–max [ms] | / integration |")
    print("|---|---|---|---|---|")
    for name, t in times.items():
        q1, med, q3 = np.percentile(t, [25, 50, 75])
        print(f"| {name} | {med * 1e3:.2f} | {q1 * 1e3:.2f}–{q3 * 1e3:.2f} | "
              f"{min(t) * 1e3:.2f}–{max(t) * 1e3:.2f} | {med / base:.2f} |")
    after = os.getloadavg()
    print(f"\n- load average before {load[0]:.2f}, {load[1]:.2f}, {load[2]:.2f}; after "
          f"{after[0]:.2f}, {after[1]:.2f}, {after[2]:.2f}\n")


def main():
    goal4()
    if "--goal4" in sys.argv[1:]:
        return
    case = rvcomp.paper_case().with_simulation(stop_altitude=30e3)
    ref = rvcomp_run(case, 1e-13, 2)
    v_ref = complex(ref.v[-1], ref.w[-1])
    rows = []

    def pick(error_of):
        for tol in TOLERANCES:
            if error_of(tol) <= TARGET:
                return tol
        return TOLERANCES[-1]

    for points in (2, 4001):
        def final_error(t, points=points):
            r = rvcomp_run(case, t, points)
            return abs(complex(r.v[-1], r.w[-1]) - v_ref)
        tol = pick(final_error)
        rows.append((f"rvcomp CVODES ({points} outputs)", tol, final_error(tol),
                     best_time(lambda tol=tol, points=points: rvcomp_run(case, tol, points))))
    for method in ("DOP853", "LSODA", "RK45"):
        def err_of(t, method=method):
            s = scipy_run(case, method, t)
            y = s.y_events[0][0]
            return abs(complex(y[6], y[7]) - v_ref)
        tol = pick(err_of)
        rows.append((f"scipy solve_ivp {method}", tol, err_of(tol),
                     best_time(lambda method=method, tol=tol: scipy_run(case, method, tol),
                               repeats=3)))
    base = rows[0][3]
    print(f"paper case to 30 km, final V matched to {TARGET:g} m/s of the reference\n")
    print("| method | tolerance | error of final V [m/s] | time [ms] | time / rvcomp |")
    print("|---|---|---|---|---|")
    for name, tol, err, t in rows:
        print(f"| {name} | {tol:.0e} | {err:.1e} | {t * 1e3:.2f} | {t / base:.1f} |")


if __name__ == "__main__":
    main()
