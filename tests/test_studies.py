"""Studies: the [uncertainty] section, seeded sampling, sweeps, chunked runs, CEP and ellipses."""

import math

import numpy as np
import pandas as pd
import pytest

import rvcomp
from rvcomp import studies
from rvcomp.case import loads_case, paper_case_path
from rvcomp.errors import CaseError

from .conftest import FT

PAPER = paper_case_path().read_text()

UNCERTAINTY = """
[uncertainty]
seed = 7
samples = 12
angle_of_attack = {dist = "rayleigh", scale = "3 deg"}
misalignment_orientation = {dist = "uniform", low = "0 deg", high = "360 deg"}
"""


@pytest.fixture(scope="module")
def uncertain_case():
    return loads_case(PAPER + UNCERTAINTY, name="uncertain")


# --- the [uncertainty] section ------------------------------------------------------------


def test_uncertainty_section_is_parsed_in_si(uncertain_case):
    u = uncertain_case.sections["uncertainty"]
    assert u.seed == 7 and u.samples == 12
    by_field = {d.field: d for d in u.distributions}
    assert by_field["entry.angle_of_attack"].kind == "rayleigh"
    assert by_field["entry.angle_of_attack"].parameters["scale"] == pytest.approx(math.radians(3))
    assert by_field["entry.misalignment_orientation"].parameters["high"] == pytest.approx(
        2 * math.pi)


def test_every_distribution_and_dotted_names():
    u = studies.parse_uncertainty_section({
        "vehicle.static_margin": {"dist": "normal", "std": "0.01 ft"},
        "speed": {"dist": "normal", "mean": "23 kft/s", "std": "10 ft/s"},
        "density_scale": {"dist": "lognormal", "sigma": 0.1},
    })
    kinds = {d.field: d.kind for d in u.distributions}
    assert kinds == {"vehicle.static_margin": "normal", "entry.speed": "normal",
                     "atmosphere.density_scale": "lognormal"}
    assert u.distributions[0].parameters["std"] == pytest.approx(0.01 * FT)


@pytest.mark.parametrize("section, field", [
    ({"angle_of_attack": {"dist": "cauchy", "scale": "1 deg"}},
     "uncertainty.angle_of_attack.dist"),
    ({"angle_of_attack": {"dist": "rayleigh"}}, "uncertainty.angle_of_attack.scale"),
    ({"angle_of_attack": {"dist": "rayleigh", "scale": "3 m"}},
     "uncertainty.angle_of_attack.scale"),
    ({"angle_of_attack": {"dist": "rayleigh", "scale": "-3 deg"}},
     "uncertainty.angle_of_attack.scale"),
    ({"angle_of_attack": {"dist": "normal", "std": "1 deg", "sigma": 1}},
     "uncertainty.angle_of_attack.sigma"),
    ({"misalignment_orientation": {"dist": "uniform", "low": "10 deg", "high": "0 deg"}},
     "uncertainty.misalignment_orientation.high"),
    ({"wingspan": {"dist": "normal", "std": "1 m"}}, "uncertainty.wingspan"),
    ({"angle_of_attack": "3 deg"}, "uncertainty.angle_of_attack"),
    ({"seed": -1}, "uncertainty.seed"),
    ({"samples": 0}, "uncertainty.samples"),
    ({"roll_rate": {"dist": "normal", "std": "0.1 rev/s"},
      "entry.roll_rate": {"dist": "normal", "std": "0.2 rev/s"}}, "uncertainty.entry.roll_rate"),
])
def test_bad_uncertainty_names_the_field(section, field):
    with pytest.raises(CaseError) as info:
        studies.parse_uncertainty_section(section, "case.toml")
    assert info.value.field == field


def test_bad_uncertainty_in_a_case_file_is_a_case_error():
    with pytest.raises(CaseError, match="uncertainty.angle_of_attack.dist"):
        loads_case(PAPER + '[uncertainty]\nangle_of_attack = {dist = "gauss"}\n', source="c.toml")


# --- sampling -----------------------------------------------------------------------------


