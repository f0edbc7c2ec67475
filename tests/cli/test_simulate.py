import json
import re
import subprocess
import sys

import pytest

from rvcomp.case import paper_case_path
from rvcomp.cli import main

from .presentation import assert_aligned, assert_in_units, assert_no_noise, table_after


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


# --- presentation: --units, number formatting, the report and the result's API ------------

@pytest.fixture(scope="module")
def zero_case(tmp_path_factory):
    """The paper's case with theta0 = 0: no dispersion, where noise used to show."""
    path = tmp_path_factory.mktemp("zero") / "zero.toml"
    path.write_text(paper_case_path().read_text().replace('"20 deg"', '"0 deg"'))
    return str(path)


def _simulate(capsys, *argv) -> str:
    assert main(["simulate", *argv]) == 0
    return capsys.readouterr().out


@pytest.mark.parametrize(("units", "system"), [("case", "english"), ("english", "english"),
                                               ("si", "si")])
def test_every_printed_number_is_in_the_chosen_units(capsys, zero_case, units, system):
    for case in ([], [zero_case]):
        out = _simulate(capsys, *case, "--units", units)
        assert_in_units(out, system)
        assert ("kft" if system == "english" else "km") in out


def test_theta0_zero_prints_no_signed_zero_or_residue(capsys, zero_case):
    for units in ("english", "si"):
        out = _simulate(capsys, zero_case, "--units", units)
        assert_no_noise(out)
        assert "no complete precession cycle" in out and "mean over 0" not in out


def test_the_per_cycle_columns_are_aligned_and_signed(capsys):
    table = table_after(_simulate(capsys), "cycle")
    assert len(table) == 12                                   # the header and 11 cycles
    assert_aligned(table, right=(0, 1, 2, 3, 4))
    assert all(row.split("  ")[-1].strip()[0] in "+-" for row in table[1:])   # w signed


def test_summary_is_what_the_command_prints(capsys, paper_result):
    def untimed(text):
        return re.sub(r"in \d+\.\d ms", "in … ms", text)

    for units in ("case", "si"):
        out = _simulate(capsys, "--units", units)
        assert untimed(out) == untimed(paper_result.summary(units) + "\n")


def test_the_result_has_a_short_repr_and_tables(paper_result):
    text = repr(paper_result)
    assert len(text) < 300 and "\n" not in text and "K=1.684" in text
    frame = paper_result.to_dataframe()
    assert len(frame) == paper_result.altitude.size
    assert frame["v_m_s"].to_numpy() == pytest.approx(paper_result.v)
    # to_dict keys: the attribute's name and its unit suffix.
    data = paper_result.to_dict()
    for key, attribute in (("K", "K"), ("scale_height_m", "scale_height"),
                           ("closed_form_velocity_m_s", "closed_form_velocity"),
                           ("eq6_drift_rad_s", "eq6_drift")):
        assert data[key] == getattr(paper_result, attribute)


@pytest.mark.parametrize(("units", "altitude", "velocity"), [("case", "kft", "ft/s"),
                                                             ("si", "km", "m/s")])
def test_the_plot_axes_carry_the_chosen_units(capsys, tmp_path, monkeypatch, units, altitude,
                                              velocity):
    import rvcomp.plotting

    drawn = []
    original = rvcomp.plotting.plot_transverse_velocity

    def keep(*args, **kwargs):
        drawn.append(original(*args, **kwargs))
        return drawn[-1]

    monkeypatch.setattr(rvcomp.plotting, "plot_transverse_velocity", keep)
    _simulate(capsys, "--plot", str(tmp_path / "fig.png"), "--units", units)
    ax_v, ax_w = drawn[0].axes[:2]
    assert ax_v.get_ylabel() == f"altitude [{altitude}]"
    assert ax_v.get_xlabel().endswith(f"[{velocity}]") and ax_w.get_xlabel().endswith(
        f"[{velocity}]")


def test_without_roll_no_k_or_closed_form_is_presented(capsys, tmp_path):
    case = tmp_path / "noroll.toml"
    case.write_text(paper_case_path().read_text().replace('"2 rev/s"', '"0 rev/s"'))
    out = _simulate(capsys, str(case))
    assert "K undefined without roll" in out and "K = 0" not in out
    assert "Eqs. 23 and 26: not meaningful without roll" in out and "Eq. 23: " not in out
    assert_no_noise(out)


def test_a_case_written_in_si_prints_si_by_default(capsys, tmp_path):
    metric = tmp_path / "metric.toml"
    metric.write_text(paper_case_path().read_text().replace('"300 kft"', '"91.44 km"'))
    out = _simulate(capsys, str(metric))
    assert_in_units(out, "si")
    assert "h0 = 91.44 km" in out and "m/s" in out
    assert_in_units(_simulate(capsys, str(metric), "--units", "english"), "english")
