"""Targeting compensation: the entry correction that cancels a known misalignment's miss.

A targeting model reaches its aim point by choosing the entry flight-path
angle γ and heading χ at a fixed entry point (optionally also the entry
speed u). Given the misalignment θ_0 and its plane, :func:`compensate` finds
the corrected entry whose *misaligned* trajectory (:mod:`rvcomp.models.trajectory`)
impacts the target, with the smallest correction, by solving

    min  (Δγ² + cos²γ Δχ² + (Δu/u_0)²) / (1 mrad)²
    s.t. impact(γ + Δγ, χ + Δχ, u_0 + Δu; θ_0, ψ_0, ...) = target,
         bounds on Δγ, Δχ, Δu,

with IPOPT (``casadi.nlpsol``) and the CVODES integrator embedded: the
constraint Jacobian is exact, from CVODES forward sensitivities, and the
Hessian of the Lagrangian is IPOPT's limited-memory quasi-Newton estimate
(the exact one would need second-order sensitivities, ~50 times dearer, and
changes nothing here: the constraint fixes γ and χ, the objective only the
split with the speed). The objective is the squared change of the entry
velocity vector relative to u_0. The NLP is built once per structure and
cached; the case and the target enter as NLP parameters.

The **aim-point offset** is where the corrected entry would land without the
misalignment, minus the target: the correction a targeting model stores as a
shifted aim point. The **residual miss** is measured by re-simulating the
corrected entry with a second, independent integrator
(:data:`~rvcomp.models.trajectory.REFERENCE_INTEGRATOR`, BDF with tighter
tolerances), not taken from the NLP's constraint.

:func:`robust_compensate` minimises the expected squared miss over a sample
of scenarios (plane, magnitude and roll rate drawn from
:class:`RobustSettings`) in one NLP, the trajectories evaluated in parallel
by ``Function.map(N, "thread", 2)``, and compares it out of sample with no
compensation and with the deterministic compensation.
:func:`orientation_sweep` turns the misalignment plane through 360 deg.
"""

from __future__ import annotations

import functools
import math
import statistics
import time
from dataclasses import dataclass, field, replace

import casadi as ca
import numpy as np

from ..models import parameters
from ..errors import CaseError, SolverError
from ..case.atmosphere import STANDARD_GRAVITY
from ..models.trajectory import (DEFAULT_INTEGRATOR, MEAN_EARTH_RADIUS, REFERENCE_INTEGRATOR,
                         TRAJECTORY_PARAMETERS, Earth, IntegratorSettings, _call, check_descent,
                         closed_form_miss, impact_function, mapped_impact_function,
                         mapped_miss_function, miss, nominal_parameters, parameter_index,
                         refuse_ascent, trajectory_parameters)
from ..units import Quantity, parse_quantity

#: Entry variables the targeting model may change.
CORRECTION_VARIABLES = ("flight_path_angle", "heading", "speed")

#: One unit of a scaled correction variable: 1 mrad for the angles, 1e-3 u_0 for the speed.
CORRECTION_UNIT = 1e-3

#: Default correction bounds: angles [rad]; the speed as a fraction of u_0.
DEFAULT_ANGLE_BOUND = math.radians(5.0)
DEFAULT_SPEED_FRACTION = 0.05

#: IPOPT statuses taken as a solution.
SUCCESS_STATUSES = ("Solve_Succeeded", "Solved_To_Acceptable_Level")

#: Regularisation of the robust objective [m² per (scaled unit)²]: picks the smallest of
#: equally good corrections (a flat direction exists when the speed may change too).
ROBUST_REGULARISATION = 1e-4

DISTRIBUTIONS = ("uniform", "normal")


# --- settings and the [targeting] section ---------------------------------------------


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
        Earth model, radius and surface gravity.
    target : tuple of float, optional
        (downrange, crossrange) of the target in the ground frame [m]; by
        default the impact of the uncorrected entry with θ_0 = 0 (the point
        it was aimed at).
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
    variables: tuple = ("flight_path_angle", "heading")
    bounds: dict = field(default_factory=dict)
    impact_altitude: float = 0.0
    residual_tolerance: float = 0.01
    robust: RobustSettings = field(default_factory=RobustSettings)
    integrator: IntegratorSettings = DEFAULT_INTEGRATOR
    reference_integrator: IntegratorSettings = REFERENCE_INTEGRATOR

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
        if not (math.isfinite(self.impact_altitude) and self.impact_altitude >= 0):
            raise CaseError(f"{prefix}.impact_altitude", self.impact_altitude,
                            "must be an altitude >= 0", source)
        if not (math.isfinite(self.residual_tolerance) and self.residual_tolerance > 0):
            raise CaseError(f"{prefix}.residual_tolerance", self.residual_tolerance,
                            "must be a positive length", source)
        self.robust.validate(f"{prefix}.robust", source)


