import contextlib
import io
import json

import numpy as np
import pytest

from rvcomp import studies
from rvcomp.case import paper_case_path
from rvcomp.cli import main

UNCERTAIN = paper_case_path().read_text() + """
[uncertainty]
seed = 5
samples = 10
angle_of_attack = {dist = "rayleigh", scale = "3 deg"}
misalignment_orientation = {dist = "uniform", low = "0 deg", high = "360 deg"}
"""


@pytest.fixture(scope="module")
def case_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("mc") / "uncertain.toml"
    path.write_text(UNCERTAIN)
    return path


@pytest.fixture(scope="module")
def run_with_table(case_file, tmp_path_factory):
    """One ``rvcomp montecarlo --json --out --plot`` run: its JSON, table and figure."""
    folder = tmp_path_factory.mktemp("out")
    out, plot = folder / "mc.csv", folder / "mc.png"
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        assert main(["montecarlo", str(case_file), "--json", "--quiet", "--out", str(out),
                     "--plot", str(plot)]) == 0
    return json.loads(printed.getvalue()), out, plot


def test_montecarlo_json_fields_against_the_table(run_with_table):
    data, out, plot = run_with_table
    assert data["samples"] == 10 and data["seed"] == 5
    assert set(data["cep_m"]) >= {"uncompensated", "compensated"}
    assert set(data["mean_miss_m"]) == {"downrange", "crossrange"}
    assert np.shape(data["covariance_m2"]) == (2, 2) and data["wall_time_s"] > 0
    table = studies.read_table(out)
    assert len(table) == 10
    x, y = table["uncompensated_downrange_m"], table["uncompensated_crossrange_m"]
    assert data["cep_m"]["uncompensated"] == pytest.approx(float(np.median(np.hypot(x, y))))
    assert data["mean_miss_m"]["crossrange"] == pytest.approx(float(y.mean()))
    assert data["covariance_m2"][0][1] == pytest.approx(float(np.cov(x, y)[0, 1]))
    assert data["cep_m"]["compensated"] < 1e-3 * data["cep_m"]["uncompensated"]
    assert plot.stat().st_size > 20_000


@pytest.mark.slow
def test_montecarlo_on_a_dask_scheduler_matches_the_local_run(run_with_table, case_file, capsys,
                                                              tmp_path):
    import distributed

    _, out, _ = run_with_table
    local = studies.read_table(out)
    remote_out = tmp_path / "remote.csv"
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        assert main(["montecarlo", str(case_file), "--quiet", "--chunk-size", "3", "--scheduler",
                     cluster.scheduler_address, "--out", str(remote_out)]) == 0
    assert "no compensation" in capsys.readouterr().out
    remote = studies.read_table(remote_out)
    np.testing.assert_array_equal(remote.to_numpy(), local.to_numpy())


