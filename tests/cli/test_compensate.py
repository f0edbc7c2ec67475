import contextlib
import io
import json
import re
import subprocess
import sys

import pytest

from rvcomp.case import paper_case_path
from rvcomp.cli import main

from .presentation import assert_aligned, assert_in_units, assert_no_noise, table_after


def _case_with(tmp_path, section: str):
    path = tmp_path / "case.toml"
    path.write_text(paper_case_path().read_text() + section)
    return str(path)


def _run(argv) -> str:
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(argv) == 0
    return out.getvalue()


@pytest.fixture(scope="module")
def paper_summary():
    """``rvcomp compensate --sensitivities`` on the paper's case, run once for these tests."""
    return _run(["compensate", "--sensitivities"])


@pytest.fixture(scope="module")
def paper_json():
    """``rvcomp compensate --json --sensitivities`` on the paper's case, run once."""
    return json.loads(_run(["compensate", "--json", "--sensitivities"]))


def test_compensate_prints_a_summary(paper_summary):
    out = paper_summary
    for text in ("uncompensated miss", "closed form", "entry correction", "aim-point offset",
                 "residual miss", "Solve_Succeeded", "sensitivities of the miss",
                 "misalignment_orientation", "ft/deg", "ft/(rev/s)", "ft/in"):
        assert text in out


def test_compensate_summary_lengths_follow_the_case_unit(paper_summary, paper_json, capsys,
                                                        tmp_path):
    """The paper's case is in feet: the residual and the sensitivities too; SI cases in metres."""
    feet = paper_summary
    residual = next(line for line in feet.splitlines() if "residual miss" in line)
    assert residual.split()[3] == "ft"
    assert " m/" not in feet and " m " not in feet.split("sensitivities")[1]
    data = paper_json
    shown = {line.split()[0]: [float(v) for v in line.split()[1:3]]
             for line in feet.split("unit\n")[1].splitlines() if line.strip()}
    jac = data["miss_sensitivities"]
    # Per degree, rev/s, inch and ft/s, in feet: the SI Jacobian converted by hand.
    per = {"angle_of_attack": 3.141592653589793 / 180, "roll_rate": 2 * 3.141592653589793,
           "static_margin": 0.0254, "speed": 0.3048}
    for name, factor in per.items():
        assert shown[name][0] == pytest.approx(jac[name]["downrange"] * factor / 0.3048,
                                               rel=1e-3)
        assert shown[name][1] == pytest.approx(jac[name]["crossrange"] * factor / 0.3048,
                                               rel=1e-3)
    text = paper_case_path().read_text().replace('"300 kft"', '"91.44 km"')
    assert '"91.44 km"' in text
    metric = tmp_path / "metric.toml"
    metric.write_text(text)
    assert main(["compensate", str(metric), "--sensitivities"]) == 0
    out = capsys.readouterr().out
    residual = next(line for line in out.splitlines() if "residual miss" in line)
    assert residual.split()[3] == "m"
    assert "m/deg" in out and "m/(rev/s)" in out and "m/cm" in out and "ft" not in out


def test_compensate_help_lists_every_targeting_key(capsys):
    from rvcomp.case.targeting import ROBUST_KEYS, TARGETING_KEYS

    with pytest.raises(SystemExit):
        main(["compensate", "--help"])
    help_text = capsys.readouterr().out
    for key in TARGETING_KEYS + ROBUST_KEYS:
        assert f"  {key} = " in help_text or key == "robust", key
    assert "[targeting.robust]" in help_text


def test_compensate_json_in_si(paper_json):
    data = paper_json
    for key in ("miss_m", "closed_form_miss_m", "aim_offset_m"):
        assert set(data[key]) == {"downrange", "crossrange"}
    assert set(data["entry_correction"]) == {"flight_path_angle_rad", "heading_rad"}
    assert data["residual_miss_m"] < 0.01
    assert data["solver"]["status"] == "Solve_Succeeded"
    assert data["solver"]["iterations"] < 20 and data["solver"]["wall_s"] > 0
    assert data["miss_m"]["crossrange"] == pytest.approx(-17.4, abs=0.5)  # metres, paper case
    assert data["aim_offset_m"]["crossrange"] == pytest.approx(
        -data["miss_m"]["crossrange"], rel=0.02)


