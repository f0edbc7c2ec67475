"""Studies at scale: uncertainty, seeded sampling, sweeps, Monte Carlo and their statistics.

A study evaluates one model for many variations of a case: a grid of values
for one or two fields (:func:`sweep`), or samples drawn from the distributions
of the case's ``[uncertainty]`` section (:func:`monte_carlo`). Both return a
:class:`pandas.DataFrame` with one row per variation, inputs and outputs in
SI, and can write it as CSV or Parquet.

Reproducibility
    Every sample is drawn up front, before any work is distributed, from a
    random stream seeded by ``(seed, field name)``: the same seed gives the
    same samples whatever the backend, the number of workers or the chunk
    size, and adding a distribution for another field does not change the
    samples of the others.
Execution
    Rows are cut into chunks. A chunk is evaluated by one call of a CasADi
    ``Function.map`` over the cached integrator (no Python loop per sample
    inside a chunk); chunks run in this process, in a pool of worker
    processes (``workers``), or on a Dask cluster (``client``). CasADi's own
    ``"thread"`` map is available with ``threads`` but on CVODES integrators
    it does not speed up on this build (see :func:`run_chunks`).
Resumable output
    With ``out``, each finished chunk is written atomically beside the final
    file (``<out>.parts/``) with a fingerprint of the study; running the same
    study again skips the chunks already there, and the final table is the
    same as that of an uninterrupted run, bit for bit.
"""

from __future__ import annotations

import concurrent.futures
import functools
import hashlib
import json
import math
import pathlib
import sys
import time
import zlib
from dataclasses import dataclass, replace

import numpy as np

from ..models import parameters, straight_path

from .. import simulation
from ..simulation import cycles

from .. import theory
from ..case import ENTRY_FIELDS, VEHICLE_FIELDS, Case
from ..errors import CaseError, SolverError
from ..io import atomic_write, write_json
from ..units import parse_quantity
from ..models.earth import Earth
from ..models.integration import IntegratorSettings
from ..simulation.trajectory import miss as trajectory_miss
from ..theory.ground_miss import closed_form_miss
from ..case.fields import STUDY_FIELDS, apply_values, nominal_value, resolve_field  # noqa: F401

# --- distributions and the [uncertainty] section -----------------------------------------

#: Distributions and their parameters: name -> (required, optional).
DISTRIBUTIONS = {
    "normal": (("std",), ("mean",)),
    "uniform": (("low", "high"), ()),
    "rayleigh": (("scale",), ()),
    "lognormal": (("sigma",), ("median",)),
}


@dataclass(frozen=True)
class Distribution:
    """The distribution of one case field (SI).

    Parameters
    ----------
    field : str
        Dotted study field, e.g. ``"entry.angle_of_attack"``.
    kind : str
        ``"normal"`` (``mean``, default the case's value, and ``std``),
        ``"uniform"`` (``low``, ``high``), ``"rayleigh"`` (``scale`` σ: the
        magnitude of a two-dimensional normal vector with standard deviation σ
        per axis, e.g. θ_0 from two independent misalignment components) or
        ``"lognormal"`` (``median``, default the case's value, and ``sigma``,
        the standard deviation of its logarithm: a density scale factor).
    parameters : dict
        The distribution's parameters in the field's SI unit (``sigma`` is
        dimensionless).
    """

    field: str
    kind: str
    parameters: dict

    def sample(self, rng: np.random.Generator, count: int, nominal: float) -> np.ndarray:
        """``count`` draws [SI]; ``nominal`` fills an omitted mean or median.

        Parameters
        ----------
        rng : numpy.random.Generator
            The stream drawn from (:func:`field_stream`).
        count : int
            Number of draws.
        nominal : float
            The case's value of the field [SI].

        Returns
        -------
        ndarray
            The draws in the field's SI unit.
        """
        p = self.parameters
        if self.kind == "normal":
            return rng.normal(p.get("mean", nominal), p["std"], count)
        if self.kind == "uniform":
            return rng.uniform(p["low"], p["high"], count)
        if self.kind == "rayleigh":
            return rng.rayleigh(p["scale"], count)
        median = p.get("median", nominal)
        return median * np.exp(rng.normal(0.0, p["sigma"], count))


@dataclass(frozen=True)
class Uncertainty:
    """The parsed ``[uncertainty]`` section: distributions, and optional seed and sample count."""

    distributions: tuple = ()
    seed: int | None = None
    samples: int | None = None

    @property
    def fields(self) -> tuple[str, ...]:
        """The dotted study fields that have a distribution, in order."""
        return tuple(d.field for d in self.distributions)


def _distribution_parameter(value, name: str, kind: str, where: str, source) -> float:
    unit_kind = "dimensionless" if name == "sigma" else kind
    return parse_quantity(value, unit_kind, where, source)


def parse_distribution(field_name: str, spec, source: str | None = None,
                       where: str | None = None) -> Distribution:
    """Parse one distribution, e.g. ``{dist = "rayleigh", scale = "3 deg"}``.

    Parameters
    ----------
    field_name : str
        The case field (section optional, see :func:`resolve_field`).
    spec : dict
        The inline table: ``dist`` and its parameters with units.
    source : str, optional
        The case file, named in errors.
    where : str, optional
        The key named in errors; default ``uncertainty.<field_name>``.

    Returns
    -------
    Distribution
        With its parameters in the field's SI unit.

    Raises
    ------
    CaseError
        Naming ``uncertainty.<field>[.<parameter>]``.
    """
    where = where or f"uncertainty.{field_name}"
    name = resolve_field(field_name, where, source)
    kind = STUDY_FIELDS[name]
    if not isinstance(spec, dict):
        raise CaseError(where, spec, 'must be an inline table such as {dist = "normal", '
                        'std = "0.01 ft"}', source)
    dist = spec.get("dist")
    if dist not in DISTRIBUTIONS:
        raise CaseError(f"{where}.dist", dist if dist is not None else "(missing)",
                        f"must be one of {', '.join(repr(d) for d in DISTRIBUTIONS)}", source)
    required, optional = DISTRIBUTIONS[dist]
    for key in spec:
        if key != "dist" and key not in required + optional:
            raise CaseError(f"{where}.{key}", spec[key],
                            f"is not a parameter of a {dist} distribution; allowed: "
                            f"{', '.join(required + optional)}", source)
    params = {}
    for key in required + optional:
        if key not in spec:
            if key in required:
                raise CaseError(f"{where}.{key}", "(missing)",
                                f"is required for a {dist} distribution", source)
            continue
        params[key] = _distribution_parameter(spec[key], key, kind, f"{where}.{key}", source)
    for key in ("std", "scale", "sigma", "median"):
        if key in params and not params[key] > 0:
            raise CaseError(f"{where}.{key}", spec[key], "must be positive", source)
    if dist == "uniform" and not params["low"] < params["high"]:
        raise CaseError(f"{where}.high", spec["high"], f"must be above low ({spec['low']})",
                        source)
    return Distribution(name, dist, params)


