"""WGS-84 geodesy inside the CasADi graph, against pymap3d and against its own definitions."""

import math

import casadi as ca
import numpy as np
import pymap3d
import pytest

from rvcomp.models import geodesy

#: The re-entry envelope: every latitude, every longitude, heights from below the
#: ellipsoid (a low-lying impact) to above any entry altitude.
RNG = np.random.default_rng(20240613)
LATITUDE = np.concatenate([RNG.uniform(-89.9, 89.9, 4000), [0.0, 89.9, -89.9, 45.0]])
LONGITUDE = np.concatenate([RNG.uniform(-180.0, 180.0, 4000), [0.0, 10.0, -170.0, 179.9]])
HEIGHT = np.concatenate([RNG.uniform(-500.0, 200e3, 4000), [0.0, 91440.0, 0.0, 200e3]])


def _function(outputs_of):
    r = ca.MX.sym("r", 3)
    return ca.Function("f", [r], [ca.vertcat(*outputs_of(r))])


@pytest.fixture(scope="module")
def ecef():
    return np.vstack(pymap3d.geodetic2ecef(LATITUDE, LONGITUDE, HEIGHT))


def test_heikkinen_agrees_with_pymap3d_to_well_under_a_centimetre(ecef):
    out = np.asarray(_function(geodesy.ecef_to_geodetic)(ecef))
    lat, lon, h = pymap3d.ecef2geodetic(*ecef)
    # Measured over 4004 points: height 4.3e-9 m, latitude 8.6e-10 deg (pymap3d's own
    # one-step method is the larger part). The issue asks < 1 cm; 1 mm and 1e-8 deg keep a
    # margin of ~1e5 and ~10 over what was measured.
    assert np.max(np.abs(out[2] - h)) < 1e-3
    assert np.max(np.abs(np.degrees(out[0]) - lat)) < 1e-8
    assert np.max(np.abs(np.degrees(out[1]) - lon)) < 1e-8


def test_heikkinen_inverts_the_exact_forward_conversion(ecef):
    # geodetic_to_ecef is closed-form exact, so the round trip measures the inverse alone:
    # 4.3e-9 m and 2e-14 deg measured; 1e-7 m and 1e-12 deg leave a margin of 20 and 50.
    out = np.asarray(_function(geodesy.ecef_to_geodetic)(ecef))
    assert np.max(np.abs(out[2] - HEIGHT)) < 1e-7
    assert np.max(np.abs(np.degrees(out[0]) - LATITUDE)) < 1e-12
    forward = np.asarray(ca.Function("g", [], [geodesy.geodetic_to_ecef(
        np.radians(45.0), np.radians(10.0), 1234.5)])()["o0"]).ravel()
    np.testing.assert_allclose(forward, pymap3d.geodetic2ecef(45.0, 10.0, 1234.5), rtol=0,
                               atol=1e-8)


def test_normal_is_the_gradient_of_the_height(ecef):
    # ḣ = n̂·v needs n̂ = ∇h exactly: compare with central differences of the height.
    r = ca.MX.sym("r", 3)
    height = geodesy.ecef_to_geodetic(r)[2]
    gradient = ca.Function("g", [r], [ca.gradient(height, r), geodesy.geodetic_normal(r)])
    sample = ecef[:, :200]
    grad, normal = (np.asarray(v) for v in gradient(sample))
    # AD of the closed form against the unit normal: 1e-15 measured.
    assert np.max(np.abs(grad - normal)) < 1e-12
    h = ca.Function("h", [r], [height])
    step = 1.0
    for k in range(3):
        offset = np.zeros((3, 1))
        offset[k] = step
        fd = (np.asarray(h(sample + offset)) - np.asarray(h(sample - offset))).ravel() / (2 * step)
        # Central differences of a smooth height over 1 m: 1e-9 measured (curvature).
        assert np.max(np.abs(fd - normal[k])) < 1e-7


def test_j2_gravity_is_the_gradient_of_the_potential():
    # U = -GM/r (1 - J2 (a/r)^2 P2(z/r)), a = -grad U by central differences.
    def potential(r):
        radius = np.linalg.norm(r)
        p2 = 1.5 * (r[2] / radius) ** 2 - 0.5
        return -geodesy.WGS84_GM / radius * (
            1 - geodesy.WGS84_J2 * (geodesy.WGS84_SEMI_MAJOR_AXIS / radius) ** 2 * p2)

    r = ca.MX.sym("r", 3)
    field = ca.Function("a", [r], [geodesy.j2_gravity(r)])
    for point in ([6.5e6, 1e5, 2e6], [1e6, -3e6, 5.5e6], [6.4e6, 0.0, 0.0]):
        point = np.array(point)
        fd = np.array([-(potential(point + d) - potential(point - d)) / 2.0
                       for d in np.eye(3)])
        # Central differences over 1 m of a potential of 6e7 m²/s²: 1e-8 m/s² of rounding.
        np.testing.assert_allclose(np.asarray(field(point)).ravel(), fd, rtol=0, atol=1e-6)
    # At the equator J2 adds 1.5 J2 (a/r)^2 of GM/r^2 toward the centre.
    equator = np.asarray(field([geodesy.WGS84_SEMI_MAJOR_AXIS, 0, 0])).ravel()
    assert equator[0] == pytest.approx(-geodesy.WGS84_GM / geodesy.WGS84_SEMI_MAJOR_AXIS**2
                                       * (1 + 1.5 * geodesy.WGS84_J2), rel=1e-14)


def test_enu_basis_is_pymap3d_s():
    lat, lon = math.radians(28.5), math.radians(-80.6)
    east, north, up = (np.asarray(ca.Function("b", [], [v])()["o0"]).ravel()
                       for v in geodesy.enu_basis(lat, lon))
    for vector, enu in ((east, (1, 0, 0)), (north, (0, 1, 0)), (up, (0, 0, 1))):
        np.testing.assert_allclose(vector, pymap3d.enu2ecefv(*enu, lat, lon, deg=False),
                                   atol=1e-15)
    np.testing.assert_allclose(np.cross(east, north), up, atol=1e-15)


def test_wgs84_constants_are_the_issue_s():
    assert geodesy.WGS84_SEMI_MAJOR_AXIS == 6378137.0
    assert 1 / geodesy.WGS84_FLATTENING == pytest.approx(298.257223563, rel=1e-15)
    assert geodesy.WGS84_GM == 3.986004418e14
    assert geodesy.WGS84_J2 == 1.08262668e-3
    assert geodesy.WGS84_ROTATION_RATE == 7.292115e-5
    ell = pymap3d.Ellipsoid.from_name("wgs84")
    assert geodesy.WGS84_SEMI_MINOR_AXIS == pytest.approx(ell.semiminor_axis, abs=1e-8)
