import json
import subprocess
import sys

import pytest

from rvcomp.case import paper_case_path
from rvcomp.cli import main


def test_simulate_prints_a_summary(capsys):
    assert main(["simulate"]) == 0
    out = capsys.readouterr().out
    assert "net dispersion velocity" in out and "ft/s" in out and "K = 1.68" in out


def test_simulate_json_in_si(capsys, tmp_path):
    plot = tmp_path / "fig7.png"
    assert main(["simulate", "--json", "--plot", str(plot)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["precession_mode"] == "negative"
    assert data["K"] == pytest.approx(1.68, abs=0.05)
    assert data["closed_form_velocity_m_s"] == pytest.approx(-2.90 * 0.3048, abs=0.002)
    assert plot.stat().st_size > 10_000


def test_bad_case_file_exits_2_without_traceback(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(paper_case_path().read_text().replace('"8.703 slug"', '"8.703 m"'))
    proc = subprocess.run([sys.executable, "-m", "rvcomp.cli", "simulate", str(bad)],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert "vehicle.mass" in proc.stderr and "Traceback" not in proc.stderr


def test_unknown_option_exits_2(capsys):
    with pytest.raises(SystemExit) as info:
        main(["simulate", "--nope"])
    assert info.value.code == 2


def test_unwritable_output_exits_2_naming_the_file(capsys):
    # /proc exists (the folder check passes) but no file can be created in it.
    assert main(["simulate", "--plot", "/proc/fig.png"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("rvcomp: error: cannot access '/proc/fig.png'")


def test_building_the_parser_imports_no_simulation_or_targeting():
    # Every command's start builds the whole parser: the commands import their work in run.
    heavy = ("rvcomp.targeting", "rvcomp.theory", "rvcomp.simulation", "rvcomp.plotting",
             "pymap3d", "scipy", "pandas", "matplotlib")
    code = ("import sys; from rvcomp.cli import build_parser; build_parser(); "
            f"print([m for m in {heavy!r} if m in sys.modules])")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=True)
    assert proc.stdout.strip() == "[]"


def test_the_paper_reference_is_printed_for_the_paper_case_only(capsys, tmp_path):
    assert main(["simulate"]) == 0
    assert "(paper, Fig. 7: -2.60 ft/s)" in capsys.readouterr().out
    other = tmp_path / "other.toml"
    other.write_text(paper_case_path().read_text().replace('"20 deg"', '"10 deg"'))
    assert main(["simulate", str(other)]) == 0
    out = capsys.readouterr().out
    assert "mean over the first three cycles" in out and "paper, Fig. 7" not in out
