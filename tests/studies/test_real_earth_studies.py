"""Monte Carlo and sweeps on a WGS-84 rotating Earth with Mach tables and a wind, and on a
flat Earth with tables: each sample or point against its own Case flown by impact_point."""

import math

import numpy as np
import pytest

from rvcomp import studies
from rvcomp.case import loads_case, paper_case_path
from rvcomp.case.fields import apply_values
from rvcomp.case.targeting import case_targeting_settings
from rvcomp.models.integration import REFERENCE_INTEGRATOR
from rvcomp.simulation.trajectory import impact_point, miss, resolve_ground_frame

TABLES = """
[aerodynamics]
mach = [2, 3, 5, 8, 12, 16, 20, 25, 30]
axial_force_coefficient = [0.16, 0.145, 0.13, 0.118, 0.11, 0.105, 0.102, 0.1, 0.1]
normal_force_slope = [1.62, 1.68, 1.75, 1.81, 1.86, 1.88, 1.9, 1.9, 1.9]
static_margin = ["0.14 ft", "0.15 ft", "0.165 ft", "0.18 ft", "0.19 ft", "0.195 ft",
                 "0.2 ft", "0.2 ft", "0.2 ft"]
"""

WGS84 = """
[targeting]
earth = "wgs84"
target_latitude = "28.5 deg"
target_longitude = "-78.99 deg"

[wind]
altitude = ["0 km", "5 km", "10 km", "15 km", "20 km", "30 km"]
east = ["5 m/s", "15 m/s", "30 m/s", "40 m/s", "20 m/s", "5 m/s"]
north = ["0 m/s", "-3 m/s", "-5 m/s", "-8 m/s", "-2 m/s", "0 m/s"]
"""

UNCERTAINTY = """
[uncertainty]
seed = 5
angle_of_attack = {dist = "rayleigh", scale = "6 deg"}
misalignment_orientation = {dist = "uniform", low = "0 deg", high = "360 deg"}
"aerodynamics.static_margin_scale" = {dist = "normal", std = 0.03}
"wind.scale" = {dist = "normal", std = 0.05}
"""


def real_earth_text():
    text = paper_case_path().read_text().replace(
        "[entry]", '[entry]\nlatitude = "28.5 deg"\nlongitude = "-80.6 deg"\n'
        'azimuth = "90 deg"', 1)
    return text + TABLES + WGS84


@pytest.fixture(scope="module")
def real_earth_case():
    return loads_case(real_earth_text() + UNCERTAINTY, name="real-earth")


@pytest.fixture(scope="module")
def real_earth_mc(real_earth_case):
    return studies.monte_carlo(real_earth_case, 16, 5, progress=False)


def _ground(point):
    return np.array([point.downrange, point.crossrange])


def _sample_case(case, row):
    return apply_values(case, {k: row[k] for k in row.index if "." in k})


def test_monte_carlo_samples_are_their_cases_impacts_on_wgs84(real_earth_case, real_earth_mc):
    table = real_earth_mc.table
    section = case_targeting_settings(real_earth_case)
    # The frame at the geodetic target, found independently of the study (BDF 1e-11).
    earth = resolve_ground_frame(real_earth_case, section.earth, REFERENCE_INTEGRATOR,
                                 target=section.target_geodetic)
    for k in (0, 7, 15):
        row = table.iloc[k]
        case = _sample_case(real_earth_case, row)
        raw = _ground(impact_point(case, earth, REFERENCE_INTEGRATOR))
        corrected = case.with_entry(flight_path_angle=case.entry.flight_path_angle
                                    + row["correction_flight_path_angle_rad"])
        aimed = _ground(impact_point(corrected, earth, REFERENCE_INTEGRATOR,
                                     heading=row["correction_heading_rad"]))
        # The study's DOP853 1e-7 against BDF 1e-11 on Case-built entries: 0.22 mm largest
        # over the 16 samples (compensated 0.17 mm) measured; 1 mm allowed (the DOP853
        # default's 1 mm budget).
        np.testing.assert_allclose([row["uncompensated_downrange_m"],
                                    row["uncompensated_crossrange_m"]], raw, atol=1e-3)
        np.testing.assert_allclose([row["compensated_downrange_m"],
                                    row["compensated_crossrange_m"]], aimed, atol=1e-3)
    # The target lies 1.6 km from the nominal impact; the known misalignment compensated,
    # what is left is the static margin's and the wind's scatter (metres, not kilometres).
    assert 1000 < real_earth_mc.statistics("uncompensated")["cep_m"] < 3000
    assert real_earth_mc.statistics("compensated")["cep_m"] < 50


def test_a_monte_carlo_on_a_flat_earth_with_tables(real_earth_case):
    text = paper_case_path().read_text() + TABLES + UNCERTAINTY.replace(
        '"wind.scale" = {dist = "normal", std = 0.05}\n', "")
    case = loads_case(text, name="flat-tables")
    mc = studies.monte_carlo(case, 8, 5, progress=False)
    target = np.asarray(mc.study.target)
    for k in (0, 5):
        row = mc.table.iloc[k]
        raw = _ground(impact_point(_sample_case(case, row), settings=REFERENCE_INTEGRATOR))
        np.testing.assert_allclose([row["uncompensated_downrange_m"],
                                    row["uncompensated_crossrange_m"]], raw - target, atol=1e-3)


def test_a_sweep_on_wgs84_with_tables_and_wind():
    case = loads_case(real_earth_text(), name="real-earth")
    table = studies.sweep(case, {"entry.roll_rate": [2 * math.pi * 2, 2 * math.pi * 3]},
                          progress=False)
    assert len(table) == 2
    section = case_targeting_settings(case)
    for _, row in table.iterrows():
        point = case.with_entry(roll_rate=row["entry.roll_rate"])
        # Each point's miss at its own nominal impact, by BDF 1e-11 (the study: CVODES Adams
        # 1e-10); 0.47 µm measured, 10 µm allowed.
        reference = _ground(miss(point, section.earth, REFERENCE_INTEGRATOR))
        np.testing.assert_allclose([row["miss_downrange_m"], row["miss_crossrange_m"]],
                                   reference, atol=1e-5)
        assert np.isfinite(row["v_bar_m_s"]) and np.isfinite(row["closed_form_miss_magnitude_m"])
