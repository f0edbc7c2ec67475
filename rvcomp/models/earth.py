"""Earth models of the 3-D trajectory: frames, gravity and the ground point.

``"flat"``: flat ground with uniform gravity g_0; the ground frame G has its
origin on the ground below the entry point, x downrange, y crossrange to the
right, z down. ``"spherical"``: a non-rotating sphere of radius R with
inverse-square gravity μ/r², μ = g_0 R², its centre at z = R + h_0 below the
entry point; downrange and crossrange are great-circle arcs (see
``docs/frames.md``). Every function works on CasADi symbols.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca

from ..case.atmosphere import STANDARD_GRAVITY
from ..errors import CaseError

__all__ = ["MEAN_EARTH_RADIUS", "EARTH_MODELS", "Earth", "entry_frame", "entry_position",
           "local_up_and_gravity", "ground_point"]

#: Mean Earth radius (IUGG) [m].
MEAN_EARTH_RADIUS = 6_371_008.8

#: Earth models.
EARTH_MODELS = ("flat", "spherical")


@dataclass(frozen=True)
class Earth:
    """A non-rotating Earth.

    Parameters
    ----------
    model : {"flat", "spherical"}
        Flat ground with uniform gravity, or a sphere with inverse-square gravity.
    radius : float
        R [m] (spherical model; with the flat model it only labels the case).
    surface_gravity : float
        g_0 [m/s²], gravity at zero altitude; μ = g_0 R² for the sphere.
    """

    model: str = "flat"
    radius: float = MEAN_EARTH_RADIUS
    surface_gravity: float = STANDARD_GRAVITY

    def __post_init__(self):
        if self.model not in EARTH_MODELS:
            raise CaseError("targeting.earth", self.model, "must be 'flat' or 'spherical'")
        if not (math.isfinite(self.radius) and self.radius > 0):
            raise CaseError("targeting.earth_radius", self.radius, "must be a positive length")
        if not (math.isfinite(self.surface_gravity) and self.surface_gravity >= 0):
            raise CaseError("targeting.surface_gravity", self.surface_gravity,
                            "must be a finite acceleration >= 0")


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


def entry_position(earth_model: str, P):
    """Position of the entry point: in G (flat), from the Earth's centre (spherical).

    Parameters
    ----------
    earth_model : {"flat", "spherical"}
        The Earth model.
    P : dict
        Trajectory parameters by name (CasADi expressions), SI.

    Returns
    -------
    casadi 3-vector
        The entry point [m].
    """
    if earth_model == "flat":
        return ca.vertcat(0, 0, -P["entry_altitude"])
    return ca.vertcat(0, 0, -(P["earth_radius"] + P["entry_altitude"]))


def local_up_and_gravity(earth_model: str, position, P):
    """Unit up vector and gravitational acceleration at ``position``.

    Parameters
    ----------
    earth_model : {"flat", "spherical"}
        The Earth model.
    position : casadi 3-vector
        In the frame of :func:`entry_position` [m].
    P : dict
        Trajectory parameters by name, SI (``surface_gravity``, ``earth_radius``).

    Returns
    -------
    up : casadi 3-vector
        The local vertical, unit [-].
    gravity : casadi 3-vector
        The gravitational acceleration [m/s²].
    """
    if earth_model == "flat":
        return ca.DM([0, 0, -1]), ca.vertcat(0, 0, P["surface_gravity"])
    r = ca.norm_2(position)
    mu = P["surface_gravity"] * P["earth_radius"]**2
    return position / r, -mu * position / r**3


def ground_point(earth_model: str, displacement, P):
    """(downrange, crossrange) [m] of a point displaced from the entry point.

    Parameters
    ----------
    earth_model : {"flat", "spherical"}
        The Earth model.
    displacement : casadi 3-vector
        From the entry point, in the ground frame G [m].
    P : dict
        Trajectory parameters by name, SI (``entry_altitude``, ``earth_radius``).

    Returns
    -------
    casadi 2-vector
        Downrange and crossrange [m] (great-circle arcs on the sphere).
    """
    if earth_model == "flat":
        return ca.vertcat(displacement[0], displacement[1])
    r = entry_position(earth_model, P) + displacement
    radius = P["earth_radius"]
    return ca.vertcat(radius * ca.atan2(r[0], -r[2]), radius * ca.asin(r[1] / ca.norm_2(r)))
