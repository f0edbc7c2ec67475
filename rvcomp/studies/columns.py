"""Trajectory parameters of many rows at once, built from the study-field columns.

A Monte Carlo chunk needs the trajectory parameter vector
(:func:`rvcomp.models.trajectory.trajectory_parameters`) of every sample: the
nominal case's, with the sampled fields replaced. Building a Case per row
for it costs about 30 µs a row; here the vector is built once for the
nominal case and each field's column is written into its row of the matrix.

Which row a field sets, and how, is not written down here but *measured* on
the model: each field is set to a few of its sampled values in a real Case
(:func:`rvcomp.case.fields.apply_values`) and the parameter vectors compared.
A field must set exactly one parameter to its value times a constant (1 for
most fields, the reference density for an exponential atmosphere's density
scale), bit for bit on every probe, or leave them all unchanged (a pitch rate
with a ``"zero-coning"`` entry); a field that does anything else (enters two
parameters, or through a formula) makes the whole table fall back to one Case
per row, which is slower but exact. The result is the same matrix, bit for
bit, as building every row's Case.
"""

from __future__ import annotations

import numpy as np

from ..case import Case
from ..case.fields import apply_values
from ..errors import CaseError
from ..models import trajectory

__all__ = ["parameter_rows", "parameters_per_row", "parameter_matrix"]


def parameters_per_row(case: Case, columns: dict, earth, impact_altitude: float) -> np.ndarray:
    """The trajectory parameters (n_p, N) of every row, one Case per row (the reference).

    Parameters
    ----------
    case : Case
        The nominal case.
    columns : dict
        Study field -> values [SI], one per row.
    earth : rvcomp.models.earth.Earth
        Earth model.
    impact_altitude : float
        Ground altitude at impact [m].

    Returns
    -------
    ndarray, shape (len(TRAJECTORY_PARAMETERS), N)
    """
    names = list(columns)
    rows = zip(*(np.asarray(columns[n], dtype=float) for n in names), strict=True)
    return np.column_stack([trajectory.trajectory_parameters(
        apply_values(case, dict(zip(names, values, strict=True))), earth,
        impact_altitude=impact_altitude) for values in rows])


def _vector(case: Case, values: dict, earth, impact_altitude: float) -> np.ndarray:
    return trajectory.trajectory_parameters(apply_values(case, values), earth,
                                            impact_altitude=impact_altitude)


def parameter_rows(case: Case, columns: dict, earth, impact_altitude: float):
    """How each field's column enters the parameter vector: ``{field: (row, factor)}``.

    Parameters
    ----------
    case : Case
        The nominal case.
    columns : dict
        Study field -> values [SI] (a few of them are probed).
    earth : rvcomp.models.earth.Earth
        Earth model.
    impact_altitude : float
        Ground altitude at impact [m].

    Returns
    -------
    dict or None
        Field -> ``(row, factor)``: parameter ``row`` is the value times
        ``factor``; ``(None, None)`` for a field that sets no parameter. None
        when some field does not enter that way (see the module notes).
    """
    nominal = trajectory.trajectory_parameters(case, earth, impact_altitude=impact_altitude)
    mapping = {}
    for name, values in columns.items():
        values = np.asarray(values, dtype=float)
        probes = sorted({float(values.min()), float(values.max()), float(values[0])})
        try:
            vectors = [_vector(case, {name: v}, earth, impact_altitude) for v in probes]
        except CaseError:
            return None
        changed = sorted({int(i) for p in vectors for i in np.flatnonzero(p != nominal)})
        if not changed:
            mapping[name] = (None, None)
            continue
        if len(changed) != 1:
            return None
        row = changed[0]
        nonzero = [(v, p[row]) for v, p in zip(probes, vectors, strict=True) if v != 0]
        if not nonzero:
            return None
        factor = float(nonzero[0][1] / nonzero[0][0])
        for v, p in zip(probes, vectors, strict=True):
            expected = nominal.copy()
            expected[row] = v * factor
            if not np.array_equal(p, expected):
                return None
        mapping[name] = (row, factor)
    return mapping


def parameter_matrix(case: Case, columns: dict, earth, impact_altitude: float,
                     count: int | None = None) -> np.ndarray:
    """The trajectory parameters (n_p, N) of every row, built from the columns.

    The same matrix, bit for bit, as :func:`parameters_per_row`, without a
    Case per row when every field enters one parameter (:func:`parameter_rows`).

    Parameters
    ----------
    case : Case
        The nominal case.
    columns : dict
        Study field -> values [SI], one per row (every row a valid case:
        :func:`rvcomp.studies.sampling.check_rows`).
    earth : rvcomp.models.earth.Earth
        Earth model.
    impact_altitude : float
        Ground altitude at impact [m].
    count : int, optional
        N, needed only without columns (every row the nominal case).

    Returns
    -------
    ndarray, shape (len(TRAJECTORY_PARAMETERS), N)
    """
    count = len(next(iter(columns.values()))) if columns else int(count or 0)
    nominal = trajectory.trajectory_parameters(case, earth, impact_altitude=impact_altitude)
    if not columns:
        return np.repeat(nominal[:, None], count, axis=1)
    mapping = parameter_rows(case, columns, earth, impact_altitude)
    if mapping is None:
        return parameters_per_row(case, columns, earth, impact_altitude)
    matrix = np.repeat(nominal[:, None], count, axis=1)
    for name, (row, factor) in mapping.items():
        if row is not None:
            values = np.asarray(columns[name], dtype=float)
            matrix[row] = values if factor == 1.0 else values * factor
    return matrix