_TARGETING_KEYS = ("earth", "earth_radius", "surface_gravity", "target_downrange",
                   "target_crossrange", "impact_altitude", "vary", "flight_path_angle_bounds",
                   "heading_bounds", "speed_bounds", "residual_tolerance", "robust")
_ROBUST_KEYS = ("distribution", "orientation_spread", "angle_of_attack_spread",
                "roll_rate_spread", "samples", "validation_samples", "seed")


def _check_table(name, mapping, allowed, source):
    if not isinstance(mapping, dict):
        raise CaseError(name, mapping, "must be a TOML table", source)
    for key in mapping:
        if key not in allowed:
            raise CaseError(f"{name}.{key}", mapping[key],
                            f"unknown key; allowed keys are {', '.join(sorted(allowed))}", source)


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

        earth = "flat"                      # or "spherical"
        earth_radius = "6371.0088 km"
        surface_gravity = "9.80665 m/s**2"
        target_downrange = "150 km"         # both or neither; default: the
        target_crossrange = "0 km"          #   uncorrected entry's θ0 = 0 impact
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
    _check_table("targeting", mapping, _TARGETING_KEYS, source)
    earth_model = mapping.get("earth", "flat")
    if earth_model not in ("flat", "spherical"):
        raise CaseError("targeting.earth", earth_model, "must be 'flat' or 'spherical'", source)
    radius = parse_quantity(mapping.get("earth_radius", f"{MEAN_EARTH_RADIUS} m"), "length",
                            "targeting.earth_radius", source)
    gravity = _parse_gravity(mapping, source)
    try:
        earth = Earth(earth_model, radius, gravity)
    except CaseError as exc:
        raise CaseError(exc.field, exc.value, exc.allowed, source) from None
    target = None
    has = [k in mapping for k in ("target_downrange", "target_crossrange")]
    if any(has) and not all(has):
        missing = "target_crossrange" if has[0] else "target_downrange"
        raise CaseError(f"targeting.{missing}", "(missing)",
                        "give both target_downrange and target_crossrange, or neither", source)
    if all(has):
        target = (parse_quantity(mapping["target_downrange"], "length",
                                 "targeting.target_downrange", source),
                  parse_quantity(mapping["target_crossrange"], "length",
                                 "targeting.target_crossrange", source))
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
    settings = TargetingSettings(earth=earth, target=target, variables=tuple(variables),
                                 bounds=bounds, impact_altitude=impact_altitude,
                                 residual_tolerance=tolerance, robust=robust)
    settings.validate(source=source)
    return settings


def _parse_gravity(mapping, source) -> float:
    value = mapping.get("surface_gravity")
    if value is None:
        return STANDARD_GRAVITY
    field_name = "targeting.surface_gravity"
    # No "acceleration" kind in rvcomp.units: a speed per time is checked by hand.
    try:
        quantity = Quantity(value) if isinstance(value, str) else None
        result = float(quantity.to("m/s**2").magnitude)
    except Exception:
        raise CaseError(field_name, value, "expected an acceleration with units, e.g. "
                        "'9.80665 m/s**2'", source) from None
    if not (math.isfinite(result) and result >= 0):
        raise CaseError(field_name, value, "must be a finite acceleration >= 0", source)
    return result


def _parse_robust(mapping, source) -> RobustSettings:
    _check_table("targeting.robust", mapping, _ROBUST_KEYS, source)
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


# --- the NLP ---------------------------------------------------------------------------


def _correction_matrix(variables: tuple, p):
    """Physical correction per unit scaled variable: p_corrected = p + M y (works on MX/DM)."""
    columns = []
    for name in variables:
        column = [0.0] * len(TRAJECTORY_PARAMETERS)
        column[parameter_index(name)] = 1.0
        unit = CORRECTION_UNIT * (p[parameter_index("speed")] if name == "speed" else 1.0)
        columns.append(ca.DM(column) * unit)
    return ca.horzcat(*columns)


def _correction_weights(variables: tuple, p):
    """Weights of the squared scaled corrections: |Δv|²/u_0² = Δγ² + cos²γ Δχ² + (Δu/u_0)²."""
    gamma = p[parameter_index("flight_path_angle")]
    return ca.vertcat(*[ca.cos(gamma)**2 if name == "heading" else 1 for name in variables])


