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

import numpy as np
import pytest

import rvcomp
from rvcomp import theory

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


TESTED = {"verify_appendix_a.py", "targeting_table.py", "roll_rate_design.py",
          "monte_carlo_compensation.py",
          "geodetic_targeting.py",  # tested in tests/test_geodetic_targeting_example.py
          "correction_table.py"}  # tested in tests/targeting/test_ccode.py (slow)
FT = 0.3048


def test_every_example_is_tested():
    """A new script in examples/ must get a test here."""
    assert {p.name for p in EXAMPLES.glob("*.py")} == TESTED


@pytest.mark.slow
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


@pytest.mark.slow
def test_targeting_table(tmp_path):
    out = run_example("targeting_table.py", "--fast", "--out", "table.csv", cwd=tmp_path)
    rows = [numbers(line) for line in out.splitlines()
            if re.match(r"\s+\d+\.\d\s+\d+\.\d\s+\|", line)]
    assert len(rows) == 8                                   # 2 angles x 4 planes
    assert (tmp_path / "table.csv").read_text().count("\n") == 9
    by = {(r[0], r[1]): r for r in rows}
    for r in rows:
        miss, aim = np.array(r[2:4]), np.array(r[8:10])
        assert r[10] < 0.01                                 # residual under 1 cm (re-simulated)
        assert r[11] < 20                                   # IPOPT iterations
        # The aim-point offset cancels the miss, to first order in the correction.
        assert np.linalg.norm(aim + miss) < 0.02 * np.linalg.norm(miss) + 0.01
    # Eq. 27 by hand for the paper's case: |V| = I_x p theta0/(m x_st) (Eq. 23), acting at h_1.
    h1 = theory.case_deflection_altitude(rvcomp.paper_case())
    for theta0 in (5.0, 20.0):
        v23 = 1.15 * 4 * math.pi * math.radians(theta0) / (8.703 * 0.2) * FT
        eq27 = v23 * h1 / (23000 * FT * 0.5)
        assert by[(theta0, 0.0)][5] == pytest.approx(-eq27, rel=1e-3)       # closed form column
        # Deflection horizontal (plane 0 deg): the crossrange miss within 25 % of Eq. 27.
        assert by[(theta0, 0.0)][3] == pytest.approx(-eq27, rel=0.25)
        # Deflection vertical (planes 90, 270 deg): downrange about 1/sin(gamma) = 2 times more.
        vertical = (by[(theta0, 90.0)][2] - by[(theta0, 270.0)][2]) / 2
        horizontal = (by[(theta0, 180.0)][3] - by[(theta0, 0.0)][3]) / 2
        assert vertical / horizontal == pytest.approx(2.0, rel=0.2)
    # Per-angle harmonics: the deflection leads the plane by 90 +- 15 deg (negative sense).
    harmonic = [numbers(line) for line in out.split("first harmonic in psi0")[1]
                .split("linear correction")[0].splitlines()[2:] if line.strip()]
    assert [h[0] for h in harmonic] == [5.0, 20.0]
    for h in harmonic:
        assert -105 < h[-1] < -75
        assert h[3] == pytest.approx(h[4], rel=0.25)        # |deflection| against Eq. 27
    # Almost linear in theta0 (the lift falls as cos theta - C_A/C_Na at large angles).
    assert 0.24 < harmonic[0][3] / harmonic[1][3] < 0.29
    # The AD sensitivity to the plane matches the sampled first harmonic: d(down)/d(psi0)
    # at psi0 = 0 is the amplitude of the sin(psi0) term of the downrange miss.
    sens = {line.split()[0]: numbers(line) for line in out.split("AD through CVODES")[1]
            .splitlines() if line.strip().startswith(("angle_of_attack", "misalignment"))}
    sine_amplitude = (by[(20.0, 90.0)][2] - by[(20.0, 270.0)][2]) / 2
    assert sens["misalignment_orientation"][0] == pytest.approx(sine_amplitude, rel=0.1)
    assert sens["angle_of_attack"][1] == pytest.approx(by[(20.0, 0.0)][3] / math.radians(20),
                                                       rel=0.2)


@pytest.mark.slow
def test_roll_rate_design(tmp_path):
    out = run_example("roll_rate_design.py", "--fast", "--plot", "design.png", cwd=tmp_path)
    assert (tmp_path / "design.png").stat().st_size > 10_000
    sweep = {v[0]: v for v in (numbers(line) for line in
                               out.split("[ft/s]")[1].split("power laws")[0].splitlines()[2:])
             if v}
    assert len(sweep) == 13
    # Eq. 26 for the paper's vehicle at 2 rev/s: -2.75 ft/s (the paper's number).
    assert sweep[2.0][2] == pytest.approx(2.75, abs=0.005)
    # Eq. 26 by hand at every rate: I_x p theta0 (1 - C_A/C_Na)/(m x_st).
    for p, v in sweep.items():
        by_hand = 1.15 * 2 * math.pi * p * math.radians(20) * (1 - 0.1 / 1.9) / (8.703 * 0.2)
        assert v[2] == pytest.approx(by_hand, rel=2e-3)
        assert v[1] == pytest.approx(v[2], rel=0.1)         # simulated against Eq. 26
        assert v[5] == pytest.approx(math.hypot(v[1], v[3]), rel=2e-3)   # RSS
    laws = [float(v) for v in re.findall(r"∝ p\^(" + NUMBER + ")",
                                          out.split("power laws:")[1].splitlines()[0])]
    assert laws[0] == pytest.approx(1.0, abs=0.03)          # misalignment ~ p
    assert -1.0 < laws[1] < -0.75                           # trim ~ 1/p below resonance
    design = numbers(out.split("per trim angle")[1].splitlines()[2])
    trim, p_sweep, rss_sweep, p_analytic = design[:4]
    assert trim == 0.05
    assert p_analytic == pytest.approx(p_sweep, rel=0.1)
    nlp = out.split("3. the design NLP")[1]
    assert "Solve_Succeeded" in nlp
    p_nlp = float(re.search(r"p\* = (" + NUMBER + ") rev/s", nlp).group(1))
    assert p_nlp == pytest.approx(p_sweep, rel=0.01)        # the NLP and the dense sweep agree
    assert min(v[5] for v in sweep.values()) >= rss_sweep - 1e-3