def test_samples_follow_their_distributions(paper_case):
    u = studies.parse_uncertainty_section({
        "angle_of_attack": {"dist": "rayleigh", "scale": "3 deg"},
        "misalignment_orientation": {"dist": "uniform", "low": "0 deg", "high": "360 deg"},
        "density_scale": {"dist": "lognormal", "sigma": 0.1},
        "static_margin": {"dist": "normal", "std": "0.01 ft"},
    })
    s = studies.draw_samples(paper_case, u, 20000, 3)
    sigma = math.radians(3)
    # Rayleigh: mean σ sqrt(π/2), E[X²] = 2σ².
    assert s["entry.angle_of_attack"].mean() == pytest.approx(sigma * math.sqrt(math.pi / 2),
                                                              rel=0.02)
    assert (s["entry.angle_of_attack"]**2).mean() == pytest.approx(2 * sigma**2, rel=0.03)
    assert s["entry.misalignment_orientation"].min() >= 0
    assert s["entry.misalignment_orientation"].max() <= 2 * math.pi
    assert np.log(s["atmosphere.density_scale"]).std() == pytest.approx(0.1, rel=0.03)
    assert np.median(s["atmosphere.density_scale"]) == pytest.approx(1.0, abs=0.005)
    assert s["vehicle.static_margin"].mean() == pytest.approx(0.2 * FT, rel=1e-3)


def test_same_seed_same_samples_and_fields_do_not_share_streams(paper_case):
    one = studies.parse_uncertainty_section({"angle_of_attack": {"dist": "rayleigh",
                                                                 "scale": "3 deg"}})
    two = studies.parse_uncertainty_section({
        "misalignment_orientation": {"dist": "uniform", "low": "0 deg", "high": "360 deg"},
        "angle_of_attack": {"dist": "rayleigh", "scale": "3 deg"}})
    a = studies.draw_samples(paper_case, one, 50, 11)
    b = studies.draw_samples(paper_case, two, 50, 11)
    c = studies.draw_samples(paper_case, one, 50, 12)
    np.testing.assert_array_equal(a["entry.angle_of_attack"], b["entry.angle_of_attack"])
    assert not np.array_equal(a["entry.angle_of_attack"], c["entry.angle_of_attack"])


def test_a_sample_the_case_rejects_names_field_and_row(paper_case):
    u = studies.parse_uncertainty_section({"static_margin": {"dist": "normal", "std": "1 ft"}})
    with pytest.raises(CaseError, match="row") as info:
        studies.draw_samples(paper_case, u, 100, 0)
    assert info.value.field == "uncertainty.vehicle.static_margin"


def test_sampling_needs_distributions_and_a_count(paper_case):
    with pytest.raises(CaseError, match="uncertainty"):
        studies.draw_samples(paper_case, None, 10)
    u = studies.parse_uncertainty_section({"angle_of_attack": {"dist": "rayleigh",
                                                               "scale": "3 deg"}})
    with pytest.raises(CaseError, match="--samples"):
        studies.draw_samples(paper_case, u)


# --- sweeps -------------------------------------------------------------------------------


def test_parse_sweep_parameter():
    name, values = studies.parse_sweep_parameter("roll_rate=1:4 rev/s:4")
    assert name == "entry.roll_rate"
    np.testing.assert_allclose(values, 2 * math.pi * np.array([1, 2, 3, 4]))
    name, values = studies.parse_sweep_parameter("vehicle.static_margin=0.1 ft:0.3 ft:3")
    np.testing.assert_allclose(values, FT * np.array([0.1, 0.2, 0.3]))
    for bad in ("roll_rate", "roll_rate=1:2", "roll_rate=1:2 rev/s:x", "roll_rate=1 m:2 m:3",
                "wingspan=1:2:3", "roll_rate=1:2 rev/s:0"):
        with pytest.raises(CaseError, match="--param"):
            studies.parse_sweep_parameter(bad)