def test_montecarlo_default_uncertainty_has_the_case_theta0_as_mean(capsys):
    assert main(["montecarlo", "--samples", "6", "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "rayleigh(scale = 15.96 deg)" in out  # 20 deg × sqrt(2/π) = 15.958 deg
    assert "compensated (known theta0, plane)" in out


def test_montecarlo_summary_shows_distributions_in_readable_units(tmp_path, capsys):
    """Rates in rev/s, angles in deg, lengths in the case file's unit; sigma bare."""
    path = tmp_path / "units.toml"
    path.write_text(paper_case_path().read_text() + """
[uncertainty]
angle_of_attack = {dist = "rayleigh", scale = "0.05 rad"}
roll_rate = {dist = "normal", std = "0.6283 rad/s"}
"vehicle.static_margin" = {dist = "normal", std = "0.12 in"}
density_scale = {dist = "lognormal", sigma = 0.1}
""")
    assert main(["montecarlo", str(path), "--samples", "2", "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "entry.angle_of_attack: rayleigh(scale = 2.865 deg)" in out    # 0.05 rad
    assert "entry.roll_rate: normal(std = 0.1 rev/s)" in out              # 0.6283 rad/s
    assert "vehicle.static_margin: normal(std = 0.01 ft)" in out          # the case's unit
    assert "atmosphere.density_scale: lognormal(sigma = 0.1)" in out
    assert "SI" not in out


@pytest.mark.parametrize("argv, field", [
    (["--samples", "0"], "--samples"),
    (["--seed", "-3"], "--seed"),
    (["--out", "table.xlsx", "--samples", "2"], "--out"),
])
def test_bad_montecarlo_options_exit_2(argv, field, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["montecarlo", "--quiet", *argv]) == 2
    assert field in capsys.readouterr().err


def _run(argv, capsys):
    status = main(argv)
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def test_a_rerun_with_the_same_inputs_is_complete_and_another_seed_needs_force(
        case_file, tmp_path, capsys):
    out = tmp_path / "mc.parquet"
    argv = ["montecarlo", str(case_file), "--quiet", "--samples", "4", "--out", str(out)]
    status, first, _ = _run(argv, capsys)
    assert status == 0
    parts = {p: p.stat().st_mtime_ns for p in out.iterdir()}
    status, again, err = _run(argv, capsys)
    assert status == 0 and f"{out} is complete" in err
    assert "read from the complete table" in again
    assert again.splitlines()[1:] == first.splitlines()[1:]      # the same summary
    assert {p: p.stat().st_mtime_ns for p in out.iterdir()} == parts   # nothing rewritten
    status, _, err = _run([*argv, "--seed", "6"], capsys)
    assert status == 2 and "--out" in err and "--force" in err
    assert {p: p.stat().st_mtime_ns for p in out.iterdir()} == parts
    before = studies.read_table(out)
    status, _, _ = _run([*argv, "--seed", "6", "--force"], capsys)
    assert status == 0
    after = studies.read_table(out)
    assert len(after) == 4 and not np.array_equal(after.to_numpy(), before.to_numpy())


@pytest.mark.parametrize("option, name, words", [
    ("--out", "mc.xlsx", ["--out", ".csv", ".parquet"]),
    ("--out", "noext", ["--out", "no extension"]),
    ("--plot", "mc.docx", ["--plot", ".png"]),
    ("--plot", "noext", ["--plot", "no extension"]),
    ("--out", "missing/mc.csv", ["--out", "missing", "does not exist"]),
    ("--plot", "missing/mc.png", ["--plot", "missing", "does not exist"]),
])
def test_output_paths_are_checked_before_any_work(option, name, words, tmp_path, capsys):
    status, out, err = _run(["montecarlo", "--quiet", "--samples", "2", option,
                             str(tmp_path / name)], capsys)
    assert status == 2 and out == ""
    assert all(w in err for w in words), err
    assert list(tmp_path.iterdir()) == []       # no folder created, nothing written


def test_a_file_it_did_not_write_is_replaced_only_with_force(tmp_path, capsys):
    plot, out = tmp_path / "mine.png", tmp_path / "mine.csv"
    plot.write_bytes(b"my picture")
    status, _, err = _run(["montecarlo", "--quiet", "--samples", "2", "--plot", str(plot)],
                          capsys)
    assert status == 2 and "--plot" in err and "not written by rvcomp" in err
    assert plot.read_bytes() == b"my picture"
    out.write_text("my table\n")
    status, _, err = _run(["montecarlo", "--quiet", "--samples", "2", "--out", str(out)],
                          capsys)
    assert status == 2 and "--out" in err and out.read_text() == "my table\n"
    status, _, _ = _run(["montecarlo", "--quiet", "--samples", "2", "--out", str(out),
                         "--plot", str(plot), "--force"], capsys)
    assert status == 0 and len(studies.read_table(out)) == 2
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_an_existing_folder_as_out_is_named(tmp_path, capsys):
    folder = tmp_path / "results.csv"
    folder.mkdir()
    status, _, err = _run(["montecarlo", "--quiet", "--samples", "2", "--out", str(folder)],
                          capsys)
    assert status == 2 and f'"{folder}"' in err and "existing folder" in err
    assert ".tmp" not in err


@pytest.mark.slow
def test_the_plot_is_in_the_format_its_extension_names(tmp_path, capsys):
    jpg, pdf = tmp_path / "mc.jpg", tmp_path / "mc.pdf"
    assert _run(["montecarlo", "--quiet", "--samples", "3", "--plot", str(jpg)], capsys)[0] == 0
    assert jpg.read_bytes()[:3] == b"\xff\xd8\xff"      # JPEG, not PNG bytes
    # A rerun replaces the command's own figure without --force.
    assert _run(["montecarlo", "--quiet", "--samples", "3", "--plot", str(jpg)], capsys)[0] == 0
    assert _run(["montecarlo", "--quiet", "--samples", "3", "--plot", str(pdf)], capsys)[0] == 0
    assert pdf.read_bytes()[:5] == b"%PDF-"


def test_an_unconverged_compensation_is_flagged_and_counted(tmp_path, capsys):
    # One chord-Newton step leaves millimetres (2.4 mm median at theta0 < 30 deg, measured):
    # above a 0.1 mm limit most samples are flagged.
    out = tmp_path / "mc.csv"
    status, printed, err = _run(["montecarlo", "--quiet", "--samples", "6", "--iterations", "1",
                                 "--max-residual", "0.1 mm", "--json", "--out", str(out)],
                                capsys)
    assert status == 0
    data = json.loads(printed)
    flagged = int((studies.read_table(out)["aim_residual_m"] > 1e-4).sum())
    assert flagged > 0 and data["unconverged_samples"] == flagged
    assert data["max_residual_m"] == pytest.approx(1e-4)
    assert data["statistics"]["compensated"]["samples"] == 6 - flagged
    assert f"did not converge for {flagged} of 6 samples" in err
    status, printed, _ = _run(["montecarlo", "--quiet", "--samples", "6", "--iterations", "1",
                               "--max-residual", "0.1 mm", "--out", str(out)], capsys)
    assert f"for {flagged} of 6 samples: left out of the compensated statistics" in printed
    assert _run(["montecarlo", "--quiet", "--max-residual", "-1 mm"], capsys)[0] == 2


def _interrupt_after_first_chunk(argv, folder, marker):
    """Run ``rvcomp`` in its own session; Ctrl-C (SIGINT to the group) once ``marker`` exists."""
    import os
    import signal
    import subprocess
    import sys
    import time

    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    process = subprocess.Popen([sys.executable, "-m", "rvcomp.cli", *argv], cwd=folder,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               env=env, start_new_session=True)
    deadline = time.monotonic() + 120
    while not marker.exists() and process.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
    if process.poll() is None:
        os.killpg(process.pid, signal.SIGINT)
    out, err = process.communicate(timeout=300)
    return process.returncode, out, err


@pytest.mark.slow
@pytest.mark.parametrize("workers", [1, 2])
def test_ctrl_c_prints_one_line_and_the_rerun_resumes(workers, tmp_path):
    import shlex
    argv = ["montecarlo", "--quiet", "--samples", "48", "--chunk-size", "4", "--workers",
            str(workers), "--out", "mc.parquet"]
    status, out, err = _interrupt_after_first_chunk(argv, tmp_path,
                                                    tmp_path / "mc.parquet" / "part-00000.parquet")
    assert status == 130 and out == ""
    lines = err.splitlines()
    assert len(lines) == 1, err             # no CasADi dump, no traceback
    assert lines[0].endswith(f"resume with: {shlex.join(['rvcomp', *argv])}")
    done = len(list((tmp_path / "mc.parquet").glob("part-*.parquet")))
    assert f"with {done} of 12 chunks saved in mc.parquet" in lines[0]
    assert done < 12
    status, out, err = _interrupt_after_first_chunk(argv, tmp_path, tmp_path / "never")
    assert status == 0, err
    assert f"resuming: {done} of 12 chunks done" in err


def test_the_interrupt_line_without_an_output_says_nothing_was_saved():
    from rvcomp.cli import interrupted_message
    from rvcomp.studies import StudyInterrupted
    assert interrupted_message(KeyboardInterrupt(), ["simulate"]) == "rvcomp: interrupted"
    line = interrupted_message(StudyInterrupted(0, 5, None), ["montecarlo"])
    assert "nothing was saved" in line and "--out" in line
    line = interrupted_message(StudyInterrupted(2, 5, "a b.csv"), ["montecarlo", "--out",
                                                                  "a b.csv"])
    assert line.endswith("resume with: rvcomp montecarlo --out 'a b.csv'")
