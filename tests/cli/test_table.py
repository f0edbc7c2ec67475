"""``rvcomp table``: the grid, the output files, the JSON and the errors."""

import json

import pytest
import xarray as xr

from rvcomp.cli import main

GRID = ["--grid", "angle_of_attack=0:20 deg:2", "--grid", "misalignment_orientation=0:360 deg:5"]


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("table")


@pytest.fixture(scope="module")
def first_run(run_dir):
    """One small table (10 solves) with every output, run once for these tests."""
    import contextlib
    import io

    out = io.StringIO()
    argv = ["table", *GRID, "--out", str(run_dir / "t.nc"), "--c-code",
            str(run_dir / "t.c"), "--validate", "12", "--seed", "4", "--plot",
            str(run_dir / "r.png"), "--json"]
    with contextlib.redirect_stdout(out):
        assert main(argv) == 0
    return argv, json.loads(out.getvalue())


def test_json_has_points_wall_time_and_validation(first_run):
    _, data = first_run
    assert data["points"] == 10 and data["solved"] == 10 and data["failed"] == []
    assert data["wall_s"] > 0 and data["table_wall_s"] > 0
    assert data["fields"] == ["entry.angle_of_attack", "entry.misalignment_orientation"]
    v = data["validation"]
    assert v["samples"] == 12
    assert 0 < v["rms_residual_m"] <= v["max_residual_m"]
    assert 0 < v["p95_residual_m"] <= v["max_residual_m"]
    assert v["max_fraction_of_uncompensated"] > 0
    assert data["model"]["outputs"] == ["delta_flight_path_angle", "delta_heading",
                                        "aim_offset_downrange", "aim_offset_crossrange"]


def test_files_are_written_and_marked(first_run, run_dir):
    with xr.open_dataset(run_dir / "t.nc") as table:
        assert table.attrs["complete"] == 1
        assert table["delta_heading"].attrs["units"] == "rad"
    assert "rvcomp_correction" in (run_dir / "t.h").read_text()
    assert (run_dir / "r.png").stat().st_size > 10_000
    marker = json.loads((run_dir / ".rvcomp-outputs.json").read_text())
    assert {"t.nc", "t.c", "t.h", "r.png"} <= set(marker)
    assert marker["t.nc"]["command"] == "table"


def test_a_rerun_finds_the_table_complete(first_run, capsys):
    argv, data = first_run
    text_argv = [a for a in argv if a != "--json"]
    assert main(text_argv) == 0
    out = capsys.readouterr().out
    assert "10 grid points: 10 solved, 0 failed" in out
    assert "validation            12 random points" in out
    # Nothing solved again: the stored solve time is what the first run measured.
    assert f"{data['table_wall_s']:.1f} s of solves" in out


@pytest.mark.parametrize("spec, part", [
    ("entry.bogus=0:1 deg:3", "is not a case field"),
    ("angle_of_attack=0 dg:20 deg:3", "'0 dg'"),
    ("angle_of_attack=0 deg:0 deg:1", "N >= 2"),
    ("angle_of_attack=0:20 deg:1", "N = 1"),
    ("angle_of_attack=20:0 deg:3", "START must be below STOP"),
    ("angle_of_attack=0:20 deg", "NAME=START:STOP:N"),
])
def test_bad_grid_exits_2_naming_the_flag_and_the_text(spec, part, tmp_path, capsys):
    assert main(["table", "--grid", spec, "--out", str(tmp_path / "t.nc")]) == 2
    err = capsys.readouterr().err
    assert f'--grid = "{spec}"' in err and part in err
    assert "Traceback" not in err
    assert not (tmp_path / "t.nc").exists()


def test_an_unknown_option_exits_2(capsys):
    with pytest.raises(SystemExit) as info:
        main(["table", *GRID, "--out", "t.nc", "--bogus"])
    assert info.value.code == 2
    assert "--bogus" in capsys.readouterr().err


