"""Monte Carlo to impact: sampled entries, with and without targeting compensation.

The samples of the case's ``[uncertainty]`` section
(:func:`rvcomp.studies.sampling.draw_samples`) are integrated to impact with
the 3-D trajectory of :mod:`rvcomp.models.trajectory`, chunk by chunk
(:func:`rvcomp.studies.runner.run_chunks`), three times each: as aimed, with
the deterministic compensation of each vehicle's own misalignment, and with
the fixed compensation of the nominal vehicle (:func:`rvcomp.targeting.compensate`).
"""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass, field, replace

import casadi as ca
import numpy as np

from .. import simulation
from ..caching import built_once
from ..case import Case
from ..case.fields import apply_values
from ..case.targeting import case_targeting_settings
from ..case.uncertainty import Uncertainty
from ..errors import CaseError, SolverError
from ..models import trajectory
from ..models.integration import (
    DEFAULT_INTEGRATOR,
    IMPACT_INTEGRATOR,
    IntegratorSettings,
    cvodes_error,
)
from ..models.sensitivities import impact_sensitivity_function
from ..results import ResultMixin
from ..simulation.trajectory import resolve_ground_frame
from ..targeting.compensation import compensate
from .batch import impact_batch
from .columns import parameter_matrix
from .runner import _ForkedCall, _forks, run_study
from .sampling import sample_source
from .statistics import streamed_impact_statistics

__all__ = ["KNOWN_MISALIGNMENT", "CORRECTION_PARAMETERS", "DEFAULT_MAX_RESIDUAL",
           "IMPACT_SETS", "MonteCarloStudy", "monte_carlo_study", "monte_carlo_integrator",
           "jacobian_integrator",
           "monte_carlo", "warn_like_simulate", "MonteCarloResult"]

#: The fields a targeting model knows for each vehicle when it compensates deterministically.
KNOWN_MISALIGNMENT = ("entry.angle_of_attack", "entry.misalignment_orientation")

#: Trajectory parameters of the entry correction: flight-path angle and heading at entry.
CORRECTION_PARAMETERS = ("flight_path_angle", "heading")


@built_once(maxsize=16)
def _impact_jacobian_function(structure, settings):
    """``(p, Δ) -> (impact, ∂impact/∂Δ)``, Δ = (Δγ, Δχ) added to the entry angles of ``p``.

    The Jacobian of the impact point itself, by CVODES forward sensitivities
    (``settings`` must be a CVODES method: DOP853 has none). For a plain
    structure it is one augmented CVODES pass with the two corrected entry
    angles as directions (:func:`rvcomp.models.sensitivities.impact_sensitivity_function`);
    with tables or a wind, CasADi's Jacobian of the impact Function.
    :func:`rvcomp.models.trajectory.miss_jacobian_function` differentiates the
    *miss* (misaligned minus θ_0 = 0 impact) instead, which leaves out the
    nominal path's own dependence on the entry angles: the part the aim
    equations need.
    """
    count = len(structure.parameter_names)
    selector = np.zeros((count, len(CORRECTION_PARAMETERS)))
    for j, name in enumerate(CORRECTION_PARAMETERS):
        selector[trajectory.parameter_index(name), j] = 1.0
    p = ca.MX.sym("p", count)
    delta = ca.MX.sym("delta", len(CORRECTION_PARAMETERS))
    corrected = p + ca.mtimes(ca.DM(selector), delta)
    if structure.is_plain:
        sensitivity = impact_sensitivity_function(structure.earth, structure.atmosphere,
                                                  settings, len(CORRECTION_PARAMETERS))
        point, jacobian = sensitivity(corrected, ca.DM(selector))
    else:
        point = trajectory.impact_function(structure, None, settings)(p=corrected)["impact"]
        jacobian = ca.jacobian(point, delta)
    return ca.Function("impact_jacobian", [p, delta], [point, jacobian],
                       ["p", "delta"], ["impact", "jacobian"])


