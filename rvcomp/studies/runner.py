"""Running a study chunk by chunk: in this process, in worker processes, or on Dask.

A study is an *evaluator*, a picklable callable ``evaluate(rows, threads=...)
-> table`` with a ``fingerprint()`` method (:class:`~rvcomp.studies.sweep.StraightPathStudy`,
:class:`~rvcomp.studies.montecarlo.MonteCarloStudy`), and its input rows: a
table, or a :class:`~rvcomp.studies.sampling.SampleSource` that draws them
chunk by chunk. :func:`run_study` cuts the rows into chunks (up to
:data:`MAX_CHUNK_ROWS` rows, the unit of work, of storage and of
resumption), evaluates each in batches of :data:`BATCH_ROWS` rows (one
``Function.map`` call each, :mod:`rvcomp.studies.batch`) on the chosen
backend, and stores every finished chunk (:class:`~rvcomp.studies.store.ChunkStore`)
so that an interrupted run resumes.

Bounded memory
    Chunks are drawn and submitted a few per worker ahead of the results,
    never all at once, and with a Parquet output nothing is gathered at the
    end: the memory a study needs does not grow with its number of rows.
Worker processes
    ``workers`` > 1 runs the chunks in a :class:`concurrent.futures.ProcessPoolExecutor`
    with the platform's default start method (``fork`` on Linux before
    Python 3.14, ``spawn`` on macOS and Windows) or the ``mp_context`` given.
    The evaluator and each chunk are pickled to the workers, which build
    (and cache) their own CasADi integrators; under ``spawn`` a script that
    starts a study must guard its entry point with
    ``if __name__ == "__main__":``, as for any process pool.
Interruption
    Ctrl-C stops the study cleanly: the workers ignore SIGINT (so CasADi
    never sees it mid-integration) and are stopped by this process; in this
    process, the interrupt is taken between two batches. The chunks already
    stored stay, and :class:`StudyInterrupted` says how many.
Identical results everywhere
    Rows are evaluated independently, with arithmetic that does not depend
    on the batch width, so the table is the same, bit for bit, in this
    process, on workers or on Dask, for any chunk size, and resumed or not.
"""

from __future__ import annotations

import concurrent.futures
import contextlib
import hashlib
import math
import signal
import sys
import threading
import time
import warnings
from dataclasses import dataclass, field

import numpy as np

from ..errors import CaseError
from .store import ChunkStore, stored_chunk_size

__all__ = ["MAX_CHUNK_ROWS", "BATCH_ROWS", "default_chunk_size", "study_fingerprint",
           "StudyInterrupted", "StudyTable", "run_study", "run_chunks"]

#: Largest default chunk: a million rows make about 120 files, each a few minutes of work.
MAX_CHUNK_ROWS = 8192

#: Rows per mapped CasADi call inside a chunk.
BATCH_ROWS = 64


def default_chunk_size(rows: int, workers: int) -> int:
    """Rows per chunk: a few chunks per worker (progress, resumption), at most 8192.

    Parameters
    ----------
    rows : int
        Rows of the study.
    workers : int
        Processes or Dask workers.

    Returns
    -------
    int
        ceil(rows / (4 workers)), between 1 and :data:`MAX_CHUNK_ROWS`.
    """
    return max(1, min(MAX_CHUNK_ROWS, math.ceil(rows / max(1, 4 * workers))))


def study_fingerprint(evaluate, inputs) -> str:
    """A hash of everything that determines a study's table (not how it is chunked).

    Parameters
    ----------
    evaluate : StraightPathStudy or MonteCarloStudy
        The study's evaluator (its ``fingerprint()``).
    inputs : pandas.DataFrame or SampleSource
        The rows of study fields [SI], or their source (its ``fingerprint()``).

    Returns
    -------
    str
        SHA-256 hex digest, with the rvcomp version.
    """
    from .. import __version__

    digest = hashlib.sha256()
    digest.update(f"rvcomp {__version__}\n{evaluate.fingerprint()}\n".encode())
    if hasattr(inputs, "fingerprint"):
        digest.update(f"{inputs.fingerprint()}\n".encode())
    else:
        import pandas as pd

        digest.update(",".join(map(str, inputs.columns)).encode())
        digest.update(pd.util.hash_pandas_object(inputs, index=True).to_numpy().tobytes())
    return digest.hexdigest()


