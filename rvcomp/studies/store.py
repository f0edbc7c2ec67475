"""A study's finished chunks on disk: a partitioned Parquet dataset, or parts of a CSV.

Where the chunks go depends on the output's extension:

Parquet (``--out mc.parquet``)
    The output *is* a dataset folder: ``mc.parquet/part-00000.parquet``, ...,
    one file per chunk, with the manifest ``mc.parquet/_rvcomp.json`` (the
    study's fingerprint, chunk size and counts, and whether it is complete).
    pandas, pyarrow, polars and DuckDB read the folder as one table
    (``pandas.read_parquet("mc.parquet")``; the manifest's leading underscore
    keeps it out of the data). Nothing is gathered at the end, so a study of
    a million samples never holds its table in memory.
CSV (``--out mc.csv``, for small studies)
    The chunks are kept in ``mc.csv.parts/`` (exact binary columns, ``.npz``)
    until the last one is done, then streamed into ``mc.csv`` and removed.

Each chunk is written atomically as it completes, so an interrupted study
resumes from the chunks on disk; a study that is already complete is not
recomputed. The manifest (or, for a CSV, the folder's marker,
:func:`rvcomp.io.record_output`) holds the study's fingerprint, so that the
chunks or the table of a study with other inputs are never taken for this
one's, nor replaced without ``force``.
"""

from __future__ import annotations

import json
import pathlib
import re

import numpy as np

from ..errors import CaseError
from ..io import (
    DATASET_MANIFEST,
    TABLE_FORMATS,
    atomic_write,
    record_output,
    require_parquet,
    write_json,
    written_by,
)
from .tables import exact_float

__all__ = ["ChunkStore", "stored_chunk_size"]

#: The manifest of the chunks of a CSV study, in ``<out>.parts/``.
_PARTS_MANIFEST = "manifest.json"


def _layout(out: pathlib.Path) -> tuple[str, pathlib.Path, pathlib.Path]:
    """(format, folder of the chunks, manifest) of the output ``out``."""
    fmt = TABLE_FORMATS.get(out.suffix.lower())
    if fmt is None:
        raise CaseError("--out", str(out), "must end in .csv or .parquet")
    if fmt == "parquet":
        return fmt, out, out / DATASET_MANIFEST
    folder = out.with_name(out.name + ".parts")
    return fmt, folder, folder / _PARTS_MANIFEST


def _read_manifest(path: pathlib.Path) -> dict:
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        return {}
    return data if isinstance(data, dict) else {}


def stored_chunk_size(out) -> int | None:
    """The chunk size of the chunks stored for ``out`` (a rerun resumes with it), if any.

    Parameters
    ----------
    out : str or os.PathLike
        The study's output.

    Returns
    -------
    int or None
    """
    _, _, manifest = _layout(pathlib.Path(out))
    size = _read_manifest(manifest).get("chunk_size")
    return size if isinstance(size, int) and size > 0 else None


