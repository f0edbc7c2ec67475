import json
import subprocess
import sys

import pytest

from rvcomp import derivations
from rvcomp.cli import main


def test_verify_prints_one_line_per_derivation_and_the_misprints(capsys, monkeypatch,
                                                                 derivation_results):
    # The derivations themselves are checked in tests/derivations; this checks what the
    # command prints of their results, computed once for the session.
    def verify_all(names=None):
        return [derivation_results[n] for n in (names or derivations.derivation_names())]

    monkeypatch.setattr(derivations, "verify_all", verify_all)
    assert main(["verify"]) == 0
    out = capsys.readouterr().out
    lines = out.splitlines()
    for name in derivations.derivation_names():
        (line,) = [ln for ln in lines if f" {name} " in ln]
        assert line.split()[0] == "ok"
    assert "FAILED" not in out
    for equation in ("Eq. 18", "Eq. A10", "Eq. A11", "Eq. B3", "Eq. 28", "Eq. 30", "Eq. 31"):
        assert f"  {equation}: " in out
    assert "18 of 18 derivations verified" in out


def test_verify_json(capsys):
    names = ["eq8_quasi_steady_precession", "eq27_31_cross_range"]
    assert main(["verify", "--json", *names]) == 0
    data = json.loads(capsys.readouterr().out)
    assert [d["name"] for d in data] == names
    for d in data:
        assert {"name", "equations", "verified", "discrepancy"} <= set(d)
        assert d["verified"] is True
    assert data[0]["discrepancy"] is None
    assert [x["equation"] for x in data[1]["discrepancy"]] == ["Eq. 28", "Eq. 30", "Eq. 31"]
    assert "Eq. 28" in data[1]["equations"]


def test_verify_latex(tmp_path, capsys):
    tex = tmp_path / "sub" / "derivations.tex"
    tex.parent.mkdir()      # rvcomp refuses a missing folder (tests/cli/test_output_policy.py)
    assert main(["verify", "appendix_a_inflection_points", "--latex", str(tex)]) == 0
    assert f"LaTeX written to {tex}" in capsys.readouterr().out
    text = tex.read_text()
    assert text.startswith(r"\documentclass") and r"\section{" in text
    assert "A10" in text and text.isascii()
    assert not list(tex.parent.glob(".*.tmp"))      # written atomically, nothing left over


def test_verify_verbose_lists_every_check(capsys):
    assert main(["verify", "-v", "eq13_xi_rate"]) == 0
    out = capsys.readouterr().out
    assert "pass [symbolic]" in out and "pass [numeric]" in out


def test_a_failing_derivation_gives_exit_status_1(monkeypatch, capsys):
    def wrong():
        """A deliberately wrong identity."""
        record = derivations.DerivationRecord("wrong", "x = x + 1", ("Eq. 0",))
        record.identity("x = x + 1", derivations.x - (derivations.x + 1))
        return record.result()
    wrong.equations = ("Eq. 0",)
    monkeypatch.setitem(derivations.DERIVATIONS, "wrong", wrong)
    assert main(["verify", "wrong", "eq13_xi_rate"]) == 1
    out = capsys.readouterr().out
    assert "FAILED  wrong" in out and "FAIL [symbolic] x = x + 1" in out
    assert main(["verify", "--json", "wrong"]) == 1
    assert json.loads(capsys.readouterr().out)[0]["verified"] is False


def test_unknown_derivation_exits_2_without_traceback():
    proc = subprocess.run([sys.executable, "-m", "rvcomp.cli", "verify", "eq99"],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert "eq99" in proc.stderr and "eq6_first_integral" in proc.stderr
    assert "Traceback" not in proc.stderr


def test_verify_help_has_examples(capsys):
    with pytest.raises(SystemExit) as info:
        main(["verify", "--help"])
    assert info.value.code == 0
    out = capsys.readouterr().out
    assert "rvcomp verify --latex" in out and "exit status" in out


def test_verify_list(capsys):
    assert main(["verify", "--list"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [ln.split()[0] for ln in lines] == list(derivations.derivation_names())
    assert "Eq. 28" in [ln for ln in lines if ln.startswith("eq27_31_cross_range")][0]


def test_building_the_parser_does_not_import_sympy():
    code = ("import sys; from rvcomp.cli import build_parser; build_parser(); "
            "print('rvcomp.derivations' in sys.modules)")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.stdout.strip() == "False"


def test_the_printed_text_is_the_library_report(capsys, monkeypatch, derivation_results):
    import re

    from rvcomp.reports.paper import verification_report

    names = ["eq8_quasi_steady_precession", "eq27_31_cross_range"]
    monkeypatch.setattr(derivations, "verify_all",
                        lambda names=None: [derivation_results[n] for n in names])
    assert main(["verify", *names]) == 0
    out = capsys.readouterr().out
    expected = verification_report([derivation_results[n] for n in names], 0.0)

    def untimed(text):
        return re.sub(r"discrepancies, \d+\.\d s", "discrepancies, … s", text)

    assert untimed(out) == untimed(expected + "\n")