def jacobian_integrator(settings: IntegratorSettings) -> IntegratorSettings:
    """The CVODES settings of the aim Jacobian J_f: ``settings``, or the default for DOP853.

    DOP853 has no sensitivities, so with the Monte Carlo's DOP853 impacts
    (:func:`monte_carlo_integrator`) J_f comes from
    :data:`~rvcomp.models.integration.DEFAULT_INTEGRATOR` (CVODES Adams). The
    chord-Newton steps need J_f only to converge, not to be exact: the
    residual they leave is the DOP853 impact's.

    Parameters
    ----------
    settings : IntegratorSettings
        The Monte Carlo's impact settings.

    Returns
    -------
    IntegratorSettings
    """
    return DEFAULT_INTEGRATOR if settings.method == "dop853" else settings


def _correction_rows() -> list[int]:
    return [trajectory.parameter_index(name) for name in CORRECTION_PARAMETERS]


@dataclass(frozen=True)
class MonteCarloStudy:
    """Impact points of sampled entries, with and without compensation (picklable).

    For each sample (a row of study fields) it computes, with the 3-D
    trajectory of :mod:`rvcomp.models.trajectory` integrated to impact by CVODES:

    * the uncompensated impact: the sample's entry as aimed for the nominal case;
    * the deterministically compensated impact: the entry flight-path angle
      and heading corrected so that a vehicle with the sample's known θ_0 and
      misalignment plane (and otherwise the nominal case) lands on the
      target, applied to the sample's true entry;
    * the impact with the fixed compensation Δ_f a targeting model would
      apply for the case's nominal θ_0 and plane.

    Every impact is relative to the target: where the nominal case lands with
    θ_0 = 0, unless the case's ``[targeting]`` section gives one. Δ_f is the
    solution of the compensation NLP of :func:`rvcomp.targeting.compensate`
    for the nominal case. The aim equations (impact = target, two equations
    in Δγ, Δχ) are that NLP's equality constraints; with two unknowns they
    have one solution, found here for a whole chunk at once by chord-Newton
    steps Δ ← Δ − J_f⁻¹ (impact(Δ) − target) from Δ_f, J_f the exact
    Jacobian (CVODES forward sensitivities) of the impact with respect to
    (γ, χ) at the nominal entry corrected by Δ_f. A sample's correction
    differs from Δ_f only by the effect of its own θ_0 and plane, however far
    the target lies from the nominal impact. Each step is one mapped
    integration; ``iterations`` = 2 leaves a residual under a millimetre up to
    θ_0 ≈ 45 deg (the ``aim_residual_m`` column reports it per sample). On
    much longer paths the residual is bounded by the integrator instead: a
    few millimetres with :func:`monte_carlo_integrator` aimed 150 km beyond
    the paper case's nominal impact (1e-9 tolerances bring it under 1 mm).

    Parameters
    ----------
    case : Case
        The nominal case; rows override its fields.
    earth : rvcomp.models.earth.Earth
        Earth model.
    settings : rvcomp.models.integration.IntegratorSettings
        CVODES settings of every impact.
    target : tuple of float
        (downrange, crossrange) of the target [m].
    aim_inverse : tuple of tuple
        J_f⁻¹ [rad/m], 2×2.
    fixed_correction : tuple of float
        Δ_f = (Δγ, Δχ) [rad].
    iterations : int
        Chord-Newton steps of each sample's compensation.
    impact_altitude : float
        Ground altitude at the target [m].
    """

    case: Case
    earth: object
    settings: object
    target: tuple
    aim_inverse: tuple
    fixed_correction: tuple
    iterations: int = 2
    impact_altitude: float = 0.0

    @property
    def label(self) -> str:
        """Short name of the study kind, ``"monte-carlo"``."""
        return "monte-carlo"

    def fingerprint(self) -> str:
        """Text that identifies what the study computes (case, Earth, integrator, target, ...).

        Part of :func:`rvcomp.studies.runner.study_fingerprint`, so that
        resumed chunks come from the same study.
        """
        return (f"monte-carlo:{self.case!r}:{self.earth!r}:{self.settings!r}:"
                f"{self.iterations}:{self.target!r}:{self.impact_altitude!r}:"
                f"{self.fixed_correction!r}")

    def _impacts(self, params: np.ndarray, threads: int, labels) -> np.ndarray:
        """Impact points relative to the target (2, N) of parameter columns, one mapped call."""
        function = trajectory.impact_function(trajectory.model_structure(self.case, self.earth),
                                              None, self.settings)
        impact = impact_batch(function, params, threads, labels, "Monte Carlo to impact")
        return impact - np.asarray(self.target)[:, None]

    def _entries(self, columns: dict, count: int | None = None) -> np.ndarray:
        """Trajectory parameters (n_p, N) of the nominal case with each row's fields."""
        return parameter_matrix(self.case, columns, self.earth, self.impact_altitude, count)

    def _corrected(self, params: np.ndarray, delta) -> np.ndarray:
        """``params`` with the entry corrections ``delta`` (2, N) or (2,) added [rad]."""
        corrected = params.copy()
        corrected[_correction_rows()] += np.asarray(delta, dtype=float).reshape(2, -1)
        return corrected

    def compensate(self, params: np.ndarray, threads: int, labels):
        """Chord-Newton entry corrections (2, N) from the fixed one, and the misses of each step.

        Parameters
        ----------
        params : ndarray, shape (len(TRAJECTORY_PARAMETERS), N)
            The entries to correct, SI (:func:`rvcomp.models.trajectory.trajectory_parameters`).
        threads : int
            CasADi threads of each mapped integration.
        labels : sequence
            Sample labels, named in errors.

        Returns
        -------
        delta : ndarray, shape (2, N)
            The corrections Δγ, Δχ [rad].
        misses : list of ndarray
            The impacts relative to the target (2, N) [m] with the fixed
            correction (before the first step) and after each of the
            ``iterations`` steps.
        """
        inverse = np.asarray(self.aim_inverse)
        delta = np.repeat(np.asarray(self.fixed_correction, dtype=float)[:, None],
                          params.shape[1], axis=1)
        misses = []
        for step in range(self.iterations + 1):
            if step:
                # Element by element, not a matrix product: BLAS rounds a column differently
                # with the chunk's width, and the same seed must give the same table bit for
                # bit whatever the chunking.
                miss = misses[-1]
                delta = delta - (inverse[:, :1] * miss[:1] + inverse[:, 1:] * miss[1:])
            misses.append(self._impacts(self._corrected(params, delta), threads, labels))
        return delta, misses

    def __call__(self, inputs, threads: int = 1):
        """The table of a chunk: the samples with their impacts, corrections and residuals.

        Parameters
        ----------
        inputs : pandas.DataFrame
            One row per sample, columns the study fields [SI].
        threads : int
            CasADi threads of the mapped calls.

        Returns
        -------
        pandas.DataFrame
            ``inputs`` then ``uncompensated_*``, ``compensated_*`` and
            ``fixed_*`` downrange and crossrange relative to the target [m],
            ``correction_flight_path_angle_rad``, ``correction_heading_rad``
            and ``aim_residual_m`` [m].

        Raises
        ------
        SolverError
            Naming the first sample whose integration fails or whose path does
            not descend all the way to impact.
        """
        import pandas as pd

        labels = list(inputs.index)
        columns = {c: inputs[c].to_numpy(dtype=float) for c in inputs.columns}
        true = self._entries(columns)
        known = self._entries({k: v for k, v in columns.items() if k in KNOWN_MISALIGNMENT},
                              len(inputs))
        delta, known_misses = self.compensate(known, threads, labels)
        uncompensated = self._impacts(true, threads, labels)
        if np.array_equal(known, true):
            # Only θ_0 and the plane are uncertain, so the known entry is the true one: the
            # chord steps' first impact (at the fixed correction) and last are the fixed and
            # compensated impacts.
            compensated, fixed = known_misses[-1], known_misses[0]
        else:
            compensated = self._impacts(self._corrected(true, delta), threads, labels)
            fixed = self._impacts(self._corrected(true, self.fixed_correction), threads, labels)
        result = pd.DataFrame({
            "uncompensated_downrange_m": uncompensated[0],
            "uncompensated_crossrange_m": uncompensated[1],
            "compensated_downrange_m": compensated[0],
            "compensated_crossrange_m": compensated[1],
            "fixed_downrange_m": fixed[0],
            "fixed_crossrange_m": fixed[1],
            "correction_flight_path_angle_rad": delta[0],
            "correction_heading_rad": delta[1],
            "aim_residual_m": np.hypot(*known_misses[-1]),
        }, index=inputs.index)
        return pd.concat([inputs, result], axis=1)


