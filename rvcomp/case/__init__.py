"""Cases: a vehicle, an entry state, an atmosphere and simulation options.

A case is read from a TOML file whose quantities carry units (parsed by pint)
and held in SI. :func:`paper_case` returns the worked case of Platus's paper;
:func:`load_case` reads a file; :func:`case_from_dict` validates a mapping.
Every field is checked, and the first bad one raises
:class:`~rvcomp.errors.CaseError` naming the field, the value and what is
allowed. Unknown sections and keys are rejected, so a typo cannot silently
fall back to a default.

Optional sections beside ``[vehicle]``, ``[entry]``, ``[atmosphere]`` and
``[simulation]``: ``[targeting]`` (:mod:`rvcomp.case.targeting`: the Earth
model, including the rotating WGS-84 ellipsoid, and the target),
``[aerodynamics]`` (:mod:`rvcomp.case.aerodynamics`: Mach tables),
``[wind]`` (:mod:`rvcomp.case.wind`) and ``[uncertainty]`` (Monte Carlo
distributions). Checks that involve more than one section (a geodetic entry
needs ``earth = "wgs84"``, a wind's components must suit the Earth model,
Mach tables need a temperature) are made by :meth:`Case.validate`.
"""

from __future__ import annotations

import dataclasses
import importlib
import importlib.resources
import math
import numbers
import pathlib
import sys
from dataclasses import dataclass, field, replace

from ..errors import CaseError
from ..units import as_si, display_unit, parse_quantity
from .atmosphere import Atmosphere, ExponentialAtmosphere, US76Atmosphere, parse_temperature
from .messages import as_written, bound, out_of_range, written_fields
from .sections import check_section_keys
from .vehicle import Vehicle

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

#: Entry motions the paper distinguishes (Fig. 3) and the general case.
MOTIONS = ("zero-coning", "symmetric-coning", "rates")

#: The entry keys of a geodetic entry (``targeting.earth = "wgs84"``).
GEODETIC_ENTRY_KEYS = ("latitude", "longitude", "azimuth")


