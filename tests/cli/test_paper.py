import json

import pytest

from rvcomp.cli import main

FT = 0.3048


@pytest.fixture(scope="module")
def json_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("paper")
    return out, ["paper", "--out", str(out), "--json"]


def test_paper_prints_the_report_and_writes_files(tmp_path, capsys):
    assert main(["paper", "--out", str(tmp_path)]) == 0
    text = capsys.readouterr().out
    assert "Table 1" in text and "| V̄− from Eq. 23 | -2.9 |" in text
    for name in ("fig4.png", "fig5.png", "fig6.png", "fig7_fig8.png", "figA1.png", "report.md",
                 "paper.json"):
        assert (tmp_path / name).stat().st_size > 1000


def test_paper_json_in_si(json_run, capsys):
    out, argv = json_run
    assert main(argv) == 0
    data = json.loads(capsys.readouterr().out)
    rows = data["table1"]
    assert [r["K"] for r in rows] == [0.5, 1.0, 2.0, 4.0, 8.0]
    assert rows[1]["h1_m"] == pytest.approx(255 * 304.8, abs=304.8)
    assert rows[1]["cr_per_theta0_m_per_rad"] == pytest.approx(110 * FT, rel=0.01)
    numbers = {n["name"]: n for n in data["paper_numbers"]}
    eq23 = numbers["V̄− from Eq. 23"]
    assert eq23["unit"] == "m/s" and eq23["paper"] == pytest.approx(-2.90 * FT)
    assert eq23["rvcomp"] == pytest.approx(-2.90 * FT, abs=0.005 * FT)
    for n in data["paper_numbers"]:
        assert {"name", "paper", "rvcomp", "unit"} <= n.keys()
    assert data["reference_density"]["implied_eq28_corrected_kg_m3"] > 0
    assert json.loads((out / "paper.json").read_text())["table1"] == rows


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