@pytest.mark.slow
def test_compensate_robust_and_plot(capsys, tmp_path):
    case = _case_with(tmp_path, "\n[targeting.robust]\nvalidation_samples = 6\n")
    plot, out_file = tmp_path / "sweep.png", tmp_path / "out.json"
    assert main(["compensate", case, "--robust", "4", "--plot", str(plot), "--sweep-points", "8",
                 "--out", str(out_file)]) == 0
    text = capsys.readouterr().out
    assert "robust compensation over 4 scenarios" in text and "out of sample" in text
    assert "RMS |miss|" in text and " m " not in text.split("out of sample")[1]   # feet
    assert plot.stat().st_size > 10_000
    data = json.loads(out_file.read_text())
    assert data["robust"]["samples"] == 4 and data["robust"]["validation_samples"] == 6
    assert set(data["robust"]["out_of_sample"]) == {"none", "deterministic", "robust"}
    assert len(data["orientation_sweep"]["miss_m"]) == 8


def test_unreachable_target_exits_1_with_ipopt_reason_and_no_traceback(tmp_path):
    case = _case_with(tmp_path, '\n[targeting]\ntarget_downrange = "600 km"\n'
                                'target_crossrange = "0 km"\n')
    proc = subprocess.run([sys.executable, "-m", "rvcomp.cli", "compensate", case],
                          capture_output=True, text=True)
    assert proc.returncode == 1
    assert "ipopt failed" in proc.stderr and "unreachable" in proc.stderr
    assert "Traceback" not in proc.stderr
    assert proc.stderr.count("\n") == 1  # one line, nothing from CVODES or IPOPT


def test_bad_targeting_key_exits_2(tmp_path, capsys):
    case = _case_with(tmp_path, '\n[targeting]\nvary = ["flight_path_angle", "mass"]\n')
    assert main(["compensate", case]) == 2
    assert "targeting.vary" in capsys.readouterr().err


def test_bad_robust_count_exits_2(capsys):
    assert main(["compensate", "--robust", "1"]) == 2
    assert "--robust" in capsys.readouterr().err


def _lead_and_crossrange(summary: str) -> tuple[float, float]:
    (line,) = [ln for ln in summary.splitlines() if ln.startswith("  closed form")]
    crossrange = float(line.split("crossrange ")[1].split()[0])
    lead = float(line.split("lead angle λ = ")[1].split()[0])
    return lead, crossrange


def test_the_closed_form_lead_angle_is_computed(paper_summary, tmp_path):
    # docs/frames.md: λ from the plane ψ_0 toward the deflection, positive toward e_3
    # (rightward). With ψ_0 = 0 a deflection to the left (crossrange < 0) is λ = -90 deg;
    # reversing the roll mirrors it to the right, λ = +90 deg.
    lead, crossrange = _lead_and_crossrange(paper_summary)
    assert lead == -90.0 and crossrange < 0
    mirrored = tmp_path / "mirrored.toml"
    mirrored.write_text(paper_case_path().read_text().replace('roll_rate = "2 rev/s"',
                                                              'roll_rate = "-2 rev/s"'))
    lead, crossrange = _lead_and_crossrange(_run(["compensate", str(mirrored)]))
    assert lead == 90.0 and crossrange > 0


# --- presentation: --units, number formatting, the report and the result's API ------------

@pytest.fixture(scope="module")
def zero_summary(tmp_path_factory):
    """``rvcomp compensate --sensitivities`` at theta0 = 0 (English and SI), run once."""
    path = tmp_path_factory.mktemp("zero") / "zero.toml"
    path.write_text(paper_case_path().read_text().replace('"20 deg"', '"0 deg"'))
    return {units: _run(["compensate", str(path), "--sensitivities", "--units", units])
            for units in ("english", "si")}


@pytest.fixture(scope="module")
def si_summary():
    return _run(["compensate", "--sensitivities", "--units", "si"])


def test_every_printed_number_is_in_the_chosen_units(paper_summary, si_summary, zero_summary):
    assert_in_units(paper_summary, "english")
    assert_in_units(zero_summary["english"], "english")
    assert_in_units(si_summary, "si")
    assert_in_units(zero_summary["si"], "si")
    assert "m/deg" in si_summary and "m/cm" in si_summary and "km" in si_summary


def test_theta0_zero_prints_no_signed_zero_residue_or_lead_angle(zero_summary):
    for out in zero_summary.values():
        # The residual miss is a measurement (a few micrometres), the rest is zero.
        assert_no_noise(out.replace(next(line for line in out.splitlines()
                                         if "residual miss" in line), ""))
        assert "µrad (0 deg)" in out and "no deflection, so no lead angle" in out
        assert "λ =" not in out


