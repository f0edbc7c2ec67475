"""Seeded sampling of the ``[uncertainty]`` distributions, and the check of every row.

Every sample of a Monte Carlo study is drawn up front, before any work is
distributed, from a random stream seeded by ``(seed, field name)``
(:func:`field_stream`): the same seed gives the same samples whatever the
backend, the number of workers or the chunk size, and adding a distribution
for another field does not change the samples of the others.
"""

from __future__ import annotations

import zlib

import numpy as np

from ..case import Case
from ..case.fields import apply_values, nominal_value
from ..case.uncertainty import Distribution, Uncertainty
from ..errors import CaseError

__all__ = ["field_stream", "sample_distribution", "draw_samples", "check_rows"]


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
        The stream drawn from (:func:`field_stream`).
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


def draw_samples(case: Case, uncertainty: Uncertainty | None = None, samples: int | None = None,
                 seed: int | None = None):
    """Draw every sample of a Monte Carlo study up front.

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
    import pandas as pd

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
    columns = {d.field: sample_distribution(d, field_stream(seed, d.field), int(samples),
                                            nominal_value(case, d.field))
               for d in uncertainty.distributions}
    table = pd.DataFrame(columns, index=pd.RangeIndex(int(samples), name="sample"))
    check_rows(case, table, "uncertainty")
    return table


def check_rows(case: Case, table, where: str) -> None:
    """Raise a :class:`CaseError` for the first row of ``table`` the case rejects.

    Parameters
    ----------
    case : Case
        The nominal case.
    table : pandas.DataFrame
        One row per sample or grid point, columns the study fields [SI].
    where : str
        Prefix of the field named in the error (``uncertainty``, ``--param``).
    """
    # Checking every row builds a Case each, which is cheap next to integrating it.
    for index, row in zip(table.index, table.to_dict("records"), strict=True):
        try:
            apply_values(case, row)
        except CaseError as exc:
            raise CaseError(f"{where}.{exc.field}", exc.value,
                            f"row {index} of the study is not a valid case ({exc.allowed}); "
                            "narrow the distribution or range") from None