def _ipopt_options(warm_start: bool, tol: float) -> dict:
    """IPOPT options.

    ``tol`` (on the constraints in metres and the scaled corrections) sits above the noise
    of the adaptive integration, a few micrometres of impact point: below it IPOPT would
    only chase that noise. The residual miss is checked independently anyway.
    """
    options = {
        "ipopt.print_level": 0, "ipopt.sb": "yes", "print_time": False,
        "ipopt.tol": tol, "ipopt.constr_viol_tol": 1e-5, "ipopt.max_iter": 50,
        "ipopt.hessian_approximation": "limited-memory",
        # Metres and milliradians are already well scaled; IPOPT's gradient-based scaling
        # would only cost one more Jacobian (one more sensitivity integration).
        "ipopt.nlp_scaling_method": "none",
        # The NLP's sensitivity to its parameters (the case) is not needed, and would cost a
        # reverse sweep through the integrator.
        "calc_lam_p": False, "error_on_fail": False,
    }
    if warm_start:
        options.update({"ipopt.warm_start_init_point": "yes",
                        "ipopt.warm_start_bound_push": 1e-9,
                        "ipopt.warm_start_mult_bound_push": 1e-9,
                        "ipopt.mu_init": 1e-6})
    return options


@functools.lru_cache(maxsize=32)
def compensation_solver(earth: str, atmosphere: str, settings: IntegratorSettings,
                        variables: tuple, warm_start: bool = False) -> ca.Function:
    """The deterministic compensation NLP of a structure, built once and cached.

    Decision variables: the scaled corrections of ``variables``
    (:data:`CORRECTION_UNIT`). NLP parameters: the trajectory parameter vector
    followed by the target (downrange, crossrange) [m]. Objective: the
    weighted squared correction (:func:`_correction_weights`). Constraints:
    the misaligned impact minus the target [m], equal to zero.

    Parameters
    ----------
    earth : {"flat", "spherical"}
        Earth model.
    atmosphere : {"us76", "exponential"}
        Atmosphere structure.
    settings : IntegratorSettings
        The integrator inside the NLP.
    variables : tuple of str
        Corrected entry variables, from :data:`CORRECTION_VARIABLES`.
    warm_start : bool
        IPOPT options for a start near the solution.

    Returns
    -------
    casadi.Function
        A ``casadi.nlpsol`` (IPOPT) solver.
    """
    impact = impact_function(earth, atmosphere, settings)
    p = ca.MX.sym("p", len(TRAJECTORY_PARAMETERS))
    target = ca.MX.sym("target", 2)
    y = ca.MX.sym("y", len(variables))
    corrected = p + ca.mtimes(_correction_matrix(variables, p), y)
    objective = ca.sum1(_correction_weights(variables, p) * y**2)
    nlp = {"x": y, "p": ca.vertcat(p, target), "f": objective,
           "g": impact(p=corrected)["impact"] - target}
    return ca.nlpsol("compensation", "ipopt", nlp, _ipopt_options(warm_start, 1e-5))


@functools.lru_cache(maxsize=16)
def robust_compensation_solver(earth: str, atmosphere: str, settings: IntegratorSettings,
                               variables: tuple, samples: int, workers: int = 2) -> ca.Function:
    """The robust compensation NLP: mean squared miss over ``samples`` scenarios, cached.

    Decision variables: the scaled corrections followed by the miss of each
    scenario (2 × ``samples``, lifted as variables so that every derivative
    IPOPT needs is a forward sensitivity in the few correction directions).
    NLP parameters: the scenario parameter vectors column by column
    (flattened) followed by the target. Constraints: each lifted miss equals
    the simulated impact minus the target, all scenarios in one call of
    ``impact_function(...).map(samples, "thread", workers)``.

    Parameters
    ----------
    earth : {"flat", "spherical"}
        Earth model.
    atmosphere : {"us76", "exponential"}
        Atmosphere structure.
    settings : IntegratorSettings
        The integrator inside the NLP.
    variables : tuple of str
        Corrected entry variables, from :data:`CORRECTION_VARIABLES`.
    samples : int
        Number of scenarios.
    workers : int
        Threads of the mapped impact function.

    Returns
    -------
    casadi.Function
        A ``casadi.nlpsol`` (IPOPT) solver.
    """
    mapped = mapped_impact_function(earth, atmosphere, settings, samples, workers)
    npar, k = len(TRAJECTORY_PARAMETERS), len(variables)
    flat = ca.MX.sym("scenarios", npar * samples)
    scenarios = ca.reshape(flat, npar, samples)
    target = ca.MX.sym("target", 2)
    y = ca.MX.sym("y", k)
    misses = ca.MX.sym("misses", 2 * samples)
    # The same physical correction for every scenario (they share the entry speed).
    step = ca.mtimes(_correction_matrix(variables, scenarios[:, 0]), y)
    impacts = mapped(scenarios + ca.repmat(step, 1, samples))[0]
    simulated = ca.vec(impacts - ca.repmat(target, 1, samples))
    objective = (ca.sumsqr(misses) / samples
                 + ROBUST_REGULARISATION * ca.sum1(
                     _correction_weights(variables, scenarios[:, 0]) * y**2))
    nlp = {"x": ca.vertcat(y, misses), "p": ca.vertcat(flat, target), "f": objective,
           "g": misses - simulated}
    return ca.nlpsol("robust_compensation", "ipopt", nlp, _ipopt_options(False, 1e-5))