@dataclass(frozen=True)
class Entry:
    """The state at atmospheric entry (SI).

    Parameters
    ----------
    altitude : float
        h_0 [m].
    speed : float
        u_0 [m/s].
    flight_path_angle : float
        γ, below the horizontal [rad], 0 < γ ≤ π/2.
    roll_rate : float
        p [rad/s]; its sign sets the roll direction.
    angle_of_attack : float
        θ_0, the entry misalignment [rad], 0 ≤ θ_0 < π/2.
    motion : str
        ``"zero-coning"`` (no exoatmospheric coning: ψ̇(0) = 0, which gives
        negative precession, Fig. 3c), ``"symmetric-coning"`` (coning about the
        velocity at ψ̇(0) = μp/cos θ_0: positive precession, Fig. 3d) or
        ``"rates"`` (``pitch_rate`` and ``precession_rate`` given).
    misalignment_orientation : float
        Plane of θ_0 in the cross plane, ψ(0) [rad].
    pitch_rate : float
        θ̇(0) [rad/s], used with ``motion = "rates"``.
    precession_rate : float
        ψ̇(0) [rad/s], used with ``motion = "rates"``.
    latitude, longitude : float, optional
        Geodetic φ_0 and λ_0 of the entry point [rad] (``targeting.earth =
        "wgs84"`` only, and required there).
    azimuth : float, optional
        Heading of the Earth-relative entry velocity, clockwise from north
        [rad] (wgs84 only, and required there).

    Notes
    -----
    On wgs84 ``altitude`` is the geodetic height above the ellipsoid, and
    ``speed`` and ``flight_path_angle`` are those of the Earth-relative
    velocity, below the ellipsoid's tangent plane.
    """

    altitude: float
    speed: float
    flight_path_angle: float
    roll_rate: float
    angle_of_attack: float
    motion: str = "zero-coning"
    misalignment_orientation: float = 0.0
    pitch_rate: float = 0.0
    precession_rate: float = 0.0
    latitude: float | None = None
    longitude: float | None = None
    azimuth: float | None = None

    def __repr__(self) -> str:
        # The geodetic fields are left out when unset, so a flat-Earth entry reads (and
        # fingerprints studies) as it always has.
        shown = [f"{f.name}={getattr(self, f.name)!r}" for f in dataclasses.fields(self)
                 if f.name not in GEODETIC_ENTRY_KEYS or getattr(self, f.name) is not None]
        return f"Entry({', '.join(shown)})"

    @property
    def is_geodetic(self) -> bool:
        """Whether any of the geodetic keys (latitude, longitude, azimuth) is set."""
        return any(getattr(self, key) is not None for key in GEODETIC_ENTRY_KEYS)

    def validate(self, prefix: str = "entry", source: str | None = None) -> None:
        """Check every field; raise :class:`~rvcomp.errors.CaseError` naming the first bad one.

        Parameters
        ----------
        prefix : str
            Section name the errors put before the field (``entry.speed``).
        source : str, optional
            The case file named in the error.

        Raises
        ------
        CaseError
            A field is not finite or out of its range (altitude and speed > 0,
            0 < γ ≤ 90 deg, 0 ≤ θ_0 < 90 deg, a known ``motion``; a latitude
            strictly between −90 and 90 deg, a longitude and an azimuth
            within ±360 deg).
        """
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if f.name == "motion" or (f.name in GEODETIC_ENTRY_KEYS and value is None):
                continue
            if not math.isfinite(value):
                raise CaseError(f"{prefix}.{f.name}", value, "must be finite", source)
        if self.latitude is not None:
            out_of_range(f"{prefix}.latitude", self.latitude, "angle", -math.pi / 2, math.pi / 2,
                         (False, False), source=source,
                         note="(east and north, and so the azimuth, are undefined at a pole)")
        for key in ("longitude", "azimuth"):
            value = getattr(self, key)
            if value is not None:
                out_of_range(f"{prefix}.{key}", value, "angle", -2 * math.pi, 2 * math.pi,
                             source=source)
        if not self.altitude > 0:
            raise CaseError(f"{prefix}.altitude", self.altitude,
                            "must be a positive altitude, e.g. '300 kft'", source)
        if not self.speed > 0:
            raise CaseError(f"{prefix}.speed", self.speed,
                            "must be a positive speed, e.g. '23 kft/s'", source)
        out_of_range(f"{prefix}.flight_path_angle", self.flight_path_angle, "angle", 0.0,
                     math.pi / 2, (False, True), source=source, note="below the horizontal")
        out_of_range(f"{prefix}.angle_of_attack", self.angle_of_attack, "angle", 0.0,
                     math.pi / 2, (True, False), source=source)
        if self.motion not in MOTIONS:
            raise CaseError(f"{prefix}.motion", self.motion,
                            f"must be one of {', '.join(repr(m) for m in MOTIONS)}", source)

    @property
    def descent_rate(self) -> float:
        """U sin γ [m/s] at entry."""
        return self.speed * math.sin(self.flight_path_angle)


@dataclass(frozen=True)
class SimulationOptions:
    """How a case is integrated.

    Parameters
    ----------
    stop_altitude : float
        Altitude where the simulation ends [m]. The default, 30 km, covers
        well over five precession cycles of the paper case.
    rtol, atol : float
        CVODES relative and absolute tolerances (the states are scaled to
        order one, see :mod:`rvcomp.models.straight_path`).
    output_points : int
        Number of output altitudes, uniformly spaced from entry to stop.
    formulation : str
        ``"complex"`` (the non-singular complex angle of attack
        ζ = sin θ e^{iψ}, the default) or ``"euler"`` (Eqs. 2-4 in θ, ψ).
    max_steps : int
        CVODES step budget between two output points.
    """

    stop_altitude: float = 30_000.0
    rtol: float = 1e-10
    atol: float = 1e-10
    output_points: int = 4001
    formulation: str = "complex"
    max_steps: int = 100_000

    def validate(self, prefix: str = "simulation", source: str | None = None) -> None:
        """Check every option; raise :class:`~rvcomp.errors.CaseError` naming the first bad one.

        Parameters
        ----------
        prefix : str
            Section name the errors put before the field (``simulation.rtol``).
        source : str, optional
            The case file named in the error.

        Raises
        ------
        CaseError
            A stop altitude below 0 m or not finite, a tolerance outside the
            open interval (0, 1), fewer than 2 output points, or an unknown
            formulation.
        """
        out_of_range(f"{prefix}.stop_altitude", self.stop_altitude, "length", 0.0,
                     what="a finite altitude", source=source)
        for name in ("rtol", "atol"):
            out_of_range(f"{prefix}.{name}", getattr(self, name), "dimensionless", 0.0, 1.0,
                         (False, False), source=source, note="(e.g. 1e-10)")
        if not (isinstance(self.output_points, int) and self.output_points >= 2):
            raise CaseError(f"{prefix}.output_points", self.output_points,
                            "must be an integer >= 2", source)
        if self.formulation not in ("complex", "euler"):
            raise CaseError(f"{prefix}.formulation", self.formulation,
                            "must be 'complex' or 'euler'", source)
        if not (isinstance(self.max_steps, int) and self.max_steps > 0):
            raise CaseError(f"{prefix}.max_steps", self.max_steps,
                            "must be a positive integer", source)


