"""The structure of a 3-D trajectory model and its parameter vector.

A trajectory model is built once per **structure** (:class:`TrajectoryStructure`:
the Earth model with its gravity and rotation, the atmosphere kind, the Mach
tables and the wind profile, if any) and takes everything else as one
parameter vector of SI numbers, so one compiled CasADi Function serves every
case of that structure. The vector starts with :data:`TRAJECTORY_PARAMETERS`,
the same for every structure; a WGS-84 Earth, Mach tables and a wind append
theirs (:func:`parameter_names`):

* wgs84: the geodetic entry point and the ground frame of the impact
  (:data:`WGS84_PARAMETERS`);
* Mach tables: one factor per tabulated column, ``<column>_scale``, and for an
  exponential atmosphere its temperature, ``air_temperature`` [K];
* a wind: ``wind_scale``, a factor on the whole profile.

The tables' and the wind's values are constants of the graph (part of the
structure); their factors are parameters, so studies vary them without
rebuilding anything.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import CaseError
from . import parameters
from .earth import EARTH_MODELS, Earth

__all__ = ["TRAJECTORY_PARAMETERS", "WGS84_PARAMETERS", "PARAMETER_UNITS", "TableStructure",
           "WindStructure", "TrajectoryStructure", "as_structure", "model_structure",
           "parameter_names", "parameter_index", "trajectory_parameters"]

_FLAT = Earth()

#: Names of the first entries of every trajectory parameter vector, in order (SI).
TRAJECTORY_PARAMETERS = (
    "mass", "roll_inertia", "transverse_inertia", "static_margin", "reference_area",
    "reference_diameter", "axial_force_coefficient", "normal_force_slope", "pitch_damping_sum",
    "damping_enabled",
    "entry_altitude", "speed", "flight_path_angle", "heading", "roll_rate", "angle_of_attack",
    "misalignment_orientation", "pitch_rate", "precession_rate", "symmetric_coning",
    "impact_altitude", "surface_gravity", "earth_radius",
    "atmosphere_0", "atmosphere_1", "atmosphere_2",
)

#: The parameters a WGS-84 Earth appends: the geodetic entry point and the ground frame.
WGS84_PARAMETERS = ("entry_latitude", "entry_longitude", "frame_latitude", "frame_longitude",
                    "frame_azimuth")

#: SI unit of each trajectory parameter, for reports.
PARAMETER_UNITS = {
    "mass": "kg", "roll_inertia": "kg m^2", "transverse_inertia": "kg m^2",
    "static_margin": "m", "reference_area": "m^2", "reference_diameter": "m",
    "axial_force_coefficient": "1", "normal_force_slope": "1/rad", "pitch_damping_sum": "1/rad",
    "damping_enabled": "1", "entry_altitude": "m", "speed": "m/s", "flight_path_angle": "rad",
    "heading": "rad", "roll_rate": "rad/s", "angle_of_attack": "rad",
    "misalignment_orientation": "rad", "pitch_rate": "rad/s", "precession_rate": "rad/s",
    "symmetric_coning": "1", "impact_altitude": "m", "surface_gravity": "m/s^2",
    "earth_radius": "m", "atmosphere_0": "-", "atmosphere_1": "-", "atmosphere_2": "-",
    "entry_latitude": "rad", "entry_longitude": "rad", "frame_latitude": "rad",
    "frame_longitude": "rad", "frame_azimuth": "rad",
    "axial_force_coefficient_scale": "1", "normal_force_slope_scale": "1",
    "static_margin_scale": "1", "pitch_damping_sum_scale": "1", "air_temperature": "K",
    "wind_scale": "1",
}


@dataclass(frozen=True)
class TableStructure:
    """Mach tables as constants of a model graph.

    A :class:`~rvcomp.case.aerodynamics.MachTables` without its scales.

    Parameters
    ----------
    mach : tuple of float
        The Mach numbers [-].
    columns : tuple of str
        The tabulated coefficients.
    values, slopes : tuple of tuple of float
        Per column, SI, and the interpolant's slopes.
    """

    mach: tuple
    columns: tuple
    values: tuple
    slopes: tuple

    @classmethod
    def of(cls, tables) -> "TableStructure | None":
        """The structure of a case's :class:`~rvcomp.case.aerodynamics.MachTables` (or None)."""
        if tables is None:
            return None
        return cls(tables.mach, tables.columns, tables.values, tables.slopes)