def correction_bounds(case, settings: TargetingSettings) -> tuple[np.ndarray, np.ndarray]:
    """Bounds of the scaled corrections (:data:`CORRECTION_UNIT`).

    User bounds on Δγ must keep the corrected γ in (0, 90] deg; the default
    bounds are clipped to it.

    Parameters
    ----------
    case : Case
        The entry (γ and u_0).
    settings : TargetingSettings
        The corrected variables and any user bounds [rad or m/s].

    Returns
    -------
    lows, highs : ndarray
        Bounds in units of :data:`CORRECTION_UNIT` (mrad, or 1e-3 u_0 for
        the speed), one per variable.

    Raises
    ------
    CaseError
        User bounds on Δγ that leave (0, 90] deg.
    """
    e = case.entry
    lows, highs = [], []
    for name in settings.variables:
        if name in settings.bounds:
            low, high = settings.bounds[name]
            if name == "flight_path_angle" and not (e.flight_path_angle + low > 0
                                                    and e.flight_path_angle + high
                                                    <= math.pi / 2):
                raise CaseError(
                    "targeting.flight_path_angle_bounds",
                    [f"{math.degrees(low):g} deg", f"{math.degrees(high):g} deg"],
                    f"the corrected flight-path angle must stay in (0, 90] deg: with "
                    f"γ = {math.degrees(e.flight_path_angle):g} deg the bounds must lie in "
                    f"(-{math.degrees(e.flight_path_angle):g}, "
                    f"{90 - math.degrees(e.flight_path_angle):g}] deg")
        elif name == "speed":
            low, high = -DEFAULT_SPEED_FRACTION * e.speed, DEFAULT_SPEED_FRACTION * e.speed
        else:
            low, high = -DEFAULT_ANGLE_BOUND, DEFAULT_ANGLE_BOUND
            if name == "flight_path_angle":
                low = max(low, -0.9 * e.flight_path_angle)
                high = min(high, math.pi / 2 - e.flight_path_angle)
        unit = CORRECTION_UNIT * (e.speed if name == "speed" else 1.0)
        lows.append(low / unit)
        highs.append(high / unit)
    return np.array(lows), np.array(highs)


def _physical_correction(case, variables, y) -> dict:
    return {name: float(value) * CORRECTION_UNIT * (case.entry.speed if name == "speed" else 1.0)
            for name, value in zip(variables, np.ravel(y))}


def corrected_parameters(p: np.ndarray, correction: dict) -> np.ndarray:
    """The parameter vector with the physical entry corrections added.

    Parameters
    ----------
    p : ndarray
        Trajectory parameters (:data:`rvcomp.models.trajectory.TRAJECTORY_PARAMETERS`), SI.
    correction : dict
        Parameter name -> correction [rad or m/s].

    Returns
    -------
    ndarray
        A corrected copy of ``p``.
    """
    q = np.array(p, dtype=float, copy=True)
    for name, value in correction.items():
        q[parameter_index(name)] += value
    return q


@dataclass(frozen=True)
class SolverReport:
    """What IPOPT did: ``status``, ``iterations``, ``wall_time`` [s] of the solve."""

    status: str
    iterations: int
    wall_time: float
    success: bool

    def to_dict(self) -> dict:
        """``name``, ``status``, ``iterations``, ``wall_s`` [s] and ``success``, for JSON."""
        return {"name": "ipopt", "status": self.status, "iterations": self.iterations,
                "wall_s": self.wall_time, "success": self.success}


def _run_ipopt(solver, args: dict, where: str, hint: str):
    started = time.perf_counter()
    try:
        solution = solver(**args)
    except RuntimeError as exc:
        lines = [line for line in str(exc).strip().splitlines() if line.strip()]
        raise SolverError("ipopt", where, lines[-1] if lines else repr(exc), hint) from None
    wall = time.perf_counter() - started
    stats = solver.stats()
    status = str(stats.get("return_status", "unknown"))
    report = SolverReport(status, int(stats.get("iter_count", -1)), wall,
                          status in SUCCESS_STATUSES)
    if not report.success:
        raise SolverError("ipopt", where, f"{status} after {report.iterations} iterations",
                          hint)
    return solution, report


def _vector_dict(v) -> dict:
    return {"downrange": float(v[0]), "crossrange": float(v[1])}


