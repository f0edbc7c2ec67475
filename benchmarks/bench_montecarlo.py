"""Benchmark: Monte Carlo throughput to impact, 1 and 2 workers.

The paper case with the default uncertainty of ``rvcomp montecarlo`` (θ_0
Rayleigh with the case's θ_0 as mean, plane uniform), 1000 samples, the
Monte Carlo integrator (Adams, rtol = atol = 1e-7). Each sample
integrates four trajectories to impact: the uncompensated impact and two
chord-Newton steps of the deterministic compensation (one mapped call each,
the first step's impact being the uncompensated one), and the fixed
compensation. Both runs start from a process that has built the models, and
share the same seed (their tables must be identical).

Run: ``python benchmarks/bench_montecarlo.py [SAMPLES]`` (prints a Markdown table).
"""

from __future__ import annotations

import sys
import time

import rvcomp
from rvcomp import studies
from rvcomp.cli.montecarlo import default_uncertainty

TRAJECTORIES_PER_SAMPLE = 4


def run(case, samples, workers):
    t0 = time.perf_counter()
    result = studies.monte_carlo(case, samples=samples, seed=2026, workers=workers,
                                 progress=False, uncertainty=default_uncertainty(case))
    return time.perf_counter() - t0, result


def main(samples: int = 1000):
    case = rvcomp.paper_case()
    run(case, 16, 1)  # build and compile the models once
    rows = []
    tables = []
    for workers in (1, 2):
        wall, result = run(case, samples, workers)
        tables.append(result.table)
        rows.append((workers, wall, result.to_dict()["cep_m"]))
    identical = tables[0].equals(tables[1])
    print(f"Monte Carlo of the paper case to impact, {samples} samples, "
          f"{TRAJECTORIES_PER_SAMPLE} trajectories each\n")
    print("| workers | wall [s] | samples/s | trajectories/s | speed-up | CEP uncompensated [m] "
          "| CEP compensated [m] |")
    print("|---|---|---|---|---|---|---|")
    for workers, wall, cep in rows:
        print(f"| {workers} | {wall:.2f} | {samples / wall:.0f} | "
              f"{TRAJECTORIES_PER_SAMPLE * samples / wall:.0f} | {rows[0][1] / wall:.2f} | "
              f"{cep['uncompensated']:.3f} | {cep['compensated']:.1e} |")
    print(f"\ntables identical across worker counts: {identical}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 1000)
