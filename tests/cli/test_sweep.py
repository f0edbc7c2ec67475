import json

import pytest

from rvcomp import studies
from rvcomp.cli import main

FT = 0.3048


def test_sweep_json_beside_the_closed_forms(capsys):
    assert main(["sweep", "--param", "roll_rate=1:2 rev/s:2", "--json", "--quiet"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["parameters"] == ["entry.roll_rate"]
    rows = data["rows"]
    assert [r["point"] for r in rows] == [0, 1]
    paper = rows[1]
    assert paper["eq23_m_s"] / FT == pytest.approx(-2.90, abs=0.005)
    assert paper["v_bar_m_s"] / FT == pytest.approx(-2.6, abs=0.1)
    # The 3-D miss beside Eq. 27 with Eq. 30 (the targeting issue asks for 25 %).
    assert paper["miss_m"] == pytest.approx(paper["closed_form_miss_m"], rel=0.25)
    assert rows[1]["miss_m"] / rows[0]["miss_m"] == pytest.approx(2, rel=0.1)


def test_two_parameter_sweep_table_and_plot(tmp_path, capsys):
    out, plot = tmp_path / "s.csv", tmp_path / "s.png"
    assert main(["sweep", "--param", "roll_rate=1:2 rev/s:2", "--param",
                 "angle_of_attack=5:10 deg:2", "--no-miss", "--quiet", "--out", str(out),
                 "--plot", str(plot)]) == 0
    text = capsys.readouterr().out
    assert "Eq. 23" in text and "h1 [kft]" in text
    table = studies.read_table(out)
    assert len(table) == 4 and "miss_m" not in table
    assert plot.stat().st_size > 20_000


@pytest.mark.parametrize("param", ["roll_rate=1:2", "wingspan=1:2 m:3",
                                   "angle_of_attack=10:100 deg:3"])
def test_bad_sweep_parameter_exits_2(param, capsys):
    assert main(["sweep", "--param", param, "--quiet", "--no-miss"]) == 2
    assert "--param" in capsys.readouterr().err