@dataclass(frozen=True)
class CompensationResult:
    """The compensation of one misaligned entry (SI).

    Attributes
    ----------
    case : Case
    settings : TargetingSettings
    target : ndarray
        (downrange, crossrange) [m].
    miss : Miss
        The uncompensated miss: misaligned impact minus θ_0 = 0 impact of the
        uncorrected entry.
    closed_form : ClosedFormMiss or None
        The paper's prediction (zero-coning entries only).
    correction : dict
        Entry correction per variable [rad, m/s].
    corrected_impact : ndarray
        Where the corrected misaligned entry lands (independent re-simulation) [m].
    aim_offset : ndarray
        Impact of the corrected entry without misalignment minus the target [m].
    residual_miss : float
        |corrected_impact − target| [m].
    solver : SolverReport
    scaled_solution, multipliers : ndarray
        IPOPT's solution and constraint multipliers, for warm starts.
    """

    case: object
    settings: TargetingSettings
    target: np.ndarray
    miss: object
    closed_form: object
    correction: dict
    corrected_impact: np.ndarray
    aim_offset: np.ndarray
    residual_miss: float
    solver: SolverReport
    scaled_solution: np.ndarray = field(repr=False, default=None)
    multipliers: np.ndarray = field(repr=False, default=None)

    def to_dict(self) -> dict:
        """JSON-ready summary in SI (what ``rvcomp compensate --json`` prints)."""
        names = {"flight_path_angle": "flight_path_angle_rad", "heading": "heading_rad",
                 "speed": "speed_m_s"}
        cf = self.closed_form
        return {
            "case": self.case.name,
            "earth": self.settings.earth.model,
            "target_m": _vector_dict(self.target),
            "nominal_impact_m": _vector_dict(self.miss.nominal_impact),
            "miss_m": _vector_dict(self.miss.vector),
            "miss_definition": "impact of the misaligned entry minus that of the same entry "
                               "with theta0 = 0",
            "closed_form_miss_m": None if cf is None else _vector_dict(cf.vector),
            "closed_form": None if cf is None else {
                "eq27_cross_range_m": cf.magnitude,
                "dispersion_velocity_eq23_m_s": cf.dispersion_velocity,
                "deflection_altitude_eq30_m": cf.deflection_altitude,
                "deflection_direction_rad": cf.deflection_direction},
            "entry_correction": {names[k]: v for k, v in self.correction.items()},
            "aim_offset_m": _vector_dict(self.aim_offset),
            "corrected_impact_m": _vector_dict(self.corrected_impact),
            "residual_miss_m": self.residual_miss,
            "residual_measured_by": f"re-simulation ({self.settings.reference_integrator.method},"
                                    f" rtol {self.settings.reference_integrator.rtol:g})",
            "solver": self.solver.to_dict(),
        }


def compensate(case, settings: TargetingSettings | None = None, *,
               warm_start: CompensationResult | None = None) -> CompensationResult:
    """Find the smallest entry correction whose misaligned trajectory hits the target.

    Parameters
    ----------
    case : Case
        Vehicle, entry (with θ_0 and its plane) and atmosphere.
    settings : TargetingSettings, optional
        Default: the case's ``[targeting]`` section, or :class:`TargetingSettings`.
    warm_start : CompensationResult, optional
        A previous solution (of the same variables) to start IPOPT from.

    Returns
    -------
    CompensationResult

    Raises
    ------
    SolverError
        If IPOPT does not converge (an unreachable target, bounds that exclude
        every solution), giving IPOPT's status, or if the independent
        re-simulation misses by more than ``settings.residual_tolerance``.
    CaseError
        For bounds that would make the path climb.
    """
    settings = settings or case_targeting_settings(case)
    settings.validate()
    earth = settings.earth
    kind = parameters.atmosphere_kind(case.atmosphere)
    p = trajectory_parameters(case, earth, impact_altitude=settings.impact_altitude)
    uncompensated = miss(case, earth, settings.reference_integrator,
                         impact_altitude=settings.impact_altitude)
    target = (np.array(settings.target, dtype=float) if settings.target is not None
              else uncompensated.nominal_impact.copy())
    lbx, ubx = correction_bounds(case, settings)
    use_warm = warm_start is not None
    if use_warm and tuple(warm_start.correction) != settings.variables:
        raise CaseError("warm_start", tuple(warm_start.correction),
                        f"must be a solution for the same variables {settings.variables}")
    solver = compensation_solver(earth.model, kind, settings.integrator, settings.variables,
                                 use_warm)
    args = {"x0": np.clip(warm_start.scaled_solution, lbx, ubx) if use_warm
            else np.zeros(len(settings.variables)),
            "p": np.concatenate([p, target]), "lbx": lbx, "ubx": ubx, "lbg": 0.0, "ubg": 0.0}
    if use_warm:
        args["lam_g0"] = warm_start.multipliers
    bounds_text = ", ".join(
        f"{name} in [{lo * (case.entry.speed if name == 'speed' else 1) * CORRECTION_UNIT:.4g},"
        f" {hi * (case.entry.speed if name == 'speed' else 1) * CORRECTION_UNIT:.4g}] "
        f"{'m/s' if name == 'speed' else 'rad'}"
        for name, lo, hi in zip(settings.variables, lbx, ubx))
    solution, report = _run_ipopt(
        solver, args, f"compensate({case.name}) toward target ({target[0]:.6g}, "
                      f"{target[1]:.6g}) m",
        f"the target may be unreachable with corrections {bounds_text}; widen "
        "targeting.*_bounds, add 'speed' to targeting.vary, or move the target")
    y = np.asarray(solution["x"], dtype=float).ravel()
    correction = _physical_correction(case, settings.variables, y)
    corrected = corrected_parameters(p, correction)
    reference = impact_function(earth.model, kind, settings.reference_integrator)
    what = f"compensate({case.name}): re-simulation of the corrected entry"
    both = _call(reference.map(2), (np.column_stack([corrected, nominal_parameters(corrected)]),),
                 what)
    check_descent(both, what)
    impacts = np.asarray(both[0], dtype=float)
    corrected_impact, corrected_nominal = impacts[:, 0], impacts[:, 1]
    residual = float(np.hypot(*(corrected_impact - target)))
    if residual > settings.residual_tolerance:
        raise SolverError("ipopt", f"compensate({case.name})",
                          f"{report.status}, but the independent re-simulation of the corrected "
                          f"entry misses the target by {residual:.4g} m (tolerance "
                          f"{settings.residual_tolerance:g} m)",
                          "tighten the integrator tolerances (settings.integrator)")
    closed = closed_form_miss(case) if case.entry.motion == "zero-coning" else None
    return CompensationResult(
        case=case, settings=settings, target=target, miss=uncompensated, closed_form=closed,
        correction=correction, corrected_impact=corrected_impact,
        aim_offset=corrected_nominal - target, residual_miss=residual, solver=report,
        scaled_solution=y, multipliers=np.asarray(solution["lam_g"], dtype=float).ravel())


