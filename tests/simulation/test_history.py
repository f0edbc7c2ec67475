"""Time histories: the default resolution, the columns against independent computations, files."""

import math

import numpy as np
import pandas as pd
import pymap3d
import pytest
import tomllib
import ussa1976

from rvcomp import simulation
from rvcomp.case import case_from_dict, paper_case_path
from rvcomp.errors import CaseError
from rvcomp.models import parameters, straight_path
from rvcomp.models.earth import Earth, entry_frame
from rvcomp.models.integration import IntegratorSettings
from rvcomp.simulation.history import check_history_path, write_history
from rvcomp.simulation.trajectory import simulate_trajectory

TIGHT = IntegratorSettings(method="bdf", rtol=1e-12, atol=1e-12)


def geodetic_case(**tables):
    data = tomllib.loads(paper_case_path().read_text())
    data["entry"].update(latitude="28.5 deg", longitude="-80.6 deg", azimuth="90 deg",
                         misalignment_orientation="40 deg")
    data["targeting"] = {"earth": "wgs84"}
    data["wind"] = {"altitude": ["0 km", "10 km", "20 km"], "east": ["5 m/s", "30 m/s", "0 m/s"],
                    "north": ["0 m/s", "-5 m/s", "0 m/s"]}
    data.update(tables)
    return case_from_dict(data)


@pytest.fixture(scope="module")
def history():
    case = geodetic_case()
    path = simulate_trajectory(case, case.sections["targeting"].earth)
    return case, path, path.to_dataframe()


def test_default_resolution_is_a_hundredth_of_a_second_or_100_m(history):
    _, path, table = history
    dt, dh = np.diff(table["time_s"]), -np.diff(table["altitude_m"])
    # Every ~0.01 s: the times come from a first pass inverted by a cubic Hermite, 1.3e-7 s
    # off at worst (measured); and never more than 100 m of altitude between two rows.
    assert dt.max() < 0.01 + 1e-6 and dh.max() <= 100.0 + 1e-9 and np.all(dh > 0)
    on_grid = np.abs(table["time_s"] / 0.01 - np.round(table["time_s"] / 0.01)) * 0.01
    assert np.mean(on_grid < 1e-6) > 0.7  # most rows are on the 0.01 s grid
    assert table["time_s"].iloc[0] == 0.0 and table["altitude_m"].iloc[-1] == 0.0
    assert len(table) == pytest.approx(path.time[-1] / 0.01 + 915, rel=0.01)


def test_columns_are_si_with_their_units(history):
    _, _, table = history
    assert list(table.columns) == [
        "time_s", "altitude_m", "latitude_rad", "longitude_rad", "speed_m_s", "airspeed_m_s",
        "mach", "dynamic_pressure_Pa", "flight_path_angle_rad", "angle_of_attack_rad",
        "misalignment_orientation_rad", "axis_east", "axis_north", "axis_up",
        "roll_rate_rad_s", "transverse_velocity_v_m_s", "transverse_velocity_w_m_s"]
    assert np.all(np.isfinite(table.to_numpy()))


def test_geodetic_columns_against_pymap3d_and_ussa1976(history):
    case, path, table = history
    e = case.entry
    rows = np.linspace(0, len(table) - 1, 25).astype(int)
    r = path.position[rows] + np.array(pymap3d.geodetic2ecef(e.latitude, e.longitude,
                                                             e.altitude, deg=False))
    angle = 7.292115e-5 * path.time[rows]
    x = np.cos(angle) * r[:, 0] + np.sin(angle) * r[:, 1]
    y = -np.sin(angle) * r[:, 0] + np.cos(angle) * r[:, 1]
    lat, lon, height = pymap3d.ecef2geodetic(x, y, r[:, 2], deg=False)
    # pymap3d's own conversion is good to 1e-11 rad and 1e-8 m here.
    np.testing.assert_allclose(table["latitude_rad"].to_numpy()[rows], lat, atol=1e-10)
    np.testing.assert_allclose(table["longitude_rad"].to_numpy()[rows], lon, atol=1e-10)
    np.testing.assert_allclose(table["altitude_m"].to_numpy()[rows], height, atol=1e-5)
    air = ussa1976.compute(z=np.clip(height, 0, None), variables=["t", "rho"])
    airspeed = table["airspeed_m_s"].to_numpy()[rows]
    # Against the library itself: the shipped tables' splines are 2e-4 (ρ) and 1e-4 (a) off.
    np.testing.assert_allclose(table["mach"].to_numpy()[rows],
                               airspeed / np.sqrt(1.4 * 287.05287 * air["t"].values), rtol=2e-4)
    np.testing.assert_allclose(table["dynamic_pressure_Pa"].to_numpy()[rows],
                               0.5 * air["rho"].values * airspeed**2, rtol=5e-4)
    first = table.iloc[0]
    # The entry state: θ_0, ψ_0, the Earth-relative speed (no wind at 91 km) and p.
    assert first["angle_of_attack_rad"] == pytest.approx(e.angle_of_attack, abs=1e-12)
    assert first["misalignment_orientation_rad"] == pytest.approx(math.radians(40), abs=1e-12)
    assert first["speed_m_s"] == pytest.approx(e.speed, rel=1e-14)
    assert first["airspeed_m_s"] == pytest.approx(e.speed, rel=1e-14)
    assert (table["roll_rate_rad_s"] == e.roll_rate).all()
    axis = table[["axis_east", "axis_north", "axis_up"]].to_numpy()
    np.testing.assert_allclose(np.linalg.norm(axis, axis=1), 1.0, atol=1e-6)
    # Near the ground the wind blows: the air-relative speed differs from the ground speed.
    assert abs(table["airspeed_m_s"].iloc[-1] - table["speed_m_s"].iloc[-1]) > 1.0


