"""Benchmark: wall time and peak memory of the commands, each in a new process.

Peak memory is the maximum resident set size of the command's process
(``getrusage(RUSAGE_CHILDREN)`` of a wrapper that runs only that command).

Run: ``python benchmarks/bench_commands.py`` (prints a Markdown table).
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile

WRAPPER = """
import resource, subprocess, sys, time, json
t0 = time.perf_counter()
code = subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode
wall = time.perf_counter() - t0
print(json.dumps({"wall": wall, "rss_kb": resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss,
                  "code": code}))
"""


def measure(args):
    out = subprocess.run([sys.executable, "-c", WRAPPER, *args], capture_output=True, text=True,
                         check=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def main():
    exe = [sys.executable, "-m", "rvcomp.cli"]
    with tempfile.TemporaryDirectory() as tmp:
        commands = [
            ("rvcomp simulate", [*exe, "simulate"]),
            ("rvcomp paper", [*exe, "paper", "--out", f"{tmp}/paper"]),
            ("rvcomp verify", [*exe, "verify"]),
            ("rvcomp compensate", [*exe, "compensate"]),
            ("rvcomp montecarlo --samples 1000 --workers 2",
             [*exe, "montecarlo", "--samples", "1000", "--workers", "2", "--quiet", "--json"]),
        ]
        print("| command | wall [s] | peak memory [MiB] | exit |\n|---|---|---|---|")
        for name, args in commands:
            m = measure(args)
            print(f"| `{name}` | {m['wall']:.2f} | {m['rss_kb'] / 1024:.0f} | {m['code']} |")


if __name__ == "__main__":
    main()
