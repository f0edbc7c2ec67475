"""Compensation on the rotating WGS-84 Earth: a geodetic target hit within 1 cm, checked by an
independent model; the JSON; Mach tables and a wind; the rotation's effect on the miss."""

import dataclasses
import json
import math

import numpy as np
import pytest
import tomllib

from rvcomp.case import case_from_dict, paper_case_path
from rvcomp.simulation.trajectory import impact_point, miss, resolve_ground_frame
from rvcomp.targeting import compensate
from tests.reference.wgs84_reference import Reference, frame_offset

TABLES = {"mach": [2, 3, 5, 8, 12, 16, 20, 25, 30],
          "axial_force_coefficient": [0.16, 0.145, 0.13, 0.118, 0.11, 0.105, 0.102, 0.1, 0.1],
          "normal_force_slope": [1.62, 1.68, 1.75, 1.81, 1.86, 1.88, 1.9, 1.9, 1.9],
          "static_margin": ["0.14 ft", "0.15 ft", "0.165 ft", "0.18 ft", "0.19 ft", "0.195 ft",
                            "0.2 ft", "0.2 ft", "0.2 ft"]}


def geodetic_case(latitude=28.5, azimuth=90.0, orientation=0.0, targeting=None, **sections):
    data = tomllib.loads(paper_case_path().read_text())
    data["entry"].update(latitude=f"{latitude} deg", longitude="-80.6 deg",
                         azimuth=f"{azimuth} deg", misalignment_orientation=f"{orientation} deg")
    data["targeting"] = {"earth": "wgs84", **(targeting or {})}
    data.update(sections)
    return case_from_dict(data)


#: A target 1.6 km from the nominal impact (28.48932 N, 79.00159 W): 1.1 km down-range of it
#: and 1.2 km to its left.
TARGET = {"target_latitude": "28.5 deg", "target_longitude": "-78.99 deg"}


@pytest.fixture(scope="module")
def result():
    return compensate(geodetic_case(targeting=TARGET))


def test_a_geodetic_target_is_hit_within_a_centimetre(result):
    assert result.solver.success
    # rvcomp's own independent re-simulation (BDF 1e-11): 3.8e-6 m measured.
    assert result.residual_miss < 0.01
    np.testing.assert_allclose(np.degrees(result.corrected_impact_geodetic), [28.5, -78.99],
                               atol=1e-7)  # 1 cm is 9e-8 deg
    assert np.degrees(result.target_geodetic) == pytest.approx([28.5, -78.99], abs=1e-12)


@pytest.mark.slow
def test_the_corrected_entry_hits_the_target_in_the_independent_model(result):
    # The corrected entry (γ + Δγ, azimuth + Δχ) flown by the numpy/pymap3d reference.
    case = result.case
    corrected = case.with_entry(
        flight_path_angle=case.entry.flight_path_angle + result.correction["flight_path_angle"],
        azimuth=case.entry.azimuth + result.correction["heading"])
    model = Reference(corrected)
    impacts, _ = model.impacts(model.entry_states([0.0]), rtol=1e-11, atol=1e-9)
    _, impact, _ = impacts[0]
    offset = frame_offset(impact, result.target_geodetic, result.earth.frame.azimuth)
    # The reference agrees with rvcomp to 1e-6 m (tests/models/test_wgs84.py): within 1 cm
    # of the target, 5e-6 m measured.
    assert np.hypot(*offset) < 0.01


def test_json_keeps_every_key_and_adds_the_geodetic_impacts(result):
    data = json.loads(json.dumps(result.to_dict()))
    for key in ("case", "earth", "target_m", "nominal_impact_m", "miss_m", "closed_form_miss_m",
                "closed_form", "entry_correction", "aim_offset_m", "corrected_impact_m",
                "residual_miss_m", "residual_measured_by", "solver"):
        assert key in data
    for key in ("nominal_impact", "impact", "corrected_impact", "target"):
        assert set(data[key]) == {"latitude_deg", "longitude_deg"}
    assert data["earth"] == "wgs84" and data["gravity"] == "j2" and data["earth_rotation"]
    assert data["target_m"] == {"downrange": 0.0, "crossrange": 0.0}
    # The nominal impact lies 1.6 km from the target, in its frame; the miss is the paper's.
    assert 1000 < math.hypot(*data["nominal_impact_m"].values()) < 3000
    assert data["miss_m"]["crossrange"] == pytest.approx(-17.8, abs=0.1)
    assert data["mach"]["entry"] == pytest.approx(25.58, abs=0.01)


def test_tables_and_wind_compensate_and_report_the_wind_shift():
    wind = {"altitude": ["0 km", "10 km", "20 km"], "east": ["20 m/s", "20 m/s", "0 m/s"],
            "north": ["0 m/s", "0 m/s", "0 m/s"]}
    case = geodetic_case(aerodynamics=TABLES, wind=wind)
    result = compensate(case)
    assert result.residual_miss < 0.01
    # The wind's shift of the nominal impact, against the same entry flown without the wind.
    calm = dataclasses.replace(case, sections={k: v for k, v in case.sections.items()
                                               if k != "wind"})
    earth = resolve_ground_frame(case, case.sections["targeting"].earth,
                                 result.settings.reference_integrator)
    assert earth == result.earth
    without = impact_point(calm.with_entry(angle_of_attack=0.0), earth,
                           result.settings.reference_integrator)
    # The same two integrations by another path: 1e-8 m measured.
    np.testing.assert_allclose(result.wind_shift, -without.vector, atol=1e-6)
    assert result.wind_shift[0] > 10.0  # an east wind pushes an eastward entry down-range
    assert 3.0 < result.mach["impact"] < result.mach["entry"]


#: The rotation's effect on the miss, as docs/howto/rotating-earth.md shows it: (latitude,
#: azimuth, plane) -> (miss without rotation, with rotation), (downrange, crossrange) [m].
DOCUMENTED = {(0, 90, 90): ((28.759, 1.895), (29.358, 1.890)),
              (60, 0, 0): ((-2.834, -17.783), (-2.921, -17.610))}


@pytest.mark.parametrize("key", sorted(DOCUMENTED))
def test_the_rotation_effect_is_the_documented_one(key):
    latitude, azimuth, plane = key
    misses = []
    for rotation in (False, True):
        case = geodetic_case(latitude, azimuth, plane, {"earth_rotation": rotation})
        misses.append(miss(case, resolve_ground_frame(case, case.sections["targeting"].earth))
                      .vector)
    for ours, documented in zip(misses, DOCUMENTED[key], strict=True):
        np.testing.assert_allclose(ours, documented, atol=2e-3)  # printed to 1 mm
