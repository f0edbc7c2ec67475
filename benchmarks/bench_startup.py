"""Benchmark (issue 14, goal 3): ``rvcomp simulate`` as a whole process against importing CasADi.

The baseline is ``python -c "import casadi, numpy"``, the least any CasADi
tool pays before it computes; the goal is ``rvcomp simulate`` (the paper's
case, printed) in at most twice its wall time. Both run as new processes,
taking turns, after one unmeasured warm-up run of each (which fills the
per-user caches: the compiled code and the unit memo, as any second run finds
them).

Run: ``python benchmarks/bench_startup.py [--rounds 15]`` (prints a Markdown table).
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import time

BASELINE = [sys.executable, "-c", "import casadi, numpy"]


def _rvcomp_command() -> list:
    script = shutil.which("rvcomp", path=os.path.dirname(sys.executable))
    return [script, "simulate"] if script else [sys.executable, "-m", "rvcomp.cli", "simulate"]


def _wall(command: list) -> float:
    started = time.perf_counter()
    subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
    return time.perf_counter() - started


def _quartiles(values: list) -> tuple:
    q = statistics.quantiles(values, n=4)
    return q[0], statistics.median(values), q[2]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=15)
    args = parser.parse_args(argv)
    commands = {"python -c \"import casadi, numpy\"": BASELINE,
                "rvcomp simulate": _rvcomp_command()}
    for command in commands.values():
        _wall(command)
    load_before = os.getloadavg()
    times = {name: [] for name in commands}
    for _ in range(args.rounds):
        for name, command in commands.items():
            times[name].append(_wall(command))
    load_after = os.getloadavg()
    base = statistics.median(times[BASELINE_NAME])
    print(f"| process ({args.rounds} rounds, interleaved) | median [s] | IQR [s] | / baseline |")
    print("|---|---|---|---|")
    for name, values in times.items():
        low, median, high = _quartiles(values)
        print(f"| `{name}` | {median:.3f} | {low:.3f}-{high:.3f} | {median / base:.2f} |")
    print(f"\nload average (1, 5, 15 min) before {', '.join(f'{x:.2f}' for x in load_before)}, "
          f"after {', '.join(f'{x:.2f}' for x in load_after)}; {os.cpu_count()} cores")
    return 0


BASELINE_NAME = "python -c \"import casadi, numpy\""

if __name__ == "__main__":
    sys.exit(main())