@pytest.mark.slow
def test_monte_carlo_compensation(tmp_path):
    out = run_example("monte_carlo_compensation.py", "--fast", "--dask", "--plot", "mc.png",
                      cwd=tmp_path)
    assert (tmp_path / "mc.png").stat().st_size > 10_000
    a, b = out.split("(b) plus")
    def cep(text, label):
        return numbers(text.split(label)[1].splitlines()[0])[0]
    assert "48 samples" in a and "48 samples" in b
    # (a) Only the misalignment varies: knowing it, the compensation removes the miss.
    un_a = cep(a, "no compensation")
    assert cep(a, "compensated (known theta0, plane)") < 1e-3 * un_a
    # The paper's closed form predicts the uncompensated CEP (Eq. 27 is within 25 % per case).
    predicted = float(re.search(r"CEP (" + NUMBER + ") m", a.split("closed form")[1]).group(1))
    assert un_a == pytest.approx(predicted, rel=0.15)
    # Rayleigh(3 deg) thetas: median 3 sqrt(2 ln 2) deg; Eq. 27 is ~0.92 m per degree here.
    assert 3.0 < un_a < 8.0
    # (b) 5 % unknown errors in p and x_st, to which V of Eq. 23 is proportional: a few % left.
    ratio = cep(b, "compensated (known theta0, plane)") / cep(b, "no compensation")
    assert 0.01 < ratio < 0.15
    assert "share their theta0 and plane samples (seeded per field): True" in out
    assert "table identical to the local run: True" in out


DOCS = EXAMPLES.parent / "docs"


def pasted_block(page: str, first_line: str) -> list[str]:
    """The lines of the ```text block of a docs page that starts with ``first_line``."""
    text = (DOCS / page).read_text(encoding="utf-8")
    for block in re.findall(r"```text\n(.*?)```", text, flags=re.S):
        if block.startswith(first_line):
            return block.rstrip("\n").splitlines()
    raise AssertionError(f"{page} has no text block starting with {first_line!r}")


@pytest.mark.parametrize("command, skip", [
    (["simulate"], ("integrated to",)),                        # the timing line
    (["compensate"], ("IPOPT", "residual miss")),              # timing; integrator-noise residual
])
def test_getting_started_shows_the_current_output(tmp_path, command, skip):
    """The output pasted in docs/getting-started.md is what the command prints today."""
    done = subprocess.run([sys.executable, "-m", "rvcomp.cli", *command], cwd=tmp_path,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    printed = done.stdout.rstrip("\n").splitlines()
    pasted = pasted_block("getting-started.md", f"rvcomp {command[0]}: paper_case")
    keep = [i for i, line in enumerate(pasted) if not line.strip().startswith(skip)]
    assert len(printed) == len(pasted)
    assert [printed[i] for i in keep] == [pasted[i] for i in keep], (
        "docs/getting-started.md shows an outdated output of 'rvcomp "
        f"{' '.join(command)}': paste the new one")


@pytest.mark.slow
def test_verification_report_shows_the_current_output(tmp_path):
    """docs/verification.md quotes rvcomp paper's table and rvcomp verify's output as they are."""
    run = [sys.executable, "-m", "rvcomp.cli"]
    paper = subprocess.run([*run, "paper", "--out", str(tmp_path / "paper")], cwd=tmp_path,
                           capture_output=True, text=True, timeout=300)
    assert paper.returncode == 0, paper.stderr
    report = (tmp_path / "paper" / "report.md").read_text(encoding="utf-8")
    page = (DOCS / "verification.md").read_text(encoding="utf-8")
    table_rows = [line for line in page.split("## `rvcomp paper`")[1].split("## `rvcomp verify`")[0]
                  .splitlines() if line.startswith("| ") and not line.startswith("| quantity")
                  and not line.startswith("|---")]
    assert len(table_rows) >= 20
    stale = [line for line in table_rows if line not in report]
    assert not stale, "docs/verification.md quotes rows rvcomp paper no longer prints:\n" + \
        "\n".join(stale)

    verify = subprocess.run([*run, "verify"], cwd=tmp_path, capture_output=True, text=True,
                            timeout=300)
    assert verify.returncode == 0, verify.stdout[-2000:]
    printed = verify.stdout.rstrip("\n").splitlines()
    snippet = (DOCS / "snippets" / "verify-output.txt").read_text(encoding="utf-8")
    pasted = snippet.rstrip("\n").splitlines()
    strip_time = re.compile(r", " + NUMBER + r" s$")
    assert [strip_time.sub("", line) for line in printed] == \
        [strip_time.sub("", line) for line in pasted], \
        "docs/snippets/verify-output.txt is not what rvcomp verify prints: paste the new output"
