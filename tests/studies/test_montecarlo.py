"""Monte Carlo to impact: statistics against the table, misses against independent impacts,
the compensations against the targeting NLP, the same table on every backend."""

import json
import math
import os
import warnings

import numpy as np
import pandas as pd
import pytest

import rvcomp
from rvcomp import studies, targeting
from rvcomp.case import loads_case
from rvcomp.errors import PhysicsWarning
from rvcomp.models.integration import REFERENCE_INTEGRATOR, IntegratorSettings
from rvcomp.simulation.trajectory import impact_point

from .conftest import PAPER, UNCERTAINTY


def test_monte_carlo_statistics_match_the_table(monte_carlo_result):
    r = monte_carlo_result
    summary = r.to_dict()
    t = r.table
    assert summary["samples"] == 16 and len(t) == 16 and summary["seed"] == 7
    for which in ("uncompensated", "compensated", "fixed"):
        x, y = t[f"{which}_downrange_m"].to_numpy(), t[f"{which}_crossrange_m"].to_numpy()
        radial = np.sort(np.sqrt(x**2 + y**2))
        assert summary["cep_m"][which] == pytest.approx(0.5 * (radial[7] + radial[8]), rel=1e-12)
    x = t["uncompensated_downrange_m"].to_numpy()
    y = t["uncompensated_crossrange_m"].to_numpy()
    assert summary["mean_miss_m"]["downrange"] == pytest.approx(x.sum() / 16, rel=1e-12)
    assert summary["mean_miss_m"]["crossrange"] == pytest.approx(y.sum() / 16, rel=1e-12)
    cxy = ((x - x.mean()) * (y - y.mean())).sum() / 15
    np.testing.assert_allclose(summary["covariance_m2"],
                               [[x.var(ddof=1), cxy], [cxy, y.var(ddof=1)]], rtol=1e-10)
    # Knowing each vehicle's θ_0 and plane, the compensation leaves the integrator's noise:
    # measured CEP 0.05 µm against 3.9 m, largest aim residual 0.3 µm.
    assert summary["cep_m"]["compensated"] < 1e-6 * summary["cep_m"]["uncompensated"]
    assert summary["cep_m"]["uncompensated"] > 1.0
    assert summary["max_aim_residual_m"] < 1e-5


def test_monte_carlo_misses_against_independent_impacts(monte_carlo_result, uncertain_case):
    r = monte_carlo_result
    settings = r.study.settings
    nominal = uncertain_case.with_entry(angle_of_attack=0.0)
    target = impact_point(nominal, settings=settings).vector
    np.testing.assert_allclose(r.study.target, target, atol=1e-9)
    row = r.table.iloc[3]
    case = uncertain_case.with_entry(
        angle_of_attack=row["entry.angle_of_attack"],
        misalignment_orientation=row["entry.misalignment_orientation"])
    hit = impact_point(case, settings=settings).vector - target
    assert row["uncompensated_downrange_m"] == pytest.approx(hit[0], abs=1e-9)
    assert row["uncompensated_crossrange_m"] == pytest.approx(hit[1], abs=1e-9)
    assert np.hypot(*hit) > 1.0
    # Re-simulate the corrected entry with the independent reference integrator (BDF, 1e-11):
    # it lands 0.04 mm from the reference target (measured).
    corrected = case.with_entry(
        flight_path_angle=case.entry.flight_path_angle + row["correction_flight_path_angle_rad"])
    reference_target = impact_point(nominal, settings=REFERENCE_INTEGRATOR).vector
    landed = impact_point(corrected, settings=REFERENCE_INTEGRATOR,
                          heading=row["correction_heading_rad"]).vector
    assert np.hypot(*(landed - reference_target)) < 2e-4


def test_fixed_compensation_is_the_nominal_vehicles(uncertain_case):
    # θ_0 within 0.1 deg of the nominal 20 deg: the fixed correction nearly cancels the miss
    # (measured: 0.5 % of it is left).
    u = studies.parse_uncertainty_section({"angle_of_attack": {"dist": "uniform",
                                                               "low": "19.9 deg",
                                                               "high": "20.1 deg"}})
    r = studies.monte_carlo(uncertain_case, 4, 1, uncertainty=u, progress=False)
    fixed = np.hypot(r.table["fixed_downrange_m"], r.table["fixed_crossrange_m"])
    raw = np.hypot(r.table["uncompensated_downrange_m"], r.table["uncompensated_crossrange_m"])
    assert fixed.max() < 0.01 * raw.min()