@dataclass(frozen=True)
class WindStructure:
    """A wind profile as constants of a model graph.

    A :class:`~rvcomp.case.wind.WindProfile` without its scale.

    Parameters
    ----------
    frame : {"east-north", "downrange-crossrange"}
        The components' axes.
    altitude, first, second : tuple of float
        Altitudes [m] and the two components [m/s].
    """

    frame: str
    altitude: tuple
    first: tuple
    second: tuple

    @classmethod
    def of(cls, wind) -> "WindStructure | None":
        """The structure of a case's :class:`~rvcomp.case.wind.WindProfile` (or None)."""
        if wind is None:
            return None
        return cls(wind.frame, wind.altitude, wind.first, wind.second)


@dataclass(frozen=True)
class TrajectoryStructure:
    """What a 3-D trajectory model is built for (the key of its caches).

    Parameters
    ----------
    earth : {"flat", "spherical", "wgs84"}
        The Earth model.
    atmosphere : {"us76", "exponential"}
        The atmosphere kind.
    gravity : {"", "j2", "point"}
        wgs84 only (``""`` otherwise): J2 or point-mass gravity.
    rotation : bool
        wgs84 only: whether the Earth and its atmosphere rotate at ω_E.
    tables : TableStructure, optional
        Mach tables of the aerodynamic coefficients.
    wind : WindStructure, optional
        A wind profile.
    """

    earth: str = "flat"
    atmosphere: str = "us76"
    gravity: str = ""
    rotation: bool = False
    tables: TableStructure | None = None
    wind: WindStructure | None = None

    def __post_init__(self):
        if self.earth not in EARTH_MODELS:
            raise ValueError(f"earth must be one of {EARTH_MODELS}, got {self.earth!r}")
        if self.atmosphere not in ("us76", "exponential"):
            raise ValueError(f"atmosphere must be 'us76' or 'exponential', "
                             f"got {self.atmosphere!r}")
        if self.earth == "wgs84":
            if self.gravity not in ("j2", "point"):
                raise ValueError(f"wgs84 gravity must be 'j2' or 'point', got {self.gravity!r}")
        elif self.gravity or self.rotation:
            raise ValueError("gravity and rotation apply only to the wgs84 Earth")

    @property
    def label(self) -> str:
        """A short name, for the names of CasADi Functions."""
        parts = [self.earth, self.atmosphere]
        if self.earth == "wgs84":
            parts += [self.gravity, "rotating" if self.rotation else "fixed"]
        if self.tables is not None:
            parts.append("tables")
        if self.wind is not None:
            parts.append("wind")
        return "_".join(parts)

    @property
    def is_plain(self) -> bool:
        """Whether it is a flat or spherical structure without tables or wind (the paper's)."""
        return self.earth != "wgs84" and self.tables is None and self.wind is None

    @property
    def parameter_names(self) -> tuple:
        """The names of the entries of this structure's parameter vector, in order."""
        return parameter_names(self)


def parameter_names(structure: TrajectoryStructure) -> tuple:
    """:data:`TRAJECTORY_PARAMETERS` and what the structure appends, in order.

    Parameters
    ----------
    structure : TrajectoryStructure
        The model structure.

    Returns
    -------
    tuple of str
        Parameter names.
    """
    names = list(TRAJECTORY_PARAMETERS)
    if structure.earth == "wgs84":
        names += WGS84_PARAMETERS
    if structure.tables is not None:
        names += [f"{column}_scale" for column in structure.tables.columns]
        if structure.atmosphere == "exponential":
            names.append("air_temperature")
    if structure.wind is not None:
        names.append("wind_scale")
    return tuple(names)


def as_structure(earth, atmosphere=None) -> TrajectoryStructure:
    """The structure meant by a model builder's ``(earth, atmosphere)`` arguments.

    Parameters
    ----------
    earth : str or TrajectoryStructure
        ``"flat"`` or ``"spherical"`` (with ``atmosphere``), or a whole structure.
    atmosphere : str, optional
        The atmosphere kind; with a structure it must be None or the structure's.

    Returns
    -------
    TrajectoryStructure
    """
    if isinstance(earth, TrajectoryStructure):
        if atmosphere not in (None, earth.atmosphere):
            raise ValueError(f"atmosphere {atmosphere!r} contradicts the structure's "
                             f"{earth.atmosphere!r}")
        return earth
    if earth == "wgs84":
        raise ValueError("a wgs84 model needs its whole TrajectoryStructure (gravity, rotation, "
                         "tables, wind): use rvcomp.models.structure.model_structure(case, earth)")
    return TrajectoryStructure(earth, "us76" if atmosphere is None else atmosphere)


