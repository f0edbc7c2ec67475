"""Robust compensation: one correction for a misalignment known only in distribution.

See :mod:`rvcomp.targeting` for the formulation.
"""

from __future__ import annotations

import math
import statistics
from dataclasses import dataclass, replace

import casadi as ca
import numpy as np

from ..caching import built_once
from ..case.targeting import RobustSettings, TargetingSettings, case_targeting_settings
from ..models.earth import Earth
from ..models.integration import IntegratorSettings, call_cvodes
from ..models.structure import model_structure
from ..models.trajectory import (
    check_descent,
    mapped_impact_function,
    parameter_index,
    trajectory_parameters,
)
from ..results import ResultMixin
from ..units import as_si
from .compensation import (
    CompensationResult,
    EntryCorrection,
    SolverReport,
    compensate,
    corrected_parameters,
    correction_bounds,
    correction_matrix,
    correction_weights,
    ipopt_options,
    physical_correction,
    run_ipopt,
    vector_dict,
)

__all__ = ["ROBUST_REGULARISATION", "robust_compensation_solver", "sample_scenarios",
           "StrategyStatistics", "RobustCompensationResult", "robust_compensate"]

#: Regularisation of the robust objective [m² per (scaled unit)²]: picks the smallest of
#: equally good corrections (a flat direction exists when the speed may change too).
ROBUST_REGULARISATION = 1e-4


