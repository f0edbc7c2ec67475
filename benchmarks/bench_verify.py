"""Benchmark: ``rvcomp verify``, every derivation re-derived and checked.

The issue requires the whole verification to run in under a minute on the
project's 2-core machine. Run: ``python benchmarks/bench_verify.py`` (prints the
wall time of each derivation in this process, then of the command in a fresh
process, which includes importing sympy and CasADi and building the models).
"""

from __future__ import annotations

import subprocess
import sys
import time

from rvcomp import derivations


def main() -> None:
    t0 = time.perf_counter()
    results = derivations.verify_all()
    t1 = time.perf_counter()
    print("| derivation | checks | verified | wall [s] |\n|---|---|---|---|")
    for r in results:
        print(f"| {r.name} | {len(r.checks)} | {r.verified} | {r.elapsed:.2f} |")
    print(f"| all, in this process | {sum(len(r.checks) for r in results)} | "
          f"{all(r.verified for r in results)} | {t1 - t0:.2f} |")
    t2 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "rvcomp.cli", "verify", "--json"], check=True,
                   stdout=subprocess.DEVNULL)
    t3 = time.perf_counter()
    print(f"\n`rvcomp verify --json` in a new process: {t3 - t2:.2f} s")
    limit = 60.0
    print(f"limit {limit:g} s: {'met' if t3 - t2 < limit else 'NOT met'}")


if __name__ == "__main__":
    main()
