"""Batches of integrations: one CasADi ``Function.map`` call per chunk of rows.

A chunk of a study is evaluated by one call of ``function.map(count)`` over
the cached CVODES integrator, with no Python loop per row. When the mapped
call fails, the rows are re-run one at a time to name the first one that
fails (slower, but only on the way to an error).

Threads
    ``threads`` > 1 maps with ``Function.map(count, "thread", threads)``.
    Measured on a 2-core machine (CasADi 3.8.2 wheel, load about 2, medians
    of 5 interleaved runs in each of two sessions), it runs 0.97-1.05 times
    as fast as the serial map on 64 trajectories to impact and 1.0-1.13
    times on the robust compensation's 16 mapped trajectories with their
    sensitivities, though its threads keep up to 1.8 CPUs busy; a 128-sample
    Monte Carlo runs 0.93-1.03 times as fast with ``threads=2``, and 1.65-1.9
    times as fast on two worker processes. Parallelism across cores comes
    from worker processes (:func:`rvcomp.studies.runner.run_chunks`).
"""

from __future__ import annotations

import math

import numpy as np

from ..caching import built_once
from ..case.targeting import case_targeting_settings
from ..errors import SolverError
from ..models import trajectory
from ..models.integration import cvodes_error
from ..simulation.trajectory import resolve_ground_frame
from ..theory.ground_miss import closed_form_miss

__all__ = ["mapped_function", "evaluate_mapped", "integrate_batch", "impact_batch",
           "ground_misses"]


@built_once(maxsize=64)
def mapped_function(function, count: int, threads: int = 1):
    """``function.map(count)``, serial or with CasADi threads, cached per chunk size.

    Parameters
    ----------
    function : casadi.Function
        The function of one row (column of inputs).
    count : int
        Rows per call.
    threads : int
        1: ``map(count, "serial")``; more: ``map(count, "thread", threads)``
        (no faster on CVODES integrators, see the module notes).

    Returns
    -------
    casadi.Function
    """
    if threads > 1:
        return function.map(count, "thread", threads)
    return function.map(count, "serial")


def evaluate_mapped(function, count: int, threads: int, **inputs) -> dict:
    """Evaluate ``function`` on ``count`` columns of inputs with one mapped call.

    Parameters
    ----------
    function : casadi.Function
        The function of one row.
    count : int
        Number of columns of every input.
    threads : int
        See :func:`mapped_function`.
    **inputs
        The named inputs, one column per row.

    Returns
    -------
    dict
        The named outputs, one column per row (``casadi.DM``).

    Raises
    ------
    RuntimeError
        As CasADi raises it; see :func:`integrate_batch` for the row that failed.
    """
    return mapped_function(function, count, threads)(**inputs)


def _raise_for_failing_row(function, inputs: dict, labels, where: str, hint: str) -> None:
    """Evaluate the rows one by one; raise a SolverError naming the first that fails."""
    for j, label in enumerate(labels):
        try:
            function(**{name: value[:, j] for name, value in inputs.items()})
        except RuntimeError as exc:
            raise cvodes_error(function, exc, f"{where}, row {label}", hint=hint) from None


def _call_mapped(function, threads: int, labels, where: str, hint: str = "",
                 **inputs) -> dict:
    """:func:`evaluate_mapped`, with a CVODES failure turned into a SolverError naming the row."""
    count = next(iter(inputs.values())).shape[1]
    try:
        return evaluate_mapped(function, count, threads, **inputs)
    except RuntimeError:
        _raise_for_failing_row(function, inputs, labels, where, hint)
        raise


def _refuse_bad_rows(good: np.ndarray, labels, where: str, reason: str, hint: str = "") -> None:
    """Raise a SolverError naming the first row whose ``good`` flag is false."""
    if not np.all(good):
        bad = int(np.nonzero(~good)[0][0])
        raise SolverError("cvodes", f"{where}, row {list(labels)[bad]}", reason, hint)