def test_monte_carlo_same_seed_same_table_with_more_workers(uncertain_case, monte_carlo_result):
    again = studies.monte_carlo(uncertain_case, 16, 7, workers=2, chunk_size=5, progress=False)
    pd.testing.assert_frame_equal(again.table, monte_carlo_result.table, check_exact=True)


def test_a_parquet_dataset_resumed_is_the_local_table(uncertain_case, monte_carlo_result,
                                                      tmp_path):
    out = tmp_path / "mc.parquet"
    first = studies.monte_carlo(uncertain_case, 16, 7, out=out, chunk_size=5, workers=2,
                                progress=False)
    assert sorted(p.name for p in out.glob("part-*")) == [f"part-0000{k}.parquet"
                                                          for k in range(4)]
    assert first.to_dict()["cep_m"] == monte_carlo_result.to_dict()["cep_m"]
    # As if interrupted in chunk 2: the rerun computes only that chunk, in this process.
    (out / "part-00002.parquet").unlink()
    manifest = json.loads((out / "_rvcomp.json").read_text())
    (out / "_rvcomp.json").write_text(json.dumps({**manifest, "complete": False}))
    messages = []
    resumed = studies.monte_carlo(uncertain_case, 16, 7, out=out, progress=False,
                                  notify=messages.append)
    assert messages == [f"resuming: 3 of 4 chunks done ({out})"]
    pd.testing.assert_frame_equal(resumed.table, monte_carlo_result.table, check_exact=True,
                                  check_index_type=False)
    assert resumed.to_dict()["statistics"] == monte_carlo_result.to_dict()["statistics"]


@pytest.mark.slow
def test_monte_carlo_on_dask_is_identical(uncertain_case, monte_carlo_result, tmp_path):
    import distributed

    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        remote = studies.monte_carlo(uncertain_case, 16, 7, client=client, chunk_size=4,
                                     progress=False, out=tmp_path / "dask.parquet")
    pd.testing.assert_frame_equal(remote.table, monte_carlo_result.table, check_exact=True,
                                  check_index_type=False)
    assert remote.to_dict()["statistics"] == monte_carlo_result.to_dict()["statistics"]


def test_a_compensation_that_did_not_converge_is_counted_and_left_out(uncertain_case):
    # One chord-Newton step leaves 3-15 cm at theta0 = 60-85 deg (measured, 48 samples):
    # above a 1 cm limit, those samples are counted, and the compensated statistics are
    # those of the others.
    u = studies.parse_uncertainty_section({
        "angle_of_attack": {"dist": "uniform", "low": "5 deg", "high": "85 deg"},
        "misalignment_orientation": {"dist": "uniform", "low": "0 deg", "high": "360 deg"}})
    with pytest.warns(PhysicsWarning, match="sample 4: entry.angle_of_attack = 79.09 deg"):
        r = studies.monte_carlo(uncertain_case, 8, 3, uncertainty=u, iterations=1,
                                progress=False, max_residual=0.01)
    residual = r.table["aim_residual_m"].to_numpy()
    bad = residual > 0.01
    assert 0 < bad.sum() < 8
    summary = r.to_dict()
    assert summary["unconverged_samples"] == bad.sum() and summary["max_residual_m"] == 0.01
    assert summary["max_aim_residual_m"] == residual.max()
    kept = r.table[~bad]
    x, y = kept["compensated_downrange_m"], kept["compensated_crossrange_m"]
    assert summary["statistics"]["compensated"]["samples"] == (~bad).sum()
    assert summary["cep_m"]["compensated"] == float(np.median(np.hypot(x, y)))
    assert summary["statistics"]["uncompensated"]["samples"] == 8
    with pytest.raises(rvcomp.errors.CaseError, match="--max-residual"):
        studies.monte_carlo(uncertain_case, 2, 3, max_residual=0.0, progress=False)