def test_transverse_velocity_is_the_straight_path_models_v(paper_case):
    # Without gravity the θ_0 = 0 path is straight, and V relative to it (in its cross
    # plane, turned by -90 deg) is what the straight-path model integrates (the same check
    # as tests/test_trajectory.py on the raw velocity, here on the history's columns).
    case = paper_case.with_entry(misalignment_orientation=0.7)
    stop, points = 60_960.0, 301
    path = simulate_trajectory(case, Earth(surface_gravity=0.0), TIGHT, output_points=points,
                               impact_altitude=stop)
    straight_case = case.with_simulation(stop_altitude=stop)
    params = parameters.case_parameters(straight_case)
    params[parameters.PARAMETERS.index("gravity")] = 0.0
    integrator = straight_path.straight_path_integrator("complex", "us76", points, 1e-12, 1e-12,
                                                        100_000)
    scale = straight_path.straight_path_model("complex", "us76").state_scale
    X = np.asarray(integrator(x0=simulation.initial_state(straight_case, "complex") / scale,
                              p=params)["xf"]) * scale[:, None]
    straight_v = X[6] + 1j * X[7]
    table = path.to_dataframe()
    ours = table["transverse_velocity_v_m_s"] + 1j * table["transverse_velocity_w_m_s"]
    # What separates them is what the straight path leaves out (the lift turning the
    # velocity frame): 0.3 % of the peak measured, 0.5 % allowed as in tests/test_trajectory.
    assert np.max(np.abs(ours - straight_v)) < 5e-3 * np.max(np.abs(straight_v))
    # And the raw velocity in the fixed entry cross plane says the same thing.
    _, e_up, e_right = (np.asarray(v).ravel() for v in entry_frame(
        case.entry.flight_path_angle, 0.0))
    raw = -1j * (path.velocity @ e_up + 1j * (path.velocity @ e_right))
    assert np.max(np.abs(ours - raw)) < 5e-3 * np.max(np.abs(raw))


def test_histories_are_written_as_csv_and_parquet(history, tmp_path):
    _, path, table = history
    for name in ("h.csv", "h.parquet"):
        written = write_history(path, tmp_path / name)
        back = pd.read_csv(written) if name.endswith(".csv") else pd.read_parquet(written)
        assert list(back.columns) == list(table.columns) and len(back) == len(table)
        np.testing.assert_allclose(back.to_numpy(), table.to_numpy(), rtol=1e-9, atol=1e-12)
    for bad, words in (("h.txt", ".csv or .parquet"), ("missing/h.csv", "folder")):
        with pytest.raises(CaseError, match=words) as info:
            check_history_path(tmp_path / bad)
        assert info.value.field == "--history"


def test_flat_histories_have_downrange_and_crossrange(paper_case):
    table = simulate_trajectory(paper_case, output_points=101).to_dataframe()
    assert {"downrange_m", "crossrange_m", "axis_downrange", "axis_down"} <= set(table.columns)
    assert "latitude_rad" not in table.columns
    # The last row is the impact: the nominal 152 758.9 m plus the miss of -2.2 m.
    assert table["downrange_m"].iloc[-1] == pytest.approx(152_756.7, abs=0.05)
