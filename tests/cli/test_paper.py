import json

import pytest

import rvcomp.paper
from rvcomp.cli import main
from rvcomp.units import FOOT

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
