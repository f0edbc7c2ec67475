"""Correction tables: the grid solve agrees with compensate, round-trips as netCDF, resumes."""

import dataclasses
import math

import numpy as np
import pytest
import xarray as xr

import rvcomp
from rvcomp import targeting
from rvcomp.errors import CaseError

GRID = ["angle_of_attack=5:15 deg:2", "misalignment_orientation=0:270 deg:4"]


@pytest.fixture(scope="module")
def case():
    return rvcomp.paper_case()


@pytest.fixture(scope="module")
def table(case):
    """8 warm-started solves of the paper's case (about 2 s)."""
    return targeting.correction_table(case, GRID)


def test_grid_points_agree_with_direct_compensate(case, table):
    """Each point equals a cold-started compensate of the same entry (no warm start)."""
    assert (table["solver_status"].values == targeting.STATUS_SOLVED).all()
    for theta_deg, plane_deg in ((5.0, 0.0), (15.0, 90.0), (15.0, 270.0)):
        point = {"entry.angle_of_attack": math.radians(theta_deg),
                 "entry.misalignment_orientation": math.radians(plane_deg)}
        row = table.sel(point)
        direct = targeting.compensate(case.with_entry(angle_of_attack=point[
            "entry.angle_of_attack"], misalignment_orientation=point[
            "entry.misalignment_orientation"]))
        # Warm against cold start, over the 8 points: measured at most 9e-13 rad and 3e-7 m
        # apart (the corrections are ~1e-4 rad, the aim offsets ~10 m); 100 times that here.
        assert float(row["delta_flight_path_angle"]) == pytest.approx(
            direct.correction["flight_path_angle"], abs=1e-10)
        assert float(row["delta_heading"]) == pytest.approx(direct.correction["heading"],
                                                             abs=1e-10)
        np.testing.assert_allclose([float(row["aim_offset_downrange"]),
                                    float(row["aim_offset_crossrange"])],
                                   direct.aim_offset, atol=3e-5)
        # The uncompensated miss is the same deterministic integration (measured equal).
        np.testing.assert_allclose([float(row["uncompensated_miss_downrange"]),
                                    float(row["uncompensated_miss_crossrange"])],
                                   direct.miss.vector, rtol=1e-12)
        assert float(row["residual_miss"]) < case_tolerance(case)


def case_tolerance(case) -> float:
    return targeting.case_targeting_settings(case).residual_tolerance


def test_netcdf_round_trips_with_units(case, table, tmp_path):
    path = tmp_path / "t.nc"
    targeting.write_netcdf(table, path)
    with xr.open_dataset(path) as stored:
        stored = stored.load()
    for name in ("delta_flight_path_angle", "delta_heading", "aim_offset_downrange",
                 "aim_offset_crossrange", "uncompensated_miss_downrange",
                 "uncompensated_miss_crossrange", "residual_miss"):
        np.testing.assert_array_equal(stored[name].values, table[name].values)
        assert stored[name].attrs["units"] in ("rad", "m")
        assert stored[name].attrs["long_name"]
    assert stored["delta_flight_path_angle"].attrs["units"] == "rad"
    assert stored["aim_offset_crossrange"].attrs["units"] == "m"
    for field in ("entry.angle_of_attack", "entry.misalignment_orientation"):
        assert stored[field].attrs["units"] == "rad"
        np.testing.assert_array_equal(stored[field].values, table[field].values)
    np.testing.assert_allclose(stored["entry.misalignment_orientation"].values,
                               np.radians([0, 90, 180, 270]), rtol=1e-15)
    assert stored.attrs["case"] == case.name and stored.attrs["earth_model"] == "flat"
    assert stored.attrs["rvcomp_version"] == rvcomp.__version__
    assert "misalignment_orientation=0:270 deg:4" in stored.attrs["grid_specs"]
    assert stored["solver_status"].attrs["flag_meanings"] == "unsolved solved failed"
    assert set(stored["solver_message"].values.ravel()) <= set(targeting.SUCCESS_STATUSES)
    assert "delta_speed" not in stored


class _Stop(Exception):
    pass


def test_an_interrupted_table_resumes(case, table, tmp_path):
    out = tmp_path / "partial.nc"

    def stop_after_three(done, total):
        if done == 3:
            raise _Stop

    with pytest.raises(_Stop):
        targeting.correction_table(case, GRID, out=out, checkpoint_every=1,
                                   progress=stop_after_three)
    with xr.open_dataset(out) as partial:
        assert int(partial["solved"].sum()) == 3 and partial.attrs["complete"] == 0
    solved_again = []
    resumed = targeting.correction_table(case, GRID, out=out, checkpoint_every=1,
                                         on_write=lambda path: solved_again.append(path))
    # Five points were left (one write each) plus the final write.
    assert len(solved_again) == 5 + 1
    assert resumed.attrs["complete"] == 1
    np.testing.assert_allclose(resumed["delta_heading"].values, table["delta_heading"].values,
                               atol=1e-10)  # warm starts differ: see the test above
    # A table of other inputs at the same path is not silently replaced.
    with pytest.raises(CaseError, match="other inputs"):
        targeting.correction_table(case, ["angle_of_attack=5:15 deg:2",
                                          "misalignment_orientation=0:180 deg:2"], out=out)


def test_ctrl_c_keeps_the_finished_chunks(case, tmp_path):
    out = tmp_path / "interrupted.nc"

    def interrupt_after_the_first_chunk(done, total):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt) as info:
        targeting.correction_table(case, GRID, out=out, checkpoint_every=3,
                                   progress=interrupt_after_the_first_chunk)
    # What the command line prints: 1 of the 3 chunks of this run is in the file.
    assert (info.value.done, info.value.chunks, info.value.out) == (1, 3, out)
    with xr.open_dataset(out) as partial:
        assert int(partial["solved"].sum()) == 3 and partial.attrs["complete"] == 0