@built_once(maxsize=16)
def robust_compensation_solver(earth: str, atmosphere: str, settings: IntegratorSettings,
                               variables: tuple, samples: int, workers: int = 1) -> ca.Function:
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
    earth : {"flat", "spherical"} or TrajectoryStructure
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
        Threads of ``Function.map``: 1 (the default) maps serially; more threads
        were measured no faster on two cores (worker processes are the parallel path).

    Returns
    -------
    casadi.Function
        A ``casadi.nlpsol`` (IPOPT) solver.
    """
    mapped = mapped_impact_function(earth, atmosphere, settings, samples, workers)
    npar, k = mapped.size1_in(0), len(variables)
    flat = ca.MX.sym("scenarios", npar * samples)
    scenarios = ca.reshape(flat, npar, samples)
    target = ca.MX.sym("target", 2)
    y = ca.MX.sym("y", k)
    misses = ca.MX.sym("misses", 2 * samples)
    # The same physical correction for every scenario (they share the entry speed).
    step = ca.mtimes(correction_matrix(variables, scenarios[:, 0]), y)
    impacts = mapped(scenarios + ca.repmat(step, 1, samples))[0]
    simulated = ca.vec(impacts - ca.repmat(target, 1, samples))
    objective = (ca.sumsqr(misses) / samples
                 + ROBUST_REGULARISATION * ca.sum1(
                     correction_weights(variables, scenarios[:, 0]) * y**2))
    nlp = {"x": ca.vertcat(y, misses), "p": ca.vertcat(flat, target), "f": objective,
           "g": misses - simulated}
    return ca.nlpsol("robust_compensation", "ipopt", nlp, ipopt_options(False, 1e-5))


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
    impact_altitude = as_si(impact_altitude, "length", "impact_altitude")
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
                "max_miss_m": self.max_miss, "mean_miss_vector_m": vector_dict(
                    self.mean_miss_vector)}


@dataclass(frozen=True, repr=False)
class RobustCompensationResult(ResultMixin):
    """Robust against deterministic compensation, compared out of sample (SI).

    ``summary(units)`` is the robust section ``rvcomp compensate --robust``
    prints (:func:`rvcomp.reports.targeting.robust_report`).

    Attributes
    ----------
    deterministic : CompensationResult
        The compensation for the nominal misalignment.
    correction : EntryCorrection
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

    _repr_fields = ("samples", "validation_samples", "in_sample_rms_miss")

    def __post_init__(self):
        object.__setattr__(self, "correction", EntryCorrection.of(self.correction))

    def __repr__(self) -> str:
        rms = {name: f"{stats.rms_miss:.4g}" for name, stats in self.statistics.items()}
        return (f"{ResultMixin.__repr__(self)[:-1]}, out_of_sample_rms_miss_m={rms}, "
                f"solver={self.solver.status!r})")

    def _case_for_units(self):
        return self.deterministic.case

    def _report(self, units) -> str:
        from ..reports.targeting import robust_report

        return robust_report(self, units)

    def to_dict(self) -> dict:
        """What ``rvcomp compensate --robust --json`` reports of the robust solve (SI)."""
        r = self.deterministic.settings.robust
        return {
            "uncertainty": {"distribution": r.distribution,
                            "orientation_spread_rad": r.orientation_spread,
                            "angle_of_attack_spread_rad": r.angle_of_attack_spread,
                            "roll_rate_spread_rad_s": r.roll_rate_spread, "seed": r.seed},
            "samples": self.samples, "validation_samples": self.validation_samples,
            "entry_correction": self.correction.to_dict(),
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
                      workers: int = 1) -> RobustCompensationResult:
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
        Threads of ``Function.map``: 1 (the default) maps serially; more threads
        were measured no faster on two cores (worker processes are the parallel path).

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
    # The Earth with the ground frame the deterministic compensation measured in (wgs84).
    earth = deterministic.earth or settings.earth
    structure = model_structure(case, earth)
    inside = sample_scenarios(case, robust, samples, robust.seed, earth,
                              settings.impact_altitude)
    solver = robust_compensation_solver(structure, None, settings.integrator,
                                        settings.variables, samples, workers)
    lbx, ubx = correction_bounds(case, settings)
    target = deterministic.target
    k = len(settings.variables)
    # Start from the deterministic compensation, with the lifted misses it gives.
    start = corrected_parameters(inside["parameters"].T, deterministic.correction)
    what = f"robust_compensate({case.name}) over {samples} scenarios"
    first = call_cvodes(mapped_impact_function(structure, None, settings.integrator, samples,
                                               workers), (start,), what)
    start_misses = (np.asarray(first[0], dtype=float) - target[:, None]).ravel(order="F")
    unbounded = np.full(2 * samples, np.inf)
    solution, report = run_ipopt(
        solver, {"x0": np.concatenate([deterministic.scaled_solution, start_misses]),
                 "p": np.concatenate([inside["parameters"].ravel(), target]),
                 "lbx": np.concatenate([lbx, -unbounded]),
                 "ubx": np.concatenate([ubx, unbounded]), "lbg": 0.0, "ubg": 0.0},
        what, "try more samples or wider bounds")
    x = np.asarray(solution["x"], dtype=float).ravel()
    y, lifted = x[:k], x[k:]
    correction = physical_correction(case, settings.variables, y)
    in_sample = float(np.sqrt(np.sum(lifted**2) / samples))

    outside = sample_scenarios(case, robust, robust.validation_samples, robust.seed + 1, earth,
                               settings.impact_altitude)["parameters"]
    strategies = {"none": {}, "deterministic": deterministic.correction, "robust": correction}
    columns = np.column_stack([corrected_parameters(row, strategy)
                               for strategy in strategies.values() for row in outside])
    mapped = mapped_impact_function(structure, None, settings.integrator, columns.shape[1],
                                    workers)
    what = f"robust_compensate({case.name}): out-of-sample re-simulation"
    out = call_cvodes(mapped, (columns,), what)
    check_descent(out, what)
    impacts = np.asarray(out[0], dtype=float)
    m = robust.validation_samples
    statistics_ = {name: _statistics(impacts[:, k * m:(k + 1) * m], target)
                   for k, name in enumerate(strategies)}
    return RobustCompensationResult(deterministic, correction, samples,
                                    robust.validation_samples, statistics_, in_sample, report)


# --- orientation sweep ------------------------------------------------------------------