def model_structure(case, earth: Earth = _FLAT) -> TrajectoryStructure:
    """The structure of a case's 3-D model on ``earth``.

    Parameters
    ----------
    case : Case
        Its atmosphere, ``[aerodynamics]`` tables and ``[wind]`` profile.
    earth : Earth
        The Earth model.

    Returns
    -------
    TrajectoryStructure
    """
    return TrajectoryStructure(
        earth.model, parameters.atmosphere_kind(case.atmosphere), earth.gravity or "",
        bool(earth.rotation), TableStructure.of(case.sections.get("aerodynamics")),
        WindStructure.of(case.sections.get("wind")))


def parameter_index(name: str, structure: TrajectoryStructure | None = None) -> int:
    """Position of ``name`` in a structure's parameter vector.

    Parameters
    ----------
    name : str
        A parameter name.
    structure : TrajectoryStructure, optional
        Needed for the names a structure appends; those of
        :data:`TRAJECTORY_PARAMETERS` have the same position in every vector.

    Returns
    -------
    int
    """
    names = TRAJECTORY_PARAMETERS if structure is None else parameter_names(structure)
    try:
        return names.index(name)
    except ValueError:
        raise ValueError(f"unknown trajectory parameter {name!r}; known: "
                         f"{', '.join(names)}") from None


def trajectory_parameters(case, earth: Earth = _FLAT, *, heading: float = 0.0,
                          impact_altitude: float = 0.0) -> np.ndarray:
    """The trajectory parameter vector of a case (:func:`parameter_names`), SI.

    Parameters
    ----------
    case : Case
    earth : Earth
        On wgs84 with its ground frame set (see
        :func:`rvcomp.simulation.trajectory.resolve_ground_frame`).
    heading : float
        Entry heading χ [rad] to the right of the downrange axis; on wgs84 a
        turn added to ``entry.azimuth``.
    impact_altitude : float
        Altitude of the ground at impact [m], below the entry altitude (on
        wgs84 the geodetic height, also that of the ground frame's origin).

    Raises
    ------
    CaseError
        An impact altitude outside the entry's and the atmosphere's range, a
        wgs84 Earth without its ground frame, or an entry without the
        geodetic keys of wgs84.
    """
    v, e = case.vehicle, case.entry
    if not (math.isfinite(impact_altitude) and 0 <= impact_altitude < e.altitude):
        raise CaseError("targeting.impact_altitude", impact_altitude,
                        f"must be >= 0 and below the entry altitude ({e.altitude:g} m)")
    if not case.atmosphere.covers(impact_altitude):
        raise CaseError("targeting.impact_altitude", impact_altitude,
                        "lies outside the atmosphere model")
    pitch_rate = e.pitch_rate if e.motion == "rates" else 0.0
    precession_rate = e.precession_rate if e.motion == "rates" else 0.0
    if earth.model == "wgs84":
        heading = _wgs84_azimuth(case) + heading
    values = [
        v.mass, v.roll_inertia, v.transverse_inertia, v.static_margin, v.reference_area,
        v.reference_diameter, v.axial_force_coefficient, v.normal_force_slope,
        v.pitch_damping_sum, float(v.damping_enabled),
        e.altitude, e.speed, e.flight_path_angle, heading, e.roll_rate, e.angle_of_attack,
        e.misalignment_orientation, pitch_rate, precession_rate,
        float(e.motion == "symmetric-coning"),
        impact_altitude, earth.surface_gravity, earth.radius,
        *parameters.atmosphere_parameters(case.atmosphere),
    ]
    if earth.model == "wgs84":
        values += _wgs84_values(case, earth)
    tables = case.sections.get("aerodynamics")
    if tables is not None:
        values += list(tables.scales)
        if parameters.atmosphere_kind(case.atmosphere) == "exponential":
            values.append(case.atmosphere.temperature(0.0).item())
    wind = case.sections.get("wind")
    if wind is not None:
        values.append(wind.scale)
    return np.array(values, dtype=float)


def _wgs84_azimuth(case) -> float:
    if case.entry.azimuth is None:
        raise CaseError("entry.azimuth", "(missing)", "is required with targeting.earth = 'wgs84'")
    return case.entry.azimuth


def _wgs84_values(case, earth: Earth) -> list:
    e = case.entry
    if e.latitude is None or e.longitude is None:
        missing = "entry.latitude" if e.latitude is None else "entry.longitude"
        raise CaseError(missing, "(missing)", "is required with targeting.earth = 'wgs84'")
    if earth.frame is None:
        raise CaseError("targeting.earth", "wgs84",
                        "its ground frame (target and downrange direction) must be resolved "
                        "first: rvcomp.simulation.trajectory.resolve_ground_frame(case, earth)")
    frame = earth.frame
    return [e.latitude, e.longitude, frame.latitude, frame.longitude, frame.azimuth]
