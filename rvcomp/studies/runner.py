"""Running a study chunk by chunk: in this process, in worker processes, or on Dask.

A study is an *evaluator*, a picklable callable ``evaluate(chunk, threads=...)
-> table`` with a ``fingerprint()`` method (:class:`~rvcomp.studies.sweep.StraightPathStudy`,
:class:`~rvcomp.studies.montecarlo.MonteCarloStudy`), and a table of input
rows. :func:`run_chunks` cuts the rows into chunks, evaluates each with one
batched call (:mod:`rvcomp.studies.batch`) on the chosen backend, and keeps
every finished chunk in a :class:`ChunkStore` so that an interrupted run
resumes.

Worker processes
    ``workers`` > 1 runs the chunks in a :class:`concurrent.futures.ProcessPoolExecutor`
    with the platform's default start method (``fork`` on Linux before
    Python 3.14, ``spawn`` on macOS and Windows) or the ``mp_context`` given.
    The evaluator and each chunk are pickled to the workers, which build
    (and cache) their own CasADi integrators; under ``spawn`` a script that
    starts a study must guard its entry point with
    ``if __name__ == "__main__":``, as for any process pool.
Resumable output
    With ``out``, each finished chunk is written atomically beside the final
    file (``<out>.parts/``) with a fingerprint of the study; running the same
    study again skips the chunks already there, and the final table is the
    same as that of an uninterrupted run, bit for bit.
"""

from __future__ import annotations

import concurrent.futures
import hashlib
import json
import math
import pathlib
import sys
from contextlib import closing

import numpy as np

from ..errors import CaseError
from ..io import atomic_write, write_json
from .tables import write_table

