"""Benchmark: ``rvcomp paper`` end to end (simulation, theory, five figures, report).

The issue requires it to finish in under a minute on the project's machine.
Run: ``python benchmarks/bench_paper.py`` (prints the wall time of each stage and of
the command in a fresh process).
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time

from rvcomp import paper


def main() -> None:
    t0 = time.perf_counter()
    rep = paper.reproduce_paper()
    t1 = time.perf_counter()
    with tempfile.TemporaryDirectory() as out:
        paper.write_paper(out, rep)
        t2 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "rvcomp.cli", "paper", "--out", out, "--json"],
                       check=True, stdout=subprocess.DEVNULL)
        t3 = time.perf_counter()
    print("| stage | wall [s] |\n|---|---|")
    print(f"| reproduce_paper (simulation + theory) | {t1 - t0:.2f} |")
    print(f"| figures, report.md, paper.json | {t2 - t1:.2f} |")
    print(f"| `rvcomp paper --json` in a new process | {t3 - t2:.2f} |")
    limit = 60.0
    print(f"\nlimit {limit:g} s: {'met' if t3 - t2 < limit else 'NOT met'}")


if __name__ == "__main__":
    main()