# --- robust compensation ---------------------------------------------------------------


def _stratified_uniform(rng, count: int) -> np.ndarray:
    """One Latin-hypercube column on (0, 1): one point per stratum, in random order."""
    return (rng.permutation(count) + rng.uniform(size=count)) / count


def sample_scenarios(case, robust: RobustSettings, count: int, seed: int,
                     earth: Earth = Earth(), impact_altitude: float = 0.0) -> dict:
    """Draw ``count`` scenarios of the uncertain plane, magnitude and roll rate.

    Latin-hypercube stratified, so that a small sample already averages well.

    Parameters
    ----------
    case : Case
        The nominal case; its θ_0, ψ_0 and p are the centres.
    robust : RobustSettings
        Distribution and spreads [rad, rad/s].
    count : int
        Number of scenarios.
    seed : int
        Seed of the draw.
    earth : Earth
        Earth model of the parameter vectors.
    impact_altitude : float
        Ground altitude at the target [m].

    Returns
    -------
    dict
        ``parameters`` (count, n_p) and the drawn ``misalignment_orientation``,
        ``angle_of_attack``, ``roll_rate`` (count,) [SI].
    """
    rng = np.random.default_rng(seed)
    base = trajectory_parameters(case, earth, impact_altitude=impact_altitude)
    e = case.entry
    drawn = {}
    for name, nominal, spread in (
            ("misalignment_orientation", e.misalignment_orientation, robust.orientation_spread),
            ("angle_of_attack", e.angle_of_attack, robust.angle_of_attack_spread),
            ("roll_rate", e.roll_rate, robust.roll_rate_spread)):
        u = _stratified_uniform(rng, count)
        if robust.distribution == "uniform":
            values = nominal + spread * (2.0 * u - 1.0)
        else:
            inverse = statistics.NormalDist().inv_cdf
            values = nominal + spread * np.array([inverse(x) for x in u])
        if name == "angle_of_attack":
            values = np.clip(values, 0.0, math.radians(89.0))
        drawn[name] = values
    parameters = np.repeat(base[None, :], count, axis=0)
    for name, values in drawn.items():
        parameters[:, parameter_index(name)] = values
    return {"parameters": parameters, **drawn}


@dataclass(frozen=True)
class StrategyStatistics:
    """Out-of-sample miss statistics of one strategy [m]."""

    rms_miss: float
    mean_miss: float
    max_miss: float
    mean_miss_vector: np.ndarray

    def to_dict(self) -> dict:
        """The statistics for JSON, keys suffixed with their unit (``rms_miss_m``)."""
        return {"rms_miss_m": self.rms_miss, "mean_miss_m": self.mean_miss,
                "max_miss_m": self.max_miss, "mean_miss_vector_m": _vector_dict(
                    self.mean_miss_vector)}


