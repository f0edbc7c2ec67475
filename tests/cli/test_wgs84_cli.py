"""The command line on geodetic cases: bad input exits 2 naming the field, --history writes."""

import json
import math
import subprocess
import sys

import pandas as pd
import pytest

from rvcomp.case import paper_case_path
from rvcomp.cli import main

GEODETIC = """
[targeting]
earth = "wgs84"
target_latitude = "28.5 deg"
target_longitude = "-78.99 deg"

[aerodynamics]
mach = [2, 3, 5, 8, 12, 16, 20, 25, 30]
axial_force_coefficient = [0.16, 0.145, 0.13, 0.118, 0.11, 0.105, 0.102, 0.1, 0.1]
normal_force_slope = [1.62, 1.68, 1.75, 1.81, 1.86, 1.88, 1.9, 1.9, 1.9]
static_margin = ["0.14 ft", "0.15 ft", "0.165 ft", "0.18 ft", "0.19 ft", "0.195 ft", "0.2 ft",
                 "0.2 ft", "0.2 ft"]

[wind]
altitude = ["0 km", "10 km", "20 km"]
east = ["5 m/s", "30 m/s", "0 m/s"]
north = ["0 m/s", "-5 m/s", "0 m/s"]
"""
ENTRY = 'misalignment_orientation = "0 deg"'
GEODETIC_ENTRY = (ENTRY + '\nlatitude = "28.5 deg"\nlongitude = "-80.6 deg"\n'
                  'azimuth = "90 deg"')


def write_case(tmp_path, text, entry=GEODETIC_ENTRY, name="case.toml"):
    path = tmp_path / name
    path.write_text(paper_case_path().read_text().replace(ENTRY, entry) + text)
    return str(path)


def run(args, capsys):
    status = main(args)
    captured = capsys.readouterr()
    return status, captured.out, captured.err


@pytest.mark.parametrize("entry, text, field", [
    (GEODETIC_ENTRY.replace('"28.5 deg"', '"95 deg"'), GEODETIC, "entry.latitude"),
    (GEODETIC_ENTRY, GEODETIC.replace("[2, 3, 5,", "[2, 5, 3,"), "aerodynamics.mach[2]"),
    (ENTRY, GEODETIC.split("[aerodynamics]")[0].replace('earth = "wgs84"', 'earth = "flat"')
     .replace('target_latitude = "28.5 deg"\ntarget_longitude = "-78.99 deg"\n', "")
     + "[wind]" + GEODETIC.split("[wind]")[1], "wind.east"),
    (GEODETIC_ENTRY, "", "entry.latitude"),
    (GEODETIC_ENTRY, GEODETIC.replace('"0.165 ft"', '"-0.165 ft"'),
     "aerodynamics.static_margin[2]"),
])
def test_bad_input_exits_2_naming_the_field(tmp_path, capsys, entry, text, field):
    path = write_case(tmp_path, text, entry)
    for command in ("simulate", "compensate"):
        status, _, err = run([command, path], capsys)
        assert status == 2 and err.startswith("rvcomp: error: ") and field in err, err
        assert err.count("\n") == 1 and "Traceback" not in err


def test_bad_input_exits_2_in_a_new_process_too(tmp_path):
    path = write_case(tmp_path, GEODETIC, GEODETIC_ENTRY.replace('"28.5 deg"', '"91 deg"'))
    proc = subprocess.run([sys.executable, "-m", "rvcomp.cli", "compensate", path],
                          capture_output=True, text=True)
    assert proc.returncode == 2 and "entry.latitude" in proc.stderr
    assert "Traceback" not in proc.stderr


@pytest.mark.slow
def test_robust_compensation_and_the_orientation_sweep_on_a_geodetic_case(tmp_path, capsys):
    path = write_case(tmp_path, GEODETIC + "\n[targeting.robust]\nvalidation_samples = 4\n")
    plot, out = tmp_path / "sweep.png", tmp_path / "out.json"
    status, text, err = run(["compensate", path, "--robust", "3", "--plot", str(plot),
                             "--sweep-points", "4", "--out", str(out)], capsys)
    assert status == 0, err
    data = json.loads(out.read_text())
    assert data["robust"]["samples"] == 3 and len(data["orientation_sweep"]["miss_m"]) == 4
    assert plot.stat().st_size > 10_000


def test_a_history_in_an_unknown_format_exits_2(tmp_path, capsys):
    path = write_case(tmp_path, GEODETIC)
    status, _, err = run(["simulate", path, "--history", str(tmp_path / "h.xlsx")], capsys)
    assert status == 2 and "--history" in err and ".csv or .parquet" in err


@pytest.fixture(scope="module")
def compensated(tmp_path_factory):
    folder = tmp_path_factory.mktemp("geodetic")
    path = write_case(folder, GEODETIC)
    history = folder / "corrected.parquet"
    from contextlib import redirect_stdout
    from io import StringIO
    out, data = StringIO(), folder / "result.json"
    with redirect_stdout(out):
        status = main(["compensate", path, "--out", str(data), "--history", str(history)])
    return status, json.loads(data.read_text()), history, out.getvalue()


def test_compensate_json_and_the_corrected_history(compensated):
    status, data, history, _ = compensated
    assert status == 0 and data["residual_miss_m"] < 0.01
    assert data["corrected_impact"]["latitude_deg"] == pytest.approx(28.5, abs=1e-7)
    assert {"nominal_impact", "impact", "mach", "wind_shift_m", "ground_frame"} <= set(data)
    table = pd.read_parquet(history)
    assert table["altitude_m"].iloc[-1] == 0.0
    # The history is the corrected, misaligned path: it ends on the target.
    # 2e-9 rad is 1.3 cm: the history is flown with the NLP's integrator (Adams 1e-10).
    assert table["latitude_rad"].iloc[-1] == pytest.approx(math.radians(28.5), abs=2e-9)
    assert table["longitude_rad"].iloc[-1] == pytest.approx(math.radians(-78.99), abs=2e-9)


def test_compensate_text_gives_the_impacts_in_degrees(compensated):
    status, _, _, out = compensated
    assert status == 0
    for text in ("corrected impact      latitude +28.500000 deg, longitude -78.990000 deg",
                 "Mach number", "wind shift", "wgs84 (J2 gravity, rotating)"):
        assert text in out, text


def test_simulate_reports_the_3d_trajectory_and_writes_a_history(tmp_path, capsys):
    path = write_case(tmp_path, GEODETIC)
    history = tmp_path / "path.csv"
    status, out, _ = run(["simulate", path, "--history", str(history)], capsys)
    assert status == 0 and "3-D trajectory to impact (wgs84 Earth)" in out
    assert "Mach 25.581 at entry" in out and "time history written" in out
    assert "wind shift of the nominal impact: downrange +" in out
    table = pd.read_csv(history)
    assert len(table) > 3000 and table["mach"].iloc[0] == pytest.approx(25.58, abs=0.01)
