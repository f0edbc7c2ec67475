"""Correction tables: the exact compensation solved over a grid of case fields.

A targeting system does not solve an NLP at fire time; it carries a correction
model built from exact solves. :func:`correction_table` solves the
compensation NLP of :func:`~rvcomp.targeting.compensate` (the same solver, the
same bounds, the same independent re-simulation of the residual) at every
point of a grid of study fields (:data:`rvcomp.case.fields.STUDY_FIELDS`),
each solve warm-started from its neighbour's solution along a snake path
through the grid, and returns the corrections as an :class:`xarray.Dataset`.
A point whose solve fails is recorded with its status, not fatal; with
``out`` the Dataset is written as netCDF every few points, and a rerun with the
same inputs continues from it.

The points are solved as a study (:func:`rvcomp.studies.run_study`): in
chunks of consecutive points along the snake path, in this process, in
worker processes or on Dask; ``out`` is written after each chunk.
"""

from __future__ import annotations

import hashlib
import json
import os
import pathlib
import tempfile
import time
from dataclasses import dataclass

import numpy as np

from ..errors import CaseError, SolverError
from ..io import require_tables

__all__ = ["GridAxis", "parse_grid_axis", "correction_variable_names", "correction_table",
           "table_fingerprint", "STATUS_UNSOLVED", "STATUS_SOLVED", "STATUS_FAILED",
           "failed_points", "grid_domain", "write_netcdf", "snake_order",
           "CompensationTableStudy"]

#: ``solver_status`` codes.
STATUS_UNSOLVED, STATUS_SOLVED, STATUS_FAILED = -1, 0, 1

#: Long names of the correction variables, by the corrected entry variable.
_DELTA_LONG_NAMES = {"flight_path_angle": "change of the entry flight-path angle",
                     "heading": "change of the entry heading",
                     "azimuth": "change of the entry azimuth",
                     "speed": "change of the entry speed"}


@dataclass(frozen=True)
class GridAxis:
    """One axis of a correction table: a study field and its values.

    Attributes
    ----------
    field : str
        Dotted study field (``entry.angle_of_attack``).
    values : ndarray
        The grid values [SI], increasing.
    spec : str
        The specification as written (``entry.angle_of_attack=0 deg:20 deg:5``).
    """

    field: str
    values: np.ndarray
    spec: str

    @property
    def unit(self) -> str:
        """The SI unit of the field (``""`` for a dimensionless one)."""
        from ..case.fields import STUDY_FIELDS
        from ..units import KINDS

        return KINDS[STUDY_FIELDS[self.field]][0]


def parse_grid_axis(text, source: str = "--grid") -> GridAxis:
    """Parse ``NAME=START:STOP:N`` with units into a grid axis (at least 2 points).

    Parameters
    ----------
    text : str or GridAxis
        The specification (the unit may be written once, on STOP), e.g.
        ``entry.misalignment_orientation=0:360 deg:13``; a GridAxis is returned as is.
    source : str
        The option named in errors.

    Returns
    -------
    GridAxis

    Raises
    ------
    CaseError
        Naming ``source`` and the text: a field a study cannot vary, a bad
        unit, N < 2, or START >= STOP.
    """
    if isinstance(text, GridAxis):
        return text
    from ..studies.sweep import parse_sweep_parameter

    try:
        name, values = parse_sweep_parameter(str(text), source)
    except CaseError as exc:
        if exc.value == text:
            raise
        # Echo the whole specification, and name the part that is wrong.
        raise CaseError(source, text, f"{exc.value!r}: {exc.allowed}") from None
    if len(values) < 2:
        raise CaseError(source, text, "a grid axis needs N >= 2 points")
    if not values[0] < values[-1]:
        raise CaseError(source, text, "START must be below STOP")
    return GridAxis(name, np.asarray(values, dtype=float), str(text))


def correction_variable_names(settings) -> list:
    """The Dataset's correction variables of the corrected entry variables.

    Parameters
    ----------
    settings : TargetingSettings
        Its ``variables`` and Earth (on wgs84 the heading is the azimuth).

    Returns
    -------
    list of str
        ``delta_flight_path_angle``, ``delta_heading`` (``delta_azimuth`` on
        wgs84), and ``delta_speed`` when the speed is corrected.
    """
    wgs84 = settings.earth.model == "wgs84"
    return [f"delta_{'azimuth' if (name == 'heading' and wgs84) else name}"
            for name in settings.variables]