class ChunkStore:
    """The finished chunks of one study, kept on disk as they complete.

    Parameters
    ----------
    out : str or os.PathLike
        The study's table: ``.parquet`` (a dataset folder) or ``.csv``.
    fingerprint : str
        :func:`rvcomp.studies.runner.study_fingerprint` of the study.
    chunk_size : int
        Rows per chunk.
    rows : int
        Rows of the study.
    command : str
        The rvcomp command writing it, recorded in the manifest and marker.
    force : bool
        Replace a table or chunks of another study, or a file rvcomp did not
        write (never a folder rvcomp did not write).

    Attributes
    ----------
    complete : bool
        The same study's table is already there, whole.
    resumed : int
        Chunks found done when the store was opened.

    Raises
    ------
    CaseError
        ``out`` holds the table or chunks of a study with other inputs, or a
        file rvcomp did not write (without ``force``), or is a folder rvcomp
        did not write; the message says what to do.
    """

    def __init__(self, out, fingerprint: str, chunk_size: int, rows: int,
                 command: str = "study", force: bool = False):
        self.out = pathlib.Path(out)
        self.format, self.folder, self.manifest_path = _layout(self.out)
        if self.format == "parquet":
            require_parquet("--out", self.out)
        self.fingerprint, self.chunk_size, self.rows = fingerprint, chunk_size, rows
        self.chunks = -(-rows // chunk_size)
        self.command, self.force = command, force
        self.complete = self._finished_table_is_this_study()
        if not self.complete:
            self._open_chunks()
        self.resumed = self.chunks if self.complete else len(self.done())

    # --- opening -----------------------------------------------------------------------

    def _manifest(self) -> dict:
        return {"writer": "rvcomp", "command": self.command, "fingerprint": self.fingerprint,
                "chunk_size": self.chunk_size, "chunks": self.chunks, "rows": self.rows,
                "complete": False}

    def _refuse(self, what: str) -> None:
        raise CaseError("--out", str(self.out), f"{what}; pass --force to replace it, or "
                        "choose another name")

    def _finished_table_is_this_study(self) -> bool:
        """Whether ``out`` already holds this study's whole table; refuse another's."""
        if not (self.out.exists() or self.out.is_symlink()):
            return False
        previous = written_by(self.out)
        if self.format == "parquet" and self.out.is_dir():
            if previous is None:
                raise CaseError("--out", str(self.out), "is an existing folder that rvcomp did "
                                "not write; choose another name (rvcomp never deletes a "
                                "folder it did not write)")
            if previous.get("fingerprint") == self.fingerprint:
                if previous.get("complete"):
                    # Read it as it was chunked, whatever chunk size this run asked for.
                    self.chunk_size, self.chunks = previous["chunk_size"], previous["chunks"]
                    return True
                return False
            if not previous.get("complete"):
                return False    # another study's chunks: _open_chunks decides
            if not self.force:
                self._refuse(f"holds the finished table of another study (other inputs: "
                             f"case, seed, sample count, ...; written by 'rvcomp "
                             f"{previous.get('command')}')")
            self._clear()
            return False
        if previous is not None and previous.get("fingerprint") == self.fingerprint \
                and self.format == "csv":
            return True
        if not self.force:
            who = (f"holds the table of another study (written by 'rvcomp "
                   f"{previous.get('command')}', other inputs)" if previous is not None
                   else "exists and was not written by rvcomp")
            self._refuse(who)
        if self.format == "parquet":
            self.out.unlink()           # a file where the dataset folder goes
        return False

    def _open_chunks(self) -> None:
        """Create the chunks' folder and manifest, or resume the same study's chunks."""
        previous = _read_manifest(self.manifest_path)
        if self.folder.is_dir() and previous:
            if previous.get("fingerprint") == self.fingerprint:
                if previous.get("chunk_size") != self.chunk_size:
                    raise CaseError("--chunk-size", self.chunk_size,
                                    f"{self.folder} holds chunks of {previous.get('chunk_size')}"
                                    " rows of this study: rerun with that chunk size (or "
                                    "without --chunk-size) to resume")
                return
            if not self.force:
                self._refuse(f"{self.folder} holds the unfinished chunks of another study "
                             "(other inputs: case, seed, sample count, ...)")
            self._clear()
        elif self.folder.is_dir() and self.format == "csv":
            if any(self.folder.iterdir()):
                raise CaseError("--out", str(self.out), f"{self.folder} exists and was not "
                                "written by rvcomp; delete it or choose another name")
        if not self.folder.is_dir():
            if not self.folder.parent.is_dir():
                raise CaseError("--out", str(self.out), f"the folder "
                                f"{str(self.folder.parent)!r} does not exist; create it first "
                                "(rvcomp does not create folders)")
            self.folder.mkdir()
        write_json(self._manifest(), self.manifest_path)

    def _clear(self) -> None:
        """Remove the chunks and manifest rvcomp wrote in the folder (nothing else)."""
        for path in self._part_files():
            path.unlink()
        self.manifest_path.unlink(missing_ok=True)

    # --- chunks ------------------------------------------------------------------------

    @property
    def _suffix(self) -> str:
        return ".parquet" if self.format == "parquet" else ".npz"

    def _part_files(self):
        """The chunk files in the folder (``part-`` and five or more digits)."""
        pattern = re.compile(rf"part-\d{{5,}}{re.escape(self._suffix)}")
        return sorted(p for p in self.folder.glob(f"part-*{self._suffix}")
                      if pattern.fullmatch(p.name))

    def path(self, index: int) -> pathlib.Path:
        """The file of chunk ``index``: ``part-NNNNN.parquet`` or ``.npz``."""
        return self.folder / f"part-{index:05d}{self._suffix}"

    def done(self) -> set:
        """Indices of the chunks already stored."""
        if self.complete:
            return set(range(self.chunks))
        return {int(p.name[5:-len(self._suffix)]) for p in self._part_files()} & set(
            range(self.chunks))

    def write(self, index: int, table) -> None:
        """Store chunk ``index`` atomically, its columns exactly.

        Parameters
        ----------
        index : int
            Chunk number.
        table : pandas.DataFrame
            The chunk's rows, numeric columns in SI.
        """
        if self.format == "parquet":
            with atomic_write(self.path(index), "wb") as file:
                table.to_parquet(file, index=True)
            return
        arrays = {f"column_{j}": table[c].to_numpy() for j, c in enumerate(table.columns)}
        with atomic_write(self.path(index), "wb") as file:
            np.savez(file, __columns__=np.array([str(c) for c in table.columns]),
                     __index__=table.index.to_numpy(),
                     __index_name__=np.array([table.index.name or ""]), **arrays)

    def read(self, index: int, columns=None):
        """The stored chunk ``index`` as a DataFrame, as it was written.

        Parameters
        ----------
        index : int
            Chunk number.
        columns : sequence of str, optional
            Only these columns (then without the row index, for speed).

        Returns
        -------
        pandas.DataFrame
        """
        import pandas as pd

        if self.format == "parquet":
            if columns is not None:
                # A few columns straight from pyarrow: a tenth of pandas's per-file cost, which
                # counts when statistics read every chunk several times.
                import pyarrow.parquet as pq

                table = pq.read_table(self.path(index), columns=list(columns))
                return pd.DataFrame({c: table.column(c).to_numpy() for c in columns})
            return pd.read_parquet(self.path(index))
        with np.load(self.path(index), allow_pickle=False) as data:
            names = list(data["__columns__"])
            wanted = names if columns is None else list(columns)
            index_name = str(data["__index_name__"][0]) or None
            return pd.DataFrame({c: data[f"column_{names.index(c)}"] for c in wanted},
                                index=pd.Index(data["__index__"], name=index_name))

    def frames(self, columns=None):
        """Every chunk in order (from the finished table once complete).

        Parameters
        ----------
        columns : sequence of str, optional
            Only these columns.

        Yields
        ------
        pandas.DataFrame
        """
        if self.complete and self.format == "csv":
            import pandas as pd

            from .tables import read_csv_options
            index_name = pd.read_csv(self.out, nrows=0).columns[0]
            yield from pd.read_csv(self.out, index_col=0, chunksize=65536,
                                   usecols=None if columns is None else [index_name, *columns],
                                   **read_csv_options())
            return
        for index in range(self.chunks):
            yield self.read(index, columns)

    def finish(self) -> None:
        """Mark the study complete: the dataset's manifest, or the CSV streamed from its chunks.

        The CSV is written chunk by chunk (never the whole table in memory),
        marked with the study's fingerprint (:func:`rvcomp.io.record_output`),
        and the chunks are removed.
        """
        missing = set(range(self.chunks)) - self.done()
        if missing:
            raise RuntimeError(f"chunks {sorted(missing)[:5]} of {self.out} are missing")
        if self.format == "parquet":
            write_json({**self._manifest(), "complete": True}, self.manifest_path)
        else:
            with atomic_write(self.out) as file:
                for index in range(self.chunks):
                    self.read(index).to_csv(file, header=index == 0, float_format=exact_float)
            record_output(self.out, self.command, self.fingerprint)
            self._clear()
            self.folder.rmdir()
        self.complete = True
