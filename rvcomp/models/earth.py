"""Earth models of the 3-D trajectory: frames, gravity and the ground point.

``"flat"``: flat ground with uniform gravity g_0; the ground frame G has its
origin on the ground below the entry point, x downrange, y crossrange to the
right, z down. ``"spherical"``: a non-rotating sphere of radius R with
inverse-square gravity μ/r², μ = g_0 R², its centre at z = R + h_0 below the
entry point; downrange and crossrange are great-circle arcs. ``"wgs84"``: the
WGS-84 ellipsoid (:mod:`rvcomp.models.geodesy`) with point-mass or J2 gravity,
rotating at ω_E or not; the vehicle flies in an Earth-centred inertial frame
(ECI) that coincides with ECEF at entry, altitude is the geodetic height, and
the ground point is taken in the local tangent frame of a :class:`GroundFrame`
(see ``docs/frames.md``). Every function works on CasADi symbols.
"""

from __future__ import annotations

import casadi as ca

from ..case.earth import EARTH_MODELS, GRAVITY_MODELS, MEAN_EARTH_RADIUS, Earth, GroundFrame
from . import geodesy

__all__ = ["MEAN_EARTH_RADIUS", "EARTH_MODELS", "GRAVITY_MODELS", "GroundFrame", "Earth",
           "entry_frame", "geodetic_entry_frame", "entry_position", "local_up_and_gravity",
           "ground_point", "frame_coordinates", "horizontal_axes"]

def entry_frame(flight_path_angle, heading):
    """û, e_2 (up in the vertical plane), e_3 (right) at entry, in the ground frame G.

    Works for CasADi symbols and floats alike; regular for a vertical entry.

    Parameters
    ----------
    flight_path_angle : casadi.SX, casadi.MX or float
        γ below the horizontal [rad].
    heading : casadi.SX, casadi.MX or float
        χ to the right of downrange [rad].

    Returns
    -------
    tuple of casadi 3-vectors
        û (along the entry velocity), e_2 and e_3, unit vectors [-] in G.
    """
    sg, cg = ca.sin(flight_path_angle), ca.cos(flight_path_angle)
    sc, cc = ca.sin(heading), ca.cos(heading)
    u_hat = ca.vertcat(cg * cc, cg * sc, sg)
    e_up = ca.vertcat(sg * cc, sg * sc, -cg)
    e_right = ca.vertcat(-sc, cc, 0)
    return u_hat, e_up, e_right


def geodetic_entry_frame(latitude, longitude, flight_path_angle, azimuth):
    """û, e_2 (up), e_3 (right) of a geodetic entry, in ECEF (= ECI at entry).

    û is the Earth-relative velocity direction: γ below the ellipsoid's
    tangent plane, heading ``azimuth`` clockwise from north. e_2 is the local
    vertical with its component along û removed, normalised, and
    e_3 = û × e_2; with d the horizontal direction of flight and û_up the
    ellipsoid normal, û = cos γ d − sin γ û_up, e_2 = sin γ d + cos γ û_up and
    e_3 = d × û_up, which reduce to :func:`entry_frame` in a local frame.

    Parameters
    ----------
    latitude, longitude : casadi.SX, casadi.MX or float
        Geodetic φ_0, λ_0 of the entry point [rad].
    flight_path_angle : casadi.SX, casadi.MX or float
        γ below the local horizontal [rad].
    azimuth : casadi.SX, casadi.MX or float
        Of the Earth-relative velocity, clockwise from north [rad].

    Returns
    -------
    tuple of casadi 3-vectors
        û, e_2, e_3 [-] in ECEF.
    """
    east, north, up = geodesy.enu_basis(latitude, longitude)
    sg, cg = ca.sin(flight_path_angle), ca.cos(flight_path_angle)
    horizontal = ca.sin(azimuth) * east + ca.cos(azimuth) * north
    right = ca.cos(azimuth) * east - ca.sin(azimuth) * north
    return cg * horizontal - sg * up, sg * horizontal + cg * up, right


def entry_position(earth_model: str, P):
    """Position of the entry point: in G (flat), from the Earth's centre (spherical, wgs84).

    Parameters
    ----------
    earth_model : {"flat", "spherical", "wgs84"}
        The Earth model.
    P : dict
        Trajectory parameters by name (CasADi expressions), SI.

    Returns
    -------
    casadi 3-vector
        The entry point [m] (wgs84: in ECEF, which is ECI at entry).
    """
    if earth_model == "flat":
        return ca.vertcat(0, 0, -P["entry_altitude"])
    if earth_model == "wgs84":
        return geodesy.geodetic_to_ecef(P["entry_latitude"], P["entry_longitude"],
                                        P["entry_altitude"])
    return ca.vertcat(0, 0, -(P["earth_radius"] + P["entry_altitude"]))


