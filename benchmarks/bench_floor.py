"""Benchmark: rvcomp against the compiled floor (issue 14), in one process, interleaved.

The floor is :mod:`floor_numba`: rvcomp's 3-D trajectory equations in numba,
integrated over the altitude drop by an adaptive DOP853 at the loosest
tolerance that keeps the impact within 1 mm of its own rtol = atol = 1e-13
solution. Measured here, each call timed alone and the methods taking turns
(round-robin, the order rotating every round) so that a change in the load
hits all of them alike:

(a) the floor, one paper-case trajectory to impact: ``floor_impact(case)``
    (the parameter vector built from the case, as rvcomp does) and the compiled
    call on a ready parameter vector;
(b) rvcomp's public ``rvcomp.simulation.trajectory.impact_point(case)`` at its
    default settings (CVODES Adams, rtol = atol = 1e-10);
(c) rvcomp's cached CVODES integrator called directly on ready inputs, which
    separates the Python and CasADi call overhead from the integration;
(d) a Monte Carlo-like batch (θ_0 Rayleigh with scale 3 deg, plane uniform,
    seed 2026, the rest the paper case) by the floor's serial compiled loop on
    one core, beside ``impact_points`` of rvcomp (the engine of its Monte
    Carlo, with the Monte Carlo integrator, Adams rtol = atol = 1e-7) on one
    and two threads.

Every timing is reported as its median and spread (quartiles, min and max);
the ratios are of medians. Accuracies: every impact against rvcomp's tight
reference (BDF, rtol = atol = 1e-11) and the floor's against its own tight
solution. The load average before and after and each method's CPU time over
its wall time (below 1 when the process waited for a core) say how quiet the
machine was.

Run: ``python benchmarks/bench_floor.py [--repeats N] [--batch N] [--json FILE]``
(prints Markdown; writes the numbers as JSON, by default ``benchmarks/bench_floor.json``).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import pathlib
import platform
import sys
import time

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

started_import = time.perf_counter()
import floor_numba as fl  # noqa: E402

import rvcomp  # noqa: E402
from rvcomp import studies  # noqa: E402
from rvcomp.models import integration  # noqa: E402
from rvcomp.models import trajectory as tr  # noqa: E402
from rvcomp.simulation import trajectory as sim  # noqa: E402

IMPORT_SECONDS = time.perf_counter() - started_import
SEED = 2026
RAYLEIGH_SCALE = math.radians(3.0)


def spread(times) -> dict:
    """Median, quartiles, min and max of a list of seconds."""
    t = np.asarray(times, dtype=float)
    q1, median, q3 = np.percentile(t, [25, 50, 75])
    return {"median_s": float(median), "q1_s": float(q1), "q3_s": float(q3),
            "min_s": float(t.min()), "max_s": float(t.max()), "repeats": int(t.size)}


def interleaved(methods: dict, repeats: int) -> dict:
    """Time each callable once per round, rotating their order; wall and CPU per call."""
    names = list(methods)
    for name in names:  # one untimed call each: caches, first-touch allocations
        methods[name]()
    wall = {name: [] for name in names}
    cpu = {name: [] for name in names}
    for r in range(repeats):
        shift = r % len(names)
        for name in names[shift:] + names[:shift]:
            c0, t0 = time.process_time(), time.perf_counter()
            methods[name]()
            t1, c1 = time.perf_counter(), time.process_time()
            wall[name].append(t1 - t0)
            cpu[name].append(c1 - c0)
    return {name: {**spread(wall[name]),
                   "cpu_over_wall": float(np.sum(cpu[name]) / np.sum(wall[name]))}
            for name in names}


def distance(a, b) -> float:
    return float(math.hypot(a[0] - b[0], a[1] - b[1]))


def one_trajectory(case, repeats: int) -> dict:
    """(a), (b), (c): one paper-case trajectory to impact."""
    settings = integration.DEFAULT_INTEGRATOR
    p = tr.trajectory_parameters(case)
    model = tr.trajectory_model("flat", "us76")
    integrator = tr.trajectory_integrator("flat", "us76", settings, 2)
    impact = tr.impact_function("flat", "us76", settings)
    x0 = np.asarray(model.entry_state(p), dtype=float).ravel() / tr.STATE_SCALE
    out = np.empty(6)
    methods = {
        "floor_impact(case)": lambda: fl.floor_impact(case),
        "floor compiled call": lambda: fl.impact_from_parameters(p, out=out),
        "rvcomp impact_point(case)": lambda: sim.impact_point(case),
        "rvcomp impact_function(p)": lambda: impact(p),
        "rvcomp CVODES integrator": lambda: integrator(x0=x0, p=p),
    }
    timings = interleaved(methods, repeats)

    reference = sim.impact_point(case, settings=integration.REFERENCE_INTEGRATOR).vector
    floor = fl.floor_impact(case, details=True)
    floor_tight = fl.floor_impact(case, fl.TIGHT_TOLERANCE, fl.TIGHT_TOLERANCE)
    public = sim.impact_point(case).vector
    xf = np.asarray(integrator(x0=x0, p=p)["xf"], dtype=float).ravel() * tr.STATE_SCALE
    direct = np.asarray(model.ground_point(xf, p), dtype=float).ravel()
    cvodes = integrator.stats()
    a = timings["floor_impact(case)"]["median_s"]
    return {
        "timings": timings,
        "ratios": {"b_over_a": timings["rvcomp impact_point(case)"]["median_s"] / a,
                   "c_over_a": timings["rvcomp CVODES integrator"]["median_s"] / a,
                   "b_over_a_compiled_call": timings["rvcomp impact_point(case)"]["median_s"]
                   / timings["floor compiled call"]["median_s"]},
        "accuracy_m": {
            "rvcomp_default_vs_reference": distance(public, reference),
            "rvcomp_integrator_direct_vs_public": distance(direct, public),
            "floor_vs_reference": distance(floor, reference),
            "floor_vs_own_tight": distance(floor, floor_tight),
            "floor_tight_vs_reference": distance(floor_tight, reference),
        },
        "work": {
            "floor_rhs_evaluations": floor[3], "floor_steps": floor[4],
            "floor_rtol": fl.DEFAULT_RTOL, "floor_atol": fl.DEFAULT_ATOL,
            "floor_ns_per_rhs_evaluation_incl_integrator":
                timings["floor compiled call"]["median_s"] / floor[3] * 1e9,
            "rvcomp_settings": {"method": settings.method, "rtol": settings.rtol,
                                "atol": settings.atol, "jit": settings.jit},
            "rvcomp_rhs_evaluations": int(cvodes["nfevals"]), "rvcomp_steps":
                int(cvodes["nsteps"]), "rvcomp_error_test_failures": int(cvodes["netfails"]),
            "rvcomp_ns_per_step_incl_integrator":
                timings["rvcomp CVODES integrator"]["median_s"] / cvodes["nsteps"] * 1e9,
            # CasADi's own clock around the right-hand side calls (last call).
            "rvcomp_rhs_s": float(cvodes["t_wall_daeF"]),
            "rvcomp_ns_per_rhs_evaluation": cvodes["t_wall_daeF"] / cvodes["nfevals"] * 1e9,
            "rvcomp_ns_per_step_outside_rhs":
                (timings["rvcomp CVODES integrator"]["median_s"] - cvodes["t_wall_daeF"])
                / cvodes["nsteps"] * 1e9,
        },
        "impact_m": {"reference": list(map(float, reference)), "floor": [floor[0], floor[1]]},
    }


def monte_carlo_rows(case, count: int) -> np.ndarray:
    """Parameter rows of the paper case with θ_0 Rayleigh(3 deg) and a uniform plane."""
    rng = np.random.default_rng(SEED)
    rows = np.repeat(tr.trajectory_parameters(case)[None, :], count, axis=0)
    rows[:, tr.parameter_index("angle_of_attack")] = rng.rayleigh(RAYLEIGH_SCALE, count)
    rows[:, tr.parameter_index("misalignment_orientation")] = rng.uniform(0, 2 * math.pi, count)
    return rows


def batch(case, count: int, repeats: int) -> dict:
    """(d): the floor's compiled loop and rvcomp's impact_points over the same rows."""
    rows = monte_carlo_rows(case, count)
    settings = studies.monte_carlo_integrator()
    for workers in (1, 2):  # build the mapped Functions outside the timing
        tr.mapped_impact_function("flat", "us76", settings, count, workers)
    results = {}
    methods = {
        "floor loop (1 core)": lambda: results.__setitem__("floor", fl.floor_impacts(rows)),
        "rvcomp impact_points, 1 thread": lambda: results.__setitem__(
            "rvcomp1", sim.impact_points(rows, settings=settings, workers=1)),
        "rvcomp impact_points, 2 threads": lambda: results.__setitem__(
            "rvcomp2", sim.impact_points(rows, settings=settings, workers=2)),
    }
    timings = interleaved(methods, repeats)
    for t in timings.values():
        t["trajectories_per_s"] = count / t["median_s"]
    floor = results["floor"]
    tight = fl.floor_impacts(rows, fl.TIGHT_TOLERANCE, fl.TIGHT_TOLERANCE)
    rv = results["rvcomp2"]["impact"]
    floor_s = timings["floor loop (1 core)"]["median_s"]
    return {
        "count": count, "seed": SEED, "theta0_rayleigh_scale_deg": 3.0,
        "rvcomp_settings": {"method": settings.method, "rtol": settings.rtol,
                            "atol": settings.atol},
        "timings": timings,
        "ratios": {name: t["median_s"] / floor_s for name, t in timings.items()},
        "all_ok": bool(np.all(floor[:, 5] == fl.OK)),
        "floor_rhs_evaluations_mean": float(floor[:, 3].mean()),
        "accuracy_m": {
            "floor_vs_own_tight_max": float(np.max(np.hypot(*(floor[:, :2] - tight[:, :2]).T))),
            "rvcomp_mc_integrator_vs_floor_tight_max":
                float(np.max(np.hypot(*(rv - tight[:, :2]).T))),
        },
    }


def table(one: dict, mc: dict) -> str:
    lines = ["| (one paper-case trajectory to impact) | median [ms] | IQR [ms] | min–max [ms] "
             "| CPU/wall | / floor |", "|---|---|---|---|---|---|"]
    a = one["timings"]["floor_impact(case)"]["median_s"]
    for name, t in one["timings"].items():
        lines.append(f"| {name} | {t['median_s'] * 1e3:.3f} | {t['q1_s'] * 1e3:.3f}–"
                     f"{t['q3_s'] * 1e3:.3f} | {t['min_s'] * 1e3:.3f}–{t['max_s'] * 1e3:.3f} | "
                     f"{t['cpu_over_wall']:.2f} | {t['median_s'] / a:.1f} |")
    w, acc = one["work"], one["accuracy_m"]
    lines += [
        "",
        f"- b/a = {one['ratios']['b_over_a']:.1f}, c/a = {one['ratios']['c_over_a']:.1f} "
        f"(medians; a = `floor_impact(case)`)",
        f"- floor: DOP853 rtol = atol = {w['floor_rtol']:g}, {w['floor_rhs_evaluations']} RHS "
        f"evaluations, {w['floor_steps']} steps, "
        f"{w['floor_ns_per_rhs_evaluation_incl_integrator']:.0f} ns per evaluation "
        f"(integrator included); impact {acc['floor_vs_own_tight'] * 1e3:.3f} mm from its own "
        f"1e-13 solution, {acc['floor_vs_reference'] * 1e3:.3f} mm from rvcomp's reference",
        f"- rvcomp default (CVODES {w['rvcomp_settings']['method']}, rtol = atol = "
        f"{w['rvcomp_settings']['rtol']:g}): {w['rvcomp_rhs_evaluations']} RHS evaluations, "
        f"{w['rvcomp_steps']} steps; impact {acc['rvcomp_default_vs_reference'] * 1e3:.4f} mm "
        f"from the reference (BDF 1e-11); in CasADi's clock "
        f"{w['rvcomp_ns_per_rhs_evaluation']:.0f} ns per RHS evaluation and "
        f"{w['rvcomp_ns_per_step_outside_rhs']:.0f} ns per step outside the RHS",
        f"- floor 1e-13 against rvcomp's reference: {acc['floor_tight_vs_reference']:.1e} m",
        "",
        f"| (batch of {mc['count']}: θ₀ Rayleigh 3°, plane uniform, seed {mc['seed']}) "
        "| median [s] | min–max [s] | CPU/wall | trajectories/s | / floor |",
        "|---|---|---|---|---|---|"]
    for name, t in mc["timings"].items():
        lines.append(f"| {name} | {t['median_s']:.3f} | {t['min_s']:.3f}–{t['max_s']:.3f} | "
                     f"{t['cpu_over_wall']:.2f} | {t['trajectories_per_s']:.0f} | "
                     f"{mc['ratios'][name]:.1f} |")
    lines += ["", f"- rvcomp's batch with its Monte Carlo integrator (Adams "
              f"{mc['rvcomp_settings']['rtol']:g}): at most "
              f"{mc['accuracy_m']['rvcomp_mc_integrator_vs_floor_tight_max'] * 1e3:.3f} mm from "
              f"the floor's 1e-13 impacts; the floor at its setting at most "
              f"{mc['accuracy_m']['floor_vs_own_tight_max'] * 1e3:.3f} mm; all floor paths ok: "
              f"{mc['all_ok']}"]
    return "\n".join(lines)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=31,
                        help="timed calls of each one-trajectory method (>= 15)")
    parser.add_argument("--batch", type=int, default=1000, help="trajectories in the batch")
    parser.add_argument("--batch-repeats", type=int, default=3, help="timed batches of each")
    parser.add_argument("--json", default=str(HERE / "bench_floor.json"),
                        help="where to write the numbers")
    args = parser.parse_args(argv)
    if args.repeats < 15:
        parser.error("--repeats must be at least 15")
    load_before = os.getloadavg()
    compile_seconds = fl.warm_up()
    case = rvcomp.paper_case()
    sim.impact_point(case)  # build rvcomp's models and integrators outside the timing
    one = one_trajectory(case, args.repeats)
    mc = batch(case, args.batch, args.batch_repeats)
    load_after = os.getloadavg()
    import casadi
    import numba
    result = {
        "machine": {"platform": platform.platform(), "cpus": os.cpu_count(),
                    "python": platform.python_version(), "numba": numba.__version__,
                    "casadi": casadi.__version__, "numpy": np.__version__,
                    "load_average_before": list(load_before),
                    "load_average_after": list(load_after)},
        "floor_import_s": IMPORT_SECONDS, "floor_compile_or_cache_load_s": compile_seconds,
        "floor_cache": str(fl.CACHE_DIR),
        "one_trajectory": one, "batch": mc,
    }
    pathlib.Path(args.json).write_text(json.dumps(result, indent=2))
    print("rvcomp against the compiled floor (numba DOP853 of the same equations), paper case, "
          "flat Earth, one process, interleaved\n")
    print(table(one, mc))
    print(f"\n- load average (1, 5, 15 min) before {', '.join(f'{x:.2f}' for x in load_before)}"
          f", after {', '.join(f'{x:.2f}' for x in load_after)}; {os.cpu_count()} cores")
    print(f"- floor: import {IMPORT_SECONDS:.2f} s (rvcomp included), compile or cache load "
          f"{compile_seconds:.2f} s (cache {fl.CACHE_DIR})")
    print(f"- numbers: {args.json}")


if __name__ == "__main__":
    main()