def parse_uncertainty_section(mapping, source: str | None = None) -> Uncertainty:
    """Parse the ``[uncertainty]`` section of a case file.

    Each key names a case field (``angle_of_attack`` or ``entry.angle_of_attack``,
    see :data:`STUDY_FIELDS`) and holds a distribution, e.g.::

        [uncertainty]
        seed = 2024
        samples = 1000
        angle_of_attack = {dist = "rayleigh", scale = "3 deg"}
        misalignment_orientation = {dist = "uniform", low = "0 deg", high = "360 deg"}
        density_scale = {dist = "lognormal", sigma = 0.1}
        "vehicle.static_margin" = {dist = "normal", std = "0.01 ft"}

    Parameters
    ----------
    mapping : dict
        The section as read from TOML.
    source : str, optional
        Where it came from, for messages.

    Returns
    -------
    Uncertainty

    Raises
    ------
    CaseError
        Naming the first bad key.
    """
    if not isinstance(mapping, dict):
        raise CaseError("uncertainty", mapping, "must be a TOML table", source)
    seed = samples = None
    distributions, seen = [], {}
    for key, spec in mapping.items():
        if key in ("seed", "samples"):
            if not isinstance(spec, int) or isinstance(spec, bool) or spec < (key == "samples"):
                raise CaseError(f"uncertainty.{key}", spec,
                                "must be a non-negative integer" if key == "seed"
                                else "must be a positive integer", source)
            seed, samples = (spec, samples) if key == "seed" else (seed, spec)
            continue
        dist = parse_distribution(key, spec, source)
        if dist.field in seen:
            raise CaseError(f"uncertainty.{key}", spec,
                            f"gives {dist.field} a second distribution (also as "
                            f"{seen[dist.field]!r})", source)
        seen[dist.field] = key
        distributions.append(dist)
    return Uncertainty(tuple(distributions), seed, samples)


def field_stream(seed: int, name: str) -> np.random.Generator:
    """The random stream of one field: seeded by (seed, a stable hash of the field name).

    Each field has its own stream, so adding or removing a distribution does
    not change the draws of the others.

    Parameters
    ----------
    seed : int
        The study's seed, ≥ 0.
    name : str
        The dotted study field.

    Returns
    -------
    numpy.random.Generator
    """
    return np.random.default_rng(np.random.SeedSequence([int(seed), zlib.crc32(name.encode())]))


def draw_samples(case: Case, uncertainty: Uncertainty | None = None, samples: int | None = None,
                 seed: int | None = None):
    """Draw every sample of a Monte Carlo study up front.

    Parameters
    ----------
    case : Case
        The nominal case; its ``[uncertainty]`` section is used when
        ``uncertainty`` is not given.
    uncertainty : Uncertainty, optional
    samples : int, optional
        Number of samples; default the section's ``samples``.
    seed : int, optional
        Default the section's ``seed``, else 0.

    Returns
    -------
    pandas.DataFrame
        One row per sample (index ``sample``), one column per uncertain field [SI].

    Raises
    ------
    CaseError
        Without distributions, with a bad count, or when a draw falls outside
        what the case accepts (the message names the field and the sample).
    """
    import pandas as pd

    uncertainty = uncertainty if uncertainty is not None else case.sections.get("uncertainty")
    if uncertainty is None or not uncertainty.distributions:
        raise CaseError("[uncertainty]", "(missing)",
                        "a Monte Carlo study needs distributions, e.g. angle_of_attack = "
                        '{dist = "rayleigh", scale = "3 deg"}')
    samples = samples if samples is not None else uncertainty.samples
    if samples is None:
        raise CaseError("--samples", "(missing)", "give the number of samples")
    if not (isinstance(samples, (int, np.integer)) and samples > 0):
        raise CaseError("--samples", samples, "must be a positive integer")
    seed = seed if seed is not None else (uncertainty.seed if uncertainty.seed is not None else 0)
    if not (isinstance(seed, (int, np.integer)) and seed >= 0):
        raise CaseError("--seed", seed, "must be a non-negative integer")
    columns = {d.field: d.sample(field_stream(seed, d.field), int(samples),
                                 nominal_value(case, d.field))
               for d in uncertainty.distributions}
    table = pd.DataFrame(columns, index=pd.RangeIndex(int(samples), name="sample"))
    check_rows(case, table, "uncertainty")
    return table


def check_rows(case: Case, table, where: str) -> None:
    """Raise a :class:`CaseError` for the first row of ``table`` the case rejects.

    Parameters
    ----------
    case : Case
        The nominal case.
    table : pandas.DataFrame
        One row per sample or grid point, columns the study fields [SI].
    where : str
        Prefix of the field named in the error (``uncertainty``, ``--param``).
    """
    # Checking every row builds a Case each, which is cheap next to integrating it.
    for index, row in zip(table.index, table.to_dict("records")):
        try:
            apply_values(case, row)
        except CaseError as exc:
            raise CaseError(f"{where}.{exc.field}", exc.value,
                            f"row {index} of the study is not a valid case ({exc.allowed}); "
                            "narrow the distribution or range") from None


# --- sweep specifications ----------------------------------------------------------------


def parse_sweep_parameter(text: str, source: str = "--param") -> tuple[str, np.ndarray]:
    """Parse ``NAME=START:STOP:N``, e.g. ``roll_rate=0.5 rev/s:4 rev/s:8``.

    The unit may be written once, on STOP (``roll_rate=0.5:4 rev/s:8``).

    Parameters
    ----------
    text : str
        The specification.
    source : str
        The option named in errors.

    Returns
    -------
    (str, ndarray)
        The dotted field and its N values [SI], evenly spaced.

    Raises
    ------
    CaseError
        Naming ``--param`` and the bad part.
    """
    form = "must be NAME=START:STOP:N, e.g. roll_rate=1 rev/s:4 rev/s:7"
    if "=" not in text:
        raise CaseError(source, text, form)
    name, _, spec = text.partition("=")
    name = resolve_field(name.strip(), source)
    parts = spec.split(":")
    if len(parts) != 3:
        raise CaseError(source, text, form)
    start, stop, count = (p.strip() for p in parts)
    try:
        n = int(count)
    except ValueError:
        n = 0
    if n < 1:
        raise CaseError(source, text, "N must be a positive integer")
    kind = STUDY_FIELDS[name]
    try:
        float(start)
        start_is_bare = True
    except ValueError:
        start_is_bare = False
    if start_is_bare and kind != "dimensionless":
        unit = stop.lstrip("+-0123456789.eE ")
        start = f"{start} {unit}" if unit else start
    lo = parse_quantity(start, kind, f"{source} {name} START", None)
    hi = parse_quantity(stop, kind, f"{source} {name} STOP", None)
    if n == 1 and lo != hi:
        raise CaseError(source, text, "with N = 1, START and STOP must be equal")
    return name, np.linspace(lo, hi, n)


