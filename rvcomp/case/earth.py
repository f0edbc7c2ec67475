"""The Earth a case flies over: its model (flat, spherical, WGS-84), gravity and rotation.

The settings of the ``[targeting]`` section's Earth (:class:`Earth`), the
local frame a WGS-84 miss is measured in (:class:`GroundFrame`), and the
WGS-84 constants. The equations that use them are in
:mod:`rvcomp.models.earth` and :mod:`rvcomp.models.geodesy`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from ..errors import CaseError
from .atmosphere import STANDARD_GRAVITY
from .messages import out_of_range

__all__ = ["MEAN_EARTH_RADIUS", "EARTH_MODELS", "GRAVITY_MODELS", "GroundFrame", "Earth",
           "WGS84_SEMI_MAJOR_AXIS", "WGS84_FLATTENING", "WGS84_SEMI_MINOR_AXIS",
           "WGS84_ECCENTRICITY_SQUARED", "WGS84_GM", "WGS84_J2", "WGS84_ROTATION_RATE"]

#: a [m], the equatorial radius of the WGS-84 ellipsoid.
WGS84_SEMI_MAJOR_AXIS = 6_378_137.0
#: f [-], the flattening of the WGS-84 ellipsoid.
WGS84_FLATTENING = 1.0 / 298.257223563
#: b = a (1 − f) [m], the polar radius.
WGS84_SEMI_MINOR_AXIS = WGS84_SEMI_MAJOR_AXIS * (1.0 - WGS84_FLATTENING)
#: e² = f (2 − f) [-], the first eccentricity squared.
WGS84_ECCENTRICITY_SQUARED = WGS84_FLATTENING * (2.0 - WGS84_FLATTENING)
#: GM [m³/s²], the Earth's gravitational parameter (atmosphere included).
WGS84_GM = 3.986004418e14
#: J2 [-], the second zonal harmonic (unnormalised): the Earth's oblateness in its gravity.
WGS84_J2 = 1.08262668e-3
#: ω_E [rad/s], the Earth's rotation rate.
WGS84_ROTATION_RATE = 7.292115e-5


#: Mean Earth radius (IUGG) [m].
MEAN_EARTH_RADIUS = 6_371_008.8

#: Earth models.
EARTH_MODELS = ("flat", "spherical", "wgs84")

#: Gravity models of the WGS-84 Earth: with the J2 term of the oblateness, or a point mass.
GRAVITY_MODELS = ("j2", "point")


@dataclass(frozen=True)
class GroundFrame:
    """The local tangent frame in which a WGS-84 ground point is measured.

    Its origin is on the ellipsoid's normal at (latitude, longitude), at the
    impact altitude above the ellipsoid (the target); downrange points along
    ``azimuth`` in the local east-north plane and crossrange to its right. A
    point's (downrange, crossrange) are its east-north offset from the
    origin (the up component dropped), turned by the azimuth.

    Parameters
    ----------
    latitude, longitude : float
        Geodetic φ and λ of the origin [rad].
    azimuth : float
        Of the downrange axis, clockwise from north [rad].
    """

    latitude: float
    longitude: float
    azimuth: float

    def __post_init__(self):
        for f in fields(self):
            if not math.isfinite(getattr(self, f.name)):
                raise CaseError(f"frame.{f.name}", getattr(self, f.name), "must be finite")
        out_of_range("frame.latitude", self.latitude, "angle", -math.pi / 2, math.pi / 2,
                     (False, False))


@dataclass(frozen=True)
class Earth:
    """An Earth model: flat, spherical, or the rotating WGS-84 ellipsoid.

    Parameters
    ----------
    model : {"flat", "spherical", "wgs84"}
        Flat ground with uniform gravity, a sphere with inverse-square
        gravity, or the WGS-84 ellipsoid.
    radius : float
        R [m] (spherical model; with the flat model it only labels the case;
        unused by wgs84, whose ellipsoid is fixed).
    surface_gravity : float
        g_0 [m/s²], gravity at zero altitude; μ = g_0 R² for the sphere
        (unused by wgs84, whose GM is fixed).
    gravity : {"j2", "point"}, optional
        wgs84 only: GM with the J2 term (the default) or GM alone.
    rotation : bool, optional
        wgs84 only: whether the Earth (and the atmosphere with it) rotates at
        ω_E (the default, True).
    frame : GroundFrame, optional
        wgs84 only: where ground points are measured. Without it,
        :func:`rvcomp.simulation.trajectory.resolve_ground_frame` puts it at
        the target or the nominal impact.
    """

    model: str = "flat"
    radius: float = MEAN_EARTH_RADIUS
    surface_gravity: float = STANDARD_GRAVITY
    gravity: str | None = None
    rotation: bool | None = None
    frame: GroundFrame | None = None

    def __post_init__(self):
        if self.model not in EARTH_MODELS:
            raise CaseError("targeting.earth", self.model,
                            "must be 'flat', 'spherical' or 'wgs84'")
        if not (math.isfinite(self.radius) and self.radius > 0):
            raise CaseError("targeting.earth_radius", self.radius, "must be a positive length")
        if not (math.isfinite(self.surface_gravity) and self.surface_gravity >= 0):
            raise CaseError("targeting.surface_gravity", self.surface_gravity,
                            "must be a finite acceleration >= 0")
        if self.model != "wgs84":
            for name, key in (("gravity", "gravity"), ("rotation", "earth_rotation"),
                              ("frame", "frame")):
                if getattr(self, name) is not None:
                    raise CaseError(f"targeting.{key}", getattr(self, name),
                                    "applies only to earth = 'wgs84'")
            return
        gravity = "j2" if self.gravity is None else self.gravity
        if gravity not in GRAVITY_MODELS:
            raise CaseError("targeting.gravity", gravity, "must be 'j2' or 'point'")
        rotation = True if self.rotation is None else self.rotation
        if not isinstance(rotation, bool):
            raise CaseError("targeting.earth_rotation", rotation, "must be true or false")
        if self.frame is not None and not isinstance(self.frame, GroundFrame):
            raise CaseError("targeting.frame", self.frame, "must be a GroundFrame")
        object.__setattr__(self, "gravity", gravity)
        object.__setattr__(self, "rotation", rotation)

    def __repr__(self) -> str:
        # The wgs84-only fields are left out when unset, so a flat or spherical Earth reads
        # (and fingerprints studies) as it always has.
        shown = [f"{f.name}={getattr(self, f.name)!r}" for f in fields(self)
                 if f.name in ("model", "radius", "surface_gravity")
                 or getattr(self, f.name) is not None]
        return f"Earth({', '.join(shown)})"

    @property
    def rotation_rate(self) -> float:
        """ω_E [rad/s] of the model: WGS-84's when it rotates, else 0."""
        return WGS84_ROTATION_RATE if self.rotation else 0.0

    def with_frame(self, frame: GroundFrame | None) -> "Earth":
        """A copy with another ground frame (wgs84)."""
        return Earth(self.model, self.radius, self.surface_gravity, self.gravity, self.rotation,
                     frame)
