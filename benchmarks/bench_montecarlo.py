"""Benchmark: ``rvcomp montecarlo --workers 2`` against the compiled floor on the same trajectories.

Goal 2 of issue 14: the trajectories per second of ``rvcomp montecarlo
--workers 2`` (the whole process: start-up, sampling, the fixed compensation,
the integrations, the statistics) at least those of one core running the
compiled floor (:mod:`floor_numba`, a numba DOP853 of the same equations)
over the same trajectories.

The paper case with the default uncertainty of ``rvcomp montecarlo`` (θ_0
Rayleigh with the case's θ_0 as mean, plane uniform), seed 0. Each sample
integrates four trajectories to impact: the uncompensated impact, and the
three of the chord-Newton compensation (at the fixed correction Δ_f, which is
the fixed impact, and after each of two steps, the last being the
compensated impact). Those 4 N parameter vectors are rebuilt from the
study's table (entries, Δ_f, J_f⁻¹ and each sample's final correction), and
the floor integrates them in one serial compiled loop in this process.

Measured, taking turns (the order rotating every round) so that a change in
the load hits both alike:

(a) ``python -m rvcomp.cli montecarlo --samples N --workers 2 --quiet --json``
    as a process, its wall time;
(b) ``rvcomp.studies.monte_carlo(case, N, workers=2)`` in this process (the
    study without the process start-up and the CLI);
(c) the floor's compiled loop over the 4 N trajectories, one core.

Each with its CPU time (every process it started included, medians): on a
busy machine the wall-time ratio says more about the other users than about
rvcomp, and the CPU times say what it would need of an idle one.

Run: ``python benchmarks/bench_montecarlo.py [--samples N] [--repeats R]``
(prints Markdown).
"""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import resource
import subprocess
import sys
import time

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import floor_numba as fl  # noqa: E402
from bench_floor import spread  # noqa: E402

import rvcomp  # noqa: E402
from rvcomp import studies  # noqa: E402
from rvcomp.cli.montecarlo import default_uncertainty  # noqa: E402
from rvcomp.models import trajectory as tr  # noqa: E402

TRAJECTORIES_PER_SAMPLE = 4
SEED = 0


def run(case, samples, workers):
    """One in-process Monte Carlo; its wall time [s] and result."""
    t0 = time.perf_counter()
    result = studies.monte_carlo(case, samples=samples, seed=SEED, workers=workers,
                                 progress=False, uncertainty=default_uncertainty(case))
    return time.perf_counter() - t0, result


def trajectory_rows(result) -> np.ndarray:
    """The (4 N, 26) parameter rows the Monte Carlo integrated, rebuilt from its table."""
    study, table = result.study, result.table
    fields = list(default_uncertainty(study.case).fields)
    true = study._entries({c: table[c].to_numpy(dtype=float) for c in fields})
    rows = [trajectory_index("flight_path_angle"), trajectory_index("heading")]
    fixed = np.asarray(study.fixed_correction, dtype=float)[:, None]
    inverse = np.asarray(study.aim_inverse)
    miss = np.vstack([table["fixed_downrange_m"], table["fixed_crossrange_m"]])
    first = fixed - (inverse[:, :1] * miss[:1] + inverse[:, 1:] * miss[1:])
    final = np.vstack([table["correction_flight_path_angle_rad"],
                       table["correction_heading_rad"]])
    sets = [true]
    for delta in (np.broadcast_to(fixed, final.shape), first, final):
        corrected = true.copy()
        corrected[rows] += delta
        sets.append(corrected)
    return np.ascontiguousarray(np.hstack(sets).T)


def trajectory_index(name):
    return tr.parameter_index(name)


def cli_process(samples: int) -> dict:
    """``rvcomp montecarlo`` as a process: its JSON summary."""
    env = dict(os.environ)
    env["PYTHONPATH"] = str(HERE.parent) + os.pathsep + env.get("PYTHONPATH", "")
    out = subprocess.run([sys.executable, "-m", "rvcomp.cli", "montecarlo", "--samples",
                          str(samples), "--seed", str(SEED), "--workers", "2", "--quiet",
                          "--json"], capture_output=True, text=True, check=True, env=env)
    return json.loads(out.stdout)