def parse_quantity_range(text: str, kind: str, field: str) -> tuple[float, float]:
    """Parse ``LOW:HIGH`` with units, the unit possibly only on HIGH (``0.25:4 rev/s``).

    Parameters
    ----------
    text : str
        The range.
    kind : str
        Unit kind of both ends (:data:`rvcomp.units.KINDS`).
    field : str
        The option named in errors.

    Returns
    -------
    (float, float)
        [SI], low < high.

    Raises
    ------
    CaseError
        Naming ``field``.
    """
    parts = [part.strip() for part in str(text).split(":")]
    if len(parts) != 2 or not all(parts):
        raise CaseError(field, text, "must be LOW:HIGH, e.g. '0.25:4 rev/s'")
    low, high = parts
    try:
        float(low)
        unit = high.lstrip("+-0123456789.eE ")
        if unit and kind != "dimensionless":
            low = f"{low} {unit}"
    except ValueError:
        pass
    lo = parse_quantity(low, kind, field)
    hi = parse_quantity(high, kind, field)
    if not lo < hi:
        raise CaseError(field, text, "LOW must be below HIGH")
    return lo, hi


def sweep_grid(parameters: dict):
    """The full grid of one or two swept fields, as a table (index ``point``)."""
    import pandas as pd

    if not 1 <= len(parameters) <= 2:
        raise CaseError("--param", len(parameters), "sweep one or two parameters")
    names = list(parameters)
    mesh = np.meshgrid(*[np.asarray(parameters[n], dtype=float) for n in names], indexing="ij")
    return pd.DataFrame({n: m.ravel() for n, m in zip(names, mesh)},
                        index=pd.RangeIndex(mesh[0].size, name="point"))


# --- the straight-path model over a batch -------------------------------------------------


def summarise_straight_path(case: Case, states: np.ndarray) -> dict:
    """The dispersion summary of one straight-path solution (SI).

    Parameters
    ----------
    case : Case
    states : ndarray
        Physical states of :mod:`rvcomp.models.straight_path` on the case's output grid,
        one column per output point.

    Returns
    -------
    dict
        ``v_bar_m_s``, ``w_bar_m_s`` (the net dispersion velocity, mean of V
        over all complete cycles, as :func:`rvcomp.simulate` defines it),
        ``cycles``, ``deflection_altitude_m`` (exact quarter-cycle altitude).
    """
    altitude = cycles.output_altitudes(case)
    time_, v, w = (states[straight_path.state_index(case.simulation.formulation, name)]
                   for name in ("time", "v", "w"))
    psi = cycles.precession_angle(states, case.simulation.formulation,
                                  case.entry.misalignment_orientation)
    complete = cycles.precession_cycles(time_, altitude, psi, v, w)
    dispersion = cycles.net_dispersion_velocity(complete, v, w)
    v_bar, w_bar = dispersion.real, dispersion.imag
    return {"v_bar_m_s": v_bar, "w_bar_m_s": w_bar, "cycles": len(complete),
            "deflection_altitude_m": cycles.turn_altitude(altitude, psi)}


def closed_form_summary(case: Case) -> dict:
    """The closed-form counterparts: Eqs. 23, 26, 21, 29-30 and the crossrange of Eq. 27."""
    band = theory.case_deflection_band(case)
    e = case.entry
    eq23 = theory.case_dispersion_velocity_eq23(case)
    return {
        "eq23_m_s": eq23,
        "eq26_m_s": theory.case_dispersion_velocity_eq26(case),
        "K": band["K"],
        "eq30_deflection_altitude_m": band["deflection_altitude_m"],
        # Eq. 27: CR ≈ V̄− h_1 / (u sin γ), with the h_1 of Eq. 30.
        "eq27_crossrange_m": abs(eq23) * band["deflection_altitude_m"] / e.descent_rate,
    }


def _map_evaluate(function, count: int, threads: int, **inputs) -> dict:
    """Evaluate ``function`` on ``count`` columns of inputs with one ``Function.map`` call."""
    return _mapped(function, count, threads)(**inputs)


@functools.lru_cache(maxsize=64)
def _mapped(function, count: int, threads: int):
    """``function.map(count)``, serial or with CasADi threads, cached per chunk size."""
    if threads > 1:
        return function.map(count, "thread", threads)
    return function.map(count, "serial")


@dataclass(frozen=True)
class StraightPathStudy:
    """Evaluates rows of study fields with the straight-path model of :mod:`rvcomp.models.straight_path`.

    Calling it with a table of study fields (one row per variation) integrates
    every row with one ``Function.map`` call of the cached CVODES integrator
    and returns, per row, the exact net dispersion velocity and deflection
    altitude beside their closed forms. Instances are plain data, so they can
    be sent to worker processes and Dask workers, which build (and cache) the
    integrator themselves.

    Parameters
    ----------
    case : Case
        The nominal case; rows override its fields.
    miss : bool
        Also the ground miss of each row with the 3-D trajectory of
        :mod:`rvcomp.models.trajectory` (misaligned impact minus θ_0 = 0 impact, one
        mapped call of its miss function), beside the closed form of Eq. 27
        with the h_1 of Eq. 30 (:func:`rvcomp.models.closed_form_miss`).
    """

    case: Case
    miss: bool = False

    @property
    def label(self) -> str:
        """Short name of the study kind, ``"straight-path"``."""
        return "straight-path"

    def fingerprint(self) -> str:
        """Text that identifies what the study computes (the case and ``miss``).

        Part of :func:`study_fingerprint`, so that resumed chunks come from
        the same study.
        """
        return f"straight-path:{self.case!r}:miss={self.miss}"

    def __call__(self, inputs, threads: int = 1):
        import pandas as pd

        cases = [apply_values(self.case, row) for row in inputs.to_dict("records")]
        for c in cases:
            simulation.check_tractable(c)
        opts = self.case.simulation
        kind = parameters.atmosphere_kind(self.case.atmosphere)
        integrator = straight_path.straight_path_integrator(opts.formulation, kind, opts.output_points,
                                                       opts.rtol, opts.atol, opts.max_steps)
        scale = straight_path.straight_path_model(opts.formulation, kind).state_scale
        x0 = np.column_stack([simulation.initial_state(c, opts.formulation) / scale
                              for c in cases])
        params = np.column_stack([parameters.case_parameters(c) for c in cases])
        states = integrate_batch(integrator, x0, params, threads, inputs.index,
                                 "straight-path study")
        states = states * scale[:, None, None]
        rows = []
        for c, X in zip(cases, np.moveaxis(states, 1, 0)):
            summary = summarise_straight_path(c, X)
            summary["dispersion_speed_m_s"] = math.hypot(summary["v_bar_m_s"],
                                                         summary["w_bar_m_s"])
            summary.update(closed_form_summary(c))
            rows.append(summary)
        table = pd.DataFrame(rows, index=inputs.index)
        if self.miss:
            table = pd.concat([table, ground_misses(cases, threads, inputs.index)], axis=1)
        return pd.concat([inputs, table], axis=1)


