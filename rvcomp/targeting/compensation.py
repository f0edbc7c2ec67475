"""The deterministic compensation NLP: the smallest entry correction that hits the target.

See :mod:`rvcomp.targeting` for the formulation. On the WGS-84 Earth the
correction is of the entry flight-path angle and azimuth (the ``heading``
parameter), the impacts are measured in the ground frame at the target
(:func:`~rvcomp.simulation.trajectory.resolve_ground_frame`: east-north at the
target, downrange along the nominal ground track at impact), and the result
also gives the impacts' geodetic latitude and longitude.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from ..caching import built_once
from ..case.targeting import (
    DEFAULT_ANGLE_BOUND,
    DEFAULT_SPEED_FRACTION,
    TargetingSettings,
    case_targeting_settings,
)
from ..errors import CaseError, SolverError
from ..models.integration import IntegratorSettings, call_cvodes
from ..models.sensitivities import shared_sensitivity_impact
from ..models.structure import as_structure, model_structure
from ..models.trajectory import (
    check_descent,
    impact_function,
    nominal_parameters,
    parameter_index,
    trajectory_model,
    trajectory_parameters,
)
from ..results import GroundOffset, ResultMixin
from ..simulation import warn_on_approximations
from ..simulation.trajectory import miss, resolve_ground_frame
from ..theory.ground_miss import closed_form_miss

__all__ = ["CORRECTION_UNIT", "SUCCESS_STATUSES", "compensation_solver", "correction_bounds",
           "corrected_parameters", "SolverReport", "EntryCorrection",
           "CompensationResult", "compensate",
           "correction_matrix", "correction_weights", "ipopt_options", "run_ipopt",
           "physical_correction", "vector_dict", "geodetic_dict"]

#: One unit of a scaled correction variable: 1 mrad for the angles, 1e-3 u_0 for the speed.
CORRECTION_UNIT = 1e-3

#: IPOPT statuses taken as a solution.
SUCCESS_STATUSES = ("Solve_Succeeded", "Solved_To_Acceptable_Level")


def correction_matrix(variables: tuple, p):
    """Physical correction per unit scaled variable: p_corrected = p + M y (works on MX/DM).

    Parameters
    ----------
    variables : tuple of str
        Corrected entry variables, from :data:`CORRECTION_VARIABLES`.
    p : casadi.MX or casadi.DM
        Trajectory parameters (the entry speed scales a speed correction), SI.

    Returns
    -------
    casadi.MX or casadi.DM
        M, shape (len(p), len(variables)) [rad or m/s per unit].
    """
    columns = []
    for name in variables:
        column = [0.0] * p.shape[0]
        column[parameter_index(name)] = 1.0
        unit = CORRECTION_UNIT * (p[parameter_index("speed")] if name == "speed" else 1.0)
        columns.append(ca.DM(column) * unit)
    return ca.horzcat(*columns)


def correction_weights(variables: tuple, p):
    """Weights of the squared scaled corrections: |Δv|²/u_0² = Δγ² + cos²γ Δχ² + (Δu/u_0)².

    Parameters
    ----------
    variables : tuple of str
        Corrected entry variables.
    p : casadi.MX or casadi.DM
        Trajectory parameters (γ weighs a heading change), SI.

    Returns
    -------
    casadi.MX or casadi.DM
        One weight [-] per variable.
    """
    gamma = p[parameter_index("flight_path_angle")]
    return ca.vertcat(*[ca.cos(gamma)**2 if name == "heading" else 1 for name in variables])


def ipopt_options(warm_start: bool, tol: float) -> dict:
    """IPOPT options of the compensation NLPs.

    Parameters
    ----------
    warm_start : bool
        Options for a start near the solution.
    tol : float
        IPOPT's ``tol`` [-].

    Returns
    -------
    dict
        Options for ``casadi.nlpsol(..., "ipopt", ...)``.

    Notes
    -----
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