@dataclass(frozen=True)
class RobustCompensationResult:
    """Robust against deterministic compensation, compared out of sample (SI).

    Attributes
    ----------
    deterministic : CompensationResult
        The compensation for the nominal misalignment.
    correction : dict
        The robust entry correction [rad, m/s].
    samples, validation_samples : int
    statistics : dict
        ``"none"``, ``"deterministic"``, ``"robust"`` → :class:`StrategyStatistics`
        over the validation scenarios (drawn independently of the NLP's).
    in_sample_rms_miss : float
        The robust NLP's own root-mean-square miss [m].
    solver : SolverReport
    """

    deterministic: CompensationResult
    correction: dict
    samples: int
    validation_samples: int
    statistics: dict
    in_sample_rms_miss: float
    solver: SolverReport

    def to_dict(self) -> dict:
        """What ``rvcomp compensate --robust --json`` reports of the robust solve (SI)."""
        r = self.deterministic.settings.robust
        names = {"flight_path_angle": "flight_path_angle_rad", "heading": "heading_rad",
                 "speed": "speed_m_s"}
        return {
            "uncertainty": {"distribution": r.distribution,
                            "orientation_spread_rad": r.orientation_spread,
                            "angle_of_attack_spread_rad": r.angle_of_attack_spread,
                            "roll_rate_spread_rad_s": r.roll_rate_spread, "seed": r.seed},
            "samples": self.samples, "validation_samples": self.validation_samples,
            "entry_correction": {names[k]: v for k, v in self.correction.items()},
            "in_sample_rms_miss_m": self.in_sample_rms_miss,
            "out_of_sample": {k: v.to_dict() for k, v in self.statistics.items()},
            "solver": self.solver.to_dict(),
        }


def _statistics(impacts: np.ndarray, target: np.ndarray) -> StrategyStatistics:
    misses = impacts - target[:, None]
    distance = np.hypot(misses[0], misses[1])
    return StrategyStatistics(float(np.sqrt(np.mean(distance**2))), float(np.mean(distance)),
                              float(np.max(distance)), misses.mean(axis=1))


def robust_compensate(case, settings: TargetingSettings | None = None, *,
                      samples: int | None = None,
                      deterministic: CompensationResult | None = None,
                      workers: int = 2) -> RobustCompensationResult:
    """Minimise the expected squared miss over uncertain misalignment scenarios.

    One NLP over ``samples`` Latin-hypercube scenarios of
    ``settings.robust`` (the trajectories by ``Function.map(samples, "thread",
    workers)``), started from the deterministic compensation; then none,
    deterministic and robust compensation are compared on
    ``validation_samples`` scenarios drawn independently (seed + 1).

    Parameters
    ----------
    case : Case
        The nominal case.
    settings : TargetingSettings, optional
        Default: the case's ``[targeting]`` section.
    samples : int, optional
        Scenarios in the NLP; default ``settings.robust.samples``.
    deterministic : CompensationResult, optional
        The deterministic compensation, if already solved.
    workers : int
        Threads of the mapped trajectories.

    Returns
    -------
    RobustCompensationResult
        Corrections [rad, m/s] and out-of-sample miss statistics [m].

    Raises
    ------
    SolverError
        If IPOPT fails.
    """
    settings = settings or case_targeting_settings(case)
    settings.validate()
    robust = settings.robust
    samples = robust.samples if samples is None else samples
    if samples != robust.samples:
        robust = replace(robust, samples=samples)
        robust.validate("--robust")
        settings = replace(settings, robust=robust)
    deterministic = deterministic or compensate(case, settings)
    earth, kind = settings.earth, parameters.atmosphere_kind(case.atmosphere)
    inside = sample_scenarios(case, robust, samples, robust.seed, earth,
                              settings.impact_altitude)
    solver = robust_compensation_solver(earth.model, kind, settings.integrator,
                                        settings.variables, samples, workers)
    lbx, ubx = correction_bounds(case, settings)
    target = deterministic.target
    k = len(settings.variables)
    # Start from the deterministic compensation, with the lifted misses it gives.
    start = corrected_parameters(inside["parameters"].T, deterministic.correction)
    what = f"robust_compensate({case.name}) over {samples} scenarios"
    first = _call(mapped_impact_function(earth.model, kind, settings.integrator, samples,
                                         workers), (start,), what)
    start_misses = (np.asarray(first[0], dtype=float) - target[:, None]).ravel(order="F")
    unbounded = np.full(2 * samples, np.inf)
    solution, report = _run_ipopt(
        solver, {"x0": np.concatenate([deterministic.scaled_solution, start_misses]),
                 "p": np.concatenate([inside["parameters"].ravel(), target]),
                 "lbx": np.concatenate([lbx, -unbounded]),
                 "ubx": np.concatenate([ubx, unbounded]), "lbg": 0.0, "ubg": 0.0},
        what, "try more samples or wider bounds")
    x = np.asarray(solution["x"], dtype=float).ravel()
    y, lifted = x[:k], x[k:]
    correction = _physical_correction(case, settings.variables, y)
    in_sample = float(np.sqrt(np.sum(lifted**2) / samples))

    outside = sample_scenarios(case, robust, robust.validation_samples, robust.seed + 1, earth,
                               settings.impact_altitude)["parameters"]
    strategies = {"none": {}, "deterministic": deterministic.correction, "robust": correction}
    columns = np.column_stack([corrected_parameters(row, strategy)
                               for strategy in strategies.values() for row in outside])
    mapped = mapped_impact_function(earth.model, kind, settings.integrator, columns.shape[1],
                                    workers)
    what = f"robust_compensate({case.name}): out-of-sample re-simulation"
    out = _call(mapped, (columns,), what)
    check_descent(out, what)
    impacts = np.asarray(out[0], dtype=float)
    m = robust.validation_samples
    statistics_ = {name: _statistics(impacts[:, k * m:(k + 1) * m], target)
                   for k, name in enumerate(strategies)}
    return RobustCompensationResult(deterministic, correction, samples,
                                    robust.validation_samples, statistics_, in_sample, report)