def ground_misses(cases, threads: int, labels):
    """The trajectory miss of each case beside the closed form (one mapped call), a table.

    Parameters
    ----------
    cases : list of Case
        Cases of one structure (the first one's ``[targeting]`` section gives
        the Earth model, integrator and impact altitude).
    threads : int
        CasADi threads of the mapped call.
    labels : sequence
        Row labels of the table returned.

    Returns
    -------
    pandas.DataFrame
        ``miss_downrange_m``, ``miss_crossrange_m``, ``miss_m`` [m] and, when
        every case is a ``"zero-coning"`` entry, the ``closed_form_miss_*``
        columns of Eq. 27 with the h_1 of Eq. 30 [m].

    Raises
    ------
    SolverError
        If an integration fails or an impact point is not finite.
    """
    import pandas as pd

    from ..models import trajectory

    targeting = _case_targeting(cases[0])
    params = np.column_stack([trajectory.trajectory_parameters(
        c, targeting.earth, impact_altitude=targeting.impact_altitude) for c in cases])
    function = trajectory.miss_function(targeting.earth.model,
                                        parameters.atmosphere_kind(cases[0].atmosphere),
                                        targeting.integrator)
    try:
        out = _map_evaluate(function, len(cases), threads, p=params)
    except RuntimeError:
        for c in cases:
            trajectory_miss(c, targeting.earth, targeting.integrator,
                            impact_altitude=targeting.impact_altitude)
        raise
    miss = np.asarray(out["miss"], dtype=float).reshape(2, len(cases))
    if not np.all(np.isfinite(miss)):
        raise SolverError("cvodes", "ground miss of a study", "non-finite impact point")
    columns = {"miss_downrange_m": miss[0], "miss_crossrange_m": miss[1],
               "miss_m": np.hypot(miss[0], miss[1])}
    if all(c.entry.motion == "zero-coning" for c in cases):
        closed = [closed_form_miss(c) for c in cases]
        columns.update({"closed_form_miss_downrange_m": [m.downrange for m in closed],
                        "closed_form_miss_crossrange_m": [m.crossrange for m in closed],
                        "closed_form_miss_m": [math.hypot(m.downrange, m.crossrange)
                                               for m in closed]})
    return pd.DataFrame(columns, index=labels)


def integrate_batch(integrator, x0: np.ndarray, params: np.ndarray, threads: int, labels,
                    where: str) -> np.ndarray:
    """Integrate a batch with one mapped call; states as (n_states, n_samples, n_outputs).

    Parameters
    ----------
    integrator : casadi.Function
        A CVODES integrator (e.g. :func:`rvcomp.models.straight_path.straight_path_integrator`).
    x0 : ndarray, shape (n_states, n_samples)
        Scaled initial states.
    params : ndarray, shape (n_parameters, n_samples)
        Parameter vectors, SI.
    threads : int
        CasADi threads of the mapped call (1: serial).
    labels : sequence
        Row labels of the samples, named in errors.
    where : str
        What is integrated, named in errors.

    Returns
    -------
    ndarray
        The scaled states, shape (n_states, n_samples, n_outputs).

    Raises
    ------
    SolverError
        Naming the first sample (by its row label) whose integration fails.
    """
    count = x0.shape[1]
    try:
        out = _map_evaluate(integrator, count, threads, x0=x0, p=params)
    except RuntimeError:
        # Find the culprit: one sample at a time is slower but says which one failed.
        for j, label in enumerate(labels):
            try:
                integrator(x0=x0[:, j], p=params[:, j])
            except RuntimeError as exc:
                from ..models.integration import cvodes_error
                raise cvodes_error(integrator, exc, f"{where}, row {label}") from None
        raise
    xf = np.asarray(out["xf"])
    states = xf.reshape(xf.shape[0], count, -1)
    if not np.all(np.isfinite(states)):
        bad = int(np.nonzero(~np.all(np.isfinite(states), axis=(0, 2)))[0][0])
        raise SolverError("cvodes", f"{where}, row {list(labels)[bad]}",
                          "non-finite state in the solution")
    return states


# --- running chunks: locally, in worker processes, on Dask ---------------------------------


def _evaluate_chunk(evaluate, index: int, chunk, threads: int):
    return index, evaluate(chunk, threads=threads)


def default_chunk_size(rows: int, workers: int) -> int:
    """Rows per chunk: a few chunks per worker (progress, resumption), at most 64 rows.

    Parameters
    ----------
    rows : int
        Rows of the study.
    workers : int
        Processes or Dask workers.

    Returns
    -------
    int
        ceil(rows / (4 workers)), between 1 and 64.
    """
    return max(1, min(64, math.ceil(rows / max(1, 4 * workers))))


def study_fingerprint(evaluate, inputs, chunk_size: int) -> str:
    """A hash of everything that determines a study's table.

    Parameters
    ----------
    evaluate : StraightPathStudy or MonteCarloStudy
        The study's evaluator (its ``fingerprint()``).
    inputs : pandas.DataFrame
        The rows of study fields [SI].
    chunk_size : int
        Rows per chunk.

    Returns
    -------
    str
        SHA-256 hex digest, with the rvcomp version.
    """
    from .. import __version__
    import pandas as pd

    digest = hashlib.sha256()
    digest.update(f"rvcomp {__version__}\n{evaluate.fingerprint()}\n{chunk_size}\n".encode())
    digest.update(",".join(map(str, inputs.columns)).encode())
    digest.update(pd.util.hash_pandas_object(inputs, index=True).to_numpy().tobytes())
    return digest.hexdigest()


class ChunkStore:
    """Finished chunks of a study, kept beside its output file so that a run can resume.

    Chunks are ``<out>.parts/chunk-NNNNN.npz`` (exact binary columns), each
    written atomically; ``manifest.json`` holds the study's fingerprint so
    that chunks of another study are never mixed in.
    """

    def __init__(self, out, fingerprint: str, chunks: int):
        self.out = pathlib.Path(out)
        self.folder = self.out.with_name(self.out.name + ".parts")
        self.fingerprint = fingerprint
        manifest = self.folder / "manifest.json"
        if manifest.exists():
            try:
                previous = json.loads(manifest.read_text())
            except (OSError, ValueError):
                previous = {}
            if previous.get("fingerprint") != fingerprint:
                raise CaseError("--out", str(self.out),
                                f"{self.folder} holds chunks of a different study (another case, "
                                "seed, sample count or chunk size); delete it or choose another "
                                "output file")
        else:
            write_json({"fingerprint": fingerprint, "chunks": chunks}, manifest)

    def path(self, index: int) -> pathlib.Path:
        """The file of chunk ``index``: ``<out>.parts/chunk-NNNNN.npz``."""
        return self.folder / f"chunk-{index:05d}.npz"

    def done(self) -> set:
        """Indices of the chunks already stored."""
        return {int(p.stem.split("-")[1]) for p in self.folder.glob("chunk-*.npz")}

    def write(self, index: int, table) -> None:
        """Store chunk ``index`` atomically, its columns exactly (binary).

        Parameters
        ----------
        index : int
            Chunk number.
        table : pandas.DataFrame
            The chunk's rows, numeric columns in SI.
        """
        arrays = {f"column_{j}": table[c].to_numpy() for j, c in enumerate(table.columns)}
        with atomic_write(self.path(index), "wb") as file:
            np.savez(file, __columns__=np.array([str(c) for c in table.columns]),
                     __index__=table.index.to_numpy(),
                     __index_name__=np.array([table.index.name or ""]), **arrays)

    def read(self, index: int):
        """The stored chunk ``index`` as a DataFrame, as it was written.

        Parameters
        ----------
        index : int
            Chunk number.

        Returns
        -------
        pandas.DataFrame
        """
        import pandas as pd

        with np.load(self.path(index), allow_pickle=False) as data:
            columns = list(data["__columns__"])
            index_name = str(data["__index_name__"][0]) or None
            frame = pd.DataFrame({c: data[f"column_{j}"] for j, c in enumerate(columns)},
                                 index=pd.Index(data["__index__"], name=index_name))
        return frame

    def remove(self) -> None:
        """Delete every stored chunk, the manifest and the ``.parts`` folder."""
        for p in self.folder.glob("*"):
            p.unlink()
        self.folder.rmdir()