def table_fingerprint(case, settings, axes) -> str:
    """A hash of what determines a correction table: the case, the settings and the grid.

    Parameters
    ----------
    case : Case
        The nominal case.
    settings : TargetingSettings
        The targeting settings.
    axes : sequence of GridAxis
        The grid.

    Returns
    -------
    str
        SHA-256 hex digest, with the rvcomp version.
    """
    from .. import __version__

    text = [f"rvcomp {__version__}", repr(case), repr(settings)]
    text += [f"{a.field}:{np.asarray(a.values).tobytes().hex()}" for a in axes]
    return hashlib.sha256("\n".join(text).encode()).hexdigest()


def grid_domain(dataset) -> dict:
    """The box a correction table covers: field -> (low, high) [SI], in grid order.

    Parameters
    ----------
    dataset : xarray.Dataset
        A table of :func:`correction_table`.

    Returns
    -------
    dict
    """
    return {name: (float(dataset[name].values[0]), float(dataset[name].values[-1]))
            for name in json.loads(dataset.attrs["grid_fields"])}


def failed_points(dataset) -> list:
    """The grid points whose solve failed: their field values [SI] and the solver's message.

    Parameters
    ----------
    dataset : xarray.Dataset
        A table of :func:`correction_table`.

    Returns
    -------
    list of dict
        ``{"point": {field: value}, "status": ..., "message": ...}``.
    """
    fields = json.loads(dataset.attrs["grid_fields"])
    status = dataset["solver_status"].values
    failed = []
    for index in zip(*np.nonzero(status == STATUS_FAILED), strict=True):
        failed.append({"point": {f: float(dataset[f].values[i])
                                 for f, i in zip(fields, index, strict=True)},
                       "status": "failed",
                       "message": str(dataset["solver_message"].values[index])})
    return failed


def snake_order(shape) -> list:
    """Every index of a grid, each next to the one before (the inner axes reverse by turns).

    The path along which :func:`correction_table` warm-starts each solve from the last.
    """
    if len(shape) == 1:
        return [(i,) for i in range(shape[0])]
    inner = snake_order(shape[1:])
    order = []
    for i in range(shape[0]):
        order += [(i, *rest) for rest in (inner if i % 2 == 0 else inner[::-1])]
    return order


def _check_grid(case, axes) -> None:
    """Refuse grid values the case would reject, naming the axis (before any solve)."""
    from ..case.fields import apply_values, rejected_rows

    fields = [a.field for a in axes]
    if len(set(fields)) != len(fields):
        raise CaseError("--grid", [a.spec for a in axes], "names the same field twice")
    for axis in axes:
        bad = rejected_rows(case, {axis.field: axis.values})
        if bad.any():
            value = float(axis.values[np.argmax(bad)])
            try:
                apply_values(case, {axis.field: value}).validate()
            except CaseError as exc:
                raise CaseError("--grid", axis.spec, f"the case rejects {axis.field} = "
                                f"{value:.6g} [SI]: {exc.allowed}") from None
            raise CaseError("--grid", axis.spec, f"the case rejects {axis.field} = {value:.6g}")