@pytest.mark.parametrize("extra, option", [
    (["--out", "t.csv"], "--out"),
    (["--out", "missing/t.nc"], "--out"),
    (["--out", "t.nc", "--c-code", "t.cpp"], "--c-code"),
    (["--out", "t.nc", "--c-code", "my-table.c"], "--c-code"),
    (["--out", "t.nc", "--validate", "-1"], "--validate"),
    (["--out", "t.nc", "--workers", "0"], "--workers"),
    (["--out", "t.nc", "--validate", "0", "--plot", "r.png"], "--plot"),
    (["--out", "t.nc", "--plot", "r.docx"], "--plot"),
])
def test_bad_outputs_exit_2_before_any_work(extra, option, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["table", *GRID, *extra]) == 2
    assert option in capsys.readouterr().err
    assert not (tmp_path / "t.nc").exists()


def test_a_file_rvcomp_did_not_write_needs_force(tmp_path, capsys):
    mine = tmp_path / "t.nc"
    mine.write_text("my notes")
    assert main(["table", *GRID, "--out", str(mine)]) == 2
    assert "--force" in capsys.readouterr().err
    assert mine.read_text() == "my notes"


def test_the_table_command_is_listed(capsys):
    with pytest.raises(SystemExit):
        main(["table", "--help"])
    out = capsys.readouterr().out
    assert "--grid" in out and "examples:" in out and "--c-code" in out


def test_building_the_parser_imports_no_table_machinery():
    import subprocess
    import sys

    heavy = ("xarray", "netCDF4", "rvcomp.targeting", "rvcomp.plotting")
    code = ("import sys; from rvcomp.cli import build_parser; build_parser(); "
            f"print([m for m in {heavy!r} if m in sys.modules])")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=True)
    assert proc.stdout.strip() == "[]"


@pytest.mark.parametrize("system, unit, other", [("case", "ft", " m,"), ("english", "ft", " m,"),
                                                 ("si", "m", " ft,")])
def test_the_summary_and_the_plot_follow_units(first_run, system, unit, other, capsys,
                                               monkeypatch):
    from rvcomp.cli import _common

    figures = []
    monkeypatch.setattr(_common, "save_figure", lambda fig, *a, **k: figures.append(fig))
    argv, data = first_run
    assert main([a for a in argv if a != "--json"] + ["--units", system, "--force"]) == 0
    out = capsys.readouterr().out
    v = data["validation"]
    shown = v["max_residual_m"] / (0.3048 if unit == "ft" else 1.0)   # the foot, by hand
    assert f"max {shown:.3g} {unit}," in out and other not in out
    (figure,) = figures
    labels = [ax.get_ylabel() for ax in figure.axes]
    assert f"miss [{unit}]" in labels and f"residual miss [{unit}]" in labels


@pytest.mark.slow
def test_a_table_on_a_dask_scheduler_equals_the_local_one(first_run, tmp_path, capsys):
    import distributed
    import numpy as np

    argv, _ = first_run
    local = xr.load_dataset(argv[argv.index("--out") + 1])
    remote_out = tmp_path / "remote.nc"
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        assert main(["table", *GRID, "--out", str(remote_out), "--validate", "0",
                     "--scheduler", cluster.scheduler_address]) == 0
    assert "10 solved, 0 failed" in capsys.readouterr().out
    remote = xr.load_dataset(remote_out)
    for name in ("delta_flight_path_angle", "delta_heading", "aim_offset_crossrange"):
        # The same chunks, each warm-started alike on whichever worker: equal to the bit.
        np.testing.assert_array_equal(remote[name].values, local[name].values)


def test_an_unreachable_scheduler_exits_2_naming_it(tmp_path, capsys):
    assert main(["table", *GRID, "--out", str(tmp_path / "t.nc"),
                 "--scheduler", "tcp://127.0.0.1:9"]) == 2
    err = capsys.readouterr().err
    assert '--scheduler = "tcp://127.0.0.1:9": cannot connect' in err


def test_without_the_tables_extra_the_command_says_what_to_install(tmp_path, capsys,
                                                                    monkeypatch):
    import importlib.util

    find_spec = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "netCDF4" else find_spec(name, *a))
    assert main(["table", *GRID, "--out", str(tmp_path / "t.nc")]) == 2
    err = capsys.readouterr().err
    assert "correction tables need netCDF4: pip install 'rvcomp[tables]'" in err
    assert not (tmp_path / "t.nc").exists()
