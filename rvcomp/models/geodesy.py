"""WGS-84: the ellipsoid, its gravity and rotation, and geodetic coordinates inside CasADi.

The constants are those of the World Geodetic System 1984 (NGA.STND.0036,
2014): the ellipsoid (a, f), the gravitational parameter GM, the second
zonal harmonic J2 and the rotation rate ω_E. The conversions take CasADi
symbols (the trajectory model differentiates through them) and plain floats
alike; outside the CasADi graph rvcomp converts with :mod:`pymap3d`, and the
tests check one against the other.

ECEF (Earth-centred, Earth-fixed): origin at the centre of the ellipsoid, z
along the rotation axis (north), x through the equator at longitude 0, y at
longitude 90 deg east. Geodetic latitude φ is the angle of the ellipsoid's
normal above the equatorial plane, longitude λ is east of x, and the height h
is measured along that normal (see ``docs/frames.md``).

The inverse conversion, ECEF to geodetic, is Heikkinen's closed form
(M. Heikkinen, "Geschlossene Formeln zur Berechnung räumlicher geodätischer
Koordinaten aus rechtwinkligen Koordinaten", Z. Vermessungswesen 107, 1982),
exact up to rounding: no iteration, so its derivatives are exact too. The
ellipsoid's normal, which the equations of motion need at every evaluation,
is computed more cheaply by two steps of Bowring's iteration (B. R. Bowring,
"Transformation from spatial to geographical coordinates", Survey Review 23,
1976) in its trigonometry-free form: from 0 to 1000 km the second step is
already at rounding (3e-16, against 4e-11 after one), so it is exact to the
last bit as well (``tests/models/test_geodesy.py``).
"""

from __future__ import annotations

import casadi as ca

__all__ = ["WGS84_SEMI_MAJOR_AXIS", "WGS84_FLATTENING", "WGS84_SEMI_MINOR_AXIS",
           "WGS84_ECCENTRICITY_SQUARED", "WGS84_GM", "WGS84_J2", "WGS84_ROTATION_RATE",
           "geodetic_to_ecef", "ecef_to_geodetic", "geodetic_normal", "enu_basis",
           "rotation_to_ecef", "point_mass_gravity", "j2_gravity"]

from ..case.earth import (  # noqa: F401  (the WGS-84 constants)
    WGS84_ECCENTRICITY_SQUARED,
    WGS84_FLATTENING,
    WGS84_GM,
    WGS84_J2,
    WGS84_ROTATION_RATE,
    WGS84_SEMI_MAJOR_AXIS,
    WGS84_SEMI_MINOR_AXIS,
)

BOWRING_STEPS = 2
_A, _B, _E2 = WGS84_SEMI_MAJOR_AXIS, WGS84_SEMI_MINOR_AXIS, WGS84_ECCENTRICITY_SQUARED
_EP2 = (_A**2 - _B**2) / _B**2  # e'², the second eccentricity squared


def geodetic_to_ecef(latitude, longitude, height):
    """ECEF position of a geodetic point (exact closed form).

    Parameters
    ----------
    latitude, longitude : casadi.SX, casadi.MX or float
        φ and λ [rad].
    height : casadi.SX, casadi.MX or float
        h above the ellipsoid [m].

    Returns
    -------
    casadi 3-vector
        (x, y, z) [m].
    """
    sin_lat, cos_lat = ca.sin(latitude), ca.cos(latitude)
    normal_radius = _A / ca.sqrt(1.0 - _E2 * sin_lat**2)  # N(φ), the prime-vertical radius
    return ca.vertcat((normal_radius + height) * cos_lat * ca.cos(longitude),
                      (normal_radius + height) * cos_lat * ca.sin(longitude),
                      (normal_radius * (1.0 - _E2) + height) * sin_lat)


def _heikkinen(position):
    """Heikkinen's closed form: (p, Z + e'² z_0, U, V) of an ECEF position."""
    x, y, z = position[0], position[1], position[2]
    p2 = x**2 + y**2
    p = ca.sqrt(p2)
    f = 54.0 * _B**2 * z**2
    g = p2 + (1.0 - _E2) * z**2 - _E2 * (_A**2 - _B**2)
    c = _E2**2 * f * p2 / g**3
    s = (1.0 + c + ca.sqrt(c**2 + 2.0 * c)) ** (1.0 / 3.0)
    k = s + 1.0 + 1.0 / s
    big_p = f / (3.0 * k**2 * g**2)
    q = ca.sqrt(1.0 + 2.0 * _E2**2 * big_p)
    r0 = (-big_p * _E2 * p / (1.0 + q)
          + ca.sqrt(0.5 * _A**2 * (1.0 + 1.0 / q) - big_p * (1.0 - _E2) * z**2 / (q * (1.0 + q))
                    - 0.5 * big_p * p2))
    u = ca.sqrt((p - _E2 * r0)**2 + z**2)
    v = ca.sqrt((p - _E2 * r0)**2 + (1.0 - _E2) * z**2)
    z0 = _B**2 * z / (_A * v)
    return p, z + _EP2 * z0, u, v