def test_a_failed_point_is_recorded_not_fatal(case):
    """Bounds of 10 µrad reach the target at θ0 = 0.5 deg (about 4 µrad) but not at 20 deg."""
    settings = dataclasses.replace(targeting.case_targeting_settings(case), bounds={
        "heading": (-1e-5, 1e-5), "flight_path_angle": (-1e-5, 1e-5)})
    table = targeting.correction_table(case, ["angle_of_attack=0.5:20 deg:2",
                                              "misalignment_orientation=0:180 deg:2"], settings)
    np.testing.assert_array_equal(table["solver_status"].values, [[0, 0], [1, 1]])
    failed = targeting.failed_points(table)
    assert len(failed) == 2
    assert failed[0]["point"]["entry.angle_of_attack"] == pytest.approx(math.radians(20))
    assert "Infeasible" in failed[0]["message"]
    assert np.isnan(table["delta_heading"].values[1]).all()


@pytest.mark.parametrize("text, part", [
    ("entry.bogus=0:1 deg:3", "is not a case field"),
    ("angle_of_attack=0 dg:20 deg:3", "'0 dg'"),
    ("angle_of_attack=0 deg:0 deg:1", "N >= 2"),
    ("angle_of_attack=20:0 deg:3", "START must be below STOP"),
    ("angle_of_attack=0:20 deg", "NAME=START:STOP:N"),
])
def test_bad_grid_axis_names_the_option_and_the_text(text, part):
    with pytest.raises(CaseError) as info:
        targeting.parse_grid_axis(text)
    assert str(info.value).startswith(f'--grid = "{text}"')
    assert part in str(info.value)


def test_grid_values_the_case_rejects_are_refused_before_solving(case):
    with pytest.raises(CaseError, match="--grid.*angle_of_attack"):
        targeting.correction_table(case, ["angle_of_attack=0:95 deg:3",
                                          "misalignment_orientation=0:90 deg:2"])


def test_a_table_into_a_missing_folder_is_refused_before_solving(case, tmp_path):
    missing = tmp_path / "missing"
    with pytest.raises(CaseError, match="does not exist"):
        targeting.correction_table(case, GRID, out=missing / "t.nc")
    assert not missing.exists()


def test_snake_order_visits_every_point_by_neighbours():
    order = targeting.snake_order((3, 2, 4))
    assert sorted(order) == sorted(np.ndindex(3, 2, 4))
    steps = [np.abs(np.subtract(a, b)).sum() for a, b in zip(order[:-1], order[1:], strict=True)]
    assert steps == [1] * (len(order) - 1)


def _case_with_targeting(targeting_section: dict, entry: dict | None = None):
    import tomllib

    from rvcomp.case import case_from_dict, paper_case_path

    data = tomllib.loads(paper_case_path().read_text())
    data["entry"].update(entry or {})
    data["targeting"] = targeting_section
    return case_from_dict(data)


def test_on_wgs84_the_heading_correction_is_the_azimuth():
    case = _case_with_targeting({"earth": "wgs84"}, {"latitude": "28.5 deg",
                                                     "longitude": "-80.6 deg",
                                                     "azimuth": "90 deg"})
    table = targeting.correction_table(case, ["angle_of_attack=5:20 deg:2",
                                              "misalignment_orientation=0:270 deg:4"])
    assert table.attrs["earth_model"] == "wgs84"
    assert "delta_azimuth" in table and "delta_heading" not in table
    assert table["delta_azimuth"].attrs["long_name"] == "change of the entry azimuth"
    # The exact solves' residuals, re-simulated: measured at most 3.6e-6 m.
    assert float(table["residual_miss"].max()) < 1e-4
    model = targeting.correction_model(table, degree=1)
    assert model.name_out()[1] == "delta_azimuth"


@pytest.mark.slow
def test_a_speed_correction_is_tabulated_when_the_speed_is_varied():
    case = _case_with_targeting({"vary": ["flight_path_angle", "heading", "speed"]})
    table = targeting.correction_table(case, ["angle_of_attack=5:20 deg:2",
                                              "misalignment_orientation=0:270 deg:4"])
    assert table["delta_speed"].attrs["units"] == "m/s"
    direct = targeting.compensate(case.with_entry(angle_of_attack=math.radians(20),
                                                  misalignment_orientation=math.pi))
    assert float(table["delta_speed"].values[1, 2]) == pytest.approx(
        # Warm against cold start: measured 9.5e-6 m/s apart. With three variables the
        # objective sets the split, to IPOPT's tol of 1e-5 units of 1e-3 u0 = 7e-5 m/s.
        direct.correction["speed"], abs=1e-4)
    assert targeting.correction_model(table).name_out()[2] == "delta_speed"


def test_worker_processes_give_the_same_table(case, table):
    """Two workers, chunks of 4 points: the same solves, warm-started differently."""
    parallel = targeting.correction_table(case, GRID, workers=2, checkpoint_every=4)
    for name in ("delta_flight_path_angle", "delta_heading"):
        # Measured 1.3e-11 rad apart on a 102-point grid (warm starts differ).
        np.testing.assert_allclose(parallel[name].values, table[name].values, atol=1e-10)
    np.testing.assert_array_equal(parallel["uncompensated_miss_crossrange"].values,
                                  table["uncompensated_miss_crossrange"].values)
