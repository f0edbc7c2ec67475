"""Study tables on disk: CSV or Parquet, chosen by the file's extension, written atomically.

A Parquet study table written chunk by chunk (:mod:`rvcomp.studies.store`)
is a dataset folder of ``part-NNNNN.parquet`` files; :func:`read_table`
reads it, like a single file, as one table.
"""

from __future__ import annotations

import pathlib

from ..errors import CaseError
from ..io import TABLE_FORMATS, atomic_write, require_parquet

__all__ = ["write_table", "read_table", "read_csv_options", "exact_float"]


def exact_float(value) -> str:
    """A float as CSV text that reads back as the same float, and as a float (``0.0``, not ``0``).

    ``%.17g`` round-trips the value but writes an exact zero as ``0``, so a
    column of zeros came back as integers.

    Parameters
    ----------
    value : float
        The number.
    """
    return repr(float(value))


def _table_format(path: pathlib.Path) -> str:
    try:
        return TABLE_FORMATS[path.suffix.lower()]
    except KeyError:
        raise CaseError("--out", str(path), "must end in .csv or .parquet") from None


def read_csv_options() -> dict:
    """Options of :func:`pandas.read_csv` that parse floats exactly as written."""
    import pandas as pd

    # pandas 3 parses floats exactly by default (and deprecates the option).
    return {} if int(pd.__version__.split(".")[0]) >= 3 else {"float_precision": "round_trip"}


def write_table(table, path) -> None:
    """Write a study table as CSV (``.csv``) or Parquet (``.parquet``), atomically.

    Parameters
    ----------
    table : pandas.DataFrame
        The table; CSV writes each float in its shortest exact form, so floats round-trip.
    path : str or os.PathLike
        The file; its extension chooses the format (``.pq`` is Parquet too).

    Raises
    ------
    CaseError
        For another extension, or Parquet without pyarrow (``pip install rvcomp[parquet]``).
    """
    path = pathlib.Path(path)
    if _table_format(path) == "csv":
        with atomic_write(path) as file:
            table.to_csv(file, float_format=exact_float)
        return
    require_parquet("--out", path)
    with atomic_write(path, "wb") as file:
        table.to_parquet(file)


def read_table(path, columns=None):
    """Read a table written by :func:`write_table` or a study (the format from the extension).

    Parameters
    ----------
    path : str or os.PathLike
        A ``.csv``, ``.parquet`` or ``.pq`` file, or a Parquet dataset folder.
    columns : sequence of str, optional
        Only these columns.

    Returns
    -------
    pandas.DataFrame
        The table, floats exactly as written.
    """
    import pandas as pd

    path = pathlib.Path(path)
    if _table_format(path) == "csv":
        table = pd.read_csv(path, index_col=0, **read_csv_options())
        return table if columns is None else table[list(columns)]
    return pd.read_parquet(path, columns=None if columns is None else list(columns))
