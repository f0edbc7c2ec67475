"""docs/verification.md claims only what is so: Eq. 18 not as a paper error, A10's error as
1 − 1/sqrt(2 + y_n), the Eq. 28 distances as rvcomp paper computes them, no unmeasured
timing, and every equation of rvcomp verify either a premise or derived, never both."""

import math
import pathlib
import re

import pytest
from scipy.optimize import brentq

from rvcomp import paper
from rvcomp.derivations.registry import DERIVATIONS
from rvcomp.units import KILOFOOT

ROOT = pathlib.Path(__file__).resolve().parents[2]
PAGE = (ROOT / "docs" / "verification.md").read_text(encoding="utf-8")


def _section(title: str) -> str:
    return PAGE.split(f"## {title}")[1].split("\n## ")[0]


def test_eq18_is_not_listed_as_a_paper_error():
    rows = [line for line in _section("Summary: what the printed paper gets wrong").splitlines()
            if line.startswith("| ")]
    assert rows and not [r for r in rows if "Eq. 18" in r.split("|")[1]]
    assert "**Eq. 18 is not in this table: the scan cannot be read there.**" in PAGE
    assert "Whether the print itself is wrong cannot be told." in PAGE


def _inflection_points(k: float, count: int) -> list:
    """The first zeros y_n of v″ of Eq. A3 (v = K ∫ sqrt(1 + y) sin ψ dy, ψ = K[ln(1 + y/2)
    − y]), by a scan and brentq: independent of rvcomp's mpmath quadrature."""
    def v_second(y):
        psi = k * (math.log(1 + y / 2) - y)
        return math.sin(psi) / (2 * math.sqrt(1 + y)) - math.sqrt(1 + y) * k * (1 + y) / (
            2 + y) * math.cos(psi)

    zeros, y, step = [], 1e-4, 1e-3
    while len(zeros) < count:
        if v_second(y) * v_second(y + step) < 0:
            zeros.append(brentq(v_second, y, y + step, xtol=1e-14))
        y += step
    return zeros


@pytest.mark.parametrize("k, quoted", [(20.0, "32–42 %"), (1.68, "47–69 %")])
def test_a10_error_is_one_minus_one_over_sqrt_two_plus_y(k, quoted):
    errors = []
    for n, y in enumerate(_inflection_points(k, 4), start=1):
        mu = -k * (math.log(1 + y / 2) - y) - (2 * n - 1) * math.pi / 2   # μ_n of A7
        printed = math.sqrt(2 + y) / (2 * k * (1 + y) ** 2)               # the printed A10 term
        # The printed term misses μ_n by 1 − 1/sqrt(2 + y_n), up to A9's z²/3 (measured below
        # 0.5 % at K = 1.68, n = 1, 4e-4 at K = 20).
        assert 1 - printed / mu == pytest.approx(1 - 1 / math.sqrt(2 + y), abs=0.006)
        errors.append(1 - 1 / math.sqrt(2 + y))
    shown = f"{100 * min(errors):.0f}–{100 * max(errors):.0f} %"
    assert shown == quoted
    row = [line for line in PAGE.splitlines() if line.startswith("| **Eq. A10**")][0]
    assert shown in row and r"$1 - 1/\sqrt{2 + y_n}$" in row
    assert "30–80 %" not in PAGE and "~30 %" not in PAGE
    snippet = (ROOT / "docs" / "snippets" / "verify-output.txt").read_text(encoding="utf-8")
    if k == 20.0:
        assert f"misses μ_n by 1 − 1/sqrt(2 + y_n): {shown.replace('–', '-')} at the first 4 " \
            "inflection points for K = 20" in snippet


def test_eq28_distances_are_the_computed_ones(paper_case, paper_result):
    q28 = paper.reproduce_paper(paper_case, paper_result).eq28
    sim = q28["simulated_quarter_cycle_altitude_m"]
    to_corrected = f"{(q28['h1_corrected_m'] - sim) / KILOFOOT:.2f} kft from the corrected Eq. 30"
    to_printed = f"{(q28['h1_printed_m'] - sim) / KILOFOOT:.2f} kft from the printed one"
    assert to_corrected == "2.37 kft from the corrected Eq. 30"
    for text in (PAGE, _section("Summary: what the printed paper gets wrong")):
        assert to_corrected in text and to_printed in text
    assert "2.5 kft from the corrected" not in PAGE
    below = (f"{(q28['h1_corrected_m'] - sim) / KILOFOOT:.2f} kft below the corrected Eq. 30",
             f"{(q28['h1_printed_m'] - sim) / KILOFOOT:.2f} kft below the printed one")
    for page in ("physics.md", "howto/paper.md"):
        text = " ".join((ROOT / "docs" / page).read_text(encoding="utf-8").split())
        assert all(b in text for b in below), page
        assert "2.5 kft" not in text


def test_timings_state_the_machine_and_its_load():
    assert "few seconds" not in PAGE
    claims = re.findall(r"[0-9.]+–[0-9.]+ s wall", PAGE)
    assert len(claims) == 2
    intro = PAGE.split("## Summary")[0]
    assert "2-core machine" in intro and "load average" in intro and "of\nCPU" in intro


def _numbers(spec: str, prefix: str = "") -> set:
    """'6–11, 13, 28 and 31' -> {'Eq. 6', ..., 'Eq. 31'}; 'A3–A15' with prefix 'A'."""
    found = set()
    for part in re.split(r",\s*|\s+and\s+", spec.strip()):
        part = part.strip().lstrip(prefix)
        if not part:
            continue
        low, _, high = part.partition("–")
        for n in range(int(low), int(high.lstrip(prefix) or low) + 1):
            found.add(f"Eq. {prefix}{n}")
    return found


def test_every_equation_is_either_a_premise_or_derived():
    section = " ".join(_section("What is derived and what is taken as given").split())
    given, derived = section.split("Everything else is **derived**")
    premises = ({f"Eq. {n}" for n in range(1, 6)} | {"Eq. 12", "Eq. 16", "Eq. 21", "Eq. 22",
                                                    "Eq. 24", "Eq. 27", "Eq. 29", "Eq. A2",
                                                    "Eq. B1", "Eq. B2"})
    for equation in premises:
        short = equation.replace("Eq. ", "")
        assert re.search(rf"(Eqs?\. [0-9–, and]*|\b){re.escape(short)}\b", given), equation
    listed = re.search(r"independent numbers: Eqs\. (.*?), x₁ of Eq\. 29", derived).group(1)
    appendix_a = re.search(r"Appendix A's (.*?), Appendix B's", derived).group(1)
    appendix_b = re.search(r"Appendix B's (.*?) and Table 1", derived).group(1)
    derived_set = (_numbers(listed) | _numbers(appendix_a, "A") | _numbers(appendix_b, "B")
                   | {"Eq. 29", "Table 1"})
    assert not (derived_set - {"Eq. 29"}) & premises           # no premise counted as checked
    covered = {e for run in DERIVATIONS.values() for e in run.equations}
    assert covered <= premises | derived_set, sorted(covered - premises - derived_set)
