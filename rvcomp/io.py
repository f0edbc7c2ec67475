"""Writing results: atomic file writes, JSON in SI, and the policy for output files.

Every file rvcomp writes goes through :func:`atomic_write`: the content is
written to a temporary file in the same folder and moved into place, so an
interrupted run never leaves a half-written CSV, JSON or PNG behind.

The output-file policy
    Every ``--out``, ``--plot``, ... path a command is given is checked
    before any work by :func:`check_output_path`:

    * **Formats by extension.** The extension names the format (a table's
      ``.csv`` or ``.parquet``, a figure's ``.png``, ``.pdf``, ``.svg``,
      ``.jpg``, ... as matplotlib writes them); an unknown or missing
      extension is refused, naming the option.
    * **Missing folders are refused**, naming the folder: rvcomp does not
      create folders for an output file (a mistyped folder would otherwise
      silently appear, at the filesystem root in one case seen), and
      :func:`atomic_write` never creates them.
    * **No overwrite of a file the command did not write**, unless
      ``force``. rvcomp marks what it writes in one hidden file per folder,
      :data:`MARKER_FILE` (:func:`record_output`): the command, a SHA-256
      of the content and, for a study table, the study's fingerprint. A
      file replaced or edited since no longer matches its marker and counts
      as the user's.
    * **An existing folder given as a file** is refused, naming the folder.
"""

from __future__ import annotations

import contextlib
import errno
import hashlib
import json
import math
import os
import pathlib
import tempfile
from dataclasses import dataclass

import numpy as np

from .errors import CaseError

__all__ = ["atomic_write", "to_jsonable", "dumps_json", "write_json", "save_figure",
           "MARKER_FILE", "TABLE_FORMATS", "JSON_FORMATS", "DATASET_MANIFEST", "OutputPath",
           "output_format", "figure_formats", "check_output_path", "record_output",
           "written_by", "file_digest", "require_parquet", "require_tables", "LATEX_FORMATS",
           "NETCDF_FORMATS", "C_FORMATS", "check_output_folder"]

#: The hidden file in each folder that records what rvcomp wrote there (the marker).
MARKER_FILE = ".rvcomp-outputs.json"

#: The manifest inside a Parquet dataset folder written by rvcomp (also its marker); a
#: leading underscore keeps it out of pyarrow's and pandas's reading of the dataset.
DATASET_MANIFEST = "_rvcomp.json"

#: Table formats by extension: CSV, and Parquet (a partitioned dataset folder for a study).
TABLE_FORMATS = {".csv": "csv", ".parquet": "parquet", ".pq": "parquet"}

#: JSON documents.
JSON_FORMATS = {".json": "json"}

#: LaTeX sources (``rvcomp verify --latex``).
LATEX_FORMATS = {".tex": "latex"}

#: netCDF datasets (``rvcomp table --out``).
NETCDF_FORMATS = {".nc": "netcdf"}

#: C sources and headers (``rvcomp table --c-code``).
C_FORMATS = {".c": "c", ".h": "c"}


@contextlib.contextmanager
def atomic_write(path, mode: str = "w", encoding: str | None = "utf-8"):
    """Open ``path`` for writing so that it appears whole or not at all.

    Parameters
    ----------
    path : str or os.PathLike
        The destination file, in a folder that exists (a missing folder is
        an error here; :func:`check_output_path` refuses it before any work).
    mode : str
        ``"w"`` for text or ``"wb"`` for bytes.
    encoding : str, optional
        Text encoding (ignored for bytes).

    Yields
    ------
    file
        A file object on a temporary file beside ``path``; on success it is
        flushed, synced and renamed over ``path``; on an exception it is removed.

    Raises
    ------
    IsADirectoryError
        If ``path`` is an existing folder (naming it, not the temporary file).
    """
    path = pathlib.Path(path)
    if path.is_dir():
        raise IsADirectoryError(errno.EISDIR, "is a folder, not a file", str(path))
    try:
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
        try:
            os.replace(tmp, path)
        except OSError as exc:
            raise OSError(exc.errno, exc.strerror, str(path)) from None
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


def write_json(obj, path, *, command: str | None = None) -> None:
    """Write ``obj`` as JSON to ``path`` atomically.

    Parameters
    ----------
    obj : object
        Dicts, lists, tuples, numbers, strings and numpy scalars and arrays
        (:func:`to_jsonable`); a non-finite float is written as ``null``.
    path : str or os.PathLike
        The file written (replaced whole, never half-written).
    command : str, optional
        The rvcomp command writing it: recorded in the folder's marker
        (:func:`record_output`) so that the command may replace it later.
    """
    with atomic_write(path) as file:
        file.write(dumps_json(obj) + "\n")
    if command:
        record_output(path, command)