def write_table(table, path) -> None:
    """Write a study table as CSV (``.csv``) or Parquet (``.parquet``), atomically.

    Parameters
    ----------
    table : pandas.DataFrame
        The table; CSV keeps 17 significant digits, so floats round-trip.
    path : str or os.PathLike
        The file; its extension chooses the format (``.pq`` is Parquet too).

    Raises
    ------
    CaseError
        For another extension, or Parquet without pyarrow (``pip install rvcomp[parquet]``).
    """
    path = pathlib.Path(path)
    suffix = path.suffix.lower()
    if suffix == ".csv":
        with atomic_write(path) as file:
            table.to_csv(file, float_format="%.17g")
    elif suffix in (".parquet", ".pq"):
        import importlib.util

        if importlib.util.find_spec("pyarrow") is None:
            raise CaseError("--out", str(path), "Parquet needs pyarrow: pip install "
                            "'rvcomp[parquet]' (or write .csv)")
        with atomic_write(path, "wb") as file:
            table.to_parquet(file)
    else:
        raise CaseError("--out", str(path), "must end in .csv or .parquet")


def read_table(path):
    """Read a table written by :func:`write_table`."""
    import pandas as pd

    path = pathlib.Path(path)
    if path.suffix.lower() == ".csv":
        # pandas 3 parses floats exactly by default (and deprecates the option).
        exact = {} if int(pd.__version__.split(".")[0]) >= 3 else {"float_precision": "round_trip"}
        return pd.read_csv(path, index_col=0, **exact)
    return pd.read_parquet(path)


def _progress_bar(total: int, label: str, enabled: bool):
    from tqdm.auto import tqdm

    return tqdm(total=total, desc=label, unit="row", file=sys.stderr, delay=1.0, leave=False,
                disable=not enabled or not sys.stderr.isatty(), dynamic_ncols=True)


def run_chunks(evaluate, inputs, *, chunk_size: int | None = None, workers: int = 1,
               threads: int = 1, client=None, out=None, progress: bool = True,
               label: str = "study", on_chunk=None):
    """Evaluate a study's rows chunk by chunk, writing each chunk as it completes.

    Parameters
    ----------
    evaluate : callable
        ``evaluate(chunk_table, threads=...) -> table`` with a ``fingerprint()``
        method, e.g. :class:`StraightPathStudy`; it must pickle for ``workers``
        and ``client``.
    inputs : pandas.DataFrame
        One row per variation.
    chunk_size : int, optional
        Rows per chunk (one ``Function.map`` call each); default
        :func:`default_chunk_size`. Results do not depend on it.
    workers : int
        Local worker processes; 1 evaluates in this process.
    threads : int
        Threads of CasADi's ``Function.map(n, "thread", threads)`` inside a
        chunk. On this build, CVODES integrators do not run faster that way
        (measured), so parallelism across cores comes from ``workers``.
    client : distributed.Client, optional
        Submit the chunks to this Dask cluster instead.
    out : path, optional
        Final table (``.csv`` or ``.parquet``); chunks are kept in
        ``<out>.parts/`` until it is written, and a rerun resumes from them.
    progress : bool
        Show a progress bar on standard error (only on a terminal, and only
        after the first second).
    label : str
        The progress bar's label.
    on_chunk : callable, optional
        Called with ``(index, table)`` after each chunk is stored.

    Returns
    -------
    pandas.DataFrame
        All rows, in input order.
    """
    import pandas as pd

    if not (isinstance(workers, (int, np.integer)) and workers >= 1):
        raise CaseError("--workers", workers, "must be a positive integer")
    if not (isinstance(threads, (int, np.integer)) and threads >= 1):
        raise CaseError("--threads", threads, "must be a positive integer")
    rows = len(inputs)
    if rows == 0:
        raise CaseError("(study)", 0, "has no rows to evaluate")
    size = chunk_size or default_chunk_size(rows, workers)
    starts = list(range(0, rows, size))
    chunks = {k: inputs.iloc[s:s + size] for k, s in enumerate(starts)}
    store = None
    if out is not None:
        store = ChunkStore(out, study_fingerprint(evaluate, inputs, size), len(chunks))
    results = {}
    pending = dict(chunks)
    if store is not None:
        for k in store.done():
            if k in pending:
                results[k] = store.read(k)
                del pending[k]
    pool = None
    if client is None and workers > 1 and len(pending) > 1:
        # Created before the progress bar starts its monitor thread: forking a process with
        # threads can deadlock. Fork (where it exists) needs no `if __name__ == "__main__"`
        # guard in the user's script and inherits the CasADi functions already built.
        import multiprocessing

        methods = multiprocessing.get_all_start_methods()
        context = multiprocessing.get_context("fork" if "fork" in methods else "spawn")
        pool = concurrent.futures.ProcessPoolExecutor(min(workers, len(pending)),
                                                      mp_context=context)
    bar = _progress_bar(rows, label, progress)
    bar.update(sum(len(t) for t in results.values()))

    def finish(k, table):
        if store is not None:
            store.write(k, table)
            table = store.read(k)
        results[k] = table
        bar.update(len(table))
        if on_chunk is not None:
            on_chunk(k, table)

    try:
        if client is not None:
            from distributed import as_completed

            futures = [client.submit(_evaluate_chunk, evaluate, k, chunk, threads, pure=False)
                       for k, chunk in pending.items()]
            try:
                for future in as_completed(futures):
                    finish(*future.result())
            except BaseException:
                client.cancel(futures)
                raise
        elif pool is not None:
            futures = [pool.submit(_evaluate_chunk, evaluate, k, chunk, threads)
                       for k, chunk in pending.items()]
            try:
                for future in concurrent.futures.as_completed(futures):
                    finish(*future.result())
            except BaseException:
                for future in futures:
                    future.cancel()
                raise
        else:
            for k, chunk in pending.items():
                finish(*_evaluate_chunk(evaluate, k, chunk, threads))
    finally:
        bar.close()
        if pool is not None:
            pool.shutdown(wait=True, cancel_futures=True)
    table = pd.concat([results[k] for k in sorted(results)])
    if store is not None:
        write_table(table, store.out)
        store.remove()
    return table


# --- sweeps -------------------------------------------------------------------------------