def test_sweep_matches_simulate_row_by_row_and_the_closed_forms(paper_case):
    rates = 2 * math.pi * np.array([1.0, 2.0, 4.0])
    table = studies.sweep(paper_case, {"roll_rate": rates}, progress=False)
    assert list(table.index) == [0, 1, 2]
    for point, rate in enumerate(rates):
        case = paper_case.with_entry(roll_rate=rate)
        r = rvcomp.simulate(case)
        row = table.loc[point]
        assert row["v_bar_m_s"] == pytest.approx(r.dispersion_velocity.real, abs=1e-12)
        assert row["w_bar_m_s"] == pytest.approx(r.dispersion_velocity.imag, abs=1e-12)
        assert row["eq23_m_s"] == pytest.approx(r.closed_form_velocity, rel=1e-12)
        assert row["K"] == pytest.approx(r.K, rel=1e-12)
        # The exact quarter-cycle altitude, from the simulated ψ on its own.
        turned = np.abs(r.psi - r.psi[0])
        j = int(np.argmax(turned >= math.pi / 2))
        assert r.altitude[j] <= row["deflection_altitude_m"] <= r.altitude[j - 1]
    paper = table.loc[1]
    # The paper case: Eq. 23 -2.90 ft/s, the exact mean about -2.6 ft/s.
    assert paper["eq23_m_s"] / FT == pytest.approx(-2.90, abs=0.005)
    assert paper["v_bar_m_s"] / FT == pytest.approx(-2.6, abs=0.1)
    # Eq. 30's h_1 within a few kft of the exact quarter-cycle altitude.
    assert abs(paper["deflection_altitude_m"] - paper["eq30_deflection_altitude_m"]) < 3e3 * FT
    # V̄ grows about linearly with p (Eq. 23) while K grows with it.
    assert table["v_bar_m_s"].iloc[2] / table["v_bar_m_s"].iloc[0] == pytest.approx(4, rel=0.15)


def test_two_parameter_sweep_is_the_full_grid(paper_case):
    table = studies.sweep(paper_case, {"roll_rate": [6.0, 12.0],
                                       "angle_of_attack": [0.05, 0.1, 0.2]}, progress=False)
    assert len(table) == 6
    assert sorted(set(zip(table["entry.roll_rate"], table["entry.angle_of_attack"]))) == sorted(
        (p, a) for p in (6.0, 12.0) for a in (0.05, 0.1, 0.2))
    # Eq. 23 is linear in θ_0 and the exact solution nearly so at these angles.
    small = table[(table["entry.roll_rate"] == 12.0)].set_index("entry.angle_of_attack")
    assert small.loc[0.2, "v_bar_m_s"] / small.loc[0.1, "v_bar_m_s"] == pytest.approx(2, rel=0.05)


def test_sweep_rejects_a_bad_row(paper_case):
    with pytest.raises(CaseError, match="--param"):
        studies.sweep(paper_case, {"angle_of_attack": [0.1, 2.0]}, progress=False)


# --- chunked runs: workers, resumption ----------------------------------------------------


class CountingStudy(studies.StraightPathStudy):
    """A study that counts its chunks and can fail on one, like an interrupted run."""

    calls = []
    fail_on = None

    def __call__(self, inputs, threads=1):
        CountingStudy.calls.append(int(inputs.index[0]))
        if CountingStudy.fail_on is not None and int(inputs.index[0]) == CountingStudy.fail_on:
            raise KeyboardInterrupt
        return super().__call__(inputs, threads)


@pytest.fixture(scope="module")
def short_case(paper_case):
    return paper_case.with_simulation(stop_altitude=200e3 * FT, output_points=801)


@pytest.fixture(scope="module")
def grid():
    return studies.sweep_grid({"entry.roll_rate": np.linspace(6, 14, 6)})


@pytest.fixture(scope="module")
def reference_table(short_case, grid):
    return studies.run_chunks(studies.StraightPathStudy(short_case), grid, chunk_size=2,
                              progress=False)


def test_interrupted_run_resumes_to_the_same_table(short_case, grid, reference_table, tmp_path):
    out = tmp_path / "sweep.csv"
    CountingStudy.calls, CountingStudy.fail_on = [], 4
    with pytest.raises(KeyboardInterrupt):
        studies.run_chunks(CountingStudy(short_case), grid, chunk_size=2, out=out,
                           progress=False)
    parts = out.with_name("sweep.csv.parts")
    assert sorted(p.name for p in parts.glob("chunk-*.npz")) == ["chunk-00000.npz",
                                                                 "chunk-00001.npz"]
    assert not out.exists()
    CountingStudy.calls, CountingStudy.fail_on = [], None
    resumed = studies.run_chunks(CountingStudy(short_case), grid, chunk_size=2, out=out,
                                 progress=False)
    assert CountingStudy.calls == [4]  # only the missing chunk was computed
    pd.testing.assert_frame_equal(resumed, reference_table, check_exact=True)
    pd.testing.assert_frame_equal(studies.read_table(out), reference_table, check_exact=True)
    assert not parts.exists()


