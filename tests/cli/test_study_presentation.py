"""montecarlo, sweep and trade: one unit system per run, clean numbers, aligned tables,
summary() equal to what the command prints, range warnings, flags echoed as typed."""

import contextlib
import io
import re
import warnings

import pytest

import rvcomp
from rvcomp import studies
from rvcomp.case import load_case, paper_case_path
from rvcomp.cli import main
from rvcomp.studies.sweep import SweepResult
from rvcomp.studies.trade import roll_rate_trade

UNCERTAIN = paper_case_path().read_text() + """
[uncertainty]
seed = 5
samples = 6
angle_of_attack = {dist = "rayleigh", scale = "3 deg"}
misalignment_orientation = {dist = "uniform", low = "0 deg", high = "360 deg"}
"""

SYSTEMS = ("case", "si", "english")


@pytest.fixture(scope="module")
def case_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("present") / "uncertain.toml"
    path.write_text(UNCERTAIN)
    return path


def _argv(command, case_file):
    return {"montecarlo": ["montecarlo", str(case_file), "--quiet"],
            "sweep": ["sweep", "--param", "roll_rate=0:2 rev/s:2", "--quiet"],
            "trade": ["trade", "--theta0", "5 deg", "--trim", "0.01 deg", "--points", "3"]
            }[command]


