import json
import math

import pytest

from rvcomp.cli import main


def test_trade_json_and_plot(tmp_path, capsys):
    plot = tmp_path / "trade.png"
    assert main(["trade", "--theta0", "5 deg", "--trim", "0.01 deg", "--points", "5",
                 "--json", "--plot", str(plot)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["solver"]["status"] == "Solve_Succeeded"
    p_nlp = data["optimum"]["roll_rate_rad_s"]
    a, b = data["analytic"]["a_m"], data["analytic"]["b_m_s2"]
    assert data["analytic"]["roll_rate_rad_s"] == pytest.approx(math.sqrt(b / a), rel=1e-12)
    assert p_nlp == pytest.approx(math.sqrt(b / a), rel=0.05)
    assert data["window_m"] == [15000.0, 30000.0]
    assert len(data["sweep"]["roll_rate_rad_s"]) == 5
    assert plot.stat().st_size > 20_000


@pytest.mark.parametrize("argv, field", [
    (["--bounds", "4:1 rev/s"], "--bounds"),
    (["--trim", "45 deg"], "trim_angle"),
    (["--window", "30:15 km"], "--window"),
    (["--theta0", "3 m"], "--theta0"),
])
def test_bad_trade_options_exit_2(argv, field, capsys):
    assert main(["trade", *argv]) == 2
    assert field in capsys.readouterr().err
