"""Writing results: atomic file writes and JSON in SI.

Every file rvcomp writes goes through :func:`atomic_write`: the content is
written to a temporary file in the same folder and moved into place, so an
interrupted run never leaves a half-written CSV, JSON or PNG behind.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import pathlib
import tempfile

import numpy as np


@contextlib.contextmanager
def atomic_write(path, mode: str = "w", encoding: str | None = "utf-8"):
    """Open ``path`` for writing so that it appears whole or not at all.

    Parameters
    ----------
    path : str or os.PathLike
        The destination file.
    mode : str
        ``"w"`` for text or ``"wb"`` for bytes.
    encoding : str, optional
        Text encoding (ignored for bytes).

    Yields
    ------
    file
        A file object on a temporary file beside ``path``; on success it is
        flushed, synced and renamed over ``path``; on an exception it is removed.
    """
    path = pathlib.Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    except OSError as exc:
        # Name the file the user asked for, not the temporary one.
        raise OSError(exc.errno, exc.strerror, str(path)) from None
    try:
        with os.fdopen(fd, mode, **({} if "b" in mode else {"encoding": encoding})) as file:
            yield file
            file.flush()
            os.fsync(file.fileno())
        # mkstemp creates the file private (0600); give it the mode open() would have.
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def to_jsonable(obj):
    """Convert numpy scalars and arrays, tuples and non-finite floats for JSON.

    Non-finite floats become ``None`` (JSON has no NaN) so that a reader is
    never handed an invalid document.
    """
    if isinstance(obj, dict):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if isinstance(obj, (np.bool_, bool)):
        return bool(obj)
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        value = float(obj)
        return value if math.isfinite(value) else None
    return obj


def dumps_json(obj) -> str:
    """JSON text of ``obj`` after :func:`to_jsonable`, indented."""
    return json.dumps(to_jsonable(obj), indent=2, allow_nan=False)


def write_json(obj, path) -> None:
    """Write ``obj`` as JSON to ``path`` atomically.

    Parameters
    ----------
    obj : object
        Dicts, lists, tuples, numbers, strings and numpy scalars and arrays
        (:func:`to_jsonable`); a non-finite float is written as ``null``.
    path : str or os.PathLike
        The file written (replaced whole, never half-written).
    """
    with atomic_write(path) as file:
        file.write(dumps_json(obj) + "\n")


def save_figure(figure, path, dpi: int = 120) -> None:
    """Save a matplotlib figure as PNG atomically.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        The figure.
    path : str or os.PathLike
        The PNG file written.
    dpi : int
        Resolution [dots per inch].
    """
    with atomic_write(path, "wb") as file:
        figure.savefig(file, format="png", dpi=dpi, bbox_inches="tight")
