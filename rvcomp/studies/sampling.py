"""Seeded sampling of the ``[uncertainty]`` distributions, and the check of every row.

Every sample of a Monte Carlo study comes from a random stream seeded by
``(seed, field name)`` (:func:`field_stream`), drawn in sample order: the same
seed gives the same samples whatever the backend, the number of workers or
the chunk size, and adding a distribution for another field does not change
the samples of the others. A :class:`SampleSource` draws them chunk by chunk
in that order, so a study of a million samples never holds them all
(numpy's generators give the same numbers drawn in pieces as at once).

Rows are checked column by column (:func:`rvcomp.case.fields.rejected_rows`);
a Case is built only for the rows at each column's extremes, as a guard, and
for the first rejected row, whose message names the field and the row.
"""

from __future__ import annotations

import hashlib
import zlib
from dataclasses import dataclass

import numpy as np

from ..case import Case
from ..case.fields import apply_values, nominal_value, rejected_rows
from ..case.uncertainty import Distribution, Uncertainty
from ..errors import CaseError

__all__ = ["field_stream", "sample_distribution", "SampleSource", "sample_source",
           "draw_samples", "check_rows"]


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


def sample_distribution(distribution: Distribution, rng: np.random.Generator, count: int,
                        nominal: float) -> np.ndarray:
    """``count`` draws of one distribution [SI]; ``nominal`` fills an omitted mean or median.

    Parameters
    ----------
    distribution : Distribution
        The field's distribution (:mod:`rvcomp.case.uncertainty`).
    rng : numpy.random.Generator
        The stream drawn from (:func:`field_stream`); successive calls continue it.
    count : int
        Number of draws.
    nominal : float
        The case's value of the field [SI].

    Returns
    -------
    ndarray
        The draws in the field's SI unit.
    """
    p, kind = distribution.parameters, distribution.kind
    if kind == "normal":
        return rng.normal(p.get("mean", nominal), p["std"], count)
    if kind == "uniform":
        return rng.uniform(p["low"], p["high"], count)
    if kind == "rayleigh":
        return rng.rayleigh(p["scale"], count)
    median = p.get("median", nominal)
    return median * np.exp(rng.normal(0.0, p["sigma"], count))


@dataclass(frozen=True)
class SampleSource:
    """The samples of a Monte Carlo study, drawn chunk by chunk in sample order.

    Parameters
    ----------
    case : Case
        The nominal case (fills omitted means and medians).
    uncertainty : Uncertainty
        The distributions.
    samples : int
        Number of samples.
    seed : int
        The seed of every field's stream (:func:`field_stream`).
    """

    case: Case
    uncertainty: Uncertainty
    samples: int
    seed: int

    def __len__(self) -> int:
        """Number of samples."""
        return self.samples

    @property
    def columns(self) -> tuple[str, ...]:
        """The sampled study fields, in order."""
        return self.uncertainty.fields

    def fingerprint(self) -> str:
        """A hash of what determines the samples: distributions, nominal values, seed, count.

        numpy's version is part of it: the draws are numpy's algorithms, which
        a new numpy may change.
        """
        nominal = [nominal_value(self.case, d.field) for d in self.uncertainty.distributions]
        text = (f"samples {self.samples} seed {self.seed} numpy {np.__version__}\n"
                f"{self.uncertainty.distributions!r}\n{nominal!r}")
        return hashlib.sha256(text.encode()).hexdigest()

    def chunks(self, size: int):
        """The samples as tables of ``size`` rows (the last shorter), in order.

        Parameters
        ----------
        size : int
            Rows per chunk.

        Yields
        ------
        pandas.DataFrame
            Index ``sample`` (the sample numbers), one column per field [SI].
        """
        import pandas as pd

        distributions = self.uncertainty.distributions
        streams = [field_stream(self.seed, d.field) for d in distributions]
        nominal = [nominal_value(self.case, d.field) for d in distributions]
        for start in range(0, self.samples, size):
            count = min(size, self.samples - start)
            yield pd.DataFrame(
                {d.field: sample_distribution(d, rng, count, n)
                 for d, rng, n in zip(distributions, streams, nominal, strict=True)},
                index=pd.RangeIndex(start, start + count, name="sample"))

    def check(self, size: int = 65536):
        """Check every sample against what the case accepts, one chunk at a time.

        Parameters
        ----------
        size : int
            Rows checked at once.

        Returns
        -------
        pandas.DataFrame
            The samples at each field's smallest and largest value (index
            ``sample``), for the checks that need a Case (physics warnings).

        Raises
        ------
        CaseError
            Naming the field and the first sample the case rejects.
        """
        import pandas as pd

        extremes = {}                   # (field, "min" or "max") -> (value, row label, row)
        for chunk in self.chunks(size):
            check_rows(self.case, chunk, "uncertainty")
            for column in chunk.columns:
                values = chunk[column].to_numpy()
                for end, position in (("min", int(np.argmin(values))),
                                      ("max", int(np.argmax(values)))):
                    best = extremes.get((column, end))
                    value = float(values[position])
                    if best is None or (value < best[0] if end == "min" else value > best[0]):
                        extremes[column, end] = (value, int(chunk.index[position]),
                                                 chunk.iloc[position].to_dict())
        rows = {label: row for _, label, row in extremes.values()}
        return pd.DataFrame([rows[k] for k in sorted(rows)],
                            index=pd.Index(sorted(rows), name="sample"), columns=self.columns)

    def table(self):
        """Every sample in one table (index ``sample``)."""
        return next(iter(self.chunks(self.samples)))