class StudyInterrupted(KeyboardInterrupt):
    """Ctrl-C stopped a study; its finished chunks are stored (when it has an output).

    Parameters
    ----------
    done : int
        Chunks stored.
    chunks : int
        Chunks of the study.
    out : path or None
        The study's output, or None when nothing was stored.
    """

    def __init__(self, done: int, chunks: int, out=None):
        super().__init__(done, chunks, out)
        self.done, self.chunks, self.out = done, chunks, out


@dataclass
class StudyTable:
    """The table of a finished study: on disk (its chunks), or in memory.

    Attributes
    ----------
    rows : int
    chunks : int
    resumed : int
        Chunks found already done when the run started.
    was_complete : bool
        The same study's table was already complete: nothing was computed.
    store : ChunkStore or None
        The table on disk, when the study had an output.
    """

    rows: int
    chunks: int
    resumed: int = 0
    was_complete: bool = False
    store: ChunkStore | None = None
    _frames: dict = field(default_factory=dict, repr=False)

    def frames(self, columns=None):
        """The table chunk by chunk, in row order.

        Parameters
        ----------
        columns : sequence of str, optional
            Only these columns.

        Yields
        ------
        pandas.DataFrame
        """
        if self.store is not None:
            yield from self.store.frames(columns)
            return
        if len(self._frames) > 1:
            # Statistics read the table in many passes: one frame in memory makes each
            # pass one column lookup instead of one per chunk.
            import pandas as pd

            self._frames = {0: pd.concat([self._frames[k] for k in sorted(self._frames)])}
        for k in sorted(self._frames):
            frame = self._frames[k]
            yield frame if columns is None else frame[list(columns)]

    def frame(self, columns=None):
        """The whole table (or some columns) in memory, rows in input order."""
        import pandas as pd

        return pd.concat(list(self.frames(columns)))