def compensation_solver(earth, atmosphere: str | None, settings: IntegratorSettings,
                        variables: tuple, warm_start: bool = False) -> ca.Function:
    """The deterministic compensation NLP of a structure, built once and cached.

    Decision variables: the scaled corrections of ``variables``
    (:data:`CORRECTION_UNIT`). NLP parameters: the trajectory parameter vector
    followed by the target (downrange, crossrange) [m]. Objective: the
    weighted squared correction (:func:`correction_weights`). Constraints:
    the misaligned impact minus the target [m], equal to zero.

    Parameters
    ----------
    earth : {"flat", "spherical"} or TrajectoryStructure
        Earth model, or a whole model structure
        (:func:`~rvcomp.models.structure.model_structure`).
    atmosphere : {"us76", "exponential"} or None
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
    # One solver per structure, however it is named ("flat" and "us76", or the structure).
    return _compensation_solver(as_structure(earth, atmosphere), settings, tuple(variables),
                                warm_start)


@built_once(maxsize=32)
def _compensation_solver(structure, settings: IntegratorSettings, variables: tuple,
                         warm_start: bool) -> ca.Function:
    if structure.is_plain:
        # Each evaluation of the constraints also computes their Jacobian, in one CVODES
        # pass: IPOPT's jac_g, which follows at the same point, then costs no integration.
        impact = shared_sensitivity_impact(structure.earth, structure.atmosphere, settings,
                                           variables)
    else:
        # The real Earth, tables or wind: CasADi's sensitivities of the impact Function.
        full = impact_function(structure, None, settings)
        p_full = ca.MX.sym("p", full.size1_in(0))
        impact = ca.Function("impact_point", [p_full], [full(p=p_full)["impact"]])
    p = ca.MX.sym("p", impact.size1_in(0))
    target = ca.MX.sym("target", 2)
    y = ca.MX.sym("y", len(variables))
    corrected = p + ca.mtimes(correction_matrix(variables, p), y)
    objective = ca.sum1(correction_weights(variables, p) * y**2)
    nlp = {"x": y, "p": ca.vertcat(p, target), "f": objective,
           "g": impact(corrected) - target}
    return ca.nlpsol("compensation", "ipopt", nlp, ipopt_options(warm_start, 1e-5))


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


def physical_correction(case, variables, y) -> dict:
    """The physical entry correction of the scaled NLP variables ``y``.

    Parameters
    ----------
    case : Case
        The entry (its speed scales a speed correction).
    variables : tuple of str
        The corrected variables, in the order of ``y``.
    y : array_like
        Scaled corrections (:data:`CORRECTION_UNIT`).

    Returns
    -------
    dict
        Variable -> correction [rad or m/s].
    """
    return {name: float(value) * CORRECTION_UNIT * (case.entry.speed if name == "speed" else 1.0)
            for name, value in zip(variables, np.ravel(y), strict=True)}


def corrected_parameters(p: np.ndarray, correction: dict) -> np.ndarray:
    """The parameter vector with the physical entry corrections added.

    Parameters
    ----------
    p : ndarray
        Trajectory parameters (:func:`rvcomp.models.structure.parameter_names`), SI.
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


@dataclass(frozen=True, repr=False)
class SolverReport(ResultMixin):
    """What IPOPT did: ``status``, ``iterations``, ``wall_time`` [s] of the solve, ``success``."""

    status: str
    iterations: int
    wall_time: float
    success: bool

    def _report(self, units) -> str:
        return f"{self.status} in {self.iterations} iterations, {self.wall_time:.3f} s"

    def _case_for_units(self):
        return None

    def to_dict(self) -> dict:
        """``name``, ``status``, ``iterations``, ``wall_s`` [s] and ``success``, for JSON."""
        return {"name": "ipopt", "status": self.status, "iterations": self.iterations,
                "wall_s": self.wall_time, "success": self.success}


def run_ipopt(solver, args: dict, where: str, hint: str):
    """Solve an NLP with IPOPT; raise a SolverError unless it converged.

    Parameters
    ----------
    solver : casadi.Function
        A ``casadi.nlpsol`` IPOPT solver.
    args : dict
        Its inputs (``x0``, ``p``, ``lbx``, ...).
    where : str
        What is being solved, for the message.
    hint : str
        What the user can do if it fails.

    Returns
    -------
    solution : dict
        The solver's outputs.
    report : SolverReport
        Status, iterations and wall time.

    Raises
    ------
    SolverError
        IPOPT failed or did not converge.
    """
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


#: The JSON key suffix of each corrected variable's unit.
_CORRECTION_KEYS = {"flight_path_angle": "flight_path_angle_rad", "heading": "heading_rad",
                    "speed": "speed_m_s"}


