"""The rotating WGS-84 Earth: an independent reference, the entry state, the fixed end, a limit."""

import dataclasses
import math

import numpy as np
import pymap3d
import pytest
import tomllib

from rvcomp.case import case_from_dict, paper_case_path
from rvcomp.models.earth import Earth, GroundFrame
from rvcomp.models.geodesy import WGS84_GM, WGS84_ROTATION_RATE, WGS84_SEMI_MAJOR_AXIS
from rvcomp.models.integration import IntegratorSettings
from rvcomp.models.structure import model_structure, trajectory_parameters
from rvcomp.models.trajectory import trajectory_model
from rvcomp.simulation.trajectory import miss, resolve_ground_frame, simulate_trajectory
from tests.reference.wgs84_reference import Reference, frame_offset, geodetic, track_azimuth

#: The re-simulation integrator of rvcomp (BDF, 1e-11).
TIGHT = IntegratorSettings(method="bdf", rtol=1e-11, atol=1e-11)
PLANES = np.radians([0.0, 90.0, 180.0, 270.0])


def geodetic_case(latitude="28.5 deg", longitude="-80.6 deg", azimuth="90 deg", **targeting):
    """The paper's vehicle and entry at a geodetic point (the issue's reference case)."""
    data = tomllib.loads(paper_case_path().read_text())
    data["entry"].update(latitude=latitude, longitude=longitude, azimuth=azimuth)
    data["targeting"] = {"earth": "wgs84", **targeting}
    return case_from_dict(data)


@pytest.fixture(scope="module")
def case():
    return geodetic_case()


@pytest.fixture(scope="module")
def reference(case):
    """The nominal impact and the four planes' misses of the independent model."""
    model = Reference(case)
    y0 = np.vstack([model.entry_states([0.0], angle_of_attack=0.0), model.entry_states(PLANES)])
    impacts, _ = model.impacts(y0, rtol=1e-11, atol=1e-9)
    _, nominal, velocity = impacts[0]
    origin, azimuth = geodetic(nominal), track_azimuth(nominal, velocity)
    return {"origin": origin, "azimuth": azimuth,
            "misses": [frame_offset(r, origin, azimuth) for _, r, _ in impacts[1:]]}


@pytest.fixture(scope="module")
def rvcomp_misses(case):
    earth = resolve_ground_frame(case, case.sections["targeting"].earth, TIGHT)
    return earth, [miss(case.with_entry(misalignment_orientation=psi), earth, TIGHT)
                   for psi in PLANES]


@pytest.mark.slow
def test_nominal_impact_agrees_with_the_reference(reference, rvcomp_misses):
    earth, _ = rvcomp_misses
    origin = pymap3d.geodetic2ecef(earth.frame.latitude, earth.frame.longitude, 0.0, deg=False)
    offset = frame_offset(np.array(origin), reference["origin"], reference["azimuth"])
    # The issue asks 1 m; 2.4e-7 m measured (DOP853 at 1e-11 against CVODES BDF at 1e-11).
    # 1e-5 m leaves a margin of ~40 for integrator and platform noise.
    assert np.hypot(*offset) < 1e-5
    # The downrange direction: 7e-13 rad measured, 1e-10 allowed.
    assert earth.frame.azimuth == pytest.approx(reference["azimuth"], abs=1e-10)


@pytest.mark.slow
def test_misses_of_the_four_planes_agree_with_the_reference(reference, rvcomp_misses):
    _, misses = rvcomp_misses
    for psi, exact, ours in zip(PLANES, reference["misses"], misses, strict=True):
        gap = np.hypot(*(ours.vector - exact))
        # The issue asks 1 % or 0.05 m; at most 2.2e-6 m measured over the planes (misses
        # of 18 to 42 m). 1e-4 m keeps a margin of ~50.
        assert gap < max(0.01 * np.hypot(*exact), 0.05), psi
        assert gap < 1e-4, psi
    # The paper's deflection leads the plane by 90 deg: psi0 = 0 goes left, 90 deg down-range.
    assert misses[0].crossrange < -15 and misses[1].downrange > 25