__all__ = ["default_chunk_size", "study_fingerprint", "ChunkStore", "run_chunks"]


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
    import pandas as pd

    from .. import __version__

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

    Parameters
    ----------
    out : str or os.PathLike
        The study's final table.
    fingerprint : str
        :func:`study_fingerprint` of the study.
    chunks : int
        Number of chunks of the study (recorded in the manifest).

    Raises
    ------
    CaseError
        If ``<out>.parts/`` holds chunks of a study with another fingerprint.
    """

    def __init__(self, out, fingerprint: str, chunks: int):
        self.out = pathlib.Path(out)
        self.folder = self.out.with_name(self.out.name + ".parts")
        self.fingerprint = fingerprint
        manifest = self.folder / "manifest.json"
        if not manifest.exists():
            write_json({"fingerprint": fingerprint, "chunks": chunks}, manifest)
            return
        try:
            previous = json.loads(manifest.read_text())
        except (OSError, ValueError):
            previous = {}
        if previous.get("fingerprint") != fingerprint:
            raise CaseError("--out", str(self.out),
                            f"{self.folder} holds chunks of a different study (another case, "
                            "seed, sample count or chunk size); delete it or choose another "
                            "output file")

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


def run_chunks(evaluate, inputs, *, chunk_size: int | None = None, workers: int = 1,
               threads: int = 1, client=None, out=None, progress: bool = True,
               label: str = "study", on_chunk=None, mp_context=None):
    """Evaluate a study's rows chunk by chunk, writing each chunk as it completes.

    Parameters
    ----------
    evaluate : callable
        ``evaluate(chunk_table, threads=...) -> table`` with a ``fingerprint()``
        method, e.g. :class:`~rvcomp.studies.sweep.StraightPathStudy`; it must
        pickle for ``workers`` and ``client``.
    inputs : pandas.DataFrame
        One row per variation.
    chunk_size : int, optional
        Rows per chunk (one ``Function.map`` call each); default
        :func:`default_chunk_size`. Results do not depend on it.
    workers : int
        Local worker processes; 1 evaluates in this process.
    threads : int
        Threads of CasADi's ``Function.map(n, "thread", threads)`` inside a
        chunk. Measured, they do not make CVODES integrations faster (see
        :mod:`rvcomp.studies.batch`); parallelism across cores comes from
        ``workers``.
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
    mp_context : multiprocessing context, optional
        Start method of the worker processes
        (``multiprocessing.get_context("spawn")``, ...); default the
        platform's.

    Returns
    -------
    pandas.DataFrame
        All rows, in input order.

    Raises
    ------
    CaseError
        For a bad ``workers`` or ``threads``, no rows, or ``out`` holding
        chunks of another study.
    """
    import pandas as pd

    _check_positive("--workers", workers)
    _check_positive("--threads", threads)
    if len(inputs) == 0:
        raise CaseError("(study)", 0, "has no rows to evaluate")
    size = chunk_size or default_chunk_size(len(inputs), workers)
    chunks = {k: inputs.iloc[s:s + size] for k, s in enumerate(range(0, len(inputs), size))}
    store = None
    if out is not None:
        store = ChunkStore(out, study_fingerprint(evaluate, inputs, size), len(chunks))
    results = {k: store.read(k) for k in store.done() if k in chunks} if store else {}
    pending = {k: chunk for k, chunk in chunks.items() if k not in results}
    pool = None
    if client is None and workers > 1 and len(pending) > 1:
        pool = concurrent.futures.ProcessPoolExecutor(min(workers, len(pending)),
                                                      mp_context=mp_context)
    try:
        # Submitted before the progress bar can start its monitor thread: under "fork" the
        # pool forks its workers at the first submission, and forking a process with
        # threads can deadlock.
        completed = _start(evaluate, pending, threads, client, pool)
        with closing(completed), _progress_bar(len(inputs), label, progress) as bar:
            bar.update(sum(len(t) for t in results.values()))
            for k, table in completed:
                if store is not None:
                    store.write(k, table)
                    table = store.read(k)
                results[k] = table
                bar.update(len(table))
                if on_chunk is not None:
                    on_chunk(k, table)
    finally:
        if pool is not None:
            pool.shutdown(wait=True, cancel_futures=True)
    table = pd.concat([results[k] for k in sorted(results)])
    if store is not None:
        write_table(table, store.out)
        store.remove()
    return table


def _check_positive(option: str, value) -> None:
    if not (isinstance(value, (int, np.integer)) and value >= 1):
        raise CaseError(option, value, "must be a positive integer")


def _evaluate_chunk(evaluate, index: int, chunk, threads: int):
    """What a worker runs: ``(index, evaluate(chunk))``."""
    return index, evaluate(chunk, threads=threads)


def _start(evaluate, pending: dict, threads: int, client, pool):
    """Start the pending chunks on their backend; an iterator of ``(index, table)`` as they end.

    The chunks are submitted to Dask or the pool at once; in this process
    they are evaluated one by one as the iterator is consumed.
    """
    if client is not None:
        from distributed import as_completed

        futures = [client.submit(_evaluate_chunk, evaluate, k, chunk, threads, pure=False)
                   for k, chunk in pending.items()]
        return _as_completed(futures, as_completed, client.cancel)
    if pool is not None:
        futures = [pool.submit(_evaluate_chunk, evaluate, k, chunk, threads)
                   for k, chunk in pending.items()]
        return _as_completed(futures, concurrent.futures.as_completed,
                             lambda fs: [f.cancel() for f in fs])
    return (_evaluate_chunk(evaluate, k, chunk, threads) for k, chunk in pending.items())


def _as_completed(futures, as_completed, cancel):
    """The futures' results as they complete; on any error (or interrupt) cancel the rest."""
    try:
        for future in as_completed(futures):
            yield future.result()
    except BaseException:
        cancel(futures)
        raise


def _progress_bar(total: int, label: str, enabled: bool):
    from tqdm.auto import tqdm

    return tqdm(total=total, desc=label, unit="row", file=sys.stderr, delay=1.0, leave=False,
                disable=not enabled or not sys.stderr.isatty(), dynamic_ncols=True)
