import json

import pytest

import rvcomp.io
import rvcomp.paper
from rvcomp.cli import main
from rvcomp.units import FOOT

from .presentation import assert_in_units

FILES = ("fig4.png", "fig5.png", "fig6.png", "fig7_fig8.png", "figA1.png", "report.md",
         "paper.json")


def test_paper_prints_the_report_and_writes_files(tmp_path, capsys):
    assert main(["paper", "--out", str(tmp_path)]) == 0
    text = capsys.readouterr().out
    assert "Table 1" in text and "| V̄− from Eq. 23 | -2.9 |" in text
    assert text.rstrip().endswith("written to " + str(tmp_path) + "/: " + ", ".join(FILES))
    for name in FILES:
        assert (tmp_path / name).stat().st_size > 1000
    assert (tmp_path / "report.md").read_text() in text
    assert json.loads((tmp_path / "paper.json").read_text())["files"] == [
        str(tmp_path / name) for name in FILES]


def test_paper_json_in_si(tmp_path, capsys, monkeypatch):
    # The figures are the text run's; here only what --json prints (the writing is skipped).
    monkeypatch.setattr(rvcomp.paper, "write_paper", lambda out, rep, **options: rep)
    assert main(["paper", "--out", str(tmp_path), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    rows = data["table1"]
    assert [r["K"] for r in rows] == [0.5, 1.0, 2.0, 4.0, 8.0]
    # CR/θ_0 is predicted (no parameter fitted to it): within 0.34 % of the print, measured.
    assert rows[1]["cr_per_theta0_m_per_rad"] == pytest.approx(110 * FOOT, rel=0.004)
    numbers = {n["name"]: n for n in data["paper_numbers"]}
    eq23 = numbers["V̄− from Eq. 23"]
    assert eq23["unit"] == "m/s" and eq23["paper"] == pytest.approx(-2.90 * FOOT)
    # Measured 0.0019 ft/s from the print, which rounds to ±0.005 ft/s.
    assert eq23["rvcomp"] == pytest.approx(-2.90 * FOOT, abs=0.005 * FOOT)
    for n in data["paper_numbers"]:
        assert {"name", "paper", "rvcomp", "unit", "difference", "note"} <= n.keys()
    assert numbers["Table 1 h_1 at K = 1"]["note"].startswith("fitted:")
    assert data["reference_density"]["implied_eq28_corrected_kg_m3"] > 0


def test_paper_help_has_examples(capsys):
    with pytest.raises(SystemExit) as info:
        main(["paper", "--help"])
    assert info.value.code == 0
    text = capsys.readouterr().out
    assert "examples:" in text and "--json" in text and "rvcomp-paper" in text


def test_out_that_is_a_file_exits_2(tmp_path, capsys):
    target = tmp_path / "a_file"
    target.write_text("x")
    assert main(["paper", "--out", str(target)]) == 2
    err = capsys.readouterr().err
    assert "--out" in err and "Traceback" not in err


@pytest.fixture(scope="module")
def reproduction(paper_case, paper_result):
    return rvcomp.paper.reproduce_paper(paper_case, paper_result)


def _paper_run(monkeypatch, capsys, reproduction, *argv):
    """``rvcomp paper ARGV`` on a reproduction computed once; the figures kept, not saved."""
    figures = {}
    monkeypatch.setattr(rvcomp.paper, "reproduce_paper", lambda case=None: reproduction)
    monkeypatch.setattr(rvcomp.io, "save_figure",
                        lambda fig, path, **options: figures.setdefault(path.name, fig))
    code = main(["paper", *argv])
    return code, capsys.readouterr(), figures


def test_units_si_prints_and_writes_si(tmp_path, capsys, monkeypatch, reproduction):
    code, captured, figures = _paper_run(monkeypatch, capsys, reproduction,
                                         "--out", str(tmp_path), "--units", "si")
    assert code == 0
    assert (tmp_path / "report.md").read_text() in captured.out
    assert_in_units(captured.out, "si")
    # The paper's Fig. 7 value, -2.60 ft/s, converted with its 3 digits (0.3048 m/ft).
    assert f"| average v of the exact solution (Fig. 7) | {-2.60 * 0.3048:.3g} |" in captured.out
    ax_v, ax_w = figures["fig7_fig8.png"].axes[:2]
    assert ax_v.get_ylabel().endswith("[km]") and ax_v.get_xlabel().endswith("[m/s]")
    assert ax_w.get_xlabel().endswith("[m/s]")
    # paper.json is SI whatever --units says.
    eq23 = {n["name"]: n for n in json.loads((tmp_path / "paper.json").read_text())[
        "paper_numbers"]}["V̄− from Eq. 23"]
    assert eq23["unit"] == "m/s" and eq23["paper"] == pytest.approx(-2.90 * FOOT)


@pytest.mark.parametrize("units", [None, "case", "english"])
def test_default_and_english_are_the_papers_units(tmp_path, capsys, monkeypatch,
                                                  reproduction, units):
    argv = ["--out", str(tmp_path)] + (["--units", units] if units else [])
    code, captured, figures = _paper_run(monkeypatch, capsys, reproduction, *argv)
    assert code == 0
    # What the report was before --units existed: the paper's values as printed.
    assert captured.out.startswith(rvcomp.paper.report_markdown(reproduction))
    assert "| V̄− from Eq. 23 | -2.9 | -2.898 |" in captured.out
    assert "m/s" not in captured.out
    ax_v = figures["fig7_fig8.png"].axes[0]
    assert ax_v.get_ylabel().endswith("[kft]") and ax_v.get_xlabel().endswith("[ft/s]")


def test_bad_units_exits_2(tmp_path, capsys):
    with pytest.raises(SystemExit) as info:
        main(["paper", "--out", str(tmp_path / "p"), "--units", "metric"])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert "--units" in err and "'metric'" in err and "Traceback" not in err
    assert not (tmp_path / "p").exists()


def test_help_says_what_units_does(capsys):
    with pytest.raises(SystemExit):
        main(["paper", "--help"])
    text = capsys.readouterr().out
    assert "--units {case,si,english}" in text and "no --units" not in text