def test_chunks_of_another_study_are_refused(short_case, grid, tmp_path):
    out = tmp_path / "sweep.csv"
    CountingStudy.calls, CountingStudy.fail_on = [], 2
    with pytest.raises(KeyboardInterrupt):
        studies.run_chunks(CountingStudy(short_case), grid, chunk_size=2, out=out,
                           progress=False)
    other = short_case.with_entry(angle_of_attack=0.1)
    with pytest.raises(CaseError, match="different study"):
        studies.run_chunks(studies.StraightPathStudy(other), grid, chunk_size=2, out=out,
                           progress=False)


def test_workers_and_chunk_size_do_not_change_the_table(short_case, grid, reference_table):
    table = studies.run_chunks(studies.StraightPathStudy(short_case), grid, chunk_size=3,
                               workers=2, progress=False)
    pd.testing.assert_frame_equal(table, reference_table, check_exact=True)


def test_parquet_round_trip(reference_table, tmp_path):
    pytest.importorskip("pyarrow")
    studies.write_table(reference_table, tmp_path / "t.parquet")
    pd.testing.assert_frame_equal(studies.read_table(tmp_path / "t.parquet"), reference_table,
                                  check_exact=True)
    with pytest.raises(CaseError, match="--out"):
        studies.write_table(reference_table, tmp_path / "t.xlsx")


# --- statistics ---------------------------------------------------------------------------


def test_cep_holds_half_the_points_about_the_target():
    rng = np.random.default_rng(5)
    x, y = rng.normal(3.0, 2.0, 2001), rng.normal(-1.0, 1.0, 2001)
    cep = studies.circular_error_probable(x, y)
    radii = np.sort(np.sqrt(x**2 + y**2))
    assert cep == pytest.approx(radii[1000], rel=1e-15)
    assert np.count_nonzero(np.hypot(x, y) <= cep) == 1001
    about_mean = studies.circular_error_probable(x, y, (x.mean(), y.mean()))
    assert about_mean == pytest.approx(np.sort(np.hypot(x - x.mean(), y - y.mean()))[1000])


def test_covariance_ellipse_against_explicit_sums_and_coverage():
    rng = np.random.default_rng(9)
    angle = 0.6
    rotation = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
    points = rotation @ (np.array([[5.0], [1.5]]) * rng.standard_normal((2, 40000)))
    points += np.array([[10.0], [-4.0]])
    x, y = points
    e = studies.covariance_ellipse(x, y, 0.5)
    n = x.size
    mx, my = x.sum() / n, y.sum() / n
    sxx = ((x - mx)**2).sum() / (n - 1)
    syy = ((y - my)**2).sum() / (n - 1)
    sxy = ((x - mx) * (y - my)).sum() / (n - 1)
    np.testing.assert_allclose(e["covariance_m2"], [[sxx, sxy], [sxy, syy]], rtol=1e-12)
    np.testing.assert_allclose(e["center_m"], [mx, my], rtol=1e-12)
    # Semi-axes: k sqrt(λ), λ of the 2×2 matrix in closed form; k² = 2 ln 2 for P = 0.5.
    half_trace, det = (sxx + syy) / 2, sxx * syy - sxy**2
    lam = half_trace + np.array([1, -1]) * math.sqrt(half_trace**2 - det)
    np.testing.assert_allclose(e["semi_axes_m"], math.sqrt(2 * math.log(2)) * np.sqrt(lam),
                               rtol=1e-10)
    assert math.tan(e["angle_rad"]) == pytest.approx(math.tan(angle), abs=0.02)
    # Coverage: half the points inside the 50 % ellipse, 95 % inside the 95 % one.
    for probability in (0.5, 0.95):
        ell = studies.covariance_ellipse(x, y, probability)
        c, s = math.cos(ell["angle_rad"]), math.sin(ell["angle_rad"])
        u = (x - mx) * c + (y - my) * s
        v = -(x - mx) * s + (y - my) * c
        inside = (u / ell["semi_axes_m"][0])**2 + (v / ell["semi_axes_m"][1])**2 <= 1
        assert inside.mean() == pytest.approx(probability, abs=0.01)