def monte_carlo_study(case: Case, *, earth=None, settings=None,
                      iterations: int = 2) -> MonteCarloStudy:
    """Prepare a :class:`MonteCarloStudy`: the target, the fixed compensation and J_f.

    Parameters
    ----------
    case : Case
        The nominal case (its θ_0 and plane give the fixed compensation). Its
        ``[targeting]`` section, if any, gives the Earth model, the impact
        altitude, the target and the bounds of the fixed compensation;
        without a target, the target is where the nominal entry lands with
        θ_0 = 0 (the point it was aimed at).
    earth : rvcomp.models.earth.Earth, optional
        Overrides the section's Earth.
    settings : rvcomp.models.integration.IntegratorSettings, optional
        Default :func:`monte_carlo_integrator`.
    iterations : int
        Chord-Newton steps of each sample's compensation (from the fixed one).

    Returns
    -------
    MonteCarloStudy

    Raises
    ------
    SolverError
        If the target cannot be computed, the compensation NLP fails (an
        unreachable target, or bounds that exclude it), or the impact does
        not depend on the entry angles.
    CaseError
        For a bad ``iterations``.

    Notes
    -----
    The fixed compensation Δ_f is :func:`rvcomp.targeting.compensate` of the
    nominal case toward the study's target, correcting the flight-path angle
    and heading within the section's bounds (±5 deg by default: a target
    150 km from the nominal impact needs wider ones). Its residual, measured
    by an independent re-simulation, is under a micrometre for the paper
    case. J_f is the impact's Jacobian at the entry corrected by Δ_f, with
    ``settings``.
    """
    section = case_targeting_settings(case)
    earth = earth if earth is not None else section.earth
    settings = settings if settings is not None else monte_carlo_integrator()
    if not (isinstance(iterations, int) and iterations >= 1):
        raise CaseError("--iterations", iterations, "must be a positive integer")
    # wgs84: one ground frame for every sample, at the geodetic target or the nominal impact
    # (the frame compensate() measures in); other Earths are returned as they are.
    earth = resolve_ground_frame(case, earth, section.reference_integrator,
                                 impact_altitude=section.impact_altitude,
                                 target=section.target_geodetic)
    entry = trajectory.trajectory_parameters(case, earth, impact_altitude=section.impact_altitude)
    if section.target is not None:
        target = np.asarray(section.target, dtype=float)
    elif section.target_geodetic is not None:
        target = np.zeros(2)  # the ground frame's origin
    else:
        target = _aimed_point(case, earth, settings, entry)
    # On wgs84 the NLP takes its target from the frame (a ground-frame target is refused).
    nlp_target = None if earth.model == "wgs84" else tuple(target)
    delta = _fixed_correction(case, replace(section, earth=earth, target=nlp_target,
                                            variables=CORRECTION_PARAMETERS))
    jacobian = _aim_jacobian(case, earth, settings, entry, delta)
    return MonteCarloStudy(case, earth, settings, tuple(target),
                           tuple(map(tuple, np.linalg.inv(jacobian))), tuple(delta), iterations,
                           section.impact_altitude)