def sample_source(case: Case, uncertainty: Uncertainty | None = None,
                  samples: int | None = None, seed: int | None = None) -> SampleSource:
    """The samples of a Monte Carlo study, their count and seed checked.

    Parameters
    ----------
    case : Case
        The nominal case; its ``[uncertainty]`` section is used when
        ``uncertainty`` is not given.
    uncertainty : Uncertainty, optional
        The distributions.
    samples : int, optional
        Number of samples; default the section's ``samples``.
    seed : int, optional
        Default the section's ``seed``, else 0.

    Returns
    -------
    SampleSource

    Raises
    ------
    CaseError
        Without distributions, or with a bad count or seed.
    """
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
    return SampleSource(case, uncertainty, int(samples), int(seed))


def draw_samples(case: Case, uncertainty: Uncertainty | None = None, samples: int | None = None,
                 seed: int | None = None):
    """Draw every sample of a Monte Carlo study at once, checked.

    Parameters
    ----------
    case : Case
        The nominal case; its ``[uncertainty]`` section is used when
        ``uncertainty`` is not given.
    uncertainty : Uncertainty, optional
        The distributions.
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
    table = sample_source(case, uncertainty, samples, seed).table()
    check_rows(case, table, "uncertainty")
    return table


def _extreme_rows(table) -> list[int]:
    """Positions of each column's smallest and largest value (NaN-free columns)."""
    rows = set()
    for column in table.columns:
        values = table[column].to_numpy(dtype=float)
        if np.all(np.isfinite(values)):
            rows.update((int(np.argmin(values)), int(np.argmax(values))))
    return sorted(rows)


def check_rows(case: Case, table, where: str) -> None:
    """Raise a :class:`CaseError` for the first row of ``table`` the case rejects.

    The rows are checked column by column (:func:`rvcomp.case.fields.rejected_rows`);
    the rows at each column's extremes are also built as Cases, which catches
    any check of the Case that the column rules might not know; the first
    rejected row is built as a Case for its message.

    Parameters
    ----------
    case : Case
        The nominal case.
    table : pandas.DataFrame
        One row per sample or grid point, columns the study fields [SI].
    where : str
        Prefix of the field named in the error (``uncertainty``, ``--param``).
    """
    columns = {c: table[c].to_numpy(dtype=float) for c in table.columns}
    bad = list(np.flatnonzero(rejected_rows(case, columns))[:1])
    for position in [*bad, *_extreme_rows(table)]:
        _check_row(case, table, position, where)
    if bad:
        # The column rules reject a row the Case accepts: trust the Case, row by row.
        for position in range(len(table)):
            _check_row(case, table, position, where)


def _check_row(case: Case, table, position: int, where: str) -> None:
    row = {c: float(table[c].iat[position]) for c in table.columns}
    try:
        apply_values(case, row)
    except CaseError as exc:
        raise CaseError(f"{where}.{exc.field}", exc.value,
                        f"row {table.index[position]} of the study is not a valid case "
                        f"({exc.allowed}); narrow the distribution or range") from None