def ecef_to_geodetic(position):
    """Geodetic latitude, longitude and height of an ECEF position (Heikkinen, exact).

    Valid everywhere except within a few kilometres of the Earth's centre and
    exactly on the polar axis (where the longitude is undefined); a re-entry
    stays far from both.

    Parameters
    ----------
    position : casadi 3-vector
        (x, y, z) ECEF [m].

    Returns
    -------
    tuple
        φ [rad], λ [rad] in (−π, π], h [m].
    """
    p, normal_z, u, v = _heikkinen(position)
    latitude = ca.atan2(normal_z, p)
    longitude = ca.atan2(position[1], position[0])
    height = u * (1.0 - _B**2 / (_A * v))
    return latitude, longitude, height


def geodetic_normal(position):
    """The unit normal of the ellipsoid through ``position``: "up", the gradient of h.

    The geodetic height h(r) is the distance from r to the ellipsoid along
    that normal, so ∇h is exactly this unit vector and ḣ = n̂ · ṙ. It is
    invariant under rotation about the polar axis, so the same expression
    serves ECEF and an Earth-centred inertial frame with the same z. Two
    steps of Bowring's iteration from his starting point tan β = a z / (b p):
    tan φ = (z + e'² b sin³β) / (p − e² a cos³β), then tan β = (b/a) tan φ
    (exact to rounding over the re-entry envelope, see the module).

    Parameters
    ----------
    position : casadi 3-vector
        (x, y, z) [m], ECEF or ECI.

    Returns
    -------
    casadi 3-vector
        (cos φ cos λ, cos φ sin λ, sin φ) in the frame of ``position`` [-].
    """
    x, y, z = position[0], position[1], position[2]
    p = ca.sqrt(x**2 + y**2)
    sine, cosine = _A * z, _B * p  # of the parametric latitude β, unnormalised
    for _ in range(BOWRING_STEPS):
        length = ca.sqrt(sine**2 + cosine**2)
        s, c = sine / length, cosine / length
        normal_z = z + _EP2 * _B * s**3  # tan φ = normal_z / normal_p
        normal_p = p - _E2 * _A * c**3
        sine, cosine = _B * normal_z, _A * normal_p
    horizontal = normal_p / p
    return ca.vertcat(x * horizontal, y * horizontal, normal_z) / ca.sqrt(normal_p**2
                                                                           + normal_z**2)


def enu_basis(latitude, longitude):
    """East, north and up unit vectors of the local geodetic frame, in ECEF.

    Parameters
    ----------
    latitude, longitude : casadi.SX, casadi.MX or float
        φ and λ [rad].

    Returns
    -------
    tuple of casadi 3-vectors
        ê, n̂, û [-]: ê × n̂ = û.
    """
    sin_lat, cos_lat = ca.sin(latitude), ca.cos(latitude)
    sin_lon, cos_lon = ca.sin(longitude), ca.cos(longitude)
    east = ca.vertcat(-sin_lon, cos_lon, 0.0)
    north = ca.vertcat(-sin_lat * cos_lon, -sin_lat * sin_lon, cos_lat)
    up = ca.vertcat(cos_lat * cos_lon, cos_lat * sin_lon, sin_lat)
    return east, north, up


def rotation_to_ecef(angle):
    """The matrix taking ECI coordinates to ECEF ones after the Earth turned by ``angle``.

    Parameters
    ----------
    angle : casadi.SX, casadi.MX or float
        ω_E t [rad], the Earth's rotation since the frames coincided.

    Returns
    -------
    casadi 3×3 matrix
        R₃(ω_E t): r_ECEF = R r_ECI.
    """
    c, s = ca.cos(angle), ca.sin(angle)
    return ca.vertcat(ca.horzcat(c, s, 0.0), ca.horzcat(-s, c, 0.0), ca.horzcat(0.0, 0.0, 1.0))


def point_mass_gravity(position, gm: float = WGS84_GM):
    """−GM r / |r|³ [m/s²].

    Parameters
    ----------
    position : casadi 3-vector
        From the Earth's centre [m].
    gm : float
        GM [m³/s²].

    Returns
    -------
    casadi 3-vector
        The gravitational acceleration [m/s²].
    """
    r = ca.norm_2(position)
    return -gm * position / r**3


def j2_gravity(position, gm: float = WGS84_GM, j2: float = WGS84_J2,
               radius: float = WGS84_SEMI_MAJOR_AXIS):
    """Point-mass gravity plus the J2 term, in a frame whose z is the polar axis [m/s²].

    a = −GM r/|r|³ − (3/2) J2 GM a²/|r|⁵ (x (1 − 5z²/r²), y (1 − 5z²/r²), z (3 − 5z²/r²)).

    Parameters
    ----------
    position : casadi 3-vector
        From the Earth's centre [m], z along the rotation axis (ECEF or ECI).
    gm : float
        GM [m³/s²].
    j2 : float
        J2 [-].
    radius : float
        The reference radius of J2, a [m].

    Returns
    -------
    casadi 3-vector
        The gravitational acceleration [m/s²].
    """
    x, y, z = position[0], position[1], position[2]
    inverse_r2 = 1.0 / (x**2 + y**2 + z**2)
    ratio = 5.0 * z**2 * inverse_r2
    k = 1.5 * j2 * radius**2 * inverse_r2
    # −GM/r³ [(1 + k (1 − 5z²/r²)) (x, y, z) + 2 k (0, 0, z)]
    horizontal = 1.0 + k * (1.0 - ratio)
    factor = -gm * inverse_r2 * ca.sqrt(inverse_r2)
    return factor * ca.vertcat(horizontal * x, horizontal * y, (horizontal + 2.0 * k) * z)