@dataclass(frozen=True)
class Case:
    """A complete case: vehicle, entry, atmosphere, simulation options.

    Attributes
    ----------
    vehicle : Vehicle
    entry : Entry
    atmosphere : Atmosphere
    simulation : SimulationOptions
    sections : dict
        Parsed optional sections (``targeting``, ``aerodynamics``, ``wind``,
        ``uncertainty``) keyed by name.
    units : dict
        The display unit the case file used for each field, e.g.
        ``{"entry.speed": "kft / s"}``, so results can be shown in them.
    name : str
        A label, by default the file name.
    """

    vehicle: Vehicle
    entry: Entry
    atmosphere: Atmosphere
    simulation: SimulationOptions = field(default_factory=SimulationOptions)
    sections: dict = field(default_factory=dict, compare=False)
    units: dict = field(default_factory=dict, compare=False)
    name: str = "case"

    def __post_init__(self):
        self.validate()

    def validate(self, source: str | None = None) -> None:
        """Check every section and the fields that involve more than one.

        Bounds are shown in the units of :attr:`units` (those the case file used).

        Parameters
        ----------
        source : str, optional
            The case file named in the error.

        Raises
        ------
        CaseError
            Naming the first bad field.
        """
        with as_written({}, self.units, source):
            self._validate(source)

    def _validate(self, source) -> None:
        self.vehicle.validate(source=source)
        self.entry.validate(source=source)
        self.simulation.validate(source=source)
        for name, altitude in (("entry.altitude", self.entry.altitude),
                               ("simulation.stop_altitude", self.simulation.stop_altitude)):
            if not self.atmosphere.covers(altitude):
                raise CaseError(name, altitude, "lies outside the atmosphere model, which covers "
                                f"{self._altitude(self.atmosphere.bottom_altitude, name)} to "
                                f"{self._altitude(self.atmosphere.top_altitude, name)}", source)
        if not self.simulation.stop_altitude < self.entry.altitude:
            raise CaseError("simulation.stop_altitude", self.simulation.stop_altitude,
                            "must be below the entry altitude ("
                            f"{self._altitude(self.entry.altitude, 'simulation.stop_altitude')})",
                            source)
        self._validate_earth_keys(source)
        self._validate_wind(source)
        if self.aerodynamics is not None and not self.atmosphere.has_temperature:
            raise CaseError("atmosphere.temperature", "(missing)",
                            "Mach tables ([aerodynamics]) need a speed of sound: give the "
                            "exponential atmosphere a temperature, e.g. temperature = '240 K', "
                            "or use model = 'us76'", source)

    def _altitude(self, altitude: float, field: str) -> str:
        """An altitude [m] in the unit ``field`` (else the entry altitude) was written in."""
        return bound(altitude, "length", field, "entry.altitude")

    @property
    def earth_model(self) -> str:
        """The Earth model of the ``[targeting]`` section (``"flat"`` without one)."""
        targeting = self.sections.get("targeting")
        return "flat" if targeting is None else targeting.earth.model

    @property
    def aerodynamics(self):
        """The ``[aerodynamics]`` Mach tables, or None.

        A :class:`~rvcomp.case.aerodynamics.MachTables`.
        """
        return self.sections.get("aerodynamics")

    @property
    def wind(self):
        """The ``[wind]`` profile (:class:`~rvcomp.case.wind.WindProfile`) or None."""
        return self.sections.get("wind")

    def _validate_earth_keys(self, source) -> None:
        """Geodetic entry keys are required with wgs84 and refused with the other Earths."""
        earth = self.earth_model
        for key in GEODETIC_ENTRY_KEYS:
            value = getattr(self.entry, key)
            if earth == "wgs84" and value is None:
                raise CaseError(f"entry.{key}", "(missing)",
                                "is required with targeting.earth = 'wgs84' (geodetic latitude "
                                "and longitude, and the azimuth of the Earth-relative velocity "
                                "clockwise from north)", source)
            if earth != "wgs84" and value is not None:
                raise CaseError(f"entry.{key}", _deg(value),
                                f"is a geodetic entry key: it needs targeting.earth = 'wgs84' "
                                f"(the case's Earth is '{earth}')", source)

    def _validate_wind(self, source) -> None:
        wind = self.wind
        if wind is None or self.earth_model in wind.earth_models:
            return
        first = wind.components[0]
        if self.earth_model == "wgs84":
            allowed = ("a wind on the wgs84 Earth is given as east and north components, "
                       "not downrange and crossrange")
        else:
            allowed = (f"east and north components need targeting.earth = 'wgs84'; on a "
                       f"{self.earth_model} Earth give downrange and crossrange")
        raise CaseError(f"wind.{first}", list(wind.first), allowed, source)

    def with_entry(self, **changes) -> "Case":
        """A copy with entry fields changed, e.g. ``case.with_entry(roll_rate="1 rev/s")``.

        Parameters
        ----------
        **changes
            Fields of :class:`Entry`: SI floats, strings with units or pint
            quantities, validated as in a case file (the field named, the
            value echoed as given).

        Returns
        -------
        Case
        """
        return self._with("entry", ENTRY_FIELDS, changes)

    def with_vehicle(self, **changes) -> "Case":
        """A copy with vehicle fields changed, e.g. ``case.with_vehicle(mass="9 slug")``.

        Parameters
        ----------
        **changes
            Fields of :class:`~rvcomp.case.vehicle.Vehicle`: SI floats, strings
            with units or pint quantities, validated as in a case file.

        Returns
        -------
        Case
        """
        return self._with("vehicle", VEHICLE_FIELDS, changes)

    def with_simulation(self, **changes) -> "Case":
        """A copy with simulation options changed, e.g. ``stop_altitude="100 kft"``.

        Parameters
        ----------
        **changes
            Fields of :class:`SimulationOptions`: quantities as SI floats,
            strings with units or pint quantities; the integer and string
            options as they are.

        Returns
        -------
        Case
        """
        return self._with("simulation", SIMULATION_FIELDS, changes)

    def _with(self, section: str, spec: dict, changes: dict) -> "Case":
        """A copy with ``changes`` to ``section``, quantities read by their kind in ``spec``."""
        current = getattr(self, section)
        names = {f.name for f in dataclasses.fields(current)}
        values, units = {}, dict(self.units)
        for key, value in changes.items():
            name = f"{section}.{key}"
            if key not in names:
                raise CaseError(name, value, f"unknown field; allowed fields are "
                                f"{', '.join(sorted(names))}")
            if key in spec:
                values[key] = as_si(value, spec[key][0], name)
                unit = display_unit(str(value)) if not _is_plain(value) else None
                if unit:
                    units[name] = unit
            else:
                values[key] = value
        written = {f"{section}.{key}": value for key, value in changes.items()}
        with as_written(written, units):
            return replace(self, **{section: replace(current, **values)}, units=units)

    def with_atmosphere(self, atmosphere: Atmosphere) -> "Case":
        """A copy with another atmosphere."""
        return replace(self, atmosphere=atmosphere)