def _empty_dataset(case, settings, axes, fingerprint: str):
    """The table before any solve: NaN corrections, every point unsolved."""
    import xarray as xr

    from .. import __version__
    from ..case.fields import STUDY_FIELDS
    from ..units import KINDS

    dims = [a.field for a in axes]
    shape = tuple(len(a.values) for a in axes)
    coords = {a.field: (a.field, np.asarray(a.values, dtype=float),
                        {"units": a.unit or "1", "long_name": a.field,
                         "kind": STUDY_FIELDS[a.field]}) for a in axes}
    nan = np.full(shape, np.nan)
    variables = {}
    for var, name in zip(correction_variable_names(settings), settings.variables, strict=True):
        variables[var] = (dims, nan.copy(), {
            "units": "m/s" if name == "speed" else "rad",
            "long_name": _DELTA_LONG_NAMES[var[len("delta_"):]]})
    for var, long_name in (
            ("aim_offset_downrange", "aim-point offset: corrected entry without misalignment "
                                     "minus the target, downrange"),
            ("aim_offset_crossrange", "aim-point offset, crossrange"),
            ("uncompensated_miss_downrange", "miss of the uncorrected misaligned entry, "
                                             "downrange"),
            ("uncompensated_miss_crossrange", "miss of the uncorrected misaligned entry, "
                                              "crossrange"),
            ("residual_miss", "distance of the corrected misaligned impact from the target, "
                              "by independent re-simulation")):
        variables[var] = (dims, nan.copy(), {"units": "m", "long_name": long_name})
    variables["solver_status"] = (dims, np.full(shape, STATUS_UNSOLVED, dtype=np.int8), {
        "long_name": "state of the point's compensation solve", "units": "1",
        "flag_values": np.array([STATUS_UNSOLVED, STATUS_SOLVED, STATUS_FAILED], dtype=np.int8),
        "flag_meanings": "unsolved solved failed"})
    variables["solved"] = (dims, np.zeros(shape, dtype=np.int8), {
        "long_name": "1 where the point was attempted (solved or failed)", "units": "1"})
    variables["ipopt_iterations"] = (dims, np.full(shape, -1, dtype=np.int32), {
        "long_name": "IPOPT iterations of the point's solve", "units": "1"})
    variables["solver_message"] = (dims, np.full(shape, "", dtype=object), {
        "long_name": "IPOPT's status, or why the point failed"})
    kinds = {a.field: KINDS[STUDY_FIELDS[a.field]][0] for a in axes}
    attrs = {"title": "rvcomp targeting correction table", "case": case.name,
             "earth_model": settings.earth.model, "rvcomp_version": __version__,
             "grid_specs": json.dumps([a.spec for a in axes]),
             "grid_fields": json.dumps(dims), "grid_units": json.dumps(kinds),
             "correction_variables": json.dumps(list(settings.variables)),
             "residual_measured_by": f"re-simulation ({settings.reference_integrator.method}, "
                                     f"rtol {settings.reference_integrator.rtol:g})",
             "fingerprint": fingerprint, "complete": 0, "wall_s": 0.0}
    return xr.Dataset(variables, coords=coords, attrs=attrs)


#: The per-point results a study chunk returns, besides the corrections.
_POINT_COLUMNS = ("aim_offset_downrange", "aim_offset_crossrange",
                  "uncompensated_miss_downrange", "uncompensated_miss_crossrange",
                  "residual_miss", "solver_status", "ipopt_iterations", "solver_message")


def _point_record(result, names) -> dict:
    """One solved point's row: the corrections, aim offset, misses and IPOPT's report."""
    record = {var: result.correction[name]
              for var, name in zip(names, result.settings.variables, strict=True)}
    record.update(aim_offset_downrange=result.aim_offset[0],
                  aim_offset_crossrange=result.aim_offset[1],
                  uncompensated_miss_downrange=result.miss.vector[0],
                  uncompensated_miss_crossrange=result.miss.vector[1],
                  residual_miss=result.residual_miss, solver_status=STATUS_SOLVED,
                  ipopt_iterations=result.solver.iterations,
                  solver_message=result.solver.status)
    return record