@dataclass(frozen=True)
class EntryCorrection:
    """The entry correction of a compensation, one field per variable (SI).

    A variable the compensation may not change is None. It also reads as the
    mapping it replaces (``correction["heading"]``, ``.items()``,
    ``.get(name, 0.0)``, iteration over the corrected variables in their order).

    Attributes
    ----------
    flight_path_angle : float or None
        Δγ [rad], positive steeper.
    heading : float or None
        Δχ [rad], positive to the right (wgs84: of the azimuth).
    speed : float or None
        Δu_0 [m/s].
    variables : tuple of str
        The corrected variables, in the order of the NLP.
    """

    flight_path_angle: float | None = None
    heading: float | None = None
    speed: float | None = None
    variables: tuple = ()

    @classmethod
    def of(cls, correction) -> EntryCorrection:
        """An EntryCorrection of a ``{variable: value}`` mapping (one stays itself)."""
        if isinstance(correction, EntryCorrection):
            return correction
        unknown = set(correction) - set(_CORRECTION_KEYS)
        if unknown:
            raise ValueError(f"unknown corrected variables {sorted(unknown)}; "
                             f"known: {', '.join(_CORRECTION_KEYS)}")
        return cls(**{name: float(value) for name, value in correction.items()},
                   variables=tuple(correction))

    def __repr__(self) -> str:
        shown = ", ".join(f"{name}={value:.6g}" for name, value in self.items())
        return f"EntryCorrection({shown})"

    def items(self):
        """(variable, correction) pairs of the corrected variables, in order."""
        return [(name, getattr(self, name)) for name in self.variables]

    def keys(self):
        """The corrected variables, in order."""
        return list(self.variables)

    def values(self):
        """The corrections [rad or m/s], in the order of :meth:`keys`."""
        return [getattr(self, name) for name in self.variables]

    def get(self, name: str, default=None):
        """The correction of ``name``, or ``default`` if it is not corrected.

        Parameters
        ----------
        name : str
            ``"flight_path_angle"``, ``"heading"`` or ``"speed"``.
        default : object
            What an uncorrected variable gives.
        """
        return getattr(self, name) if name in self.variables else default

    def __getitem__(self, name: str) -> float:
        if name not in self.variables:
            raise KeyError(name)
        return getattr(self, name)

    def __iter__(self):
        return iter(self.variables)

    def __len__(self) -> int:
        return len(self.variables)

    def __contains__(self, name) -> bool:
        return name in self.variables

    def to_dict(self) -> dict:
        """``{"flight_path_angle_rad": .., "heading_rad": .., "speed_m_s": ..}``, corrected only."""
        return {_CORRECTION_KEYS[name]: value for name, value in self.items()}


def vector_dict(v) -> dict:
    """``{"downrange": v[0], "crossrange": v[1]}`` as floats [m], for JSON."""
    return {"downrange": float(v[0]), "crossrange": float(v[1])}


def geodetic_dict(point) -> dict:
    """``{"latitude_deg": ..., "longitude_deg": ...}`` of (φ, λ) [rad], for JSON."""
    return {"latitude_deg": math.degrees(float(point[0])),
            "longitude_deg": math.degrees(float(point[1]))}


