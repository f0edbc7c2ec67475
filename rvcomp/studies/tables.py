"""Study tables on disk: CSV or Parquet, chosen by the file's extension, written atomically."""

from __future__ import annotations

import pathlib

from ..errors import CaseError
from ..io import atomic_write

__all__ = ["write_table", "read_table"]

#: File extensions of the table formats: CSV, and Parquet (two spellings).
_FORMATS = {".csv": "csv", ".parquet": "parquet", ".pq": "parquet"}


def _table_format(path: pathlib.Path) -> str:
    try:
        return _FORMATS[path.suffix.lower()]
    except KeyError:
        raise CaseError("--out", str(path), "must end in .csv or .parquet") from None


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
    if _table_format(path) == "csv":
        with atomic_write(path) as file:
            table.to_csv(file, float_format="%.17g")
        return
    import importlib.util

    if importlib.util.find_spec("pyarrow") is None:
        raise CaseError("--out", str(path), "Parquet needs pyarrow: pip install "
                        "'rvcomp[parquet]' (or write .csv)")
    with atomic_write(path, "wb") as file:
        table.to_parquet(file)


def read_table(path):
    """Read a table written by :func:`write_table` (the format from the extension).

    Parameters
    ----------
    path : str or os.PathLike
        A ``.csv``, ``.parquet`` or ``.pq`` file.

    Returns
    -------
    pandas.DataFrame
        The table, floats exactly as written.
    """
    import pandas as pd

    path = pathlib.Path(path)
    if _table_format(path) == "csv":
        # pandas 3 parses floats exactly by default (and deprecates the option).
        exact = {} if int(pd.__version__.split(".")[0]) >= 3 else {"float_precision": "round_trip"}
        return pd.read_csv(path, index_col=0, **exact)
    return pd.read_parquet(path)