def local_up_and_gravity(earth_model: str, position, P, gravity: str = "j2"):
    """Unit up vector and gravitational acceleration at ``position``.

    Parameters
    ----------
    earth_model : {"flat", "spherical", "wgs84"}
        The Earth model.
    position : casadi 3-vector
        In the frame of :func:`entry_position` [m].
    P : dict
        Trajectory parameters by name, SI (``surface_gravity``, ``earth_radius``).
    gravity : {"j2", "point"}
        wgs84 only: the gravity model.

    Returns
    -------
    up : casadi 3-vector
        The local vertical, unit [-]: on wgs84 the ellipsoid's normal, the
        gradient of the geodetic height.
    gravity : casadi 3-vector
        The gravitational acceleration [m/s²].
    """
    if earth_model == "flat":
        return ca.DM([0, 0, -1]), ca.vertcat(0, 0, P["surface_gravity"])
    if earth_model == "wgs84":
        field = (geodesy.j2_gravity(position) if gravity == "j2"
                 else geodesy.point_mass_gravity(position))
        return geodesy.geodetic_normal(position), field
    r = ca.norm_2(position)
    mu = P["surface_gravity"] * P["earth_radius"]**2
    return position / r, -mu * position / r**3


def horizontal_axes(earth_model: str, position, up):
    """Two horizontal unit vectors at ``position``: the axes of the wind's components.

    Parameters
    ----------
    earth_model : {"flat", "spherical", "wgs84"}
        The Earth model.
    position : casadi 3-vector
        In the frame of :func:`entry_position` [m].
    up : casadi 3-vector
        The local vertical there (:func:`local_up_and_gravity`).

    Returns
    -------
    tuple of casadi 3-vectors
        wgs84: east and north; flat and spherical: downrange (along the
        reference ground track, the plane y = 0 of G) and crossrange (to its
        right).
    """
    if earth_model == "flat":
        return ca.DM([1, 0, 0]), ca.DM([0, 1, 0])
    if earth_model == "wgs84":
        # East is along ẑ × r, the same direction in ECI and ECEF; north = up × east.
        east = ca.vertcat(-position[1], position[0], 0) / ca.sqrt(position[0]**2
                                                                   + position[1]**2)
        return east, ca.cross(up, east)
    downrange = ca.cross(up, ca.DM([0, 1, 0]))
    downrange = downrange / ca.norm_2(downrange)
    return downrange, ca.cross(downrange, up)


def ground_point(earth_model: str, displacement, P, time=0.0, rotation_rate: float = 0.0):
    """(downrange, crossrange) [m] of a point displaced from the entry point.

    Parameters
    ----------
    earth_model : {"flat", "spherical", "wgs84"}
        The Earth model.
    displacement : casadi 3-vector
        From the entry point, in the ground frame G (wgs84: ECI) [m].
    P : dict
        Trajectory parameters by name, SI (``entry_altitude``, ``earth_radius``;
        on wgs84 the entry point and the ground frame).
    time : casadi.SX or float
        Since entry [s] (wgs84: how far the Earth has turned).
    rotation_rate : float
        ω_E [rad/s] (wgs84).

    Returns
    -------
    casadi 2-vector
        Downrange and crossrange [m] (great-circle arcs on the sphere; on
        wgs84 the coordinates in the :class:`GroundFrame` of the parameters).
    """
    if earth_model == "flat":
        return ca.vertcat(displacement[0], displacement[1])
    r = entry_position(earth_model, P) + displacement
    if earth_model == "wgs84":
        ecef = ca.mtimes(geodesy.rotation_to_ecef(rotation_rate * time), r)
        return frame_coordinates(ecef, P["frame_latitude"], P["frame_longitude"],
                                 P["frame_azimuth"], P["impact_altitude"])
    radius = P["earth_radius"]
    return ca.vertcat(radius * ca.atan2(r[0], -r[2]), radius * ca.asin(r[1] / ca.norm_2(r)))


def frame_coordinates(ecef, latitude, longitude, azimuth, height):
    """(downrange, crossrange) [m] of an ECEF point in a :class:`GroundFrame`.

    Parameters
    ----------
    ecef : casadi 3-vector
        The point, ECEF [m].
    latitude, longitude, azimuth, height : casadi.SX, casadi.MX or float
        The frame (:class:`GroundFrame`) [rad, rad, rad, m].

    Returns
    -------
    casadi 2-vector
        East-north offset from the origin turned so that downrange lies along
        the azimuth, crossrange to its right [m].
    """
    east, north, _ = geodesy.enu_basis(latitude, longitude)
    offset = ecef - geodesy.geodetic_to_ecef(latitude, longitude, height)
    e, n = ca.dot(offset, east), ca.dot(offset, north)
    sa, cs = ca.sin(azimuth), ca.cos(azimuth)
    return ca.vertcat(e * sa + n * cs, e * cs - n * sa)