# --- Monte Carlo to impact ----------------------------------------------------------------

@pytest.fixture(scope="module")
def trajectory():
    """The 3-D trajectory's settings and impact point, in one namespace for these tests."""
    import types

    from rvcomp.models import integration
    from rvcomp.simulation.trajectory import impact_point

    return types.SimpleNamespace(IntegratorSettings=integration.IntegratorSettings,
                                 REFERENCE_INTEGRATOR=integration.REFERENCE_INTEGRATOR,
                                 impact_point=impact_point)


@pytest.fixture(scope="module")
def monte_carlo_result(uncertain_case, trajectory):
    return studies.monte_carlo(uncertain_case, 16, 7, progress=False)


def test_monte_carlo_statistics_match_the_table(monte_carlo_result):
    r = monte_carlo_result
    summary = r.to_dict()
    t = r.table
    assert summary["samples"] == 16 and len(t) == 16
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
    # Knowing each vehicle's θ_0 and plane, the compensation leaves almost nothing.
    assert summary["cep_m"]["compensated"] < 1e-3 * summary["cep_m"]["uncompensated"]
    assert summary["cep_m"]["uncompensated"] > 1.0
    assert summary["max_aim_residual_m"] < 1e-3


def test_monte_carlo_misses_against_independent_impacts(monte_carlo_result, uncertain_case,
                                                       trajectory):
    r = monte_carlo_result
    settings = r.study.settings
    nominal = uncertain_case.with_entry(angle_of_attack=0.0)
    target = trajectory.impact_point(nominal, settings=settings).vector
    np.testing.assert_allclose(r.study.target, target, atol=1e-9)
    row = r.table.iloc[3]
    case = uncertain_case.with_entry(
        angle_of_attack=row["entry.angle_of_attack"],
        misalignment_orientation=row["entry.misalignment_orientation"])
    hit = trajectory.impact_point(case, settings=settings).vector - target
    assert row["uncompensated_downrange_m"] == pytest.approx(hit[0], abs=1e-9)
    assert row["uncompensated_crossrange_m"] == pytest.approx(hit[1], abs=1e-9)
    # Re-simulate the corrected entry with the independent reference integrator (BDF, 1e-11).
    corrected = case.with_entry(
        flight_path_angle=case.entry.flight_path_angle + row["correction_flight_path_angle_rad"])
    reference_target = trajectory.impact_point(nominal,
                                               settings=trajectory.REFERENCE_INTEGRATOR).vector
    landed = trajectory.impact_point(corrected, settings=trajectory.REFERENCE_INTEGRATOR,
                                     heading=row["correction_heading_rad"]).vector
    assert np.hypot(*(landed - reference_target)) < 5e-3
    assert np.hypot(*hit) > 1.0


def test_fixed_compensation_is_the_nominal_vehicles(uncertain_case, trajectory):
    u = studies.parse_uncertainty_section({"angle_of_attack": {"dist": "uniform",
                                                               "low": "19.9 deg",
                                                               "high": "20.1 deg"}})
    r = studies.monte_carlo(uncertain_case, 4, 1, uncertainty=u, progress=False)
    fixed = np.hypot(r.table["fixed_downrange_m"], r.table["fixed_crossrange_m"])
    raw = np.hypot(r.table["uncompensated_downrange_m"], r.table["uncompensated_crossrange_m"])
    assert fixed.max() < 0.02 * raw.min()


def test_monte_carlo_same_seed_same_table_with_more_workers(uncertain_case, monte_carlo_result):
    again = studies.monte_carlo(uncertain_case, 16, 7, workers=2, chunk_size=5, progress=False)
    pd.testing.assert_frame_equal(again.table, monte_carlo_result.table, check_exact=True)


@pytest.mark.slow
def test_monte_carlo_on_dask_is_identical(uncertain_case, monte_carlo_result):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        remote = studies.monte_carlo(uncertain_case, 16, 7, client=client, chunk_size=4,
                                     progress=False)
    pd.testing.assert_frame_equal(remote.table, monte_carlo_result.table, check_exact=True)