def sweep(case: Case, parameters: dict, *, miss: bool = True, out=None, workers: int = 1,
          threads: int = 1, client=None, chunk_size: int | None = None, progress: bool = True):
    """V̄ and the deflection altitude against one or two fields, exact beside closed form.

    Parameters
    ----------
    case : Case
        The nominal case.
    parameters : dict
        ``{field: values}`` [SI] for one or two study fields (see
        :data:`STUDY_FIELDS`; the section may be omitted), e.g.
        ``{"roll_rate": np.linspace(2, 25, 6)}``. Two fields give their grid.
    out, workers, threads, client, chunk_size, progress
        See :func:`run_chunks`.

    Returns
    -------
    pandas.DataFrame
        Index ``point``; the swept fields, then ``v_bar_m_s``, ``w_bar_m_s``,
        ``dispersion_speed_m_s`` (exact net dispersion velocity, the mean of V
        over all complete precession cycles), ``cycles``,
        ``deflection_altitude_m`` (exact: the lift vector's first quarter
        cycle), and the closed forms ``eq23_m_s``, ``eq26_m_s``, ``K``
        (Eq. 21), ``eq30_deflection_altitude_m`` and ``eq27_crossrange_m``;
        with ``miss``, ``miss_downrange_m``, ``miss_crossrange_m``, ``miss_m``
        (3-D trajectory to impact) and, for zero-coning entries, the closed
        form ``closed_form_miss_*`` (see :class:`StraightPathStudy`).
    """
    resolved = {resolve_field(name, "--param"): values for name, values in parameters.items()}
    grid = sweep_grid(resolved)
    check_rows(case, grid, "--param")
    return run_chunks(StraightPathStudy(case, miss), grid, chunk_size=chunk_size, workers=workers,
                      threads=threads, client=client, out=out, progress=progress, label="sweep")


# --- impact statistics --------------------------------------------------------------------


def circular_error_probable(downrange, crossrange, center=(0.0, 0.0)) -> float:
    """CEP [m]: the radius about ``center`` (the target) holding half of the impacts.

    The sample median of the radial miss ``hypot(x − x_c, y − y_c)``.

    Parameters
    ----------
    downrange, crossrange : array_like
        Impact points [m].
    center : tuple of float
        (x_c, y_c), the point the radius is measured from [m].

    Returns
    -------
    float
        CEP [m].
    """
    x = np.asarray(downrange, dtype=float) - center[0]
    y = np.asarray(crossrange, dtype=float) - center[1]
    return float(np.median(np.hypot(x, y)))


def chi2_2dof_radius(probability: float) -> float:
    """k with P(χ²₂ ≤ k²) = probability: the Mahalanobis radius of a 2-D normal [-]."""
    if not 0 < probability < 1:
        raise ValueError("probability must be in (0, 1)")
    return math.sqrt(-2.0 * math.log1p(-probability))


def covariance_ellipse(downrange, crossrange, probability: float = 0.5) -> dict:
    """The covariance ellipse of the impact points.

    Parameters
    ----------
    downrange, crossrange : array_like
        Impact points [m].
    probability : float
        The ellipse holds this fraction of a bivariate normal with the sample
        mean and covariance: semi-axes k sqrt(λ_i), k² = −2 ln(1 − P).

    Returns
    -------
    dict
        ``center_m`` (mean point of impact), ``covariance_m2`` (2×2, unbiased),
        ``semi_axes_m`` (major, minor), ``angle_rad`` (major axis from the
        downrange axis toward crossrange), ``probability``.
    """
    points = np.vstack([np.asarray(downrange, dtype=float), np.asarray(crossrange, dtype=float)])
    center = points.mean(axis=1)
    cov = np.cov(points, ddof=1)
    eigenvalues, eigenvectors = np.linalg.eigh(cov)
    major = eigenvectors[:, 1]
    k = chi2_2dof_radius(probability)
    return {
        "center_m": center.tolist(),
        "covariance_m2": cov.tolist(),
        "semi_axes_m": [k * math.sqrt(max(eigenvalues[1], 0.0)),
                        k * math.sqrt(max(eigenvalues[0], 0.0))],
        "angle_rad": float(math.atan2(major[1], major[0])),
        "probability": probability,
    }


def impact_statistics(downrange, crossrange, probability: float = 0.5) -> dict:
    """CEP about the target and about the mean point of impact, mean miss, covariance ellipse.

    Parameters
    ----------
    downrange, crossrange : array_like
        Impact points relative to the target [m].
    probability : float
        Fraction held by the ellipse (:func:`covariance_ellipse`).

    Returns
    -------
    dict
        ``cep_m`` and ``cep_about_mean_m`` [m], ``mean_miss_m`` (downrange,
        crossrange) [m], ``covariance_m2`` [m²] and ``ellipse``
        (:func:`covariance_ellipse`).
    """
    ellipse = covariance_ellipse(downrange, crossrange, probability)
    return {
        "cep_m": circular_error_probable(downrange, crossrange),
        "cep_about_mean_m": circular_error_probable(downrange, crossrange,
                                                    tuple(ellipse["center_m"])),
        "mean_miss_m": {"downrange": ellipse["center_m"][0],
                        "crossrange": ellipse["center_m"][1]},
        "covariance_m2": ellipse["covariance_m2"],
        "ellipse": ellipse,
    }


# --- Monte Carlo to impact ----------------------------------------------------------------

#: The fields a targeting model knows for each vehicle when it compensates deterministically.
KNOWN_MISALIGNMENT = ("entry.angle_of_attack", "entry.misalignment_orientation")

#: Trajectory parameters of the entry correction: flight-path angle and heading at entry.
CORRECTION_PARAMETERS = ("flight_path_angle", "heading")


@functools.lru_cache(maxsize=16)
def _aim_jacobian_function(earth: str, atmosphere: str, settings):
    """``(p, Δ) -> (impact, ∂impact/∂Δ, descent rate)``, Δ = (Δγ, Δχ) the entry correction."""
    import casadi as ca

    from ..models import trajectory

    impact = trajectory.impact_function(earth, atmosphere, settings)
    n = len(trajectory.TRAJECTORY_PARAMETERS)
    selector = np.zeros((n, len(CORRECTION_PARAMETERS)))
    for j, name in enumerate(CORRECTION_PARAMETERS):
        selector[trajectory.parameter_index(name), j] = 1.0
    p = ca.MX.sym("p", n)
    delta = ca.MX.sym("delta", len(CORRECTION_PARAMETERS))
    out = impact(p=p + ca.mtimes(ca.DM(selector), delta))
    point = out["impact"]
    return ca.Function("aim_jacobian", [p, delta],
                       [point, ca.jacobian(point, delta), out["impact_descent_rate"]],
                       ["p", "delta"], ["impact", "jacobian", "impact_descent_rate"])