def _fixed_correction(case: Case, settings) -> np.ndarray:
    """Δ_f = (Δγ, Δχ) [rad]: the compensation NLP's solution for the nominal vehicle."""
    nlp = compensate(case, settings)
    return np.array([nlp.correction[name] for name in CORRECTION_PARAMETERS])


def _aimed_point(case: Case, earth, settings, entry: np.ndarray) -> np.ndarray:
    """Where the nominal entry lands with θ_0 = 0 (the point it was aimed at) [m]."""
    function = trajectory.impact_function(trajectory.model_structure(case, earth), None,
                                          settings)
    nominal = trajectory.nominal_parameters(entry)[:, None]
    return impact_batch(function, nominal, 1, ["(θ_0 = 0)"],
                        f"Monte Carlo target of {case.name}")[:, 0]


def _aim_jacobian(case: Case, earth, settings, entry: np.ndarray, delta: np.ndarray):
    """J_f: ∂impact/∂(γ, χ) at the entry corrected by Δ_f, refused if singular."""
    aim = _impact_jacobian_function(trajectory.model_structure(case, earth),
                                    jacobian_integrator(settings))
    where = f"Monte Carlo compensation of {case.name}"
    try:
        jacobian = np.asarray(aim(entry, delta)[1], dtype=float)
    except RuntimeError as exc:
        raise cvodes_error(aim, exc, where) from None
    if not (np.all(np.isfinite(jacobian))
            and abs(np.linalg.det(jacobian)) > 1e-12 * np.abs(jacobian).max() ** 2):
        raise SolverError("cvodes", where, "the impact does not depend on the entry angles",
                          "check the entry state")
    return jacobian