@dataclass(frozen=True)
class CompensationTableStudy:
    """The study evaluator of a correction table (:func:`rvcomp.studies.run_study`).

    Called with rows of grid points (study fields [SI], indexed by the point's
    flat index in the grid), it compensates each in turn, warm-started from
    the row before, and returns one row of results per point; a failed solve
    gives a row with ``solver_status`` :data:`STATUS_FAILED` and the message.

    Attributes
    ----------
    case : Case
        The nominal case.
    settings : TargetingSettings
        The targeting settings of every point.
    fields : tuple of str
        The grid's study fields, the columns of the rows.
    """

    case: object
    settings: object
    fields: tuple

    def fingerprint(self) -> str:
        """Text that identifies what the study computes (the case, settings and fields)."""
        return f"correction-table:{self.case!r}:{self.settings!r}:{self.fields!r}"

    def __call__(self, rows, threads: int = 1):
        """The results of ``rows`` (one per grid point), in their order.

        Parameters
        ----------
        rows : pandas.DataFrame
            One column per field of :attr:`fields` [SI]; the index is kept.
        threads : int
            Unused: the solves are sequential, each warm-started from the last.

        Returns
        -------
        pandas.DataFrame
        """
        import pandas as pd

        from ..case.fields import apply_values
        from .compensation import compensate

        names = correction_variable_names(self.settings)
        records, previous = [], None
        for values in rows[list(self.fields)].to_numpy(dtype=float):
            point = apply_values(self.case, dict(zip(self.fields, values, strict=True)))
            try:
                previous = compensate(point, self.settings, warm_start=previous)
                records.append(_point_record(previous, names))
            except SolverError as exc:
                previous = None
                records.append({"solver_status": STATUS_FAILED, "solver_message": str(exc)})
        table = pd.DataFrame.from_records(records, index=rows.index)
        return table.reindex(columns=[*names, *_POINT_COLUMNS])


def _store_chunk(dataset, table) -> None:
    """Put a chunk's results into the table, at the points its index names."""
    shape = dataset["solver_status"].shape
    indices = np.unravel_index(table.index.to_numpy(dtype=np.int64), shape)
    for name in table.columns:
        column = table[name].to_numpy()
        if name == "solver_message":
            column = np.array([v if isinstance(v, str) else "" for v in column], dtype=object)
        elif name == "ipopt_iterations":
            column = np.nan_to_num(column.astype(float), nan=-1).astype(np.int32)
        dataset[name].values[indices] = column
    dataset["solved"].values[indices] = 1


def write_netcdf(dataset, path) -> None:
    """Write a table as netCDF-4 so that it appears whole or not at all.

    Parameters
    ----------
    dataset : xarray.Dataset
        The table.
    path : str or os.PathLike
        The ``.nc`` file; its folder must exist.
    """
    path = pathlib.Path(path)
    descriptor, temporary = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp",
                                             dir=path.parent)
    os.close(descriptor)
    try:
        dataset.to_netcdf(temporary, engine="netcdf4")
        os.chmod(temporary, 0o666 & ~_umask())
        os.replace(temporary, path)
    except BaseException:
        pathlib.Path(temporary).unlink(missing_ok=True)
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _resume(out, fingerprint: str, force: bool):
    """The partial table at ``out`` of the same inputs, or None to start afresh."""
    import xarray as xr

    path = pathlib.Path(out)
    if not path.is_file():
        return None
    try:
        with xr.open_dataset(path, engine="netcdf4") as stored:
            previous = stored.load()
    except (OSError, ValueError):
        previous = None
    if previous is not None and previous.attrs.get("fingerprint") == fingerprint:
        if previous["solver_message"].dtype != object:
            previous["solver_message"] = previous["solver_message"].astype(object)
        return previous
    if not force:
        raise CaseError("--out", str(out), "holds a table of other inputs (another case, "
                        "settings or grid); pass --force to replace it, or choose another name")
    return None