def figure_formats() -> dict:
    """Figure formats by extension, as the installed matplotlib writes them (``".png"``: ...)."""
    from matplotlib.backend_bases import FigureCanvasBase

    return {f".{ext}": ext for ext in FigureCanvasBase.get_supported_filetypes()}


def save_figure(figure, path, dpi: int = 120, *, option: str = "--plot",
                command: str | None = None) -> None:
    """Save a matplotlib figure atomically, in the format its extension names.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        The figure.
    path : str or os.PathLike
        The file written: ``.png``, ``.pdf``, ``.svg``, ``.jpg``, ... (any
        format of :func:`figure_formats`).
    dpi : int
        Resolution of raster formats [dots per inch].
    option : str
        The option that named ``path``, in errors.
    command : str, optional
        The rvcomp command writing it, recorded in the folder's marker.

    Raises
    ------
    CaseError
        For an extension matplotlib cannot write, naming ``option``.
    """
    fmt = output_format(option, path, "figure")[1]
    with atomic_write(path, "wb") as file:
        figure.savefig(file, format=fmt, dpi=dpi, bbox_inches="tight")
    if command:
        record_output(path, command)


# --- the output-file policy ---------------------------------------------------------------


@dataclass(frozen=True)
class OutputPath:
    """An output path that passed :func:`check_output_path`.

    Attributes
    ----------
    path : pathlib.Path
    kind : str
        ``"table"``, ``"figure"`` or ``"json"``.
    format : str
        ``"csv"``, ``"parquet"``, ``"png"``, ``"pdf"``, ``"json"``, ...
    previous : dict or None
        The marker of what is there now, when rvcomp wrote it
        (:func:`written_by`): ``command``, and ``fingerprint`` for a study table.
    exists : bool
        Whether something is there now (rvcomp's or, with ``force``, not).
    force : bool
        Whether it may be replaced whoever wrote it.
    """

    path: pathlib.Path
    kind: str
    format: str
    previous: dict | None
    exists: bool
    force: bool


def _formats(kind: str) -> dict:
    if kind == "table":
        return TABLE_FORMATS
    if kind == "json":
        return JSON_FORMATS
    if kind == "latex":
        return LATEX_FORMATS
    if kind == "netcdf":
        return NETCDF_FORMATS
    if kind == "c":
        return C_FORMATS
    if kind == "figure":
        return figure_formats()
    raise ValueError(f"unknown output kind {kind!r}")


def output_format(option: str, path, kinds) -> tuple[str, str]:
    """The kind and format an output path's extension names, or a CaseError naming ``option``.

    Parameters
    ----------
    option : str
        The command-line option (``--out``), named in errors.
    path : str or os.PathLike
        The output path.
    kinds : str or sequence of str
        The kinds accepted: ``"table"``, ``"figure"``, ``"json"``, ``"latex"``,
        ``"netcdf"``, ``"c"``.

    Returns
    -------
    (str, str)
        The kind and the format (``("table", "parquet")``).
    """
    kinds = (kinds,) if isinstance(kinds, str) else tuple(kinds)
    suffix = pathlib.Path(path).suffix.lower()
    allowed = []
    for kind in kinds:
        formats = _formats(kind)
        if suffix in formats:
            return kind, formats[suffix]
        allowed += list(formats)
    what = f"the extension {suffix!r}" if suffix else "no extension"
    raise CaseError(option, str(path), f"has {what}; the format is chosen by the extension: "
                    f"use one of {', '.join(allowed)}")


def check_output_path(option: str, path, kinds, force: bool = False,
                      command: str | None = None) -> OutputPath:
    """Check an output path before any work: format, folder, and whose file is there.

    Parameters
    ----------
    option : str
        The command-line option that gave ``path`` (``--out``), named in errors.
    path : str or os.PathLike
        The output file (or, for a Parquet study table, the dataset folder).
    kinds : str or sequence of str
        Kinds accepted (:func:`output_format`).
    force : bool
        Replace what is there even if rvcomp did not write it (``--force``).
        An existing folder rvcomp did not write is refused even then: rvcomp
        never deletes a folder of the user's.
    command : str, optional
        The rvcomp command that will write it; a file it wrote before
        (:func:`written_by`) may be replaced without ``force``.

    Returns
    -------
    OutputPath

    Raises
    ------
    CaseError
        An unknown extension (or Parquet without pyarrow), a missing folder,
        an existing folder where a file is expected, or an existing file this
        command did not write (without ``force``); each names ``option``.
    """
    path = pathlib.Path(path)
    kind, fmt = output_format(option, path, kinds)
    if fmt == "parquet":
        require_parquet(option, path)
    folder = path.parent
    if not folder.is_dir():
        raise CaseError(option, str(path), f"the folder {str(folder)!r} does not exist; create "
                        "it first (rvcomp does not create folders)")
    previous = written_by(path)
    if path.is_dir():
        if not (kind == "table" and fmt == "parquet" and previous is not None):
            example = path / ("results" + (path.suffix or ".csv"))
            raise CaseError(option, str(path), "is an existing folder, not a file rvcomp "
                            f"wrote; name a new file, e.g. {str(example)!r}")
    elif path.exists() or path.is_symlink():
        if not force and (previous is None or (command and previous.get("command") != command)):
            who = (f"was written by 'rvcomp {previous['command']}'" if previous is not None
                   else "exists and was not written by rvcomp")
            raise CaseError(option, str(path), f"{who}; pass --force to replace it, or choose "
                            "another name")
    return OutputPath(path, kind, fmt, previous, path.exists(), force)