def test_a_monte_carlo_warns_as_simulate_does(uncertain_case):
    # A nearly neutral vehicle: simulate's warning, before the compensation NLP fails.
    neutral = uncertain_case.with_vehicle(static_margin=1e-9 * 0.3048)
    with pytest.warns(PhysicsWarning, match="static_margin"), \
            pytest.raises(rvcomp.errors.SolverError, match="ipopt"):
        studies.monte_carlo(neutral, 2, 1, progress=False)
    # A sample beyond the small-angle range the paper checked (60 deg): named, once.
    u = studies.parse_uncertainty_section({"angle_of_attack": {"dist": "uniform",
                                                               "low": "50 deg",
                                                               "high": "64 deg"}})
    with pytest.warns(PhysicsWarning, match=r"Monte Carlo sample \d+: entry.angle_of_attack"
                      ) as caught:
        studies.monte_carlo(uncertain_case, 6, 2, uncertainty=u, progress=False)
    assert sum("angle_of_attack" in str(w.message) for w in caught) == 1


def test_fixed_and_deterministic_compensation_are_the_targeting_nlps(paper_case):
    study = studies.monte_carlo_study(paper_case)
    nominal = targeting.compensate(paper_case)
    # The fixed correction is the NLP's for the nominal vehicle (toward the study's own
    # target, which the 1e-7 integrator puts 1.3 mm from the NLP's; measured 3e-10 rad).
    assert study.fixed_correction == pytest.approx(
        (nominal.correction["flight_path_angle"], nominal.correction["heading"]), abs=1e-8)
    # A sample's chord-Newton correction solves the same aim equations as the NLP for that
    # vehicle: the two integrators (rtol 1e-7 here, 1e-10 in the NLP) differ by about a
    # millimetre on the ground, 3e-9 rad in γ.
    theta0, plane = math.radians(4.0), 1.0
    nlp = targeting.compensate(paper_case.with_entry(angle_of_attack=theta0,
                                                     misalignment_orientation=plane))
    row = study(pd.DataFrame({"entry.angle_of_attack": [theta0],
                              "entry.misalignment_orientation": [plane]})).iloc[0]
    assert row["correction_flight_path_angle_rad"] == pytest.approx(
        nlp.correction["flight_path_angle"], abs=1e-8)
    assert row["correction_heading_rad"] == pytest.approx(nlp.correction["heading"], abs=1e-8)


#: A target 150 km from the paper case's nominal impact (144 km downrange on a sphere): the
#: fixed compensation needs -13.8 deg of flight-path angle and 5.7 deg of heading, beyond
#: the default ±5 deg bounds.
FAR_TARGET = """
[targeting]
earth = "spherical"
target_downrange = "300 km"
target_crossrange = "30 km"
flight_path_angle_bounds = ["-20 deg", "20 deg"]
heading_bounds = ["-10 deg", "10 deg"]
"""


def test_monte_carlo_toward_a_far_target():
    # Chord steps from the fixed correction land every sample. On this 450 km path the
    # default 1e-7 integrator is itself good to a few mm only, so 1e-9 here.
    case = loads_case(PAPER + FAR_TARGET + UNCERTAINTY, name="far")
    settings = IntegratorSettings(method="adams", rtol=1e-9, atol=1e-9)
    r = studies.monte_carlo(case, 3, 7, progress=False, settings=settings)
    study, t = r.study, r.table
    assert study.target == (300e3, 30e3)
    earth = case.sections["targeting"].earth
    nominal = impact_point(case, earth, study.settings).vector
    assert np.hypot(*(nominal - study.target)) > 140e3
    # The fixed correction (the compensation NLP's) lands the nominal vehicle (θ_0 = 20 deg)
    # on the target, re-simulated by the independent reference integrator (BDF, 1e-11):
    # measured 38 µm. The study's 1e-9 integrator lands it where that integrator's own
    # error on this path puts it: measured 1.0 mm from the reference.
    d_gamma, d_chi = study.fixed_correction
    corrected = case.with_entry(flight_path_angle=case.entry.flight_path_angle + d_gamma)
    reference = impact_point(corrected, earth, REFERENCE_INTEGRATOR, heading=d_chi).vector
    landed = impact_point(corrected, earth, study.settings, heading=d_chi).vector
    assert np.hypot(*(reference - study.target)) < 1e-4
    assert np.hypot(*(landed - reference)) < 2e-3
    # Each sample's own compensation lands it (measured residual 0.09 mm); its uncompensated
    # miss is the far target's.
    assert t["aim_residual_m"].max() < 3e-4
    assert np.hypot(t["compensated_downrange_m"], t["compensated_crossrange_m"]).max() < 3e-4
    assert np.hypot(t["uncompensated_downrange_m"], t["uncompensated_crossrange_m"]).min() > 140e3
    row = t.iloc[1]
    sample = case.with_entry(angle_of_attack=row["entry.angle_of_attack"],
                             misalignment_orientation=row["entry.misalignment_orientation"])
    hit = impact_point(sample, earth, study.settings).vector - study.target
    assert row["uncompensated_downrange_m"] == pytest.approx(hit[0], abs=1e-9)
    assert row["uncompensated_crossrange_m"] == pytest.approx(hit[1], abs=1e-9)