def _run(argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = main(argv)
    return status, out.getvalue(), err.getvalue()


@pytest.fixture(scope="module")
def printed(case_file):
    """(status, stdout, stderr) of each command in each unit system."""
    return {(command, system): _run([*_argv(command, case_file), "--units", system])
            for command in ("montecarlo", "sweep", "trade") for system in SYSTEMS}


@pytest.fixture(scope="module")
def results(case_file):
    """The same studies through the Python API."""
    case = load_case(case_file)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        mc = studies.monte_carlo(case, progress=False)
        mc.uncertainty = case.sections["uncertainty"]
        paper = rvcomp.paper_case()
        rates = {"roll_rate": [0.0, 4 * 3.141592653589793]}
        sweep = SweepResult(paper, ["entry.roll_rate"], studies.sweep(paper, rates,
                                                                      progress=False))
        trade = roll_rate_trade(paper, 5 * 3.141592653589793 / 180,
                                0.01 * 3.141592653589793 / 180, sweep_points=3)
    return {"montecarlo": mc, "sweep": sweep, "trade": trade}


# Tokens of the other system: a word-bounded unit, or one in an axis/column bracket.
_SI_TOKENS = re.compile(r"(?<![\w/*])(m|km|m/s|km/s|kg|m/s\*\*2)(?![\w/*])")
_ENGLISH_TOKENS = re.compile(r"(?<![\w/*])(ft|kft|ft/s|kft/s|slug|ft/s\*\*2)(?![\w/*])")
# +0, -0 or a bare 0 with a sign: rounding residue shown as a result.
_SIGNED_ZERO = re.compile(r"(?<![\w.])[+-]0(?![\d.e])")


@pytest.mark.parametrize("command", ["montecarlo", "sweep", "trade"])
@pytest.mark.parametrize("system", SYSTEMS)
def test_every_number_in_one_unit_system(printed, command, system):
    status, out, _ = printed[command, system]
    assert status == 0
    if system in ("si",):
        assert not _ENGLISH_TOKENS.search(out), _ENGLISH_TOKENS.search(out)
        assert _SI_TOKENS.search(out)
    else:   # the paper's case is written in English units
        assert not _SI_TOKENS.search(out), _SI_TOKENS.search(out)
        assert _ENGLISH_TOKENS.search(out)
        assert _body(out) == _body(printed[command, "english"][1])
    assert not _SIGNED_ZERO.search(out), _SIGNED_ZERO.search(out)


@pytest.mark.parametrize("command, rows", [("montecarlo", 3), ("sweep", 2), ("trade", 3)])
@pytest.mark.parametrize("system", ["si", "english"])
def test_tables_are_aligned(printed, command, rows, system):
    lines = printed[command, system][1].splitlines()
    # The units row ([ft], [m/s], ...) follows the header; every row has its length.
    units_row = next(i for i, line in enumerate(lines) if line.strip().startswith("["))
    table = lines[units_row - 1:units_row + 1 + rows]
    assert len({len(line) for line in table}) == 1, table
    # Columns end where their titles end: each title's right edge is a cell's in every row.
    header = table[0]
    edges = [m.end() for m in re.finditer(r"\S+(?: \S+)*", header)]
    for line in table[1:]:
        for edge in edges[1:]:
            assert line[edge - 1] != " ", (line, edge)


def _body(text: str) -> str:
    """The printed text without its timings and the notices of files written."""
    text = re.sub(r"to impact in [\d.]+ s", "to impact in T s", text)
    text = re.sub(r"iterations, [\d.]+ s\)", "iterations, T s)", text)
    return "\n".join(line for line in text.splitlines() if " written to " not in line)


@pytest.mark.parametrize("command", ["montecarlo", "sweep", "trade"])
@pytest.mark.parametrize("system", SYSTEMS)
def test_summary_is_what_the_command_prints(printed, results, command, system):
    result = results[command]
    assert _body(result.summary(system)) == _body(printed[command, system][1])
    text = repr(result)
    assert len(text) < 300 and "\n" not in text and text.startswith(type(result).__name__)


def test_results_to_dict_keys_carry_units(results):
    trade = results["trade"].to_dict()
    for name in ("theta0_rad", "trim_angle_rad", "bounds_rad_s", "roll_rate_rad_s", "rss_m_s",
                 "a_m", "b_m_s2", "analytic_roll_rate_rad_s", "fitted_roll_rate_rad_s",
                 "rss_at_analytic_m_s", "window_m"):
        assert name in trade
    assert results["trade"].window.to_dict() == {"low_m": 15e3, "high_m": 30e3, "points": 1501}
    mc = results["montecarlo"].to_dict()
    assert {"samples", "seed", "max_residual_m", "wall_time_s"} <= set(mc)
    assert results["montecarlo"].to_dataframe() is results["montecarlo"].table
    assert list(results["trade"].to_dataframe().index) == trade["sweep"]["roll_rate_rad_s"]
    sweep = results["sweep"]
    assert sweep.to_dict()["parameters"] == ["entry.roll_rate"]
    assert len(sweep.to_dataframe()) == sweep.points == 2


def test_sweep_without_roll_says_so_and_warns_once(printed):
    _, out, err = printed["sweep", "english"]
    zero = next(line for line in out.splitlines() if line.strip().startswith("0 rev/s"))
    # The exact values stand; the closed forms of a non-spinning point are not shown.
    # V-bar and h1 too: no complete precession cycle, no quarter cycle without roll.
    assert zero.count("n/a") == 8
    assert "V-bar n/a: no complete precession cycle at 1 of 2 points" in out
    assert "n/a (no roll): at 1 of 2 points the roll rate is 0" in out
    warned = [line for line in err.splitlines() if "non-spinning" in line]
    assert len(warned) == 1 and warned[0].startswith(
        "rvcomp: warning: sweep at entry.roll_rate = 0 rev/s, 1 of 2 points: ")


def test_sweep_miss_columns_are_signed_and_magnitudes_labelled(printed):
    _, out, _ = printed["sweep", "english"]
    header = out.splitlines()[2]
    assert "|miss|" in header and "|Eq. 27|" in header and "miss cross" in header
    spinning = next(line for line in out.splitlines() if line.strip().startswith("2 rev/s"))
    cells = spinning.split()
    # miss down, miss cross, |miss|, Eq. 27 down, Eq. 27 cross, |Eq. 27| (compensate:
    # closed form crossrange -60.47 ft, |miss| 57.48 ft).
    assert cells[-6:] == ["-7.219", "-57.03", "57.48", "0", "-60.47", "60.47"]


def test_trade_warns_of_its_bounds_outside_the_theory(printed):
    _, _, err = printed["trade", "case"]
    warned = [line for line in err.splitlines() if line.startswith("rvcomp: warning: trade")]
    assert len(warned) == 1
    assert warned[0].startswith("rvcomp: warning: trade at roll rate p = 0.25 rev/s (the lower "
                                "bound), theta0 = 5 deg, 1 of 2 points: K = 0.201 is far outside")


@pytest.mark.parametrize("command, plot_function", [("montecarlo", "plot_monte_carlo"),
                                                    ("sweep", "plot_sweep"),
                                                    ("trade", "plot_roll_rate_trade")])
def test_plots_take_the_unit_system(command, plot_function, case_file, tmp_path, monkeypatch):
    import rvcomp.plotting

    seen = {}
    original = getattr(rvcomp.plotting, plot_function)

    def recording(*args, **kwargs):
        seen["units"] = kwargs.get("units")
        return original(*args, **kwargs)

    monkeypatch.setattr(rvcomp.plotting, plot_function, recording)
    argv = [*_argv(command, case_file), "--units", "si", "--plot", str(tmp_path / "p.png")]
    if command == "sweep":
        argv[2] = "roll_rate=1:2 rev/s:2"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert _run(argv)[0] == 0
    assert seen["units"].system == "si"
    assert (tmp_path / "p.png").read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize("argv, message", [
    (["sweep", "--param", "static_margin=-1:1 ft:3", "--no-miss", "--quiet"],
     "--param = 'static_margin=-1:1 ft:3': its value vehicle.static_margin = -1 ft is not "
     "allowed: must be a positive static margin"),
    (["sweep", "--param", "static_margin=-1:1 ft:3", "--no-miss", "--quiet", "--units", "si"],
     "--param = 'static_margin=-1:1 ft:3': its value vehicle.static_margin = -0.3048 m is not "
     "allowed"),
    (["sweep", "--param", "angle_of_attack=10:100 deg:3", "--no-miss", "--quiet"],
     "--param = 'angle_of_attack=10:100 deg:3': its value entry.angle_of_attack = 100 deg is "
     "not allowed: must be in [0, 90) deg"),
    (["sweep", "--param", "roll_rate=1:2 m:2", "--quiet"],
     "--param = 'roll_rate=1:2 m:2': START '1 m': wrong dimension"),
    (["sweep", "--param", "roll_rate=1:x rev/s:2", "--quiet"],
     "--param = 'roll_rate=1:x rev/s:2': START '1 x rev/s': not a quantity"),
    (["trade", "--window", "15:30"], "--window = '15:30': LOW '15': wrong dimension"),
    (["trade", "--bounds", "0.5:x rev/s"], "--bounds = '0.5:x rev/s': LOW '0.5 x rev/s': "
                                           "not a quantity"),
    (["sweep", "--param", "roll_rate=1:2 rev/s:0", "--quiet"],
     "--param = 'roll_rate=1:2 rev/s:0': N must be a positive integer"),
    (["sweep", "--param", "roll_rate=1:2 rev/s:2", "--param", "roll_rate=1:3 rev/s:2"],
     "--param = 'roll_rate=1:2 rev/s:2 roll_rate=1:3 rev/s:2': names the same field twice"),
    (["sweep", "--param", "roll_rate=1:2 rev/s:2", "--workers", "0", "--quiet"],
     "--workers = 0: must be a positive integer"),
    (["montecarlo", "--max-residual", "-1 cm", "--quiet"],
     "--max-residual = '-1 cm': must be a positive length, e.g. '1 cm'"),
    (["montecarlo", "--max-residual", "0 cm", "--quiet"],
     "--max-residual = '0 cm': must be a positive length"),
    (["montecarlo", "--max-residual", "1 s", "--quiet"],
     "--max-residual = '1 s': wrong dimension"),
    (["montecarlo", "--samples", "0", "--quiet"], "--samples = 0: must be a positive integer"),
    (["montecarlo", "--seed", "-1", "--quiet"], "--seed = -1: must be a non-negative integer"),
    (["montecarlo", "--chunk-size", "0", "--quiet"],
     "--chunk-size = 0: must be a positive integer"),
    (["montecarlo", "--iterations", "-1", "--samples", "2", "--quiet"],
     "--iterations = -1: must be a positive integer"),
    (["montecarlo", "--workers", "0", "--samples", "2", "--quiet"],
     "--workers = 0: must be a positive integer"),
    (["montecarlo", "--threads", "0", "--samples", "2", "--quiet"],
     "--threads = 0: must be a positive integer"),
])
def test_bad_study_options_echo_the_flag_and_the_text(argv, message):
    status, _, err = _run(argv)
    assert status == 2 and "Traceback" not in err
    # The value typed is echoed in quotes, single or double.
    assert f"rvcomp: error: {message}" in err.replace('"', "'"), err
    assert not re.search(r"\d{6}", err)        # no converted SI digits


def test_trade_of_a_non_spinning_case_needs_bounds(tmp_path):
    # No roll: the default bounds (p/8 to 2p of the case's roll rate) would be nonsense.
    path = tmp_path / "no_roll.toml"
    path.write_text(paper_case_path().read_text().replace('roll_rate = "2 rev/s"',
                                                          'roll_rate = "0 rev/s"'))
    status, _, err = _run(["trade", str(path), "--theta0", "5 deg"])
    assert status == 2
    assert err.startswith('rvcomp: error: --bounds = "(missing)": give roll-rate bounds for a '
                          "non-rolling case")


def test_sweep_of_a_non_spinning_case_gives_no_closed_form(tmp_path):
    path = tmp_path / "no_roll.toml"
    path.write_text(paper_case_path().read_text().replace('roll_rate = "2 rev/s"',
                                                          'roll_rate = "0 rev/s"'))
    status, out, err = _run(["sweep", str(path), "--param", "static_margin=0.1:0.2 ft:2",
                             "--no-miss", "--quiet"])
    assert status == 0
    rows = [line for line in out.splitlines() if line.strip().endswith("n/a")]
    assert len(rows) == 2 and all(line.count("n/a") == 7 for line in rows)
    warned = [line for line in err.splitlines() if "non-spinning" in line]
    assert len(warned) == 1 and "static_margin = 0.1 ft; vehicle.static_margin = 0.2 ft, " \
        "2 of 2 points" in warned[0]