def correction_table(case, grid, settings=None, *, out=None, checkpoint_every: int = 10,
                     workers: int = 1, client=None, force: bool = False, progress=None,
                     on_write=None):
    """Solve the exact compensation at every point of a grid of case fields.

    Each point is the case with the grid's field values
    (:func:`~rvcomp.case.fields.apply_values`), compensated by
    :func:`~rvcomp.targeting.compensate` with the case's targeting settings,
    warm-started from the previous point of a snake path through the grid.

    Parameters
    ----------
    case : Case
        The nominal case.
    grid : sequence of str or GridAxis
        The axes, ``"field=START:STOP:N"`` with units (:func:`parse_grid_axis`).
    settings : TargetingSettings, optional
        Default: the case's ``[targeting]`` section.
    out : str or os.PathLike, optional
        A netCDF file written every ``checkpoint_every`` points and at the end;
        a partial table there of the same inputs (:func:`table_fingerprint`)
        is continued, its attempted points skipped.
    checkpoint_every : int
        Points per chunk of the study (:func:`rvcomp.studies.run_study`):
        ``out`` is written after each chunk.
    workers : int
        Local worker processes solving chunks side by side (the points of a
        chunk warm-started one from the other).
    client : distributed.Client, optional
        Solve the chunks on this Dask cluster instead.
    force : bool
        Replace a table of other inputs at ``out`` (else a CaseError).
    progress : callable, optional
        Called as ``progress(done, total)`` after each chunk (points attempted).
    on_write : callable, optional
        Called with ``out`` after each write (the CLI marks the file as its own).

    Returns
    -------
    xarray.Dataset
        One dimension per grid axis (coordinates in SI, ``units`` and
        ``long_name`` attributes); the corrections ``delta_*`` [rad, m/s], the
        aim offset, the uncompensated miss and the residual miss [m],
        ``solver_status`` (:data:`STATUS_SOLVED`, :data:`STATUS_FAILED`) and
        ``solver_message``; the attributes name the case, the Earth model, the
        rvcomp version and the grid.

    Raises
    ------
    CaseError
        A bad grid specification, a grid value the case rejects, or a table
        of other inputs at ``out`` without ``force``.
    """
    from ..case.targeting import case_targeting_settings

    require_tables("out", out)
    axes = [parse_grid_axis(text) for text in grid]
    if not axes:
        raise CaseError("--grid", [], "give at least one grid axis")
    settings = settings or case_targeting_settings(case)
    settings.validate()
    _check_grid(case, axes)
    fingerprint = table_fingerprint(case, settings, axes)
    if out and not pathlib.Path(out).parent.is_dir():
        raise CaseError("out", str(out), f"the folder {str(pathlib.Path(out).parent)!r} does "
                        "not exist; create it first")
    dataset = _resume(out, fingerprint, force) if out else None
    if dataset is None:
        dataset = _empty_dataset(case, settings, axes, fingerprint)
    started = time.perf_counter() - float(dataset.attrs.get("wall_s", 0.0))
    # On Ctrl-C the chunks finished are in ``out`` already: the rerun continues from them.
    solved = _solve_points(CompensationTableStudy(case, settings, tuple(a.field for a in axes)),
                           axes, dataset, out, checkpoint_every, workers, client, progress,
                           on_write, started)
    if solved:  # a finished table read back keeps the time its solves took
        dataset.attrs["wall_s"] = time.perf_counter() - started
    dataset.attrs["complete"] = 1
    if out:
        _write(dataset, out, on_write)
    return dataset


def _unsolved_rows(axes, dataset):
    """The grid points not yet attempted, in snake order, indexed by their flat index."""
    import pandas as pd

    shape = tuple(len(a.values) for a in axes)
    order = [index for index in snake_order(shape) if not dataset["solved"].values[index]]
    flat = [int(np.ravel_multi_index(index, shape)) for index in order]
    return pd.DataFrame({a.field: [float(a.values[index[k]]) for index in order]
                         for k, a in enumerate(axes)}, index=pd.Index(flat, name="point"))


def _solve_points(study, axes, dataset, out, checkpoint_every, workers, client, progress,
                  on_write, started) -> bool:
    """Solve the unattempted points as a study, chunk by chunk, writing ``out`` after each.

    Returns whether there was any point left to solve.
    """
    from ..studies.runner import StudyInterrupted, run_study

    rows = _unsolved_rows(axes, dataset)
    if rows.empty:
        return False
    total = int(dataset["solved"].size)
    stored_chunks = []

    def stored(index, table):
        _store_chunk(dataset, table)
        if out:
            dataset.attrs["wall_s"] = time.perf_counter() - started
            _write(dataset, out, on_write)
        stored_chunks.append(index)
        if progress is not None:
            progress(int(dataset["solved"].sum()), total)

    try:
        run_study(study, rows, chunk_size=checkpoint_every, workers=workers, client=client,
                  progress=False, command="table", on_chunk=stored)
    except StudyInterrupted:
        if not out:
            raise
        # The runner stored nothing itself: say what this table kept, and where.
        raise StudyInterrupted(len(stored_chunks), -(-len(rows) // checkpoint_every),
                               out) from None
    return True


def _write(dataset, out, on_write) -> None:
    write_netcdf(dataset, out)
    if on_write is not None:
        on_write(out)
