"""The ``[wind]`` section of a case: a horizontal wind against altitude.

The wind moves with the air, so the aerodynamic force and moments see the
air-relative velocity v − v_wind (and, on a rotating Earth, minus the
co-rotating atmosphere ω_E × r as well). Its components are horizontal:

* ``east`` and ``north`` [m/s] on ``targeting.earth = "wgs84"``, toward the
  east and north of the local geodetic frame (a wind *blowing toward* the
  east has ``east > 0``);
* ``downrange`` and ``crossrange`` [m/s] on the flat and spherical Earths,
  along the ground frame's downrange axis and to its right (on the sphere:
  along and across the reference great circle at the vehicle's position).

Between the tabulated altitudes the components are interpolated linearly;
beyond the table they keep the end values. The study field ``wind.scale``
multiplies the whole profile.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from ..errors import CaseError
from ..units import written
from .sections import check_section_keys, parse_row

__all__ = ["WIND_FRAMES", "WindProfile", "parse_wind_section"]

#: Component names per frame, and the Earth models each frame belongs to.
WIND_FRAMES = {
    "east-north": (("east", "north"), ("wgs84",)),
    "downrange-crossrange": (("downrange", "crossrange"), ("flat", "spherical")),
}

_MAX_ROWS = 500


@dataclass(frozen=True)
class WindProfile:
    """A horizontal wind tabulated against altitude (SI).

    Parameters
    ----------
    altitude : tuple of float
        Strictly increasing altitudes [m] (geodetic height on wgs84).
    frame : {"east-north", "downrange-crossrange"}
        Which horizontal components the table gives (:data:`WIND_FRAMES`).
    first, second : tuple of float
        The two components at each altitude [m/s]: east and north, or
        downrange and crossrange.
    scale : float
        A factor on the whole profile [-] (the study field ``wind.scale``).
    """

    altitude: tuple
    frame: str
    first: tuple
    second: tuple
    scale: float = 1.0

    def __post_init__(self):
        for name in ("altitude", "first", "second"):
            object.__setattr__(self, name, tuple(float(v) for v in getattr(self, name)))
        object.__setattr__(self, "scale", float(self.scale))
        self.validate()

    @property
    def components(self) -> tuple:
        """The names of the two components, e.g. ``("east", "north")``."""
        return WIND_FRAMES[self.frame][0]

    @property
    def earth_models(self) -> tuple:
        """The Earth models the frame of the components belongs to."""
        return WIND_FRAMES[self.frame][1]

    def validate(self, prefix: str = "wind", source: str | None = None) -> None:
        """Check the profile; raise :class:`~rvcomp.errors.CaseError` naming the field and row.

        Parameters
        ----------
        prefix : str
            Section name the errors put before the column (``wind.altitude``).
        source : str, optional
            The case file named in the error.

        Raises
        ------
        CaseError
            An unknown frame, no rows, altitudes that are not finite or not
            strictly increasing, components of another length or not finite,
            or a scale that is negative or not finite.
        """
        if self.frame not in WIND_FRAMES:
            raise CaseError(f"{prefix}.frame", self.frame,
                            f"must be one of {', '.join(WIND_FRAMES)}", source)
        _check_altitudes(self.altitude, self.altitude, prefix, source)
        for name, values in zip(self.components, (self.first, self.second), strict=True):
            _check_speeds(name, values, values, self.altitude, prefix, source)
        if not (math.isfinite(self.scale) and self.scale >= 0):
            raise CaseError(f"{prefix}.scale", self.scale, "must be a finite factor >= 0", source)

    def with_scale(self, scale: float) -> "WindProfile":
        """A copy with the profile scaled by ``scale`` [-] (instead of the current factor)."""
        return replace(self, scale=float(scale))


def _check_altitudes(written, altitude, prefix, source) -> None:
    if not 1 <= len(altitude) <= _MAX_ROWS:
        raise CaseError(f"{prefix}.altitude", list(written),
                        f"must hold 1 to {_MAX_ROWS} altitudes, in increasing order", source)
    for i, h in enumerate(altitude):
        if not math.isfinite(h):
            raise CaseError(f"{prefix}.altitude[{i}]", written[i],
                            f"(row {i + 1} of {len(altitude)}) must be a finite altitude",
                            source)
        if i and not h > altitude[i - 1]:
            raise CaseError(f"{prefix}.altitude[{i}]", written[i],
                            f"(row {i + 1} of {len(altitude)}) the table must be strictly "
                            f"increasing in altitude: {_shown(written[i])} follows "
                            f"{_shown(written[i - 1])}",
                            source)


def _shown(altitude) -> str:
    """An altitude as written (``"20 km"``), or an SI float with its unit."""
    return f"{altitude:g} m" if isinstance(altitude, (int, float)) else repr(written(altitude))


def _check_speeds(name, written, values, altitude, prefix, source) -> None:
    if len(values) != len(altitude):
        raise CaseError(f"{prefix}.{name}", list(written),
                        f"has {len(values)} entries; it needs one per altitude ({len(altitude)})",
                        source)
    for i, value in enumerate(values):
        if not math.isfinite(value):
            raise CaseError(f"{prefix}.{name}[{i}]", written[i],
                            f"(row {i + 1} of {len(altitude)}) must be a finite speed", source)


def _parse_column(name, kind, items, source) -> tuple:
    return parse_row(f"wind.{name}", kind, items, "altitude",
                     '["0 km", "20 km"] or ["5 m/s", "30 m/s"]', source)


def parse_wind_section(mapping, source: str | None = None) -> WindProfile:
    """Parse the ``[wind]`` section of a case file.

    Keys::

        altitude = ["0 km", "10 km", "20 km", "40 km"]
        east = ["5 m/s", "30 m/s", "15 m/s", "0 m/s"]      # wgs84: east and north
        north = ["0 m/s", "-5 m/s", "0 m/s", "0 m/s"]
        # downrange = [...]                                 # flat, spherical:
        # crossrange = [...]                                #   downrange and crossrange

    Parameters
    ----------
    mapping : dict
        The section as read from TOML.
    source : str, optional
        The case file, named in errors.

    Returns
    -------
    WindProfile
        In SI. Whether its components suit the case's Earth model is checked
        with the whole case (:meth:`rvcomp.case.Case.validate`).

    Raises
    ------
    CaseError
        Naming the first bad key, or the column and row of the first bad entry.
    """
    names = [n for frame in WIND_FRAMES.values() for n in frame[0]]
    check_section_keys("wind", mapping, ("altitude", *names), source)
    if "altitude" not in mapping:
        raise CaseError("wind.altitude", "(missing)", "is required: the altitudes of the table",
                        source)
    altitude = _parse_column("altitude", "length", mapping["altitude"], source)
    _check_altitudes(mapping["altitude"], altitude, "wind", source)
    given = [frame for frame, (components, _) in WIND_FRAMES.items()
             if any(c in mapping for c in components)]
    if len(given) != 1:
        raise CaseError("wind", sorted(k for k in mapping if k != "altitude"),
                        "give either east and north (targeting.earth = 'wgs84') or downrange "
                        "and crossrange (flat and spherical Earths), not both or neither", source)
    frame = given[0]
    columns = []
    for name in WIND_FRAMES[frame][0]:
        if name not in mapping:
            other = [c for c in WIND_FRAMES[frame][0] if c != name][0]
            raise CaseError(f"wind.{name}", "(missing)",
                            f"is required with wind.{other}: give both components", source)
        values = _parse_column(name, "speed", mapping[name], source)
        _check_speeds(name, mapping[name], values, altitude, "wind", source)
        columns.append(values)
    return WindProfile(altitude, frame, columns[0], columns[1])