def monte_carlo_integrator() -> IntegratorSettings:
    """Settings of Monte Carlo impacts: compiled DOP853, rtol = atol = 1e-7.

    :data:`~rvcomp.models.integration.IMPACT_INTEGRATOR`, the settings of
    :func:`rvcomp.simulation.trajectory.impact_point`: within 0.30 mm of a
    tight solution (BDF, 1e-12) over the paper case and 191 variations (θ_0
    0-40 deg, planes 0-270 deg, roll rates 1-4 rev/s, flat and spherical
    Earth), where the CVODES Adams 1e-7 used before reached 2.9 mm, and
    faster. DOP853 has no sensitivities: the aim Jacobian of the
    compensation takes CVODES instead (:func:`jacobian_integrator`).
    """
    return IMPACT_INTEGRATOR


#: Largest aim residual [m] of a sample whose compensation counts as converged (1 cm).
#: Two chord-Newton steps leave at most 2.3 mm on the paper case with θ_0 up to 85 deg
#: (measured, 48 samples; a median of 15 µm), and the Monte Carlo integrator is itself
#: good to about 0.3 mm: a centimetre is four times what converged samples show, while a
#: compensation that failed (a nearly neutral vehicle, a target out of reach) misses by
#: metres to kilometres.
DEFAULT_MAX_RESIDUAL = 0.01


