"""Benchmark: where rvcomp's speed comes from, lever by lever, in one process, interleaved.

Measured, every variant timed alone and the variants taking turns (round-robin,
the order rotating every round) so that a change in the machine's load hits
them alike; each timing is reported as its median, quartiles and extremes:

(a) ``rvcomp.simulation.trajectory.impact_point(paper_case)`` at its default
    settings (compiled DOP853, rtol = atol = 1e-7) against the same call with
    the settings before issue 14 (CVODES Adams, 1e-10, CasADi's virtual
    machine, the 2001-knot B-spline of ln ρ), and the steps in between: the
    O(1) density lookup, the compiled CVODES functions, Adams at 1e-8 (the
    loosest CVODES tolerance within 1 mm over the variations), and the
    uncompiled fallback of DOP853 (Adams at 1e-8 on the virtual machine).
    Each with its error against a tight solution (BDF, 1e-12) and the
    right-hand-side evaluations it needed.
(b) One right-hand-side evaluation: the virtual machine with the B-spline and
    with the lookup, and the compiled code (1,000 states through one
    ``Function.map`` call, compiled as a loop for the compiled code).
(c) ``targeting.compensate(paper_case)`` once built: wall time, IPOPT
    iterations, integrations with sensitivities (counted) and without (four by
    construction: the uncompensated miss and the two re-simulations), beside
    one trajectory with forward sensitivities in the NLP's two directions.
(d) A Monte Carlo-like batch (θ_0 Rayleigh with scale 3 deg, plane uniform,
    seed 2026, the rest the paper case) through ``mapped_impact_function``:
    ``Function.map`` serial against threaded on 2 workers.
(e) The first run ever: a fresh process with an empty cache folder compiles
    the models; the same in a second process that finds them.

The load average before and after, and CPU time over wall time per section
(below 1 when the process waited for a core), say how quiet the machine was.

Run: ``python benchmarks/bench_speed.py [--repeats N] [--batch N] [--json FILE]``.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import pathlib
import subprocess
import sys
import tempfile
import time

import casadi as ca
import numpy as np

import rvcomp
from rvcomp import targeting
from rvcomp.case import atmosphere as atmosphere_module
from rvcomp.models import jit, sensitivities
from rvcomp.models import trajectory as tr
from rvcomp.models.integration import (
    DEFAULT_INTEGRATOR,
    IMPACT_INTEGRATOR,
    IntegratorSettings,
    call_cvodes,
)
from rvcomp.simulation import trajectory as st

SEED = 2026
RAYLEIGH_SCALE = math.radians(3.0)
TIGHT = IntegratorSettings(method="bdf", rtol=1e-12, atol=1e-12, jit=False)
VM_ADAMS_1E10 = IntegratorSettings(method="adams", rtol=1e-10, atol=1e-10, jit=False)


# --- timing ----------------------------------------------------------------------------------

def spread(samples) -> dict:
    """Median, quartiles and extremes of timings [s]."""
    a = np.asarray(samples, dtype=float)
    return {"median": float(np.median(a)), "q1": float(np.percentile(a, 25)),
            "q3": float(np.percentile(a, 75)), "min": float(a.min()), "max": float(a.max()),
            "n": int(a.size)}


def interleaved(variants: dict, repeats: int) -> tuple[dict, float]:
    """Time each callable ``repeats`` times, round-robin with a rotating order.

    Returns the spreads per variant and the CPU time over wall time of the whole section.
    """
    for run in variants.values():
        run()  # warm: built, compiled, loaded
    times = {name: [] for name in variants}
    names = list(variants)
    cpu0, wall0 = time.process_time(), time.perf_counter()
    for k in range(repeats):
        for name in names[k % len(names):] + names[:k % len(names)]:
            started = time.perf_counter()
            variants[name]()
            times[name].append(time.perf_counter() - started)
    cpu = (time.process_time() - cpu0) / (time.perf_counter() - wall0)
    return {name: spread(t) for name, t in times.items()}, cpu


def ms(s: dict) -> str:
    return (f"{s['median'] * 1e3:.3g} ms (IQR {s['q1'] * 1e3:.3g}-{s['q3'] * 1e3:.3g}, "
            f"{s['min'] * 1e3:.3g}-{s['max'] * 1e3:.3g})")


def load() -> str:
    return " / ".join(f"{x:.2f}" for x in os.getloadavg())


# --- the settings before issue 14 ------------------------------------------------------------

def _bspline():
    altitude, density = atmosphere_module.us76_table()
    return ca.interpolant("us76_log_density", "bspline", [altitude.tolist()],
                          np.log(density).tolist())


def _clear_model_caches():
    tr.clear_caches()


def legacy_functions():
    """The impact Function and the model of the B-spline density, built aside and kept.

    The density is swapped for CasADi's 2001-knot ``bspline`` interpolant while they are
    built, and the caches are cleared before and after, so that everything else in this
    process builds the current model.
    """
    saved = atmosphere_module._us76_log_density_spline
    _clear_model_caches()
    atmosphere_module._us76_log_density_spline = _bspline
    try:
        model = tr.trajectory_model("flat", "us76")
        impact = tr.impact_function("flat", "us76", VM_ADAMS_1E10)
    finally:
        atmosphere_module._us76_log_density_spline = saved
        _clear_model_caches()
    return impact, model


def impact_point_with(function, case):
    """What ``impact_point`` does, with a given impact Function (for the legacy model)."""
    p = tr.trajectory_parameters(case)
    out = call_cvodes(function, (p,), f"impact_point({case.name})", hint=tr.DESCENT_HINT)
    tr.check_descent(out, f"impact_point({case.name})")
    ground, tof, speed, hdot = (np.asarray(v, dtype=float).ravel() for v in out[:4])
    return st.ImpactPoint(float(ground[0]), float(ground[1]), float(tof[0]), float(speed[0]),
                          float(math.asin(min(1.0, -hdot[0] / speed[0]))))


def evaluations(settings: IntegratorSettings, p: np.ndarray, legacy_model=None) -> int:
    """Right-hand-side evaluations of one paper-case integration to impact."""
    integrator = tr.trajectory_integrator("flat", "us76", settings, 2)
    model = tr.trajectory_model("flat", "us76")
    x0 = np.asarray(model.entry_state(p), dtype=float).ravel() / tr.STATE_SCALE
    out = integrator(x0=x0, p=p)
    if "stats" in out:
        return int(np.asarray(out["stats"]).ravel()[0])
    return int(integrator.stats()["nfevals"])


# --- sections --------------------------------------------------------------------------------

def one_trajectory(case, repeats: int) -> dict:
    p = tr.trajectory_parameters(case)
    legacy_impact, _ = legacy_functions()
    reference = st.impact_point(case, settings=TIGHT).vector
    variants = {
        "default: DOP853 1e-7, compiled": (lambda: st.impact_point(case), IMPACT_INTEGRATOR),
        "CVODES Adams 1e-8, compiled": (
            lambda: st.impact_point(case, settings=IntegratorSettings(rtol=1e-8, atol=1e-8)),
            IntegratorSettings(rtol=1e-8, atol=1e-8)),
        "CVODES Adams 1e-10, compiled": (lambda: st.impact_point(case, settings=DEFAULT_INTEGRATOR),
                                         DEFAULT_INTEGRATOR),
        "CVODES Adams 1e-10, VM, lookup": (lambda: st.impact_point(case, settings=VM_ADAMS_1E10),
                                           VM_ADAMS_1E10),
        "fallback without a compiler: Adams 1e-8, VM": (
            lambda: st.impact_point(case, settings=IntegratorSettings(rtol=1e-8, atol=1e-8,
                                                                      jit=False)),
            IntegratorSettings(rtol=1e-8, atol=1e-8, jit=False)),
        "before: Adams 1e-10, VM, B-spline": (lambda: impact_point_with(legacy_impact, case),
                                              None),
    }
    before = load()
    spreads, cpu = interleaved({k: v[0] for k, v in variants.items()}, repeats)
    rows = {}
    for name, (run, settings) in variants.items():
        point = run().vector
        rows[name] = {"time": spreads[name], "error_m": float(np.hypot(*(point - reference))),
                      "rhs_evaluations": None if settings is None else evaluations(settings, p)}
    base = spreads["before: Adams 1e-10, VM, B-spline"]["median"]
    for name in rows:
        rows[name]["speedup_vs_before"] = base / rows[name]["time"]["median"]
    return {"rows": rows, "load_before": before, "load_after": load(), "cpu_over_wall": cpu}


def rhs_cost(case, repeats: int, count: int = 1000, calls: int = 10) -> dict:
    p = tr.trajectory_parameters(case)
    model = tr.trajectory_model("flat", "us76")
    _, legacy_model = legacy_functions()
    x0 = np.asarray(model.entry_state(p), dtype=float).ravel() / tr.STATE_SCALE
    X = ca.DM(np.repeat(x0[:, None], count, axis=1))
    P = ca.DM(np.repeat(p[:, None], count, axis=1))
    S = ca.DM(np.linspace(0.0, 1.0, count)[None, :])
    x, q, s = ca.SX.sym("x", 14), ca.SX.sym("p", 26), ca.SX.sym("s")
    rhs = ca.Function("bench_rhs", [x, q, s], [model.rhs(x, q, s)])
    mapped = {"VM, B-spline (before)": legacy_model.rhs.map(count, "serial"),
              "VM, lookup": model.rhs.map(count, "serial")}
    # Compiled: the generated C of the mapped Function is a loop over the columns, so no
    # CasADi call per evaluation is timed (as inside the compiled DOP853).
    loop = rhs.map(f"bench_rhs_{count}", "serial", count, [], [])
    compiled = jit.load_functions(jit.generate_source([loop], "bench_rhs"), "bench_rhs",
                                  [loop.name()])
    if compiled is not None:
        mapped["compiled, lookup"] = compiled[loop.name()]
    before = load()
    # A thousand states stay in the cache (as the one state of an integration does); each
    # sample is ten calls.
    def run(function):
        for _ in range(calls):
            function(X, P, S)

    spreads, cpu = interleaved({name: (lambda m=m: run(m)) for name, m in mapped.items()},
                               repeats)
    per = {name: {k: (v / (count * calls) if k != "n" else v) for k, v in s.items()}
           for name, s in spreads.items()}
    return {"per_evaluation": per, "load_before": before, "load_after": load(),
            "cpu_over_wall": cpu, "count": count}


def compensation(case, repeats: int) -> dict:
    settings = targeting.compensation.case_targeting_settings(case)
    shared = sensitivities.shared_sensitivity_impact(settings.earth.model, "us76",
                                                     settings.integrator, settings.variables)
    result = targeting.compensate(case)
    corrected = targeting.compensation.corrected_parameters(tr.trajectory_parameters(case),
                                                            result.correction)
    seeds = np.zeros((len(tr.TRAJECTORY_PARAMETERS), len(settings.variables)))
    for j, name in enumerate(settings.variables):
        seeds[tr.parameter_index(name), j] = 1.0
    one_pass = sensitivities.impact_sensitivity_function(settings.earth.model, "us76",
                                                         settings.integrator,
                                                         len(settings.variables))
    counts = []

    def solve():
        before = dict(shared.integrations)
        r = targeting.compensate(case)
        counts.append((r.solver.iterations,
                       shared.integrations["shared"] - before["shared"],
                       shared.integrations["other"] - before["other"]))

    before = load()
    spreads, cpu = interleaved({"compensate(paper_case)": solve,
                                "one trajectory with sensitivities (2 directions)":
                                    lambda: one_pass(corrected, seeds),
                                "one DOP853 1e-9 trajectory (verification)":
                                    lambda: st.impact_point(
                                        case, settings=settings.reference_integrator)},
                               repeats)
    iterations, shared_passes, other_passes = counts[-1]
    t_comp = spreads["compensate(paper_case)"]["median"]
    t_sens = spreads["one trajectory with sensitivities (2 directions)"]["median"]
    return {"time": spreads, "iterations": iterations,
            "integrations_with_sensitivities": shared_passes,
            "integrations_outside_the_kept_point": other_passes,
            "integrations_without_sensitivities": 4,
            "ratio_to_two_sensitivity_trajectories_per_iteration":
                t_comp / (2 * t_sens * max(iterations, 1)),
            "residual_miss_m": result.residual_miss,
            "load_before": before, "load_after": load(), "cpu_over_wall": cpu}


def batch(case, repeats: int, count: int) -> dict:
    rng = np.random.default_rng(SEED)
    rows = np.repeat(tr.trajectory_parameters(case)[None, :], count, axis=0)
    rows[:, tr.parameter_index("angle_of_attack")] = rng.rayleigh(RAYLEIGH_SCALE, count)
    rows[:, tr.parameter_index("misalignment_orientation")] = rng.uniform(0, 2 * np.pi, count)
    columns = rows.T.copy()
    serial = tr.impact_function("flat", "us76", IMPACT_INTEGRATOR).map(count, "serial")
    threaded = tr.mapped_impact_function("flat", "us76", IMPACT_INTEGRATOR, count, 2)
    before = load()
    spreads, cpu = interleaved({"serial map": lambda: serial(columns),
                                "thread map, 2 workers": lambda: threaded(columns)},
                               repeats)
    return {"time": spreads, "count": count,
            "trajectories_per_s": {k: count / v["median"] for k, v in spreads.items()},
            "load_before": before, "load_after": load(), "cpu_over_wall": cpu}


FIRST_RUN = """
import json, time
t0 = time.perf_counter()
import rvcomp
from rvcomp import targeting
from rvcomp.simulation import trajectory as st
case = rvcomp.paper_case()
t1 = time.perf_counter(); st.impact_point(case); t2 = time.perf_counter()
targeting.compensate(case); t3 = time.perf_counter()
print(json.dumps({"impact_point_s": t2 - t1, "compensate_s": t3 - t2}))
"""


def first_run() -> dict:
    with tempfile.TemporaryDirectory() as folder:
        env = dict(os.environ, RVCOMP_CACHE_DIR=folder)
        runs = []
        for _ in range(2):
            out = subprocess.run([sys.executable, "-c", FIRST_RUN], capture_output=True,
                                 text=True, check=True, env=env).stdout
            runs.append(json.loads(out.strip().splitlines()[-1]))
        libraries = sorted(p.name for p in (pathlib.Path(folder) / "jit").glob("*.so"))
    return {"empty_cache": runs[0], "filled_cache": runs[1], "libraries": libraries,
            "compile_s": {k: runs[0][k] - runs[1][k] for k in runs[0]}}


# --- report ----------------------------------------------------------------------------------

def report(results: dict) -> str:
    lines = ["## One trajectory to impact (paper case)", "",
             f"load {results['trajectory']['load_before']} -> "
             f"{results['trajectory']['load_after']}, CPU/wall "
             f"{results['trajectory']['cpu_over_wall']:.2f}", "",
             "| settings | time | error vs BDF 1e-12 [mm] | RHS evaluations | speed-up vs before |",
             "|---|---|---|---|---|"]
    for name, row in results["trajectory"]["rows"].items():
        lines.append(f"| {name} | {ms(row['time'])} | {row['error_m'] * 1e3:.4f} | "
                     f"{row['rhs_evaluations'] or '-'} | {row['speedup_vs_before']:.1f}x |")
    r = results["rhs"]
    lines += ["", "## One right-hand-side evaluation", "",
              f"load {r['load_before']} -> {r['load_after']}, CPU/wall {r['cpu_over_wall']:.2f}"
              f"; {r['count']} states per Function.map call, 10 calls per sample", "",
              "| evaluation | ns (median, IQR) |", "|---|---|"]
    for name, s in r["per_evaluation"].items():
        lines.append(f"| {name} | {s['median'] * 1e9:.0f} ({s['q1'] * 1e9:.0f}-"
                     f"{s['q3'] * 1e9:.0f}) |")
    c = results["compensation"]
    lines += ["", "## compensate(paper_case), built", "",
              f"load {c['load_before']} -> {c['load_after']}, CPU/wall {c['cpu_over_wall']:.2f}",
              ""]
    for name, s in c["time"].items():
        lines.append(f"- {name}: {ms(s)}")
    lines += [f"- IPOPT iterations {c['iterations']}; integrations with sensitivities "
              f"{c['integrations_with_sensitivities']} (outside the kept point "
              f"{c['integrations_outside_the_kept_point']}), without "
              f"{c['integrations_without_sensitivities']} (by construction: uncompensated miss, "
              "re-simulations)",
              f"- compensate / (2 sensitivity trajectories x iterations): "
              f"{c['ratio_to_two_sensitivity_trajectories_per_iteration']:.2f}",
              f"- residual miss {c['residual_miss_m']:.2e} m"]
    b = results["batch"]
    lines += ["", f"## A batch of {b['count']} trajectories (mapped_impact_function, DOP853 1e-7)",
              "", f"load {b['load_before']} -> {b['load_after']}, CPU/wall "
              f"{b['cpu_over_wall']:.2f}", ""]
    for name, s in b["time"].items():
        lines.append(f"- {name}: {ms(s)}, {b['trajectories_per_s'][name]:.0f} trajectories/s")
    if "first_run" in results:
        f = results["first_run"]
        lines += ["", "## First run ever (fresh process, empty cache folder)", "",
                  f"- empty cache: impact_point {f['empty_cache']['impact_point_s']:.2f} s, "
                  f"then compensate {f['empty_cache']['compensate_s']:.2f} s",
                  f"- cache filled: impact_point {f['filled_cache']['impact_point_s']:.2f} s, "
                  f"then compensate {f['filled_cache']['compensate_s']:.2f} s",
                  f"- libraries: {', '.join(f['libraries'])}"]
    return "\n".join(lines)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=15)
    parser.add_argument("--batch", type=int, default=1000)
    parser.add_argument("--no-first-run", action="store_true")
    parser.add_argument("--json", metavar="FILE")
    args = parser.parse_args(argv)
    case = rvcomp.paper_case()
    results = {"machine_load_start": load()}
    if not args.no_first_run:
        results["first_run"] = first_run()
    results["trajectory"] = one_trajectory(case, args.repeats)
    results["rhs"] = rhs_cost(case, args.repeats)
    results["compensation"] = compensation(case, args.repeats)
    results["batch"] = batch(case, args.repeats, args.batch)
    results["machine_load_end"] = load()
    print(report(results))
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
