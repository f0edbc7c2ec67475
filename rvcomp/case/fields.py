"""The case fields a study may vary, by dotted name, and how to read and set them.

Sweeps, Monte Carlo distributions, the roll-rate trade and correction tables
all name a field of the case as ``section.key`` (``entry.roll_rate``); this is
the one list of those names, with the unit kind of each. Beside the entry and
vehicle fields and the US 1976 density scale, a study can scale a whole Mach
table column (``aerodynamics.static_margin_scale`` ...) or the whole wind
profile (``wind.scale``) of a case that has them.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import NamedTuple

from ..errors import CaseError
from ..units import KINDS, written
from . import ENTRY_FIELDS, VEHICLE_FIELDS, Case
from .aerodynamics import TABLE_COLUMNS

__all__ = ["STUDY_FIELDS", "StudyField", "study_fields", "resolve_field", "nominal_value",
           "apply_values", "rejected_rows"]

#: Fields a study may vary: dotted name -> unit kind (see :data:`rvcomp.units.KINDS`).
STUDY_FIELDS = {
    **{f"entry.{name}": kind for name, (kind, _) in ENTRY_FIELDS.items()},
    **{f"vehicle.{name}": kind for name, (kind, _) in VEHICLE_FIELDS.items()},
    "atmosphere.density_scale": "dimensionless",
    **{f"aerodynamics.{name}_scale": "dimensionless" for name in TABLE_COLUMNS},
    "wind.scale": "dimensionless",
}


#: What each study field is (the symbols of the paper where it has one).
_DESCRIPTIONS = {
    "entry.altitude": "h_0, the entry altitude (geodetic height on wgs84)",
    "entry.speed": "u_0, the entry speed",
    "entry.flight_path_angle": "γ, the flight-path angle below the horizontal",
    "entry.roll_rate": "p, the roll rate (its sign sets the roll direction)",
    "entry.angle_of_attack": "θ_0, the entry misalignment",
    "entry.misalignment_orientation": "ψ(0), the plane of θ_0 in the cross plane",
    "entry.pitch_rate": "θ̇(0), with motion = 'rates'",
    "entry.precession_rate": "ψ̇(0), with motion = 'rates'",
    "entry.latitude": "φ_0, the geodetic latitude of the entry point (wgs84)",
    "entry.longitude": "λ_0, the longitude of the entry point (wgs84)",
    "entry.azimuth": "the heading of the Earth-relative entry velocity, clockwise from north "
                     "(wgs84)",
    "vehicle.mass": "m, the mass",
    "vehicle.roll_inertia": "I_x, the moment of inertia about the axis of symmetry",
    "vehicle.transverse_inertia": "I, the pitch (= yaw) moment of inertia",
    "vehicle.static_margin": "x_st, the centre of pressure behind the centre of mass",
    "vehicle.reference_area": "S, the reference area",
    "vehicle.reference_diameter": "d, the reference diameter",
    "vehicle.axial_force_coefficient": "C_A, the axial-force coefficient",
    "vehicle.normal_force_slope": "C_Nα, the normal-force slope",
    "vehicle.pitch_damping_sum": "C_mq + C_mα̇, the pitch-damping sum (Appendix B)",
    "atmosphere.density_scale": "a factor on the density (US 1976), or on the reference density "
                                "(exponential)",
    **{f"aerodynamics.{name}_scale": f"a factor on the whole [aerodynamics] {name} column"
       for name in TABLE_COLUMNS},
    "wind.scale": "a factor on the whole [wind] profile",
}


class StudyField(NamedTuple):
    """What :func:`study_fields` says of one field: its unit kind, SI unit and meaning."""

    kind: str
    unit: str
    description: str


def study_fields() -> dict:
    """The case fields a sweep, a Monte Carlo or a correction table can vary.

    Returns
    -------
    dict
        Dotted name (``"entry.roll_rate"``) -> :class:`StudyField` (kind of
        :data:`rvcomp.units.KINDS`, the SI unit its values are in, ``""`` when
        dimensionless, and what the field is), in the order of
        :data:`STUDY_FIELDS`.

    Examples
    --------
    >>> study_fields()["entry.roll_rate"].unit
    'rad/s'
    """
    return {name: StudyField(kind, KINDS[kind][0], _DESCRIPTIONS[name])
            for name, kind in STUDY_FIELDS.items()}


def resolve_field(name: str, where: str, source: str | None = None) -> str:
    """The dotted study field for ``name``, which may omit its section (``roll_rate``).

    Parameters
    ----------
    name : str
        ``entry.roll_rate`` or, when unambiguous, ``roll_rate``.
    where : str
        The option or case key the name came from, named in errors.
    source : str, optional
        The case file, named in errors.

    Returns
    -------
    str
        A key of :data:`STUDY_FIELDS`.

    Raises
    ------
    CaseError
        If ``name`` is not a field a study can vary.
    """
    if name in STUDY_FIELDS:
        return name
    matches = [f for f in STUDY_FIELDS if f.split(".", 1)[1] == name]
    if len(matches) == 1:
        return matches[0]
    raise CaseError(where, written(name), "is not a case field a study can vary; allowed: "
                    + ", ".join(sorted(STUDY_FIELDS))
                    + " (rvcomp.case.fields.study_fields() describes each)", source)


def nominal_value(case: Case, name: str) -> float:
    """The value [SI] of study field ``name`` in ``case``.

    ``atmosphere.density_scale`` is the US 1976 density scale, or 1 for an
    exponential atmosphere (where it multiplies the reference density).
    ``aerodynamics.<column>_scale`` and ``wind.scale`` are the factors on a
    Mach table column and on the wind profile (1 as read).

    Parameters
    ----------
    case : Case
        The case.
    name : str
        A key of :data:`STUDY_FIELDS`.

    Returns
    -------
    float
        The value in the field's SI unit.

    Raises
    ------
    CaseError
        If the case does not have the field (a geodetic entry key on a flat
        Earth, a table column or a wind it lacks).
    """
    section, key = name.split(".", 1)
    if section == "atmosphere":
        return float(getattr(case.atmosphere, "density_scale", 1.0))
    if section == "aerodynamics":
        return float(_tables(case, name).scale_of(key[:-len("_scale")]))
    if section == "wind":
        return float(_wind(case, name).scale)
    value = getattr(getattr(case, section), key)
    if value is None:
        raise CaseError(name, "(unset)", "the case does not give this field (a geodetic entry "
                        "key needs targeting.earth = 'wgs84')")
    return float(value)


def _tables(case: Case, name: str):
    if case.aerodynamics is None:
        raise CaseError(name, "(no [aerodynamics] section)",
                        "the case has no Mach tables to scale")
    return case.aerodynamics


def _wind(case: Case, name: str):
    if case.wind is None:
        raise CaseError(name, "(no [wind] section)", "the case has no wind profile to scale")
    return case.wind


def apply_values(case: Case, values: dict) -> Case:
    """A copy of ``case`` with study fields set to ``values`` (SI), validated.

    Parameters
    ----------
    case : Case
        The nominal case.
    values : dict
        Keys of :data:`STUDY_FIELDS` -> values in their SI units.

    Returns
    -------
    Case
        The case with those fields replaced.

    Raises
    ------
    CaseError
        Naming the field whose value the case rejects.
    """
    entry, vehicle = {}, {}
    atmosphere = case.atmosphere
    sections = dict(case.sections)
    for name, value in values.items():
        section, key = name.split(".", 1)
        value = float(value)
        if section == "entry":
            entry[key] = value
        elif section == "vehicle":
            _refuse_tabulated(case, name, key)
            vehicle[key] = value
        elif section == "aerodynamics":
            tables = sections.get("aerodynamics") or _tables(case, name)
            sections["aerodynamics"] = tables.with_scale(key[:-len("_scale")], value)
        elif section == "wind":
            sections["wind"] = _wind(case, name).with_scale(value)
        else:
            if not (value > 0 and math.isfinite(value)):
                raise CaseError(name, value, "must be a positive density scale factor")
            if hasattr(atmosphere, "density_scale"):
                atmosphere = replace(atmosphere, density_scale=value)
            else:
                atmosphere = replace(atmosphere,
                                     reference_density=case.atmosphere.reference_density * value)
    return replace(case, entry=replace(case.entry, **entry),
                   vehicle=replace(case.vehicle, **vehicle), atmosphere=atmosphere,
                   sections=sections)


def _refuse_tabulated(case: Case, name: str, key: str) -> None:
    """A vehicle constant that a Mach table replaces cannot be varied: its scale can."""
    tables = case.aerodynamics
    if tables is not None and key in tables.columns:
        raise CaseError(name, key, f"is tabulated in [aerodynamics], which replaces the vehicle's "
                        f"constant; vary aerodynamics.{key}_scale instead")


#: Vehicle fields that must be positive (:meth:`rvcomp.case.vehicle.Vehicle.validate`).
_POSITIVE_VEHICLE_FIELDS = ("mass", "roll_inertia", "transverse_inertia", "static_margin",
                            "reference_area", "reference_diameter", "normal_force_slope")


def rejected_rows(case: Case, columns: dict):
    """Which rows of study-field columns the case would reject, checked column by column.

    The range checks of :meth:`Case.validate <rvcomp.case.Case.validate>` (and of
    the entry and vehicle it holds), applied to whole columns at once so that a
    million sampled rows are checked without building a Case per row; a field
    without a column keeps its value in ``case``. The message of a rejected row
    comes from building that one row's Case (:func:`apply_values`).

    Parameters
    ----------
    case : Case
        The nominal case.
    columns : dict
        Keys of :data:`STUDY_FIELDS` -> arrays of values [SI], all of one length.

    Returns
    -------
    ndarray of bool
        True where the row is outside what the case accepts.
    """
    import numpy as np

    length = len(next(iter(columns.values()))) if columns else 0

    def value(name):
        if name in columns:
            return np.asarray(columns[name], dtype=float)
        return np.full(length, nominal_value(case, name))

    bad = np.zeros(length, dtype=bool)
    for values in columns.values():
        bad |= ~np.isfinite(np.asarray(values, dtype=float))
    with np.errstate(invalid="ignore"):
        if "entry.altitude" in columns:
            h = value("entry.altitude")
            atmosphere = case.atmosphere
            bad |= ~((h > 0) & (h >= atmosphere.bottom_altitude)
                     & (h <= atmosphere.top_altitude) & (h > case.simulation.stop_altitude))
        if "entry.speed" in columns:
            bad |= ~(value("entry.speed") > 0)
        if "entry.flight_path_angle" in columns:
            gamma = value("entry.flight_path_angle")
            bad |= ~((gamma > 0) & (gamma <= math.pi / 2))
        if "entry.angle_of_attack" in columns:
            theta = value("entry.angle_of_attack")
            bad |= ~((theta >= 0) & (theta < math.pi / 2))
        for name in _POSITIVE_VEHICLE_FIELDS:
            if f"vehicle.{name}" in columns:
                bad |= ~(value(f"vehicle.{name}") > 0)
        if "vehicle.roll_inertia" in columns or "vehicle.transverse_inertia" in columns:
            bad |= ~(value("vehicle.roll_inertia") < 2 * value("vehicle.transverse_inertia"))
        if "vehicle.axial_force_coefficient" in columns:
            bad |= ~(value("vehicle.axial_force_coefficient") >= 0)
        if "atmosphere.density_scale" in columns:
            bad |= ~(value("atmosphere.density_scale") > 0)
    return bad
