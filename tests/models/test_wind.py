"""Winds: the profile in the CasADi graph, no wind as no wind, and an independent numpy model."""

import dataclasses
import math

import casadi as ca
import numpy as np
import pytest
import tomllib

from rvcomp.case import case_from_dict, paper_case_path
from rvcomp.case.wind import WindProfile
from rvcomp.models.integration import IntegratorSettings
from rvcomp.models.structure import WindStructure
from rvcomp.models.trajectory_dynamics import wind_components
from rvcomp.simulation.trajectory import impact_point, miss
from tests.reference.mach_reference import FlatReference

TIGHT = IntegratorSettings(method="bdf", rtol=1e-11, atol=1e-11)
WIND = {"altitude": ["0 km", "10 km", "20 km", "40 km"],
        "downrange": ["5 m/s", "30 m/s", "15 m/s", "0 m/s"],
        "crossrange": ["0 m/s", "-5 m/s", "3 m/s", "0 m/s"]}


def wind_case(wind=WIND, **sections):
    data = tomllib.loads(paper_case_path().read_text())
    data["wind"] = wind
    data.update(sections)
    return case_from_dict(data)


def test_profile_is_linear_between_rows_and_held_beyond_them():
    profile = WindProfile((0.0, 1e4, 2e4, 4e4), "downrange-crossrange", (5, 30, 15, 0),
                          (0, -5, 3, 0))
    h = ca.SX.sym("h")
    f = ca.Function("w", [h], wind_components(WindStructure.of(profile), h))
    altitude = np.linspace(-5e3, 6e4, 1301)
    values = np.array([np.asarray(v).ravel() for v in f(altitude.reshape(1, -1))])
    # np.interp holds the end values too: the same function to rounding (1e-14 measured).
    np.testing.assert_allclose(values[0], np.interp(altitude, profile.altitude, profile.first),
                               atol=1e-12)
    np.testing.assert_allclose(values[1], np.interp(altitude, profile.altitude,
                                                    profile.second), atol=1e-12)


def test_zero_wind_changes_nothing(paper_case):
    calm = wind_case({"altitude": ["0 km", "30 km"], "downrange": ["0 m/s", "0 m/s"],
                      "crossrange": ["0 m/s", "0 m/s"]})
    plain, windless = miss(paper_case), miss(calm)
    # A zero wind adds exact zeros to the air velocity and has no kink to restart at: bit for
    # bit the same (0 measured).
    np.testing.assert_array_equal(windless.vector, plain.vector)
    np.testing.assert_array_equal(windless.nominal_impact, plain.nominal_impact)
    windy = wind_case()
    scaled = dataclasses.replace(windy, sections=dict(windy.sections,
                                                      wind=windy.wind.with_scale(0.0)))
    # A kinked wind scaled by 0 (the study field wind.scale) is integrated in stretches
    # between its kinks, so it differs by CVODES's error at 1e-10 alone: 3.9e-6 m measured
    # on the nominal impact, 2.5e-6 m on the miss; 2e-5 m allowed.
    calm = miss(scaled)
    np.testing.assert_allclose(calm.vector, plain.vector, rtol=0, atol=2e-5)
    np.testing.assert_allclose(calm.nominal_impact, plain.nominal_impact, rtol=0, atol=2e-5)


@pytest.mark.slow
def test_wind_trajectory_agrees_with_a_numpy_model():
    case = wind_case()
    reference = FlatReference(case)
    nominal, _ = reference.impact(reference.entry_state(0.0, angle_of_attack=0.0))
    impact, _ = reference.impact(reference.entry_state(0.0))
    ours = miss(case, settings=TIGHT)
    # Measured 2.3e-6 m for the impact (152.8 km downrange), 2.1e-6 m for the miss (17 m):
    # 1e-4 m allowed, a margin of ~50 (the 1 m and 1 % or 0.05 m are far looser).
    assert np.hypot(*(ours.nominal_impact - nominal)) < 1e-4
    assert np.hypot(*(ours.vector - (impact - nominal))) < 1e-4


def test_a_tail_wind_carries_the_impact_downrange(paper_case):
    # A uniform 20 m/s tail wind below 20 km (the last ~10 s of flight, where the drag
    # drags the vehicle along with the air): 73 m downrange measured, and 0.08 m across
    # (the trim of the spinning θ_0 = 0 vehicle turns with the air-relative velocity).
    tail = wind_case({"altitude": ["0 km", "20 km"], "downrange": ["20 m/s", "20 m/s"],
                      "crossrange": ["0 m/s", "0 m/s"]})
    plain = impact_point(paper_case.with_entry(angle_of_attack=0.0))
    shifted = impact_point(tail.with_entry(angle_of_attack=0.0))
    shift = shifted.downrange - plain.downrange
    assert 50.0 < shift < 20 * 10 and abs(shifted.crossrange - plain.crossrange) < 0.01 * shift
    assert math.isfinite(shifted.time_of_flight)