def monte_carlo(case: Case, samples: int | None = None, seed: int | None = None, *,
                uncertainty: Uncertainty | None = None, out=None, workers: int = 1,
                threads: int = 1, client=None, chunk_size: int | None = None,
                progress: bool = True, earth=None, settings=None, iterations: int = 2,
                mp_context=None, max_residual: float = DEFAULT_MAX_RESIDUAL,
                force: bool = False, notify=None):
    """A Monte Carlo study of the impact points, with and without compensation.

    The samples are checked (column by column) and the physics warnings of
    :func:`rvcomp.simulate` given for the nominal case and the most extreme
    samples before any integration; the samples are then drawn again chunk
    by chunk as the chunks are evaluated, so memory does not grow with their
    number. With worker processes forked from this one (``workers`` > 1, no
    ``client``, Linux's default start method), the study itself
    (:func:`monte_carlo_study`: the compensation NLP and J_f) is prepared in
    a forked child meanwhile, instead of after them.

    Parameters
    ----------
    case : Case
        Nominal case with an ``[uncertainty]`` section (or pass ``uncertainty``).
    samples, seed : int, optional
        Default from the section (seed 0 if none).
    uncertainty : Uncertainty, optional
        The distributions (:mod:`rvcomp.case.uncertainty`).
    out, workers, threads, client, chunk_size, progress, mp_context, force, notify
        See :func:`rvcomp.studies.runner.run_study`. With ``out`` a
        ``.parquet`` path, the table is a partitioned dataset folder and is
        never gathered in memory (:mod:`rvcomp.studies.store`).
    earth, settings, iterations
        See :func:`monte_carlo_study`.
    max_residual : float
        Aim residual [m] above which a sample's compensation has not
        converged (:data:`DEFAULT_MAX_RESIDUAL`): such samples are counted
        and left out of the compensated statistics.

    Returns
    -------
    MonteCarloResult

    Raises
    ------
    CaseError
        For a sample the case rejects, a bad option, or an ``out`` that holds
        another study's table.
    StudyInterrupted
        On Ctrl-C, the chunks done so far stored in ``out``.
    """
    started = time.perf_counter()
    if not (isinstance(max_residual, (int, float)) and max_residual > 0):
        raise CaseError("--max-residual", max_residual, "must be a positive length")
    source = sample_source(case, uncertainty, samples, seed)
    options = {"earth": earth, "settings": settings, "iterations": iterations}
    # With worker processes, a forked child prepares the study (the compensation NLP, J_f)
    # while this process imports pandas, draws and checks the samples and warns (each
    # about 0.3 s), instead of leaving a core idle; the same study either way.
    preparing = (_ForkedCall(_prepare_study, case, options)
                 if workers > 1 and client is None and _forks(mp_context) else None)
    try:
        extremes = source.check()
        warn_like_simulate(case, extremes)
    except BaseException:
        if preparing is not None:
            preparing.cancel()
        raise
    if preparing is not None:
        _prebuild_impact_function(case, options)    # for the workers to inherit
        study = preparing.result()
    else:
        study = monte_carlo_study(case, **options)
    run = run_study(study, source, chunk_size=chunk_size, workers=workers, threads=threads,
                    client=client, out=out, progress=progress, label="monte carlo",
                    command="montecarlo", force=force, mp_context=mp_context, notify=notify)
    return MonteCarloResult(run, study, source.seed, time.perf_counter() - started,
                            float(max_residual))


def _prepare_study(case: Case, options: dict) -> "MonteCarloStudy":
    """:func:`monte_carlo_study` with ``options`` (looked up when called, for tests' stand-ins)."""
    return monte_carlo_study(case, **options)


def _prebuild_impact_function(case: Case, options: dict) -> None:
    """Build (or load) the impact Function of the study here, so that forked workers inherit it.

    Only an optimisation: whatever fails here is the study's to report.
    """
    try:
        earth = options["earth"] if options["earth"] is not None else (
            case_targeting_settings(case).earth)
        if earth.model == "wgs84":
            return                      # its ground frame is the study's to resolve
        settings = options["settings"] if options["settings"] is not None else (
            monte_carlo_integrator())
        trajectory.impact_function(trajectory.model_structure(case, earth), None, settings)
    except Exception:
        return