@dataclass(frozen=True, repr=False)
class CompensationResult(ResultMixin):
    """The compensation of one misaligned entry (SI).

    ``summary(units)`` is what ``rvcomp compensate`` prints
    (:func:`rvcomp.reports.targeting.compensation_report`), ``to_dict()``
    its ``--json`` (SI).

    Attributes
    ----------
    case : Case
    settings : TargetingSettings
    target : GroundOffset
        (downrange, crossrange) [m] (wgs84: in the ground frame at the
        target, so (0, 0) for a geodetic target).
    miss : Miss
        The uncompensated miss: misaligned impact minus θ_0 = 0 impact of the
        uncorrected entry.
    closed_form : ClosedFormMiss or None
        The paper's prediction (zero-coning entries only; with Mach tables,
        the coefficients at the deflection altitude).
    correction : EntryCorrection
        Entry correction per variable [rad, m/s].
    corrected_impact : GroundOffset
        Where the corrected misaligned entry lands (independent re-simulation) [m].
    aim_offset : GroundOffset
        Impact of the corrected entry without misalignment minus the target [m].
    residual_miss : float
        |corrected_impact − target| [m].
    solver : SolverReport
    scaled_solution, multipliers : ndarray
        IPOPT's solution and constraint multipliers, for warm starts.
    earth : Earth or None
        wgs84: the Earth with the ground frame the impacts are measured in.
    target_geodetic, corrected_impact_geodetic : ndarray or None
        wgs84: (latitude, longitude) [rad] of the target and of the
        corrected impact.
    mach : dict or None
        Mach numbers of the corrected misaligned trajectory, ``entry`` and
        ``impact`` [-] (cases with Mach tables or on wgs84, when the
        atmosphere has a temperature).
    wind_shift : GroundOffset or None
        The wind's shift of the nominal impact, (downrange, crossrange) [m]:
        the θ_0 = 0 impact of the uncorrected entry minus the same without
        wind (cases with a ``[wind]``).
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
    earth: object = None
    target_geodetic: np.ndarray | None = None
    corrected_impact_geodetic: np.ndarray | None = None
    mach: dict | None = None
    wind_shift: GroundOffset | None = None

    _repr_fields = ("target", "aim_offset", "residual_miss")

    def __post_init__(self):
        # The computation hands over arrays and a dict; the result holds named forms.
        for name in ("target", "corrected_impact", "aim_offset", "wind_shift"):
            object.__setattr__(self, name, GroundOffset.of(getattr(self, name)))
        object.__setattr__(self, "correction", EntryCorrection.of(self.correction))

    def __repr__(self) -> str:
        head = ResultMixin.__repr__(self)[:-1]
        return (f"{head}, miss={GroundOffset.of(self.miss.vector)!r}, "
                f"solver={self.solver.status!r}, case={self.case.name!r})")

    def _report(self, units) -> str:
        from ..reports.targeting import compensation_report

        return compensation_report(self, units)

    def to_dict(self) -> dict:
        """JSON-ready summary in SI (what ``rvcomp compensate --json`` prints)."""
        cf = self.closed_form
        data = {
            "case": self.case.name,
            "earth": self.settings.earth.model,
            "target_m": vector_dict(self.target),
            "nominal_impact_m": vector_dict(self.miss.nominal_impact),
            "miss_m": vector_dict(self.miss.vector),
            "miss_definition": "impact of the misaligned entry minus that of the same entry "
                               "with theta0 = 0",
            "closed_form_miss_m": None if cf is None else vector_dict(cf.vector),
            "closed_form": None if cf is None else cf.to_dict(),
            "entry_correction": self.correction.to_dict(),
            "aim_offset_m": vector_dict(self.aim_offset),
            "corrected_impact_m": vector_dict(self.corrected_impact),
            "residual_miss_m": self.residual_miss,
            "residual_measured_by": f"re-simulation ({self.settings.reference_integrator.method},"
                                    f" rtol {self.settings.reference_integrator.rtol:g})",
            "solver": self.solver.to_dict(),
        }
        if self.earth is not None and self.earth.model == "wgs84":
            frame = self.earth.frame
            data.update({
                "gravity": self.earth.gravity, "earth_rotation": self.earth.rotation,
                "target": geodetic_dict(self.target_geodetic),
                "nominal_impact": geodetic_dict(self.miss.nominal_impact_geodetic),
                "impact": geodetic_dict(self.miss.impact_geodetic),
                "corrected_impact": geodetic_dict(self.corrected_impact_geodetic),
                "ground_frame": {**geodetic_dict((frame.latitude, frame.longitude)),
                                 "downrange_azimuth_deg": math.degrees(frame.azimuth)},
                "miss_frame": "east-north plane at the target, downrange along the nominal "
                              "trajectory's Earth-relative ground track at impact, crossrange "
                              "to its right",
            })
        if self.mach is not None:
            data["mach"] = dict(self.mach)
        if self.wind_shift is not None:
            data["wind_shift_m"] = vector_dict(self.wind_shift)
        return data


def _air_mach(case, structure, p, state, altitude: float) -> float:
    """The Mach number of a physical state at ``altitude`` [m] (NaN without a temperature)."""
    if not case.atmosphere.has_temperature:
        return math.nan
    model = trajectory_model(structure)
    airspeed = float(np.linalg.norm(np.asarray(model.air_velocity(state, p, altitude))))
    return airspeed / float(case.atmosphere.speed_of_sound(altitude))


def _mach_numbers(case, structure, p, final_state, impact_altitude) -> dict | None:
    """Entry and impact Mach numbers of a trajectory, for cases where Mach matters."""
    if (structure.tables is None and structure.earth != "wgs84") \
            or not case.atmosphere.has_temperature:
        return None
    entry = np.asarray(trajectory_model(structure).entry_state(p), dtype=float).ravel()
    return {"entry": _air_mach(case, structure, p, entry, case.entry.altitude),
            "impact": _air_mach(case, structure, p, final_state, impact_altitude)}


def _wind_shift(structure, p, nominal_impact, settings: TargetingSettings, what: str):
    """The nominal impact with the case's wind minus that without it [m]."""
    if structure.wind is None:
        return None
    calm = nominal_parameters(p)
    calm[parameter_index("wind_scale", structure)] = 0.0
    reference = impact_function(structure, settings=settings.reference_integrator)
    out = call_cvodes(reference, (calm,), what)
    check_descent(out, what)
    return np.asarray(nominal_impact, dtype=float) - np.asarray(out[0], dtype=float).ravel()