def check_output_folder(option: str, path) -> pathlib.Path:
    """Check a folder a command writes its files into (``rvcomp paper --out DIR``).

    The folder itself may be created by the command, but not its parent; a
    file at ``path`` is refused. Each file written into it is then checked
    with :func:`check_output_path`.

    Parameters
    ----------
    option : str
        The option that gave ``path``, named in errors.
    path : str or os.PathLike
        The folder.

    Returns
    -------
    pathlib.Path

    Raises
    ------
    CaseError
        A missing parent folder, or a file where the folder should be.
    """
    path = pathlib.Path(path)
    if not path.parent.is_dir():
        raise CaseError(option, str(path), f"the folder {str(path.parent)!r} does not exist; "
                        "create it first (rvcomp does not create folders)")
    if path.exists() and not path.is_dir():
        raise CaseError(option, str(path), "is an existing file, not a folder")
    return path


def require_parquet(option: str, path) -> None:
    """Refuse Parquet output without pyarrow, naming the option (``pip install 'rvcomp[parquet]'``).

    Parameters
    ----------
    option : str
        The option that named ``path``.
    path : str or os.PathLike
        The Parquet output.
    """
    import importlib.util

    if importlib.util.find_spec("pyarrow") is None:
        raise CaseError(option, str(path), "Parquet needs pyarrow: pip install "
                        "'rvcomp[parquet]' (or write .csv)")


def require_tables(option: str, value) -> None:
    """Refuse a correction table without xarray and netCDF4 (``pip install 'rvcomp[tables]'``).

    Parameters
    ----------
    option : str
        The option or argument that asked for the table (``--out``).
    value : object
        What it was given, echoed in the message.
    """
    import importlib.util

    missing = [name for name in ("xarray", "netCDF4") if importlib.util.find_spec(name) is None]
    if missing:
        raise CaseError(option, str(value), f"correction tables need {' and '.join(missing)}: "
                        "pip install 'rvcomp[tables]'")


def file_digest(path) -> str:
    """SHA-256 hex digest of a file's content."""
    digest = hashlib.sha256()
    with open(path, "rb") as file:
        for block in iter(lambda: file.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def _read_json(path: pathlib.Path) -> dict:
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        return {}
    return data if isinstance(data, dict) else {}


def written_by(path) -> dict | None:
    """The marker of what rvcomp wrote at ``path``, if it is still what rvcomp wrote there.

    Parameters
    ----------
    path : str or os.PathLike
        A file, or a Parquet dataset folder (its :data:`DATASET_MANIFEST` is the marker).

    Returns
    -------
    dict or None
        ``command``, and for study tables ``fingerprint``; None when rvcomp
        did not write it, or when its content changed since.
    """
    path = pathlib.Path(path)
    if path.is_dir():
        manifest = _read_json(path / DATASET_MANIFEST)
        return manifest if manifest.get("writer") == "rvcomp" else None
    if not path.is_file():
        return None
    entry = _read_json(path.parent / MARKER_FILE).get(path.name)
    if not isinstance(entry, dict) or entry.get("sha256") != file_digest(path):
        return None
    return entry


def record_output(path, command: str, fingerprint: str | None = None) -> None:
    """Mark ``path`` as written by ``rvcomp command`` in its folder's :data:`MARKER_FILE`.

    Parameters
    ----------
    path : str or os.PathLike
        The file just written.
    command : str
        The rvcomp command (``"montecarlo"``).
    fingerprint : str, optional
        For a study table, :func:`rvcomp.studies.runner.study_fingerprint`:
        a rerun with the same inputs finds the table complete.
    """
    path = pathlib.Path(path)
    marker = path.parent / MARKER_FILE
    entries = _read_json(marker)
    # Forget files that are gone, so the marker does not grow without bound.
    entries = {name: e for name, e in entries.items() if (path.parent / name).is_file()}
    entries[path.name] = {"command": command, "sha256": file_digest(path),
                          **({"fingerprint": fingerprint} if fingerprint else {})}
    with atomic_write(marker) as file:
        file.write(json.dumps(entries, indent=1, sort_keys=True) + "\n")