def test_targets_read_in_the_larger_unit_and_vectors_are_signed(paper_summary, si_summary):
    target = next(line for line in paper_summary.splitlines() if line.strip().startswith("target"))
    assert "downrange +501.2 kft, crossrange -3.173 ft" in target
    assert "downrange +152.8 km" in si_summary
    miss = next(line for line in paper_summary.splitlines() if "uncompensated miss" in line)
    assert re.search(r"downrange -\S+ ft, crossrange -\S+ ft   \(\|miss\| \d", miss)


def test_the_sensitivity_table_is_aligned(paper_summary, si_summary):
    for out in (paper_summary, si_summary):
        table = table_after(out, "parameter")
        assert len(table) == 7
        assert_aligned(table, right=(1, 2), left=(0, 3))


def test_summary_is_what_the_command_prints(paper_summary, si_summary, paper_case):
    from rvcomp.display import display_units
    from rvcomp.reports.targeting import compensation_report
    from rvcomp.simulation.trajectory import miss_sensitivities
    from rvcomp.targeting import case_targeting_settings, compensate

    settings = case_targeting_settings(paper_case)
    result = compensate(paper_case, settings)
    sensitivities = miss_sensitivities(paper_case, settings.earth, settings.integrator)

    def untimed(text):
        return re.sub(r"iterations, \d+\.\d+ s", "iterations, … s", text)

    for out, units in ((paper_summary, "case"), (si_summary, "si")):
        assert untimed(out.split("\n\n")[0]) == untimed(result.summary(units))
        assert untimed(out) == untimed(compensation_report(
            result, display_units(paper_case, units), sensitivities=sensitivities) + "\n")


def test_the_result_has_named_fields_a_short_repr_and_consistent_keys(paper_case):
    from rvcomp.results import GroundOffset
    from rvcomp.targeting import compensate

    result = compensate(paper_case)
    assert len(repr(result)) < 300 and "\n" not in repr(result)
    assert isinstance(result.aim_offset, GroundOffset)
    assert result.aim_offset.downrange == result.aim_offset[0]        # reads as the array
    assert result.correction.heading == result.correction["heading"]  # and as the dict
    assert result.correction.speed is None and "speed" not in result.correction
    data = result.to_dict()
    assert data["aim_offset_m"] == result.aim_offset.to_dict()
    assert data["entry_correction"] == {
        "flight_path_angle_rad": result.correction.flight_path_angle,
        "heading_rad": result.correction.heading}
    closed = result.closed_form
    assert data["closed_form"] == {"downrange_m": closed.downrange,
                                   "crossrange_m": closed.crossrange,
                                   "magnitude_m": closed.magnitude,
                                   "dispersion_velocity_m_s": closed.dispersion_velocity,
                                   "deflection_altitude_m": closed.deflection_altitude,
                                   "deflection_direction_rad": closed.deflection_direction}
    for small in (result.miss, result.closed_form, result.solver, result.aim_offset):
        assert len(repr(small)) < 300


@pytest.mark.parametrize(("units", "unit"), [("case", "ft"), ("si", "m")])
def test_the_plot_axes_carry_the_chosen_units(tmp_path, monkeypatch, units, unit):
    import rvcomp.plotting

    drawn = []
    original = rvcomp.plotting.plot_orientation_sweep

    def keep(*args, **kwargs):
        drawn.append(original(*args, **kwargs))
        return drawn[-1]

    monkeypatch.setattr(rvcomp.plotting, "plot_orientation_sweep", keep)
    _run(["compensate", "--plot", str(tmp_path / "sweep.png"), "--sweep-points", "4",
          "--units", units])
    ground, components = drawn[0].axes[:2]
    assert ground.get_xlabel() == f"downrange miss [{unit}]"
    assert ground.get_ylabel() == f"crossrange miss, + to the right [{unit}]"
    assert components.get_ylabel().endswith(f"[{unit}]")


def test_without_roll_the_closed_form_is_not_presented(tmp_path):
    case = tmp_path / "noroll.toml"
    case.write_text(paper_case_path().read_text().replace('"2 rev/s"', '"0 rev/s"'))
    out = _run(["compensate", str(case)])
    line = next(line for line in out.splitlines() if line.strip().startswith("closed form"))
    assert "not meaningful without roll" in line and "Eq. 27" not in line
