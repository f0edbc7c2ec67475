"""The scripts in examples/ run, with their fast setting, and print the right numbers.

Each example runs in a subprocess exactly as a user would run it
(``python examples/NAME.py --fast``), from a scratch directory; the tests read
the numbers it prints and check them against the paper and closed forms, so an
example that silently drifts fails here, not only one that crashes.
"""

from __future__ import annotations

import math
import re
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
NUMBER = r"[-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?"


def run_example(name: str, *args: str, cwd: Path, timeout: float = 120.0) -> str:
    """Run ``examples/<name>`` with ``args``; return its standard output (exit 0 required)."""
    script = EXAMPLES / name
    assert script.is_file(), f"{script} is missing"
    done = subprocess.run([sys.executable, str(script), *args], cwd=cwd, capture_output=True,
                          text=True, timeout=timeout)
    assert done.returncode == 0, (f"{name} {' '.join(args)} exited {done.returncode}\n"
                                  f"stdout:\n{done.stdout[-3000:]}\nstderr:\n{done.stderr[-3000:]}")
    return done.stdout


def numbers(line: str) -> list[float]:
    return [float(v) for v in re.findall(NUMBER, line)]


TESTED = {"verify_appendix_a.py"}


def test_every_example_is_tested():
    """A new script in examples/ must get a test here."""
    assert {p.name for p in EXAMPLES.glob("*.py")} == TESTED


def test_verify_appendix_a(tmp_path):
    out = run_example("verify_appendix_a.py", "--fast", "--plot", "a.png", cwd=tmp_path)
    assert "Appendix A verified" in out
    assert (tmp_path / "a.png").stat().st_size > 10_000
    # The sympy derivations ran and found the two printed misprints of Appendix A.
    assert out.count("ok    appendix_a_") == 4
    assert "printed paper, Eq. A10" in out and "printed paper, Eq. A11" in out

    # A3: the theory's quadrature and the script's Simpson rule agree.
    a3 = [numbers(line) for line in out.splitlines() if "Re G(Y = 6)" in line]
    assert len(a3) == 3
    for row in a3:
        assert abs(row[-1]) < 1e-8

    # A12-A13 table: K, y_1, π/K, K y_1/π, v(y_1), K|v + 2|, then Ḡ (limit), Ḡ (inflection).
    table = out.split("A12-A13")[1].split("A14")[0].splitlines()[2:]
    rows = {}
    for line in table:
        if line.strip():
            v = numbers(line)
            rows[v[0]] = v
    assert sorted(rows) == [1.0, 1.68, 8.0]
    for k, v in rows.items():
        assert v[2] == pytest.approx(math.pi / k, abs=1e-4)          # the π/K column
        assert v[3] == pytest.approx(v[1] * k / math.pi, abs=2e-4)   # K y_1/π from y_1
        assert 0.7 < v[3] < 1.0                                      # y_1 below π/K, approaching it
        assert v[4] < -2.0                                           # v(y_1) overshoots −2
        assert v[6] == pytest.approx(-2.0, abs=0.05)                 # Ḡ ≈ −2 (Eq. A15)
    assert rows[1.0][3] < rows[1.68][3] < rows[8.0][3]               # → 1 as K grows (A12)
    assert abs(rows[1.0][4] + 2) > abs(rows[1.68][4] + 2) > abs(rows[8.0][4] + 2)  # → −2 (A13)
    # The paper's K = 1.68: the mean level −1.96 (the paper's "about −2.0").
    assert rows[1.68][6] == pytest.approx(-1.964, abs=2e-3)