def warn_like_simulate(case: Case, extremes) -> None:
    """The checks and physics warnings of :func:`rvcomp.simulate`, for a Monte Carlo.

    The nominal case is checked as ``simulate`` checks it
    (:func:`rvcomp.simulation.check_tractable` and
    :func:`rvcomp.simulation.warn_on_approximations`), then the samples at
    the extremes of each sampled field: a warning of a sample names it, once
    per kind of warning.

    Parameters
    ----------
    case : Case
        The nominal case.
    extremes : pandas.DataFrame
        Samples at each column's smallest and largest value
        (:meth:`~rvcomp.studies.sampling.SampleSource.check`).

    Raises
    ------
    CaseError
        If the nominal case or an extreme sample has too many oscillations
        to integrate.
    """
    simulation.check_tractable(case)
    with warnings.catch_warnings(record=True) as nominal:
        warnings.simplefilter("always")
        simulation.warn_on_approximations(case)
    seen = set()
    for w in nominal:
        seen.add(str(w.message).split(" ", 1)[0])
        warnings.warn(w.message, w.category, stacklevel=2)
    for label, row in zip(extremes.index, extremes.to_dict("records"), strict=True):
        sample = apply_values(case, row)
        simulation.check_tractable(sample)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            simulation.warn_on_approximations(sample)
        for w in caught:
            kind = str(w.message).split(" ", 1)[0]
            if kind not in seen:
                seen.add(kind)
                warnings.warn(f"Monte Carlo sample {label}: {w.message} (the sample at the "
                              "extreme of its distribution; others may be affected too)",
                              w.category, stacklevel=2)


#: The impact sets of a Monte Carlo, in the order reports list them.
IMPACT_SETS = ("uncompensated", "compensated", "fixed")