def _ignore_interrupts() -> None:
    """Worker initializer: Ctrl-C is the parent's to handle (CasADi never sees it)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


@contextlib.contextmanager
def _interrupt_between_batches():
    """In this process, take Ctrl-C between two batches instead of inside CasADi.

    A KeyboardInterrupt raised inside a CasADi callback makes CVODES print a
    dump of the function's inputs; here the first Ctrl-C only sets a flag
    (checked after each batch), and a second one interrupts at once.
    """
    if (threading.current_thread() is not threading.main_thread()
            or signal.getsignal(signal.SIGINT) is not signal.default_int_handler):
        yield lambda: False
        return
    requested = []

    def request(signum, frame):
        requested.append(signum)
        signal.signal(signal.SIGINT, signal.default_int_handler)

    signal.signal(signal.SIGINT, request)
    try:
        yield lambda: bool(requested)
    finally:
        signal.signal(signal.SIGINT, signal.default_int_handler)


def _evaluate_chunk(evaluate, index: int, chunk, threads: int, batch: int = BATCH_ROWS,
                    interrupted=None, on_batch=None):
    """What a worker runs: ``(index, table)`` of one chunk, evaluated ``batch`` rows at a time."""
    import pandas as pd

    tables = []
    for start in range(0, len(chunk), batch):
        rows = chunk.iloc[start:start + batch]
        tables.append(evaluate(rows, threads=threads))
        if on_batch is not None:
            on_batch(len(rows))
        if interrupted is not None and interrupted():
            raise KeyboardInterrupt
    return index, tables[0] if len(tables) == 1 else pd.concat(tables)


def _chunks(inputs, size: int):
    """The input chunks in order: drawn by a SampleSource, or cut from a table."""
    if hasattr(inputs, "chunks"):
        yield from enumerate(inputs.chunks(size))
        return
    for k, start in enumerate(range(0, len(inputs), size)):
        yield k, inputs.iloc[start:start + size]


def _check_positive(option: str, value) -> None:
    if not (isinstance(value, (int, np.integer)) and value >= 1):
        raise CaseError(option, value, "must be a positive integer")


def _resolve_chunk_size(chunk_size, rows: int, workers: int, out) -> int:
    if chunk_size is not None:
        _check_positive("--chunk-size", chunk_size)
        return int(chunk_size)
    stored = stored_chunk_size(out) if out is not None else None
    return stored or default_chunk_size(rows, workers)


def run_study(evaluate, inputs, *, chunk_size: int | None = None, workers: int = 1,
              threads: int = 1, client=None, out=None, progress: bool = True,
              label: str = "study", command: str = "study", force: bool = False,
              on_chunk=None, mp_context=None, notify=None) -> StudyTable:
    """Evaluate a study's rows chunk by chunk, storing each chunk as it completes.

    Parameters
    ----------
    evaluate : callable
        ``evaluate(rows, threads=...) -> table`` with a ``fingerprint()``
        method, e.g. :class:`~rvcomp.studies.sweep.StraightPathStudy`; it must
        pickle for ``workers`` and ``client``.
    inputs : pandas.DataFrame or SampleSource
        One row per variation, or their source (drawn chunk by chunk).
    chunk_size : int, optional
        Rows per chunk: the unit of work, of storage and of resumption;
        default :func:`default_chunk_size` (or that of the chunks stored for
        ``out``). Results do not depend on it.
    workers : int
        Local worker processes; 1 evaluates in this process.
    threads : int
        Threads of CasADi's ``Function.map(n, "thread", threads)`` inside a
        batch. Measured, they do not make CVODES integrations faster (see
        :mod:`rvcomp.studies.batch`); parallelism comes from ``workers``.
    client : distributed.Client, optional
        Submit the chunks to this Dask cluster instead.
    out : path, optional
        The table: ``.parquet`` (a partitioned dataset folder) or ``.csv``
        (see :mod:`rvcomp.studies.store`); a rerun resumes from its chunks,
        and finds a complete table complete.
    progress : bool
        Show a progress bar on standard error (only on a terminal, and only
        after the first second).
    label : str
        The progress bar's label.
    command : str
        The rvcomp command, recorded with the output.
    force : bool
        Replace an output of another study or one rvcomp did not write.
    on_chunk : callable, optional
        Called with ``(index, table)`` after each chunk is stored.
    mp_context : multiprocessing context, optional
        Start method of the worker processes
        (``multiprocessing.get_context("spawn")``, ...); default the platform's.
    notify : callable, optional
        Called with a one-line message when the run resumes
        (``"resuming: k of n chunks done"``) or finds its table complete.

    Returns
    -------
    StudyTable

    Raises
    ------
    CaseError
        For a bad ``workers``, ``threads`` or ``chunk_size``, no rows, or
        ``out`` holding another study's table or chunks.
    StudyInterrupted
        On Ctrl-C, after the chunks finished so far are stored.
    """
    _check_positive("--workers", workers)
    _check_positive("--threads", threads)
    rows = len(inputs)
    if rows == 0:
        raise CaseError("(study)", 0, "has no rows to evaluate")
    size = _resolve_chunk_size(chunk_size, rows, workers, out)
    chunks = -(-rows // size)
    store = None
    if out is not None:
        store = ChunkStore(out, study_fingerprint(evaluate, inputs), size, rows,
                           command=command, force=force)
        if store.complete:
            if notify is not None:
                notify(f"{out} is complete (the same study, {rows} rows): nothing to compute")
            return StudyTable(rows, chunks, chunks, True, store)
        if store.resumed and notify is not None:
            notify(f"resuming: {store.resumed} of {chunks} chunks done ({out})")
    result = StudyTable(rows, chunks, store.resumed if store else 0, False, store)
    done = store.done() if store is not None else set()
    pool = _start_pool(workers, mp_context) if client is None and workers > 1 else None
    try:
        with _progress_bar(rows, label, progress) as bar:
            bar.update(sum(min(size, rows - k * size) for k in done))
            pending = ((k, chunk) for k, chunk in _chunks(inputs, size) if k not in done)
            for k, table in _results(evaluate, pending, threads, client, pool, workers, bar):
                if store is not None:
                    store.write(k, table)
                else:
                    result._frames[k] = table
                done.add(k)
                if on_chunk is not None:
                    on_chunk(k, table)
    except KeyboardInterrupt:
        raise StudyInterrupted(len(done) if store is not None else 0, chunks,
                               store.out if store is not None else None) from None
    finally:
        if pool is not None:
            pool.shutdown(wait=True, cancel_futures=True)
    if store is not None:
        store.finish()
    return result


class _ForkedCall:
    """``function(*args)`` in a forked child process, started now, its result collected later.

    For work that would leave a core idle while this process does something
    else first (:func:`rvcomp.studies.montecarlo.monte_carlo` prepares its
    study this way while it samples). The result comes back pickled; the
    warnings the child gave are given again here by :meth:`result`. If the
    child fails in any way (an exception, a result that does not pickle, a
    crash), :meth:`result` calls ``function(*args)`` in this process instead,
    which raises the error as it would have without the child.

    Parameters
    ----------
    function : callable
        A module-level function (looked up now: the child is a fork).
    *args
        Its arguments.
    """

    def __init__(self, function, *args):
        import multiprocessing

        context = multiprocessing.get_context("fork")
        self._function, self._args = function, args
        self._receive, send = context.Pipe(duplex=False)
        self._process = context.Process(target=_forked_call_child,
                                        args=(send, function, args), daemon=True)
        self._process.start()
        send.close()

    #: How long [s] the child may take before it is given up for this process's own call
    #: (a fork can inherit a lock another thread held; the child would then never answer).
    TIMEOUT = 120.0

    def result(self):
        """The function's result: the child's, or computed here if the child failed."""
        ok, value, caught = False, None, []
        try:
            if self._answered():
                ok, value, caught = self._receive.recv()
        except (EOFError, OSError):
            pass
        finally:
            self._receive.close()
            if self._process.is_alive():
                self._process.terminate()
            self._process.join()
        if not ok:
            return self._function(*self._args)
        for message, category in caught:
            warnings.warn(message, category, stacklevel=3)
        return value

    def _answered(self) -> bool:
        """Wait for the child's answer: False if it died or took over :attr:`TIMEOUT`."""
        deadline = time.monotonic() + self.TIMEOUT
        while not self._receive.poll(0.05):
            if not self._process.is_alive() and not self._receive.poll(0):
                return False
            if time.monotonic() > deadline:
                return False
        return True

    def cancel(self) -> None:
        """Stop the child without waiting for its result."""
        self._process.terminate()
        self._process.join()
        self._receive.close()