# --- reading case files ---------------------------------------------------------------

#: Field kinds per section: key -> (unit kind of rvcomp.units.KINDS, required).
VEHICLE_FIELDS = {
    "mass": ("mass", True),
    "roll_inertia": ("inertia", True),
    "transverse_inertia": ("inertia", True),
    "static_margin": ("length", True),
    "reference_area": ("area", True),
    "reference_diameter": ("length", True),
    "axial_force_coefficient": ("dimensionless", True),
    "normal_force_slope": ("per_angle", True),
    "pitch_damping_sum": ("per_angle", False),
}
ENTRY_FIELDS = {
    "altitude": ("length", True),
    "speed": ("speed", True),
    "flight_path_angle": ("angle", True),
    "roll_rate": ("angular_rate", True),
    "angle_of_attack": ("angle", True),
    "misalignment_orientation": ("angle", False),
    "pitch_rate": ("angular_rate", False),
    "precession_rate": ("angular_rate", False),
    "latitude": ("angle", False),
    "longitude": ("angle", False),
    "azimuth": ("angle", False),
}
SIMULATION_FIELDS = {
    "stop_altitude": ("length", False),
    "rtol": ("dimensionless", False),
    "atol": ("dimensionless", False),
}

#: Optional sections parsed by other modules: name -> "module:function".
#: Each function takes (mapping, source) and returns the parsed section.
OPTIONAL_SECTIONS = {
    "targeting": "rvcomp.case.targeting:parse_targeting_section",
    "aerodynamics": "rvcomp.case.aerodynamics:parse_aerodynamics_section",
    "wind": "rvcomp.case.wind:parse_wind_section",
    "uncertainty": "rvcomp.case.uncertainty:parse_uncertainty_section",
}


