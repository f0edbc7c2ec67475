"""Benchmark: the targeting compensation NLP (rvcomp.targeting.compensate).

Measured:

* **first solve, build included**: in a fresh Python process, after ``import
  rvcomp``, the wall time of the first ``compensate`` call (building the 3-D
  model, the CVODES integrators and the IPOPT NLP, the derivative functions CasADi
  generates on first use, the uncompensated miss, the solve and the independent
  re-simulation), and IPOPT's own solve time within it;
* **solve once built**: IPOPT's wall time for the paper case and for θ_0 = 45 deg
  in several planes (best of the repeats, the model already built), with the
  iterations and the residual miss of the independent re-simulation;
* **robust compensation**: the NLP over 16 scenarios (``Function.map`` on two
  threads) and the out-of-sample evaluation.

Targets (issue 5): residual < 1 cm, < 20 IPOPT iterations, first solve < 2 s
including the build, < 0.5 s once built.

Run: ``python benchmarks/bench_compensate.py`` (prints a Markdown table).
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
import time

FRESH = """
import json, time
import rvcomp
from rvcomp import targeting
case = rvcomp.paper_case()
t0 = time.perf_counter()
r = targeting.compensate(case)
print(json.dumps({"total_s": time.perf_counter() - t0, "ipopt_s": r.solver.wall_time,
                  "iterations": r.solver.iterations, "residual_m": r.residual_miss}))
"""


def fresh_process_first_solve() -> dict:
    out = subprocess.run([sys.executable, "-c", FRESH], capture_output=True, text=True,
                         check=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def main(repeats: int = 5):
    import rvcomp
    from rvcomp import targeting

    first = min((fresh_process_first_solve() for _ in range(3)), key=lambda d: d["total_s"])
    print("## first solve in a fresh process (build included), best of 3\n")
    print("| total [s] | of which IPOPT [s] | iterations | residual miss [m] |")
    print("|---|---|---|---|")
    print(f"| {first['total_s']:.3f} | {first['ipopt_s']:.3f} | {first['iterations']} | "
          f"{first['residual_m']:.2e} |\n")

    paper = rvcomp.paper_case()
    cases = [("paper case (20 deg, plane 0)", paper)]
    for plane in (0, 120, 240):
        cases.append((f"45 deg, plane {plane} deg", paper.with_entry(
            angle_of_attack=math.radians(45), misalignment_orientation=math.radians(plane))))
    print(f"## solve once built, best of {repeats}\n")
    print("| case | IPOPT wall [s] | iterations | status | residual miss [m] |")
    print("|---|---|---|---|---|")
    for name, case in cases:
        results = [targeting.compensate(case) for _ in range(repeats)]
        best = min(results, key=lambda r: r.solver.wall_time)
        print(f"| {name} | {best.solver.wall_time:.3f} | {best.solver.iterations} | "
              f"{best.solver.status} | {best.residual_miss:.2e} |")

    cold = min((targeting.compensate(paper) for _ in range(repeats)),
               key=lambda r: r.solver.wall_time)
    shifted = paper.with_entry(misalignment_orientation=math.radians(5))
    warm = min((targeting.compensate(shifted, warm_start=cold) for _ in range(repeats)),
               key=lambda r: r.solver.wall_time)
    cold_shifted = min((targeting.compensate(shifted) for _ in range(repeats)),
                       key=lambda r: r.solver.wall_time)
    print("\n## cold and warm starts once built, best of 5\n")
    print("| solve | IPOPT wall [s] | iterations | residual miss [m] |")
    print("|---|---|---|---|")
    print(f"| plane 5 deg, cold (from zero correction) | {cold_shifted.solver.wall_time:.3f} | "
          f"{cold_shifted.solver.iterations} | {cold_shifted.residual_miss:.2e} |")
    print(f"| plane 5 deg, warm (from the plane-0 solution and multipliers) | "
          f"{warm.solver.wall_time:.3f} | {warm.solver.iterations} | {warm.residual_miss:.2e} |")

    deterministic = targeting.compensate(paper)
    settings = targeting.TargetingSettings(robust=targeting.RobustSettings(samples=16,
                                                                           validation_samples=64))
    t0 = time.perf_counter()
    robust = targeting.robust_compensate(paper, settings, deterministic=deterministic)
    total = time.perf_counter() - t0
    s = robust.statistics
    print("\n## robust compensation, plane uniform within ±30 deg, 16 scenarios, 64 "
          "out of sample\n")
    print("| total [s] | IPOPT [s] | iterations | RMS miss none / deterministic / robust [m] |")
    print("|---|---|---|---|")
    print(f"| {total:.2f} | {robust.solver.wall_time:.2f} | {robust.solver.iterations} | "
          f"{s['none'].rms_miss:.3f} / {s['deterministic'].rms_miss:.3f} / "
          f"{s['robust'].rms_miss:.3f} |")


if __name__ == "__main__":
    main()