def _forked_call_child(send, function, args) -> None:
    """The child of :class:`_ForkedCall`: send (ok, result, the warnings it gave)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)    # Ctrl-C is the parent's to handle
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            outcome = (True, function(*args))
        except Exception:
            outcome = (False, None)     # the parent calls again, to raise the error
    try:
        send.send((*outcome, [(str(w.message), w.category) for w in caught]))
    except Exception:
        send.send((False, None, []))
    finally:
        send.close()


def _forks(mp_context=None) -> bool:
    """Whether worker processes started with ``mp_context`` are forks of this process.

    Parameters
    ----------
    mp_context : multiprocessing context, optional
        The workers' start method; default the platform's (``fork`` on Linux
        before Python 3.14).

    Returns
    -------
    bool
    """
    import multiprocessing

    context = mp_context if mp_context is not None else multiprocessing.get_context()
    return context.get_start_method() == "fork"


def run_chunks(evaluate, inputs, **options):
    """:func:`run_study`, the whole table returned in memory (small studies: sweeps).

    Parameters
    ----------
    evaluate : callable
        The study's evaluator.
    inputs : pandas.DataFrame or SampleSource
        Its rows.
    **options
        As :func:`run_study`.

    Returns
    -------
    pandas.DataFrame
        All rows, in input order.
    """
    return run_study(evaluate, inputs, **options).frame()


def _start_pool(workers: int, mp_context):
    """The worker processes, started now, before the progress bar's thread exists.

    Forking a process that has threads can deadlock.
    """
    pool = concurrent.futures.ProcessPoolExecutor(workers, mp_context=mp_context,
                                                  initializer=_ignore_interrupts)
    try:
        pool.submit(int).result()
    except BaseException:
        _stop_workers(pool)
        pool.shutdown(wait=True, cancel_futures=True)
        raise
    return pool


def _results(evaluate, pending, threads: int, client, pool, workers: int, bar):
    """``(index, table)`` of the pending chunks as they complete, on the chosen backend."""
    if client is not None:
        yield from _dask_results(client, evaluate, pending, threads, bar)
    elif pool is not None:
        yield from _pool_results(pool, 2 * workers, evaluate, pending, threads, bar)
    else:
        with _interrupt_between_batches() as interrupted:
            for k, chunk in pending:
                yield _evaluate_chunk(evaluate, k, chunk, threads, interrupted=interrupted,
                                      on_batch=bar.update)


def _pool_results(pool, ahead: int, evaluate, pending, threads: int, bar):
    """Chunks on the worker processes, ``ahead`` submitted at a time; stopped on any error."""
    running = set()
    try:
        for item in pending:
            if len(running) >= ahead:
                finished, running = concurrent.futures.wait(
                    running, return_when=concurrent.futures.FIRST_COMPLETED)
                yield from _finished(finished, bar)
            running.add(pool.submit(_evaluate_chunk, evaluate, *item, threads))
        while running:
            finished, running = concurrent.futures.wait(
                running, return_when=concurrent.futures.FIRST_COMPLETED)
            yield from _finished(finished, bar)
    except BaseException:
        _stop_workers(pool)
        raise


def _finished(futures, bar):
    for future in sorted(futures, key=lambda f: f.result()[0]):
        index, table = future.result()
        bar.update(len(table))
        yield index, table


def _stop_workers(pool) -> None:
    """Stop the workers now, without waiting for their chunks (Ctrl-C, an error)."""
    if hasattr(pool, "terminate_workers"):      # Python >= 3.14
        pool.terminate_workers()
        return
    for process in list((getattr(pool, "_processes", None) or {}).values()):
        process.terminate()


def _dask_results(client, evaluate, pending, threads: int, bar):
    """Chunks on a Dask cluster, a few submitted ahead per worker thread."""
    from distributed import as_completed

    window = 2 * max(1, sum(client.nthreads().values()))
    submitted = []

    def submit(item):
        future = client.submit(_evaluate_chunk, evaluate, *item, threads, pure=False)
        submitted.append(future)
        return future

    completed = as_completed([submit(item) for _, item in zip(range(window), pending,
                                                                 strict=False)])
    try:
        for future in completed:
            index, table = future.result()
            submitted.remove(future)
            bar.update(len(table))
            yield index, table
            item = next(pending, None)
            if item is not None:
                completed.add(submit(item))
    except BaseException:
        client.cancel(submitted)
        raise


class _NoProgress:
    """The progress bar where none is shown (no tqdm import)."""

    def __enter__(self):
        return self

    def __exit__(self, *exc_info):
        return False

    def update(self, count: int = 1) -> None:
        """Nothing to show."""


def _progress_bar(total: int, label: str, enabled: bool):
    if not enabled or not sys.stderr.isatty():
        return _NoProgress()
    from tqdm.auto import tqdm

    return tqdm(total=total, desc=label, unit="row", file=sys.stderr, delay=1.0, leave=False,
                disable=not enabled or not sys.stderr.isatty(), dynamic_ncols=True)