def compensate(case, settings: TargetingSettings | None = None, *,
               warm_start: CompensationResult | None = None) -> CompensationResult:
    """Find the smallest entry correction whose misaligned trajectory hits the target.

    Parameters
    ----------
    case : Case
        Vehicle, entry (with θ_0 and its plane) and atmosphere (and the
        case's Mach tables and wind).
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
    # The same warnings as simulate: the closed form printed beside the exact miss relies on
    # the paper's approximations.
    warn_on_approximations(case)
    earth = resolve_ground_frame(case, settings.earth, settings.reference_integrator,
                                 impact_altitude=settings.impact_altitude,
                                 target=settings.target_geodetic)
    structure = model_structure(case, earth)
    p = trajectory_parameters(case, earth, impact_altitude=settings.impact_altitude)
    uncompensated = miss(case, earth, settings.reference_integrator,
                         impact_altitude=settings.impact_altitude)
    if settings.target is not None:
        target = np.array(settings.target, dtype=float)
    elif settings.target_geodetic is not None:
        target = np.zeros(2)  # the ground frame's origin
    else:
        target = uncompensated.nominal_impact.copy()
    lbx, ubx = correction_bounds(case, settings)
    use_warm = warm_start is not None
    if use_warm and tuple(warm_start.correction) != settings.variables:
        raise CaseError("warm_start", tuple(warm_start.correction),
                        f"must be a solution for the same variables {settings.variables}")
    solver = compensation_solver(structure, None, settings.integrator, settings.variables,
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
        for name, lo, hi in zip(settings.variables, lbx, ubx, strict=True))
    solution, report = run_ipopt(
        solver, args, f"compensate({case.name}) toward target ({target[0]:.6g}, "
                      f"{target[1]:.6g}) m",
        f"the target may be unreachable with corrections {bounds_text}; widen "
        "targeting.*_bounds, add 'speed' to targeting.vary, or move the target")
    y = np.asarray(solution["x"], dtype=float).ravel()
    correction = physical_correction(case, settings.variables, y)
    corrected = corrected_parameters(p, correction)
    reference = impact_function(structure, settings=settings.reference_integrator)
    what = f"compensate({case.name}): re-simulation of the corrected entry"
    both = call_cvodes(reference.map(2),
                       (np.column_stack([corrected, nominal_parameters(corrected)]),), what)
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
    wgs84 = structure.earth == "wgs84"
    final_state = np.asarray(both[5], dtype=float)[:, 0]
    return CompensationResult(
        case=case, settings=settings, target=target, miss=uncompensated, closed_form=closed,
        correction=correction, corrected_impact=corrected_impact,
        aim_offset=corrected_nominal - target, residual_miss=residual, solver=report,
        scaled_solution=y, multipliers=np.asarray(solution["lam_g"], dtype=float).ravel(),
        earth=earth if wgs84 else None,
        target_geodetic=(np.array([earth.frame.latitude, earth.frame.longitude]) if wgs84
                         else None),
        corrected_impact_geodetic=np.asarray(both[6], dtype=float)[:, 0] if wgs84 else None,
        mach=_mach_numbers(case, structure, corrected, final_state, settings.impact_altitude),
        wind_shift=_wind_shift(structure, p, uncompensated.nominal_impact, settings,
                               f"compensate({case.name}): the nominal impact without wind"))


# --- robust compensation ---------------------------------------------------------------