def _correction_rows() -> list[int]:
    from ..models import trajectory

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
    * the impact with the fixed compensation a targeting model would apply
      for the case's nominal θ_0 and plane.

    Every impact is relative to the target: where the nominal case lands with
    θ_0 = 0. The aim equations (impact = target, two equations in Δγ, Δχ)
    are the equality constraints of the compensation NLP of
    :mod:`rvcomp.targeting`; with two unknowns they have one solution, found
    here for a whole chunk at once by chord-Newton steps
    Δ ← Δ − J_f⁻¹ (impact(Δ) − target) from the fixed correction Δ_f, J_f the
    exact Jacobian (CVODES forward sensitivities) of the impact with respect
    to (γ, χ) at the nominal entry corrected by Δ_f. A sample's correction
    differs from Δ_f only by the effect of its own θ_0 and plane, however far
    the target lies from the nominal impact (Δ_f itself is solved by full
    Newton steps in :func:`monte_carlo_study`). Each step is one mapped
    integration; ``iterations`` = 2 leaves a residual under a millimetre up to
    θ_0 ≈ 45 deg (the ``aim_residual_m`` column reports it per sample). On
    much longer paths the residual is bounded by the integrator instead: a
    few millimetres with :func:`monte_carlo_integrator` aimed 150 km beyond
    the paper case's nominal impact (1e-9 tolerances bring it under 1 mm).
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

        Part of :func:`study_fingerprint`, so that resumed chunks come from
        the same study.
        """
        return (f"monte-carlo:{self.case!r}:{self.earth!r}:{self.settings!r}:"
                f"{self.iterations}:{self.target!r}:{self.impact_altitude!r}:"
                f"{self.fixed_correction!r}")

    def _impacts(self, params: np.ndarray, threads: int, labels) -> np.ndarray:
        """Impact points (2, N) of parameter columns (n_p, N) in one mapped call."""
        from ..models import trajectory

        kind = parameters.atmosphere_kind(self.case.atmosphere)
        function = trajectory.impact_function(self.earth.model, kind, self.settings)
        count = params.shape[1]
        try:
            out = _map_evaluate(function, count, threads, p=params)
        except RuntimeError:
            for j, label in enumerate(labels):
                try:
                    function(p=params[:, j])
                except RuntimeError as exc:
                    from ..models.integration import cvodes_error
                    raise cvodes_error(function, exc, f"Monte Carlo to impact, sample {label}",
                                       ) from None
            raise
        impact = np.asarray(out["impact"], dtype=float).reshape(2, count)
        descent = np.asarray(out["impact_descent_rate"], dtype=float).ravel()
        if not (np.all(np.isfinite(impact)) and np.all(descent < 0)):
            bad = int(np.nonzero(~(np.all(np.isfinite(impact), axis=0) & (descent < 0)))[0][0])
            raise SolverError("cvodes", f"Monte Carlo to impact, sample {list(labels)[bad]}",
                              "the path does not descend to impact",
                              "altitude is the independent variable and must decrease")
        return impact - np.asarray(self.target)[:, None]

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
        rows = _correction_rows()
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
            corrected = params.copy()
            corrected[rows] += delta
            misses.append(self._impacts(corrected, threads, labels))
        return delta, misses

    def __call__(self, inputs, threads: int = 1):
        import pandas as pd

        from ..models import trajectory

        labels = list(inputs.index)
        records = inputs.to_dict("records")
        def parameters(rows):
            return np.column_stack([trajectory.trajectory_parameters(
                apply_values(self.case, r), self.earth, impact_altitude=self.impact_altitude)
                for r in rows])

        true = parameters(records)
        known = parameters([{k: v for k, v in r.items() if k in KNOWN_MISALIGNMENT}
                            for r in records])
        delta, known_misses = self.compensate(known, threads, labels)
        rows = _correction_rows()
        # With only θ_0 and the plane uncertain the known entry is the true one: the chord
        # steps' first impact (at the fixed correction) and last are the fixed and
        # compensated impacts.
        same = np.array_equal(known, true)
        uncompensated = self._impacts(true, threads, labels)
        if same:
            compensated, fixed_misses = known_misses[-1], known_misses[0]
        else:
            corrected = true.copy()
            corrected[rows] += delta
            compensated = self._impacts(corrected, threads, labels)
            fixed = true.copy()
            fixed[rows] += np.asarray(self.fixed_correction)[:, None]
            fixed_misses = self._impacts(fixed, threads, labels)
        result = pd.DataFrame({
            "uncompensated_downrange_m": uncompensated[0],
            "uncompensated_crossrange_m": uncompensated[1],
            "compensated_downrange_m": compensated[0],
            "compensated_crossrange_m": compensated[1],
            "fixed_downrange_m": fixed_misses[0],
            "fixed_crossrange_m": fixed_misses[1],
            "correction_flight_path_angle_rad": delta[0],
            "correction_heading_rad": delta[1],
            "aim_residual_m": np.hypot(*known_misses[-1]),
        }, index=inputs.index)
        return pd.concat([inputs, result], axis=1)


def monte_carlo_study(case: Case, *, earth=None, settings=None, iterations: int = 2,
                      threads: int = 1) -> MonteCarloStudy:
    """Prepare a :class:`MonteCarloStudy`: the target, the fixed compensation and J_f.

    Parameters
    ----------
    case : Case
        The nominal case (its θ_0 and plane give the fixed compensation). Its
        ``[targeting]`` section, if any, gives the Earth model, the impact
        altitude and the target; without a target, the target is where the
        nominal entry lands with θ_0 = 0 (the point it was aimed at).
    earth : rvcomp.models.Earth, optional
        Overrides the section's Earth.
    settings : rvcomp.models.IntegratorSettings, optional
        Default :func:`monte_carlo_integrator`.
    iterations : int
        Chord-Newton steps of each sample's compensation (from the fixed one).

    Notes
    -----
    The fixed compensation Δ_f brings the nominal vehicle (its θ_0 and plane)
    within :data:`FIXED_AIM_TOLERANCE` of the target by Newton steps with the
    exact Jacobian at each iterate, as many as it needs (at most
    :data:`FIXED_AIM_MAX_STEPS`). On a spherical Earth, the paper case aimed
    at 150 km downrange (5.9 km beyond its nominal impact) takes 3, where
    chord steps with the Jacobian at the uncorrected entry take 5; aimed at
    (300, 30) km (150 km away) it takes 8, and the chord steps diverge. The
    Jacobian at the converged Δ_f is the J_f of the samples' chord steps.

    Raises
    ------
    SolverError
        If the target cannot be computed, the impact does not depend on the
        entry angles, or the Newton steps do not bring the nominal vehicle
        within :data:`FIXED_AIM_TOLERANCE` of the target.
    """
    from ..models import trajectory

    targeting = _case_targeting(case)
    earth = earth if earth is not None else targeting.earth
    settings = settings if settings is not None else monte_carlo_integrator()
    if not (isinstance(iterations, int) and iterations >= 1):
        raise CaseError("--iterations", iterations, "must be a positive integer")
    kind = parameters.atmosphere_kind(case.atmosphere)
    entry = trajectory.trajectory_parameters(case, earth,
                                             impact_altitude=targeting.impact_altitude)
    aim = _aim_jacobian_function(earth.model, kind, settings)
    try:
        point, jacobian, _ = (np.asarray(v, dtype=float)
                              for v in aim(trajectory.nominal_parameters(entry), np.zeros(2)))
    except RuntimeError as exc:
        from ..models.integration import cvodes_error
        raise cvodes_error(aim, exc, f"Monte Carlo target of {case.name}") from None
    if abs(np.linalg.det(jacobian)) <= 1e-12 * np.abs(jacobian).max() ** 2:
        raise SolverError("cvodes", f"Monte Carlo target of {case.name}",
                          "the impact does not depend on the entry angles",
                          "check the entry state")
    target = point.ravel() if targeting.target is None else np.asarray(targeting.target, float)
    delta, jacobian = _fixed_correction(aim, entry, target, case.name)
    return MonteCarloStudy(case, earth, settings, tuple(target),
                           tuple(map(tuple, np.linalg.inv(jacobian))), tuple(delta), iterations,
                           targeting.impact_altitude)


#: The fixed compensation's Newton steps stop once the nominal vehicle lands this near the
#: target [m]: far below the spread of any Monte Carlo, and within reach of the 1e-7
#: integrator of :func:`monte_carlo_integrator`.
FIXED_AIM_TOLERANCE = 1e-3

#: At most this many Newton steps for the fixed compensation (3 for a target kilometres
#: from the nominal impact, 8 for one 150 km away).
FIXED_AIM_MAX_STEPS = 12


def _fixed_correction(aim, entry: np.ndarray, target: np.ndarray, name: str):
    """Newton steps Δ ← Δ − J(Δ)⁻¹ (impact(Δ) − target) from Δ = 0; (Δ, J(Δ)) at the end."""
    delta = np.zeros(len(CORRECTION_PARAMETERS))
    where = f"fixed compensation of {name}"
    residuals = []
    for step in range(FIXED_AIM_MAX_STEPS + 1):
        try:
            point, jacobian, descent = (np.asarray(v, dtype=float) for v in aim(entry, delta))
        except RuntimeError as exc:
            from ..models.integration import cvodes_error
            raise cvodes_error(aim, exc, f"{where}, Newton step {step}") from None
        if not np.all(descent < 0):
            raise SolverError("newton", where, f"Newton step {step} gives a path that does not "
                              "descend to impact", "bring the target nearer the nominal impact")
        miss = point.ravel() - target
        residuals.append(float(np.hypot(*miss)))
        if not np.all(np.isfinite(miss)):
            break
        if residuals[-1] < FIXED_AIM_TOLERANCE:
            return delta, jacobian
        if step < FIXED_AIM_MAX_STEPS:
            try:
                delta = delta - np.linalg.solve(jacobian, miss)
            except np.linalg.LinAlgError:
                break
    stalled = min(residuals) < 1.0
    raise SolverError("newton", where,
                      f"the nominal vehicle still misses the target by {residuals[-1]:.4g} m "
                      f"after {len(residuals) - 1} Newton steps (residuals "
                      + ", ".join(f"{r:.3g}" for r in residuals) + " m)",
                      "the steps stall at the integration noise: pass tighter integrator "
                      "settings (rtol, atol)" if stalled else
                      "the target may be out of reach of entry-angle corrections; bring it "
                      "nearer the nominal impact")


def _case_targeting(case: Case):
    from .. import targeting

    settings = case.sections.get("targeting")
    return settings if settings is not None else targeting.TargetingSettings()


def monte_carlo_integrator():
    """CVODES settings of Monte Carlo impacts: Adams, rtol = atol = 1e-7.

    Against rtol = atol = 1e-11 they move the impact points of the paper case
    with θ_0 up to 10 deg by at most 1.3 mm (the 1e-10 default of
    :mod:`rvcomp.models.trajectory`: 3 µm), and take half the time (measured, 64
    samples: 6.5 against 13.7 ms per impact). ``IntegratorSettings(jit=True)``
    passed as ``settings`` compiles the model with the system C compiler, about
    20 % faster here.
    """
    from ..models import trajectory

    return IntegratorSettings(method="adams", rtol=1e-7, atol=1e-7)


def monte_carlo(case: Case, samples: int | None = None, seed: int | None = None, *,
                uncertainty: Uncertainty | None = None, out=None, workers: int = 1,
                threads: int = 1, client=None, chunk_size: int | None = None,
                progress: bool = True, earth=None, settings=None, iterations: int = 2):
    """A Monte Carlo study of the impact points, with and without compensation.

    Parameters
    ----------
    case : Case
        Nominal case with an ``[uncertainty]`` section (or pass ``uncertainty``).
    samples, seed : int, optional
        Default from the section (seed 0 if none).
    uncertainty : Uncertainty, optional
    out, workers, threads, client, chunk_size, progress
        See :func:`run_chunks`.
    earth, settings, iterations
        See :func:`monte_carlo_study`.

    Returns
    -------
    MonteCarloResult
    """
    started = time.perf_counter()
    inputs = draw_samples(case, uncertainty, samples, seed)
    study = monte_carlo_study(case, earth=earth, settings=settings, iterations=iterations)
    table = run_chunks(study, inputs, chunk_size=chunk_size, workers=workers, threads=threads,
                       client=client, out=out, progress=progress, label="monte carlo")
    return MonteCarloResult(table=table, study=study,
                            seed=seed if seed is not None else _section_seed(case, uncertainty),
                            wall_time=time.perf_counter() - started)


def _section_seed(case, uncertainty) -> int:
    u = uncertainty if uncertainty is not None else case.sections.get("uncertainty")
    return u.seed if u is not None and u.seed is not None else 0


@dataclass
class MonteCarloResult:
    """A Monte Carlo table and its statistics (SI).

    Attributes
    ----------
    table : pandas.DataFrame
        One row per sample: the sampled fields, then the misses relative to
        the target (``uncompensated_*``, ``compensated_*``, ``fixed_*``
        downrange and crossrange [m]), the entry correction and the aim residual.
    study : MonteCarloStudy
    seed : int
    wall_time : float
        [s], sampling, preparation and integration.
    """

    table: object
    study: MonteCarloStudy
    seed: int
    wall_time: float = 0.0

    def statistics(self, which: str = "uncompensated", probability: float = 0.5) -> dict:
        """:func:`impact_statistics` of ``"uncompensated"``, ``"compensated"`` or ``"fixed"``.

        Parameters
        ----------
        which : {"uncompensated", "compensated", "fixed"}
            The impacts: as aimed, compensated for each sample's known
            misalignment, or with the nominal case's fixed compensation.
        probability : float
            Fraction held by the covariance ellipse.

        Returns
        -------
        dict
            As :func:`impact_statistics` [m, m²].
        """
        return impact_statistics(self.table[f"{which}_downrange_m"],
                                 self.table[f"{which}_crossrange_m"], probability)

    def to_dict(self) -> dict:
        """The summary ``rvcomp montecarlo --json`` prints (SI)."""
        stats = {k: self.statistics(k) for k in ("uncompensated", "compensated", "fixed")}
        un = stats["uncompensated"]
        return {
            "samples": int(len(self.table)),
            "seed": int(self.seed),
            "cep_m": {k: s["cep_m"] for k, s in stats.items()},
            "mean_miss_m": un["mean_miss_m"],
            "covariance_m2": un["covariance_m2"],
            "ellipse_50": {k: {"center_m": s["ellipse"]["center_m"],
                               "semi_axes_m": s["ellipse"]["semi_axes_m"],
                               "angle_rad": s["ellipse"]["angle_rad"]}
                           for k, s in stats.items()},
            "statistics": {k: {"cep_m": s["cep_m"], "cep_about_mean_m": s["cep_about_mean_m"],
                               "mean_miss_m": s["mean_miss_m"],
                               "covariance_m2": s["covariance_m2"]} for k, s in stats.items()},
            "target_m": {"downrange": self.study.target[0], "crossrange": self.study.target[1]},
            "fixed_correction": {"flight_path_angle_rad": self.study.fixed_correction[0],
                                 "heading_rad": self.study.fixed_correction[1]},
            "max_aim_residual_m": float(self.table["aim_residual_m"].max()),
            "wall_s": self.wall_time,
        }
