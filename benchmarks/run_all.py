"""Run every benchmark and write benchmarks/RESULTS.md.

Each ``bench_*.py`` runs in its own process (so one's caches and compiled code
do not help another) and prints Markdown; this script collects them under a
header that records the machine, the versions and the command.

Run from the repository root: ``python benchmarks/run_all.py``.
"""

from __future__ import annotations

import datetime
import os
import pathlib
import platform
import subprocess
import sys
import time

HERE = pathlib.Path(__file__).resolve().parent
BENCHMARKS = [
    ("Straight-path simulation (issue 2)", "bench_simulate.py"),
    ("One trajectory to impact: scipy and the compiled floor", "bench_trajectory.py"),
    ("rvcomp against the compiled floor (numba DOP853, issue 14)", "bench_floor.py"),
    ("Monte Carlo throughput", "bench_montecarlo.py"),
    ("Compensation NLP", "bench_compensate.py"),
    ("rvcomp paper", "bench_paper.py"),
    ("rvcomp verify", "bench_verify.py"),
    ("Peak memory and wall time of the commands", "bench_commands.py"),
]


def machine() -> str:
    import casadi
    import numpy
    import scipy
    cpu = "unknown"
    try:
        for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return (f"- machine: {platform.machine()}, {os.cpu_count()} cores ({cpu}), "
            f"{platform.system()} {platform.release()}\n"
            f"- Python {platform.python_version()}, CasADi {casadi.__version__}, "
            f"numpy {numpy.__version__}, scipy {scipy.__version__}\n"
            f"- date: {datetime.date.today().isoformat()}\n"
            f"- command: `python benchmarks/run_all.py` (each benchmark also runs alone: "
            f"`python benchmarks/bench_<name>.py`)")


def main() -> None:
    sections = []
    for title, script in BENCHMARKS:
        t0 = time.perf_counter()
        out = subprocess.run([sys.executable, str(HERE / script)], capture_output=True,
                             text=True, cwd=HERE.parent)
        body = out.stdout.strip() if out.returncode == 0 else (
            f"FAILED (exit {out.returncode}):\n\n```\n{out.stderr.strip()[-2000:]}\n```")
        sections.append(f"## {title}\n\n`benchmarks/{script}`, {time.perf_counter() - t0:.0f} s"
                        f"\n\n{body}\n")
        print(f"{script}: done", file=sys.stderr)
    text = "# Benchmark results\n\n" + machine() + "\n\n" + "\n".join(sections)
    (HERE / "RESULTS.raw.md").write_text(text)  # merged by hand into RESULTS.md with the analysis
    print(text)


if __name__ == "__main__":
    main()
