"""The ``[targeting]`` section of a case: target, Earth model, corrections, robust scenarios.

Parsed with the rest of the case (:func:`rvcomp.case.case_from_dict`) into a
:class:`TargetingSettings`, which :mod:`rvcomp.targeting` solves with.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..errors import CaseError
from ..units import parse_quantity, registry
from .atmosphere import STANDARD_GRAVITY
from .earth import EARTH_MODELS, GRAVITY_MODELS, MEAN_EARTH_RADIUS, Earth
from .integrator import DEFAULT_INTEGRATOR, VERIFICATION_INTEGRATOR, IntegratorSettings
from .messages import out_of_range
from .sections import check_section_keys

__all__ = ["CORRECTION_VARIABLES", "DEFAULT_ANGLE_BOUND", "DEFAULT_SPEED_FRACTION",
           "DISTRIBUTIONS", "TARGETING_KEYS", "ROBUST_KEYS", "RobustSettings",
           "TargetingSettings", "parse_targeting_section", "case_targeting_settings"]

#: Entry variables the targeting model may change.
CORRECTION_VARIABLES = ("flight_path_angle", "heading", "speed")

#: Default correction bounds: angles [rad]; the speed as a fraction of u_0.
DEFAULT_ANGLE_BOUND = math.radians(5.0)
DEFAULT_SPEED_FRACTION = 0.05

#: Distributions of the robust compensation's scenarios.
DISTRIBUTIONS = ("uniform", "normal")


@dataclass(frozen=True)
class RobustSettings:
    """The uncertainty robust compensation averages over.

    Parameters
    ----------
    distribution : {"uniform", "normal"}
        Uniform over nominal ± spread, or normal with standard deviation spread.
    orientation_spread : float
        Of the misalignment plane ψ_0 [rad] (default 30 deg).
    angle_of_attack_spread : float
        Of θ_0 [rad] (samples are clipped to [0, 89] deg).
    roll_rate_spread : float
        Of p [rad/s].
    samples : int
        Scenarios in the NLP (Latin-hypercube stratified).
    validation_samples : int
        Independent scenarios for the out-of-sample comparison.
    seed : int
        Seeds the in-sample draw; the validation draw uses ``seed + 1``.
    """

    distribution: str = "uniform"
    orientation_spread: float = math.radians(30.0)
    angle_of_attack_spread: float = 0.0
    roll_rate_spread: float = 0.0
    samples: int = 16
    validation_samples: int = 64
    seed: int = 1

    def validate(self, prefix: str = "targeting.robust", source: str | None = None) -> None:
        """Check every setting; raise :class:`~rvcomp.errors.CaseError` naming the first bad one.

        Parameters
        ----------
        prefix : str
            Section name the errors put before the key (``targeting.robust.samples``).
        source : str, optional
            The case file named in the error.

        Raises
        ------
        CaseError
            An unknown distribution, a negative or non-finite spread, sample
            counts outside 2 to 4096, or a negative seed.
        """
        if self.distribution not in DISTRIBUTIONS:
            raise CaseError(f"{prefix}.distribution", self.distribution,
                            "must be 'uniform' or 'normal'", source)
        for name in ("orientation_spread", "angle_of_attack_spread", "roll_rate_spread"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise CaseError(f"{prefix}.{name}", value, "must be finite and >= 0", source)
        for name, low in (("samples", 2), ("validation_samples", 2)):
            value = getattr(self, name)
            if not (isinstance(value, int) and not isinstance(value, bool) and low <= value
                    <= 4096):
                raise CaseError(f"{prefix}.{name}", value,
                                f"must be an integer from {low} to 4096", source)
        if not (isinstance(self.seed, int) and not isinstance(self.seed, bool)
                and self.seed >= 0):
            raise CaseError(f"{prefix}.seed", self.seed, "must be an integer >= 0", source)


@dataclass(frozen=True)
class TargetingSettings:
    """How the miss is compensated (the ``[targeting]`` section of a case).

    Parameters
    ----------
    earth : Earth
        Earth model, radius and surface gravity (flat, spherical), or the
        WGS-84 Earth with its gravity model and rotation.
    target : tuple of float, optional
        (downrange, crossrange) of the target in the ground frame [m]; by
        default the impact of the uncorrected entry with θ_0 = 0 (the point
        it was aimed at). Flat and spherical Earths.
    target_geodetic : tuple of float, optional
        (latitude, longitude) of the target, geodetic [rad], on wgs84; by
        default, as above, the nominal impact.
    variables : tuple of str
        Entry variables that may change, from :data:`CORRECTION_VARIABLES`.
    bounds : dict
        Correction bounds per variable, (low, high) [rad or m/s]; by default
        ±5 deg for the angles (kept within 0 < γ ≤ 90 deg) and ±5 % of u_0.
    impact_altitude : float
        Ground altitude at the target [m].
    residual_tolerance : float
        Largest residual miss of the independent re-simulation accepted [m].
    robust : RobustSettings
    integrator, reference_integrator : IntegratorSettings
        For the NLP, and for the re-simulation that measures the results.
    """

    earth: Earth = field(default_factory=Earth)
    target: tuple | None = None
    target_geodetic: tuple | None = None
    variables: tuple = ("flight_path_angle", "heading")
    bounds: dict = field(default_factory=dict)
    impact_altitude: float = 0.0
    residual_tolerance: float = 0.01
    robust: RobustSettings = field(default_factory=RobustSettings)
    integrator: IntegratorSettings = DEFAULT_INTEGRATOR
    reference_integrator: IntegratorSettings = VERIFICATION_INTEGRATOR

    def validate(self, prefix: str = "targeting", source: str | None = None) -> None:
        """Check every setting; raise :class:`~rvcomp.errors.CaseError` naming the first bad one.

        Parameters
        ----------
        prefix : str
            Section name the errors put before the key (``targeting.vary``).
        source : str, optional
            The case file named in the error.

        Raises
        ------
        CaseError
            No or unknown correction variables, bounds that exclude a zero
            correction, a non-finite target, a negative impact altitude, a
            residual tolerance ≤ 0, or bad robust settings.
        """
        if not self.variables:
            raise CaseError(f"{prefix}.vary", list(self.variables),
                            f"must name at least one of {', '.join(CORRECTION_VARIABLES)}",
                            source)
        for name in self.variables:
            if name not in CORRECTION_VARIABLES:
                raise CaseError(f"{prefix}.vary", list(self.variables),
                                f"may hold only {', '.join(CORRECTION_VARIABLES)}", source)
        if len(set(self.variables)) != len(self.variables):
            raise CaseError(f"{prefix}.vary", list(self.variables), "names a variable twice",
                            source)
        for name, (low, high) in self.bounds.items():
            if name not in CORRECTION_VARIABLES:
                raise CaseError(f"{prefix}.{name}_bounds", (low, high), "unknown variable",
                                source)
            if not (math.isfinite(low) and math.isfinite(high) and low <= 0 <= high
                    and low < high):
                raise CaseError(f"{prefix}.{name}_bounds", (low, high),
                                "must be finite [low, high] with low <= 0 <= high, low < high "
                                "(a correction of zero must be allowed)", source)
        if self.target is not None and not all(math.isfinite(t) for t in self.target):
            raise CaseError(f"{prefix}.target", self.target, "must be finite", source)
        if self.target_geodetic is not None:
            if self.earth.model != "wgs84":
                raise CaseError(f"{prefix}.target_latitude", self.target_geodetic[0],
                                "a geodetic target needs earth = 'wgs84'", source)
            latitude, longitude = self.target_geodetic
            out_of_range(f"{prefix}.target_latitude", latitude, "angle", -math.pi / 2,
                         math.pi / 2, (False, False), source=source,
                         note="(the downrange direction is undefined at a pole)")
            out_of_range(f"{prefix}.target_longitude", longitude, "angle", -2 * math.pi,
                         2 * math.pi, source=source)
        if self.earth.model == "wgs84" and self.target is not None:
            raise CaseError(f"{prefix}.target_downrange", self.target[0],
                            "on the wgs84 Earth give target_latitude and target_longitude",
                            source)
        out_of_range(f"{prefix}.impact_altitude", self.impact_altitude, "length", 0.0,
                     what="an altitude", source=source)
        if not (math.isfinite(self.residual_tolerance) and self.residual_tolerance > 0):
            raise CaseError(f"{prefix}.residual_tolerance", self.residual_tolerance,
                            "must be a positive length", source)
        self.robust.validate(f"{prefix}.robust", source)


#: The keys of ``[targeting]`` and of ``[targeting.robust]``.
TARGETING_KEYS = ("earth", "earth_radius", "surface_gravity", "gravity", "earth_rotation",
                  "target_downrange", "target_crossrange", "target_latitude", "target_longitude",
                  "impact_altitude", "vary", "flight_path_angle_bounds", "heading_bounds",
                  "speed_bounds", "residual_tolerance", "robust")

#: The keys each Earth model refuses: those of the other models.
_EARTH_ONLY_KEYS = {
    "wgs84": ("gravity", "earth_rotation", "target_latitude", "target_longitude"),
    "round": ("earth_radius", "surface_gravity", "target_downrange", "target_crossrange"),
}
ROBUST_KEYS = ("distribution", "orientation_spread", "angle_of_attack_spread",
                "roll_rate_spread", "samples", "validation_samples", "seed")


def _parse_bounds(name, value, kind, source):
    if not (isinstance(value, (list, tuple)) and len(value) == 2):
        raise CaseError(name, value, "must be a pair [low, high], e.g. [\"-2 deg\", \"2 deg\"]",
                        source)
    return tuple(parse_quantity(v, kind, name, source) for v in value)


def _parse_integer(name, value, source):
    if not isinstance(value, int) or isinstance(value, bool):
        raise CaseError(name, value, "must be an integer", source)
    return value


def parse_targeting_section(mapping, source: str | None = None) -> TargetingSettings:
    """Parse the ``[targeting]`` section of a case file.

    Keys (all optional)::

        earth = "flat"                      # or "spherical", or "wgs84"
        earth_radius = "6371.0088 km"       # flat and spherical only
        surface_gravity = "9.80665 m/s**2"  # flat and spherical only
        target_downrange = "150 km"         # flat and spherical: both or neither; default:
        target_crossrange = "0 km"          #   the uncorrected entry's θ0 = 0 impact
        gravity = "j2"                      # wgs84 only: or "point"
        earth_rotation = true               # wgs84 only
        target_latitude = "28.4 deg"        # wgs84 only: geodetic, both or neither;
        target_longitude = "-75.2 deg"      #   default: the θ0 = 0 impact
        impact_altitude = "0 m"
        vary = ["flight_path_angle", "heading"]   # and/or "speed"
        flight_path_angle_bounds = ["-5 deg", "5 deg"]
        heading_bounds = ["-5 deg", "5 deg"]
        speed_bounds = ["-100 m/s", "100 m/s"]
        residual_tolerance = "1 cm"

        [targeting.robust]
        distribution = "uniform"            # or "normal"
        orientation_spread = "30 deg"       # half-width (uniform) or sigma (normal)
        angle_of_attack_spread = "0 deg"
        roll_rate_spread = "0 rev/s"
        samples = 16
        validation_samples = 64
        seed = 1

    Parameters
    ----------
    mapping : dict
        The section as read from TOML (quantities as strings with units).
    source : str, optional
        The case file, named in errors.

    Returns
    -------
    TargetingSettings
        In SI.

    Raises
    ------
    CaseError
        Naming the first bad key.
    """
    check_section_keys("targeting", mapping, TARGETING_KEYS, source)
    earth = _parse_earth(mapping, source)
    target, target_geodetic = None, None
    pair = (("target_latitude", "target_longitude") if earth.model == "wgs84"
            else ("target_downrange", "target_crossrange"))
    kind = "angle" if earth.model == "wgs84" else "length"
    has = [k in mapping for k in pair]
    if any(has) and not all(has):
        missing = pair[1] if has[0] else pair[0]
        raise CaseError(f"targeting.{missing}", "(missing)",
                        f"give both {pair[0]} and {pair[1]}, or neither", source)
    if all(has):
        point = tuple(parse_quantity(mapping[k], kind, f"targeting.{k}", source) for k in pair)
        if earth.model == "wgs84":
            target_geodetic = point
        else:
            target = point
    variables = mapping.get("vary", ["flight_path_angle", "heading"])
    if not (isinstance(variables, list) and all(isinstance(v, str) for v in variables)):
        raise CaseError("targeting.vary", variables,
                        f"must be a list of names from {', '.join(CORRECTION_VARIABLES)}", source)
    bounds = {}
    for name, kind in (("flight_path_angle", "angle"), ("heading", "angle"),
                       ("speed", "speed")):
        key = f"{name}_bounds"
        if key in mapping:
            bounds[name] = _parse_bounds(f"targeting.{key}", mapping[key], kind, source)
    impact_altitude = parse_quantity(mapping.get("impact_altitude", "0 m"), "length",
                                     "targeting.impact_altitude", source)
    tolerance = parse_quantity(mapping.get("residual_tolerance", "1 cm"), "length",
                               "targeting.residual_tolerance", source)
    robust = _parse_robust(mapping.get("robust", {}), source)
    settings = TargetingSettings(earth=earth, target=target, target_geodetic=target_geodetic,
                                 variables=tuple(variables),
                                 bounds=bounds, impact_altitude=impact_altitude,
                                 residual_tolerance=tolerance, robust=robust)
    settings.validate(source=source)
    return settings


def _parse_earth(mapping, source) -> Earth:
    """The Earth model of the section, refusing the keys of the other models."""
    earth_model = mapping.get("earth", "flat")
    if earth_model not in EARTH_MODELS:
        raise CaseError("targeting.earth", earth_model, "must be 'flat', 'spherical' or 'wgs84'",
                        source)
    refused = _EARTH_ONLY_KEYS["round" if earth_model == "wgs84" else "wgs84"]
    for key in refused:
        if key in mapping:
            allowed = ("applies only to earth = 'wgs84'" if earth_model != "wgs84" else
                       "does not apply to earth = 'wgs84' (its ellipsoid and gravity are "
                       "WGS-84's; a target is target_latitude and target_longitude)")
            raise CaseError(f"targeting.{key}", mapping[key], allowed, source)
    if earth_model == "wgs84":
        gravity = mapping.get("gravity", "j2")
        if gravity not in GRAVITY_MODELS:
            raise CaseError("targeting.gravity", gravity,
                            "must be 'j2' (GM and the oblateness term J2) or 'point' (GM only)",
                            source)
        rotation = mapping.get("earth_rotation", True)
        if not isinstance(rotation, bool):
            raise CaseError("targeting.earth_rotation", rotation,
                            "must be true (the Earth and its atmosphere rotate at 7.292115e-5 "
                            "rad/s) or false", source)
        return Earth("wgs84", gravity=gravity, rotation=rotation)
    radius = parse_quantity(mapping.get("earth_radius", f"{MEAN_EARTH_RADIUS} m"), "length",
                            "targeting.earth_radius", source)
    gravity = _parse_gravity(mapping, source)
    try:
        return Earth(earth_model, radius, gravity)
    except CaseError as exc:
        raise CaseError(exc.field, exc.value, exc.allowed, source) from None


def _parse_gravity(mapping, source) -> float:
    value = mapping.get("surface_gravity")
    if value is None:
        return STANDARD_GRAVITY
    field_name = "targeting.surface_gravity"
    # No "acceleration" kind in rvcomp.units: a speed per time is checked by hand.
    try:
        quantity = registry().Quantity(value) if isinstance(value, str) else None
        result = float(quantity.to("m/s**2").magnitude)
    except Exception:
        raise CaseError(field_name, value, "expected an acceleration with units, e.g. "
                        "'9.80665 m/s**2'", source) from None
    if not (math.isfinite(result) and result >= 0):
        raise CaseError(field_name, value, "must be a finite acceleration >= 0", source)
    return result


def _parse_robust(mapping, source) -> RobustSettings:
    check_section_keys("targeting.robust", mapping, ROBUST_KEYS, source)
    values = {}
    if "distribution" in mapping:
        values["distribution"] = mapping["distribution"]
    for key, kind in (("orientation_spread", "angle"), ("angle_of_attack_spread", "angle"),
                      ("roll_rate_spread", "angular_rate")):
        if key in mapping:
            values[key] = parse_quantity(mapping[key], kind, f"targeting.robust.{key}", source)
    for key in ("samples", "validation_samples", "seed"):
        if key in mapping:
            values[key] = _parse_integer(f"targeting.robust.{key}", mapping[key], source)
    robust = RobustSettings(**values)
    robust.validate(source=source)
    return robust


def case_targeting_settings(case) -> TargetingSettings:
    """The case's ``[targeting]`` section, or the defaults."""
    return case.sections.get("targeting") or TargetingSettings()