def test_deterministic_compensation_is_the_targeting_nlp_solution(paper_case):
    targeting = pytest.importorskip("rvcomp.targeting")
    theta0, plane = math.radians(4.0), 1.0
    nlp = targeting.compensate(paper_case.with_entry(angle_of_attack=theta0,
                                                     misalignment_orientation=plane))
    study = studies.monte_carlo_study(paper_case)
    row = study(pd.DataFrame({"entry.angle_of_attack": [theta0],
                              "entry.misalignment_orientation": [plane]})).iloc[0]
    # Same aim equations; the two integrators (rtol 1e-7 here, 1e-10 in the NLP) differ by
    # about a millimetre on the ground, 3e-9 rad in γ.
    assert row["correction_flight_path_angle_rad"] == pytest.approx(
        nlp.correction["flight_path_angle"], abs=1e-8)
    assert row["correction_heading_rad"] == pytest.approx(nlp.correction["heading"], abs=1e-8)


FAR_TARGET = """
[targeting]
earth = "spherical"
target_downrange = "300 km"
target_crossrange = "30 km"
"""


def test_monte_carlo_toward_a_far_target(trajectory):
    # The paper case lands 144 km downrange; a target 150 km from there on a spherical
    # Earth. Chord steps with the Jacobian at the uncorrected entry diverge; Newton steps
    # for the fixed correction, then each sample's chord steps from it, land every sample.
    # On this 450 km path the default 1e-7 integrator is itself good to a few mm only.
    case = loads_case(PAPER + FAR_TARGET + UNCERTAINTY, name="far")
    settings = trajectory.IntegratorSettings(method="adams", rtol=1e-9, atol=1e-9)
    r = studies.monte_carlo(case, 3, 7, progress=False, settings=settings)
    study, t = r.study, r.table
    assert study.target == (300e3, 30e3)
    earth = case.sections["targeting"].earth
    nominal = trajectory.impact_point(case, earth, study.settings).vector
    assert np.hypot(*(nominal - study.target)) > 140e3
    # The fixed correction, re-simulated by impact_point, lands the nominal vehicle
    # (θ_0 = 20 deg) on the target; with the independent reference integrator (BDF, 1e-11)
    # it lands as near as the two integrators agree.
    d_gamma, d_chi = study.fixed_correction
    corrected = case.with_entry(flight_path_angle=case.entry.flight_path_angle + d_gamma)
    landed = trajectory.impact_point(corrected, earth, study.settings, heading=d_chi).vector
    reference = trajectory.impact_point(corrected, earth, trajectory.REFERENCE_INTEGRATOR,
                                        heading=d_chi).vector
    assert np.hypot(*(landed - study.target)) < 1e-3
    assert np.hypot(*(reference - study.target)) < np.hypot(*(reference - landed)) + 1e-3
    # Each sample's own compensation lands it; its uncompensated miss is the far target's.
    assert t["aim_residual_m"].max() < 1e-3
    assert np.hypot(t["compensated_downrange_m"], t["compensated_crossrange_m"]).max() < 1e-3
    assert np.hypot(t["uncompensated_downrange_m"], t["uncompensated_crossrange_m"]).min() > 140e3
    row = t.iloc[1]
    sample = case.with_entry(angle_of_attack=row["entry.angle_of_attack"],
                             misalignment_orientation=row["entry.misalignment_orientation"])
    hit = trajectory.impact_point(sample, earth, study.settings).vector - study.target
    assert row["uncompensated_downrange_m"] == pytest.approx(hit[0], abs=1e-9)
    assert row["uncompensated_crossrange_m"] == pytest.approx(hit[1], abs=1e-9)


def test_a_fixed_compensation_that_does_not_converge_is_a_solver_error(trajectory):
    # 3000 km downrange: the Newton steps come within a centimetre, then wander in the
    # 1e-7 integrator's noise above the millimetre they must reach.
    case = loads_case(PAPER + FAR_TARGET.replace("300 km", "3000 km"), name="farther")
    with pytest.raises(rvcomp.errors.SolverError,
                       match="after 12 Newton steps.*tighter integrator settings"):
        studies.monte_carlo_study(case)