def _is_plain(value) -> bool:
    """A number or None: a value that carries no unit of its own."""
    return value is None or isinstance(value, numbers.Real)


def _deg(angle_rad: float) -> str:
    return f"{math.degrees(angle_rad):g} deg"


def _parse_fields(section: str, mapping, spec, source, units) -> dict:
    check_section_keys(section, mapping, spec, source)
    values = {}
    for key, (kind, required) in spec.items():
        name = f"{section}.{key}"
        if key not in mapping:
            if required:
                raise CaseError(name, "(missing)", "is required", source)
            continue
        values[key] = parse_quantity(mapping[key], kind, name, source)
        unit = display_unit(mapping[key])
        if unit:
            units[name] = unit
    return values


def _parse_atmosphere(mapping, source, units) -> Atmosphere:
    if mapping is None:
        return US76Atmosphere()
    check_section_keys("atmosphere", mapping,
                ("model", "density", "scale_height", "reference_altitude", "density_scale",
                 "temperature"), source)
    model = mapping.get("model", "us76")
    scale = parse_quantity(mapping.get("density_scale", 1.0), "dimensionless",
                           "atmosphere.density_scale", source)
    if not scale > 0:
        raise CaseError("atmosphere.density_scale", scale, "must be positive", source)
    if model == "us76":
        for key in ("density", "scale_height", "reference_altitude", "temperature"):
            if key in mapping:
                raise CaseError(f"atmosphere.{key}", mapping[key],
                                "applies only to model = 'exponential' (the US 1976 model has "
                                "its own)" if key == "temperature" else
                                "applies only to model = 'exponential'", source)
        return US76Atmosphere(density_scale=scale)
    if model == "exponential":
        values = _parse_fields(
            "atmosphere", {k: v for k, v in mapping.items()
                           if k not in ("model", "density_scale", "temperature")},
            {"density": ("density", True), "scale_height": ("length", True),
             "reference_altitude": ("length", False)}, source, units)
        temperature = (parse_temperature(mapping["temperature"], "atmosphere.temperature", source)
                       if "temperature" in mapping else None)
        return ExponentialAtmosphere(
            reference_density=scale * values["density"], scale_height_m=values["scale_height"],
            reference_altitude=values.get("reference_altitude", 0.0), temperature_k=temperature)
    raise CaseError("atmosphere.model", model, "must be 'us76' or 'exponential'", source)


def case_from_dict(data: dict, source: str | None = None, name: str = "case") -> Case:
    """Build a validated :class:`Case` from a mapping shaped like a case file.

    Parameters
    ----------
    data : dict
        Sections ``vehicle``, ``entry`` (required), ``atmosphere``,
        ``simulation`` and the optional sections of :data:`OPTIONAL_SECTIONS`,
        with quantities as unit strings.
    source : str, optional
        Where the data came from, for error messages.
    name : str
        The case's label.

    Raises
    ------
    CaseError
        Naming the first field that is missing, unknown or not allowed.
    """
    if not isinstance(data, dict):
        raise CaseError("(case)", data, "must be a mapping of sections", source)
    with as_written(written_fields(data), source=source):
        return _case_from_dict(data, source, name)