# --- orientation sweep ------------------------------------------------------------------


@dataclass(frozen=True)
class OrientationSweep:
    """The miss as the misalignment plane turns (SI).

    Attributes
    ----------
    case : Case
    orientations : ndarray
        ψ_0 [rad].
    miss : ndarray, shape (N, 2)
        Simulated miss (downrange, crossrange) [m].
    closed_form : ndarray, shape (N, 2) or None
        The closed-form prediction (zero-coning entries).
    plane_independent_part : ndarray
        The mean of the miss over the plane [m]: the extra drag of the
        misaligned vehicle shortens the range whatever the plane.
    """

    case: object
    orientations: np.ndarray
    miss: np.ndarray
    closed_form: np.ndarray | None
    plane_independent_part: np.ndarray

    def closed_form_at(self, orientations) -> np.ndarray:
        """The closed-form miss (N, 2) [m] at any planes ψ_0 [rad], e.g. a fine grid to draw."""
        if self.closed_form is None:
            raise CaseError("entry.motion", self.case.entry.motion,
                            "the closed form is for 'zero-coning' entries")
        return np.array([closed_form_miss(self.case, psi).vector
                         for psi in np.atleast_1d(orientations)])

    def deflection_lead(self) -> float:
        """By how much the deflection leads the misalignment plane [rad], from the sweep.

        The first harmonic of the miss in ψ_0, mapped back to the cross plane
        (downrange × sin γ, crossrange), has a phase φ − ψ_0 that is the lead;
        the negative value means leading in the sense of decreasing ψ (the
        negative precession for p > 0).
        """
        gamma = self.case.entry.flight_path_angle
        cross_plane = self.miss[:, 0] * math.sin(gamma) + 1j * self.miss[:, 1]
        harmonic = np.mean(cross_plane * np.exp(-1j * self.orientations))
        return float(np.angle(harmonic))


def orientation_sweep(case, settings: TargetingSettings | None = None, points: int = 36,
                      workers: int = 2) -> OrientationSweep:
    """The miss for ``points`` misalignment planes evenly spread over 360 deg.

    The trajectories run as one ``Function.map(points, "thread", workers)`` call.

    Parameters
    ----------
    case : Case
        The case; its misalignment orientation is replaced.
    settings : TargetingSettings, optional
        Earth model, integrator and impact altitude; default the case's.
    points : int
        Number of planes, ≥ 4.
    workers : int
        Threads.

    Returns
    -------
    OrientationSweep
        The misses [m] per plane [rad], with the closed form for a
        ``"zero-coning"`` entry.
    """
    settings = settings or case_targeting_settings(case)
    if points < 4:
        raise CaseError("points", points, "must be at least 4")
    orientations = np.linspace(0.0, 2.0 * math.pi, points, endpoint=False)
    base = trajectory_parameters(case, settings.earth, impact_altitude=settings.impact_altitude)
    columns = np.repeat(base[:, None], points, axis=1)
    columns[parameter_index("misalignment_orientation")] = orientations
    mapped = mapped_miss_function(settings.earth.model, parameters.atmosphere_kind(case.atmosphere),
                                  settings.integrator, points, workers)
    out = _call(mapped, (columns,), f"orientation_sweep({case.name})")
    refuse_ascent(out[3], f"orientation_sweep({case.name})")
    misses = np.asarray(out[0], dtype=float).T
    closed = (np.array([closed_form_miss(case, psi).vector for psi in orientations])
              if case.entry.motion == "zero-coning" else None)
    return OrientationSweep(case, orientations, misses, closed, misses.mean(axis=0))