def test_entry_state_is_the_documented_geodetic_one(case):
    e = case.entry
    earth = Earth("wgs84", frame=GroundFrame(e.latitude, e.longitude, e.azimuth))
    right = case.with_entry(misalignment_orientation=math.pi / 2)
    structure = model_structure(right, earth)
    x0 = np.asarray(trajectory_model(structure).entry_state(
        trajectory_parameters(right, earth))).ravel()
    r0 = pymap3d.geodetic2ecef(e.latitude, e.longitude, e.altitude, deg=False)
    velocity = x0[4:7] - WGS84_ROTATION_RATE * np.array([-r0[1], r0[0], 0.0])
    east, north, up = pymap3d.ecef2enuv(*velocity, e.latitude, e.longitude, deg=False)
    g = e.flight_path_angle
    # Earth-relative entry velocity: speed, γ below the tangent plane, azimuth 90 deg.
    np.testing.assert_allclose([east, north, up], e.speed * np.array([math.cos(g), 0.0,
                                                                        -math.sin(g)]),
                               atol=1e-9)
    axis = pymap3d.ecef2enuv(*x0[7:10], e.latitude, e.longitude, deg=False)
    theta = e.angle_of_attack
    # ψ0 = 90 deg tilts the axis to the right of the track: south for an eastward entry.
    np.testing.assert_allclose(axis, [math.cos(theta) * math.cos(g), -math.sin(theta),
                                      -math.cos(theta) * math.sin(g)], atol=1e-14)
    assert np.all(x0[10:13] == 0.0)  # zero coning: no transverse rate in inertial space


def test_impact_is_at_geodetic_height_zero_and_the_grid_is_the_height(case):
    # σ is the geodetic height drop: the position's height (pymap3d) follows the grid.
    path = simulate_trajectory(case, case.sections["targeting"].earth, TIGHT,
                               output_points=41, transverse_velocity=False)
    r = np.asarray(path.position) + np.array(pymap3d.geodetic2ecef(
        case.entry.latitude, case.entry.longitude, case.entry.altitude, deg=False))
    _, _, height = pymap3d.ecef2geodetic(r[:, 0], r[:, 1], r[:, 2], deg=False)
    # 5e-8 m measured over the path (integration error of CVODES at 1e-11 and pymap3d's
    # own); 1e-6 m keeps a margin of 20.
    assert np.max(np.abs(height - path.altitude)) < 1e-6
    assert abs(height[-1]) < 1e-6 and path.altitude[-1] == 0.0


def test_non_rotating_point_mass_ellipsoid_at_the_equator_is_the_sphere():
    # Along the equator the ellipsoid's section is a circle of radius a: with GM alone and
    # no rotation the wgs84 model must fly the sphere of radius a with μ = GM.
    equator = geodetic_case("0 deg", "10 deg", "90 deg", gravity="point", earth_rotation=False)
    earth = resolve_ground_frame(equator, equator.sections["targeting"].earth, TIGHT)
    sphere = Earth("spherical", WGS84_SEMI_MAJOR_AXIS, WGS84_GM / WGS84_SEMI_MAJOR_AXIS**2)
    turn = earth.frame.azimuth - math.pi / 2  # the nominal track at impact vs the equator
    rotation = np.array([[math.cos(turn), -math.sin(turn)], [math.sin(turn), math.cos(turn)]])
    for psi in (0.0, math.pi / 2):
        ours = miss(equator.with_entry(misalignment_orientation=psi), earth, TIGHT)
        entry = dataclasses.replace(equator.entry, misalignment_orientation=psi,
                                    latitude=None, longitude=None, azimuth=None)
        round_earth = miss(dataclasses.replace(equator, entry=entry, sections={}), sphere, TIGHT)
        arc = WGS84_SEMI_MAJOR_AXIS * (ours.nominal_impact_geodetic[1] - math.radians(10.0))
        # Nominal downrange along the equator: 2.1e-7 m measured; 1e-5 m allowed.
        assert arc == pytest.approx(round_earth.nominal_impact[0], abs=1e-5)
        # The misses in the frame turned by the nominal track's 2.8e-5 rad: 2.7e-7 m
        # measured; 1e-5 m allowed.
        np.testing.assert_allclose(rotation @ ours.vector, round_earth.vector, rtol=0,
                                   atol=1e-5)