def _case_from_dict(data: dict, source: str | None, name: str) -> Case:
    known = {"vehicle", "entry", "atmosphere", "simulation", *OPTIONAL_SECTIONS}
    for section in data:
        if section not in known:
            raise CaseError(section, data[section],
                            f"unknown section; allowed sections are {', '.join(sorted(known))}",
                            source)
    for section in ("vehicle", "entry"):
        if section not in data:
            raise CaseError(f"[{section}]", "(missing)", "the section is required", source)
    units: dict = {}
    vehicle_values = _parse_fields("vehicle", data["vehicle"], VEHICLE_FIELDS, source, units)
    vehicle = _build(Vehicle, "vehicle", vehicle_values, source)

    entry_map = dict(data["entry"])
    motion = entry_map.pop("motion", "zero-coning")
    if not isinstance(motion, str) or motion not in MOTIONS:
        raise CaseError("entry.motion", motion,
                        f"must be one of {', '.join(repr(m) for m in MOTIONS)}", source)
    entry_values = _parse_fields("entry", entry_map, ENTRY_FIELDS, source, units)
    rate_keys = {"pitch_rate", "precession_rate"} & set(entry_values)
    if motion != "rates" and rate_keys:
        key = sorted(rate_keys)[0]
        raise CaseError(f"entry.{key}", entry_map[key],
                        "is used only with motion = 'rates'", source)
    if motion == "rates":
        # A missing rate would silently be zero: the user asked for rates, so both are named.
        for key in ("pitch_rate", "precession_rate"):
            if key not in entry_values:
                raise CaseError(f"entry.{key}", "(missing)",
                                "is required with motion = 'rates' (give '0 rad/s' for none)",
                                source)
    entry = _build(Entry, "entry", dict(entry_values, motion=motion), source)

    atmosphere = _parse_atmosphere(data.get("atmosphere"), source, units)

    sim_map = dict(data.get("simulation", {}))
    if not isinstance(data.get("simulation", {}), dict):
        raise CaseError("simulation", data["simulation"], "must be a TOML table", source)
    extra = {}
    for key, check in (("output_points", int), ("max_steps", int), ("formulation", str)):
        if key in sim_map:
            value = sim_map.pop(key)
            if not isinstance(value, check) or isinstance(value, bool):
                raise CaseError(f"simulation.{key}", value,
                                f"must be {'an integer' if check is int else 'a string'}", source)
            extra[key] = value
    check_section_keys("simulation", sim_map, SIMULATION_FIELDS, source)
    sim_values = _parse_fields("simulation", sim_map, SIMULATION_FIELDS, source, units)
    simulation = _build(SimulationOptions, "simulation", dict(sim_values, **extra), source)

    sections = {}
    for section, target in OPTIONAL_SECTIONS.items():
        if section in data:
            module_name, func_name = target.split(":")
            try:
                parser = getattr(importlib.import_module(module_name), func_name)
            except (ImportError, AttributeError):
                raise CaseError(section, data[section],
                                "this section is not supported by this version of rvcomp",
                                source) from None
            sections[section] = parser(data[section], source)

    return Case(vehicle=vehicle, entry=entry, atmosphere=atmosphere, simulation=simulation,
                sections=sections, units=units, name=name)


def _build(cls, section, values, source):
    obj = cls(**values)
    if hasattr(obj, "validate"):
        obj.validate(section, source)
    return obj


def load_case(path) -> Case:
    """Read and validate a case file (TOML with unit strings).

    Parameters
    ----------
    path : str or os.PathLike
        The case file.

    Returns
    -------
    Case

    Raises
    ------
    CaseError
        If the file cannot be read, is not valid TOML, or any field is bad.
    """
    path = pathlib.Path(path)
    source = str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise CaseError("(file)", source, "no such case file", None) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise CaseError("(file)", source, f"cannot be read: {exc}", None) from None
    return loads_case(text, source=source, name=path.stem)


def loads_case(text: str, source: str | None = "<string>", name: str = "case") -> Case:
    """Parse and validate a case from TOML text.

    Parameters
    ----------
    text : str
        The case file's TOML text, quantities with units.
    source : str, optional
        Where the text came from, named in errors.
    name : str
        The case's name (a file's stem for :func:`load_case`).

    Returns
    -------
    Case
        The case, in SI.

    Raises
    ------
    CaseError
        Invalid TOML, or a field that is missing, has the wrong unit or is out
        of range.
    """
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CaseError("(toml)", text[:40] + ("..." if len(text) > 40 else ""),
                        f"is not valid TOML: {exc}", source) from None
    return case_from_dict(data, source=source, name=name)


def paper_case_path() -> pathlib.Path:
    """Path of the paper's case file shipped with rvcomp."""
    return pathlib.Path(str(importlib.resources.files("rvcomp") / "data" / "paper_case.toml"))


def paper_case() -> Case:
    """The worked case of Platus's paper (h_0 = 300 kft, u_0 = 23 kft/s, θ_0 = 20 deg...)."""
    return load_case(paper_case_path())


#: Names of :mod:`rvcomp.case.fields` also offered here; that module imports this one, so they
#: are looked up on first use.
_FIELDS_NAMES = ("study_fields", "StudyField", "STUDY_FIELDS")


def __getattr__(name):
    if name in _FIELDS_NAMES:
        from . import fields

        return getattr(fields, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