def test_a_target_out_of_the_bounds_is_a_solver_error():
    # 2.2 km beyond the nominal impact, with corrections bounded to ±0.01 deg: IPOPT finds
    # the problem infeasible, and says which bounds to widen.
    case = loads_case(PAPER + """
[targeting]
target_downrange = "155 km"
target_crossrange = "0 km"
flight_path_angle_bounds = ["-0.01 deg", "0.01 deg"]
heading_bounds = ["-0.01 deg", "0.01 deg"]
""", name="bounded")
    with pytest.raises(rvcomp.errors.SolverError, match="ipopt.*widen targeting"):
        studies.monte_carlo_study(case)


def test_iterations_must_be_positive(paper_case):
    with pytest.raises(rvcomp.errors.CaseError, match="--iterations"):
        studies.monte_carlo_study(paper_case, iterations=0)


def test_with_workers_the_study_is_prepared_beside_the_sampling(uncertain_case,
                                                                monte_carlo_result, monkeypatch):
    # With worker processes the compensation NLP runs in a forked child while this process
    # samples; its warnings reach the caller once, and the study is the one prepared here.
    from rvcomp.studies import montecarlo

    prepare = montecarlo.monte_carlo_study

    def noisy(case, **options):
        warnings.warn(f"prepared in process {os.getpid()}", UserWarning, stacklevel=2)
        return prepare(case, **options)

    monkeypatch.setattr(montecarlo, "monte_carlo_study", noisy)
    with pytest.warns(UserWarning, match="prepared in process") as caught:
        again = studies.monte_carlo(uncertain_case, 16, 7, workers=2, chunk_size=5,
                                    progress=False)
    prepared = [w for w in caught if "prepared in process" in str(w.message)]
    assert len(prepared) == 1
    assert str(prepared[0].message) != f"prepared in process {os.getpid()}"
    assert again.study == monte_carlo_result.study
    pd.testing.assert_frame_equal(again.table, monte_carlo_result.table, check_exact=True)


def test_with_workers_a_failing_study_raises_as_in_one_process(uncertain_case):
    neutral = uncertain_case.with_vehicle(static_margin=1e-9 * 0.3048)
    with pytest.warns(PhysicsWarning, match="static_margin"), \
            pytest.raises(rvcomp.errors.SolverError, match="ipopt"):
        studies.monte_carlo(neutral, 4, 1, workers=2, progress=False)
    with pytest.raises(rvcomp.errors.CaseError, match="--iterations"):
        studies.monte_carlo(uncertain_case, 4, 1, workers=2, iterations=0, progress=False)
    # A sample the case rejects stops the study before the child's result is awaited.
    u = studies.parse_uncertainty_section({"angle_of_attack": {"dist": "uniform",
                                                               "low": "91 deg",
                                                               "high": "99 deg"}})
    with pytest.raises(rvcomp.errors.CaseError, match="angle_of_attack"):
        studies.monte_carlo(uncertain_case, 6, 2, uncertainty=u, workers=2, progress=False)