_NOT_DESCENDING = (f"the path does not descend all the way to impact (the descent rate fell "
                   f"below {trajectory.MINIMUM_DESCENT_RATE:g} m/s)",
                   "altitude is the independent variable and must decrease monotonically "
                   "from entry to impact")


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
    out = _call_mapped(integrator, threads, labels, where, x0=x0, p=params)
    xf = np.asarray(out["xf"])
    states = xf.reshape(xf.shape[0], x0.shape[1], -1)
    _refuse_bad_rows(np.all(np.isfinite(states), axis=(0, 2)), labels, where,
                     "non-finite state in the solution")
    return states


def impact_batch(function, params: np.ndarray, threads: int, labels, where: str) -> np.ndarray:
    """Impact points of parameter columns with one mapped call, every path checked.

    Parameters
    ----------
    function : casadi.Function
        :func:`rvcomp.models.trajectory.impact_function`.
    params : ndarray, shape (len(TRAJECTORY_PARAMETERS), N)
        Trajectory parameters, SI (:func:`rvcomp.models.trajectory.trajectory_parameters`).
    threads : int
        CasADi threads of the mapped call (1: serial).
    labels : sequence
        Row labels, named in errors.
    where : str
        What is computed, named in errors.

    Returns
    -------
    ndarray, shape (2, N)
        (downrange, crossrange) of each impact [m].

    Raises
    ------
    SolverError
        Naming the first row whose integration fails, whose impact is not
        finite, or whose path does not descend all the way (its ascent
        measure, :data:`rvcomp.models.trajectory.STATES`, is not zero).
    """
    out = _call_mapped(function, threads, labels, where, trajectory.DESCENT_HINT, p=params)
    count = params.shape[1]
    impact = np.asarray(out["impact"], dtype=float).reshape(2, count)
    ascent = np.asarray(out["ascent"], dtype=float).ravel()
    _refuse_bad_rows(np.all(np.isfinite(impact), axis=0) & np.isfinite(ascent), labels, where,
                     "non-finite impact point")
    _refuse_bad_rows(ascent == 0, labels, where, *_NOT_DESCENDING)
    return impact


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
        ``miss_downrange_m``, ``miss_crossrange_m``, ``miss_m`` (its
        magnitude) [m] and, when every case is a ``"zero-coning"`` entry, the
        ``closed_form_miss_*`` columns of Eq. 27 with the h_1 of Eq. 30 [m]
        (:func:`rvcomp.theory.ground_miss.closed_form_miss`).

    Raises
    ------
    SolverError
        Naming the first row whose integration fails, whose impact point is
        not finite, or whose path does not descend all the way to impact.
    """
    import pandas as pd

    section = case_targeting_settings(cases[0])
    # wgs84: each case's miss in the ground frame at its own nominal impact.
    earths = [resolve_ground_frame(c, section.earth, section.reference_integrator,
                                   impact_altitude=section.impact_altitude) for c in cases]
    params = np.column_stack([trajectory.trajectory_parameters(
        c, e, impact_altitude=section.impact_altitude)
        for c, e in zip(cases, earths, strict=True)])
    function = trajectory.miss_function(trajectory.model_structure(cases[0], earths[0]), None,
                                        section.integrator)
    where = "ground miss of a study"
    out = _call_mapped(function, threads, labels, where, trajectory.DESCENT_HINT, p=params)
    miss = np.asarray(out["miss"], dtype=float).reshape(2, len(cases))
    ascent = np.asarray(out["ascent"], dtype=float).ravel()
    _refuse_bad_rows(np.all(np.isfinite(miss), axis=0) & np.isfinite(ascent), labels, where,
                     "non-finite impact point")
    _refuse_bad_rows(ascent == 0, labels, where, *_NOT_DESCENDING)
    columns = {"miss_downrange_m": miss[0], "miss_crossrange_m": miss[1],
               "miss_m": np.hypot(miss[0], miss[1])}
    if all(c.entry.motion == "zero-coning" for c in cases):
        closed = [closed_form_miss(c) for c in cases]
        columns.update({"closed_form_miss_downrange_m": [m.downrange for m in closed],
                        "closed_form_miss_crossrange_m": [m.crossrange for m in closed],
                        "closed_form_miss_m": [math.hypot(m.downrange, m.crossrange)
                                               for m in closed]})
    return pd.DataFrame(columns, index=labels)
