import json
import math
import re

import numpy as np
import pytest

from rvcomp.cli import main
from rvcomp.units import FOOT


def test_trade_json_and_plot(tmp_path, capsys):
    plot = tmp_path / "trade.png"
    assert main(["trade", "--theta0", "5 deg", "--trim", "0.01 deg", "--points", "5",
                 "--json", "--plot", str(plot)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["solver"]["status"] == "Solve_Succeeded"
    a, b = data["a_m"], data["b_m_s2"]
    # a: Eq. 26 per unit roll rate, by hand from the paper's parameter list (slug, ft),
    # I_x θ_0 (1 − C_A/C_Nα) / (m x_st); measured equal to the last bit.
    by_hand = 1.15 * math.radians(5) * (1 - 0.1 / 1.9) / (8.703 * 0.2) * FOOT
    assert a == pytest.approx(by_hand, rel=1e-12)
    # b: the 1/p law against the simulated trim dispersion at 0.5 rev/s, well below roll
    # resonance with two roll cycles in the window (measured 0.58 % above b/p).
    rates = np.array(data["sweep"]["roll_rate_rad_s"])
    half_rev = int(np.argmin(np.abs(rates - math.pi)))
    assert rates[half_rev] == pytest.approx(math.pi, rel=1e-12)
    assert data["sweep"]["trim_m_s"][half_rev] * math.pi == pytest.approx(b, rel=0.01)
    # The analytic optimum is the least of the model RSS sqrt((a p)² + (b/p)²), and of
    # a p + b/p, found by brute force on a grid of step 7e-5 in ln p.
    grid = np.geomspace(*data["bounds_rad_s"], 40001)
    rss_model = np.hypot(a * grid, b / grid)
    analytic = data["analytic_roll_rate_rad_s"]
    assert analytic == pytest.approx(grid[np.argmin(rss_model)], rel=1e-4)
    assert analytic == pytest.approx(grid[np.argmin(a * grid + b / grid)], rel=1e-4)
    assert data["analytic_rss_m_s"] == pytest.approx(rss_model.min(), rel=1e-8)
    # The NLP's optimum lies measured 2.7 % below it: the simulated trim dispersion rises
    # above b/p toward roll resonance.
    assert data["roll_rate_rad_s"] == pytest.approx(analytic, rel=0.04)
    assert data["window_m"] == [15000.0, 30000.0]
    assert len(data["sweep"]["roll_rate_rad_s"]) == 5
    assert plot.stat().st_size > 20_000


@pytest.mark.parametrize("argv, message", [
    (["--theta0", "95 deg"], "--theta0 = '95 deg': must be in (0, 90) deg"),
    (["--theta0", "-5 deg"], "--theta0 = '-5 deg': must be in (0, 90) deg"),
    (["--theta0", "0 deg"], "--theta0 = '0 deg': must be in (0, 90) deg"),
    (["--theta0", "3 m"], "--theta0 = '3 m': wrong dimension"),
    (["--theta0", "abc"], "--theta0 = 'abc': not a quantity"),
    (["--trim", "45 deg"], "--trim = '45 deg': must be in (0, 30) deg"),
    (["--trim", "-1 deg"], "--trim = '-1 deg': must be in (0, 30) deg"),
    (["--trim", "0 deg"], "--trim = '0 deg': must be in (0, 30) deg"),
    (["--trim-orientation", "1 m"], "--trim-orientation = '1 m': wrong dimension"),
    (["--trim-orientation", "inf deg"], "--trim-orientation = 'inf deg': must be finite"),
    (["--bounds", "4:1 rev/s"], "--bounds = '4:1 rev/s': LOW must be below HIGH"),
    (["--bounds", "0:1 rev/s"], "--bounds = '0:1 rev/s': must satisfy 0 < LOW < HIGH, in "
                                "rev/s"),
    (["--bounds", "1 rev/s"], "--bounds = '1 rev/s': must be LOW:HIGH"),
    (["--window", "30:15 km"], "--window = '30:15 km': LOW must be below HIGH"),
    (["--window", "-1:15 km"], "--window = '-1:15 km': must satisfy 0 <= LOW < HIGH < the "
                               "entry altitude (300 kft)"),
    (["--window", "15:500 km", "--units", "si"],
     "--window = '15:500 km': must satisfy 0 <= LOW < HIGH < the entry altitude (91.44 km)"),
    (["--points", "2"], "--points = 2: must be an integer of at least 3"),
])
def test_bad_trade_options_echo_the_flag_and_the_text(argv, message, capsys):
    assert main(["trade", *argv]) == 2
    err = capsys.readouterr().err.replace('"', "'")     # the text typed, in either quotes
    assert err.startswith(f"rvcomp: error: {message}") and "Traceback" not in err
    assert not re.search(r"\brad\b|\d{6}", err)     # no radians, no converted SI digits