@dataclass(repr=False)
class MonteCarloResult(ResultMixin):
    """A Monte Carlo table and its statistics (SI).

    Attributes
    ----------
    run : rvcomp.studies.runner.StudyTable
        The table, chunk by chunk (on disk with an output, else in memory).
    study : MonteCarloStudy
    seed : int
    wall_time : float
        [s], sampling, preparation and integration.
    max_residual : float
        Aim residual [m] above which a sample's compensation has not converged.
    uncertainty : rvcomp.case.uncertainty.Uncertainty, optional
        The distributions sampled, listed by :meth:`summary` (default: the
        case's ``[uncertainty]`` section).

    ``repr`` is one line; ``summary(units)`` is what ``rvcomp montecarlo``
    prints (:func:`rvcomp.reports.studies.monte_carlo_report`);
    ``to_dict()`` what ``--json`` prints; ``to_dataframe()`` the per-sample table.
    """

    run: object
    study: MonteCarloStudy
    seed: int
    wall_time: float = 0.0
    max_residual: float = DEFAULT_MAX_RESIDUAL
    uncertainty: object = field(default=None, repr=False, compare=False)
    _cache: dict = field(default_factory=dict, repr=False, compare=False)

    def __repr__(self) -> str:
        return (f"MonteCarloResult(case={self.study.case.name!r}, samples={self.samples}, "
                f"seed={self.seed}, wall_time={self.wall_time:.3g}, "
                f"max_residual={self.max_residual:.3g})")

    def _case_for_units(self):
        return self.study.case

    def _report(self, units) -> str:
        from ..reports.studies import monte_carlo_report

        return monte_carlo_report(self, units)

    def to_dataframe(self):
        """The per-sample table (SI, units in the column names): :attr:`table`."""
        return self.table

    @property
    def samples(self) -> int:
        """Number of samples."""
        return self.run.rows

    @property
    def table(self):
        """The whole table in memory (read from the output's chunks when it has one).

        One row per sample: the sampled fields, then the misses relative to
        the target (``uncompensated_*``, ``compensated_*``, ``fixed_*``
        downrange and crossrange [m]), the entry correction and the aim residual.
        """
        if "table" not in self._cache:
            self._cache["table"] = self.run.frame()
        return self._cache["table"]

    def _column_chunks(self, columns):
        if "table" in self._cache:
            return lambda: iter([self._cache["table"][list(columns)]])
        return lambda: self.run.frames(columns)

    def convergence(self) -> dict:
        """How many samples' compensation converged (aim residual ≤ ``max_residual``).

        Returns
        -------
        dict
            ``unconverged`` (count), ``largest_residual_m`` [m] and
            ``max_residual_m`` [m].
        """
        if "convergence" not in self._cache:
            unconverged, largest = 0, 0.0
            for frame in self._column_chunks(["aim_residual_m"])():
                residual = frame["aim_residual_m"].to_numpy()
                # NaN counts as not converged: it is not below the limit.
                unconverged += int(np.count_nonzero(~(residual <= self.max_residual)))
                largest = max(largest, float(np.nanmax(residual)) if residual.size else 0.0)
            self._cache["convergence"] = {"unconverged": unconverged,
                                          "largest_residual_m": largest,
                                          "max_residual_m": self.max_residual}
        return self._cache["convergence"]

    def statistics(self, which: str = "uncompensated", probability: float = 0.5) -> dict:
        """:func:`~rvcomp.studies.statistics.impact_statistics` of one set of impacts.

        Parameters
        ----------
        which : {"uncompensated", "compensated", "fixed"}
            The impacts: as aimed, compensated for each sample's known
            misalignment (the samples whose compensation converged only, see
            :meth:`convergence`), or with the nominal case's fixed compensation.
        probability : float
            Fraction held by the covariance ellipse.

        Returns
        -------
        dict
            As :func:`~rvcomp.studies.statistics.impact_statistics` [m, m²],
            with ``samples``, the number of impacts it is computed from.
        """
        if which not in IMPACT_SETS:
            raise ValueError(f"which must be one of {IMPACT_SETS}")
        key = ("statistics", which, probability)
        if key not in self._cache:
            x, y = f"{which}_downrange_m", f"{which}_crossrange_m"
            columns = [x, y, "aim_residual_m"] if which == "compensated" else [x, y]
            chunks = self._column_chunks(columns)

            def points():
                for frame in chunks():
                    if which == "compensated":
                        frame = frame[frame["aim_residual_m"] <= self.max_residual]
                    yield frame[x].to_numpy(), frame[y].to_numpy()

            self._cache[key] = streamed_impact_statistics(points, probability)
        return self._cache[key]

    def to_dict(self) -> dict:
        """The summary ``rvcomp montecarlo --json`` prints (SI).

        The attributes with a unit suffix (``samples``, ``seed``,
        ``max_residual_m``, ``wall_time_s``), then the statistics.
        """
        stats = {k: self.statistics(k) for k in IMPACT_SETS}
        un = stats["uncompensated"]
        convergence = self.convergence()
        return {
            "samples": int(self.samples),
            "seed": int(self.seed),
            "cep_m": {k: s["cep_m"] for k, s in stats.items()},
            "mean_miss_m": un["mean_miss_m"],
            "covariance_m2": un["covariance_m2"],
            "ellipse_50": {k: {"center_m": s["ellipse"]["center_m"],
                               "semi_axes_m": s["ellipse"]["semi_axes_m"],
                               "angle_rad": s["ellipse"]["angle_rad"]}
                           for k, s in stats.items()},
            "statistics": {k: {"samples": s["samples"], "cep_m": s["cep_m"],
                               "cep_about_mean_m": s["cep_about_mean_m"],
                               "mean_miss_m": s["mean_miss_m"],
                               "covariance_m2": s["covariance_m2"]} for k, s in stats.items()},
            "target_m": {"downrange": self.study.target[0], "crossrange": self.study.target[1]},
            "fixed_correction": {"flight_path_angle_rad": self.study.fixed_correction[0],
                                 "heading_rad": self.study.fixed_correction[1]},
            "max_aim_residual_m": convergence["largest_residual_m"],
            "max_residual_m": self.max_residual,
            "unconverged_samples": convergence["unconverged"],
            "wall_time_s": self.wall_time,
        }