def _cpu_seconds() -> float:
    """CPU time of this process and of every descendant it has waited for [s]."""
    own = resource.getrusage(resource.RUSAGE_SELF)
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def interleaved(methods: dict, repeats: int) -> dict:
    """Wall and CPU time (processes included) of each callable once per round, rotating."""
    names = list(methods)
    wall = {name: [] for name in names}
    cpu = {name: [] for name in names}
    for r in range(repeats):
        shift = r % len(names)
        for name in names[shift:] + names[:shift]:
            c0, t0 = _cpu_seconds(), time.perf_counter()
            methods[name]()
            wall[name].append(time.perf_counter() - t0)
            cpu[name].append(_cpu_seconds() - c0)
    return {name: {**spread(wall[name]), "cpu_median_s": float(np.median(cpu[name]))}
            for name in names}


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=1000)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args(argv)
    samples = args.samples
    load_before = os.getloadavg()
    fl.warm_up()
    case = rvcomp.paper_case()
    run(case, 16, 1)  # build and compile the models once in this process
    _, reference = run(case, samples, 1)
    rows = trajectory_rows(reference)
    floor = fl.floor_impacts(rows)
    summaries = []
    in_process = []
    methods = {
        "rvcomp montecarlo --workers 2 (process)": lambda: summaries.append(
            cli_process(samples)),
        "studies.monte_carlo(workers=2) (in process)": lambda: in_process.append(
            run(case, samples, 2)[1]),
        "floor loop (1 core)": lambda: fl.floor_impacts(rows),
    }
    methods["rvcomp montecarlo --workers 2 (process)"]()  # the on-disk caches, warm
    timings = interleaved(methods, args.repeats)
    load_after = os.getloadavg()
    trajectories = TRAJECTORIES_PER_SAMPLE * samples
    floor_s = timings["floor loop (1 core)"]["median_s"]
    print(f"Monte Carlo of the paper case to impact, {samples} samples (seed {SEED}), "
          f"{TRAJECTORIES_PER_SAMPLE} trajectories each ({trajectories} in all), "
          f"{args.repeats} rounds interleaved\n")
    print("| method | median [s] | IQR [s] | min–max [s] | CPU [s] | trajectories/s "
          "| / floor rate |")
    print("|---|---|---|---|---|---|---|")
    for name, t in timings.items():
        print(f"| {name} | {t['median_s']:.3f} | {t['q1_s']:.3f}–{t['q3_s']:.3f} | "
              f"{t['min_s']:.3f}–{t['max_s']:.3f} | {t['cpu_median_s']:.2f} | "
              f"{trajectories / t['median_s']:.0f} | {floor_s / t['median_s']:.2f} |")
    ratio = floor_s / timings["rvcomp montecarlo --workers 2 (process)"]["median_s"]
    print(f"\n- goal 2 ratio (rvcomp --workers 2 trajectories/s over the floor's, medians): "
          f"**{ratio:.2f}** (at least 1 meets the goal)")
    same = all(s["cep_m"] == summaries[0]["cep_m"] for s in summaries)
    cep = reference.to_dict()["cep_m"]
    gap = max(abs(s["cep_m"][k] - cep[k]) for s in summaries for k in cep)
    identical = all(r.table.equals(reference.table) for r in in_process)
    print(f"- CEP uncompensated {cep['uncompensated']:.3f} m, compensated "
          f"{cep['compensated']:.1e} m, fixed {cep['fixed']:.3f} m; the processes agree: "
          f"{same}, largest CEP gap to the 1-worker run {gap:.1e} m; the 2-worker tables "
          f"identical to the 1-worker table: {identical}")
    miss = np.hypot(*(np.vstack([reference.table["uncompensated_downrange_m"],
                                 reference.table["uncompensated_crossrange_m"]])
                      + np.asarray(reference.study.target)[:, None]
                      - floor[:samples, :2].T))
    print(f"- floor and rvcomp uncompensated impacts: at most {miss.max() * 1e3:.3f} mm "
          f"apart; all floor paths ok: {bool(np.all(floor[:, 5] == fl.OK))}; floor mean "
          f"{floor[:, 3].mean():.0f} RHS evaluations per trajectory")
    print(f"- load average (1, 5, 15 min) before {load_before[0]:.2f}, {load_before[1]:.2f}, "
          f"{load_before[2]:.2f}, after {load_after[0]:.2f}, {load_after[1]:.2f}, "
          f"{load_after[2]:.2f}; {os.cpu_count()} cores")


if __name__ == "__main__":
    main()
