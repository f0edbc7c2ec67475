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
    assert np.shape(data["covariance_m2"]) == (2, 2) and data["wall_s"] > 0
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
