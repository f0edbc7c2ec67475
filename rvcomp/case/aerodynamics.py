"""The ``[aerodynamics]`` section of a case: coefficients tabulated against Mach number.

Where the section gives a coefficient it replaces the vehicle's constant in
the 3-D trajectory model: the coefficient at the Mach number of the moment,
interpolated by the monotone C¹ cubic of :mod:`rvcomp.models.mach_table` and
held constant beyond the table's ends. Mach is the air-relative speed over
the speed of sound sqrt(γ R T(h)) of the atmosphere model. The closed-form
theory and the straight-path model keep constant coefficients: those of the
tables at the Mach number of the deflection altitude
(:func:`rvcomp.theory.ground_miss.idealised_case`).

A Monte Carlo or sweep can scale a whole column through the study fields
``aerodynamics.<column>_scale`` (:data:`rvcomp.case.fields.STUDY_FIELDS`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from ..errors import CaseError
from .mach_table import evaluate_tables, pchip_slopes
from .sections import check_section_keys, parse_row

__all__ = ["TABLE_COLUMNS", "MachTables", "parse_aerodynamics_section"]

#: The coefficients a table may give: name -> (unit kind, rule, what the rule allows).
TABLE_COLUMNS = {
    "axial_force_coefficient": ("dimensionless", "non-negative", "a number >= 0, e.g. 0.1"),
    "normal_force_slope": ("per_angle", "positive",
                           "a positive normal-force slope, e.g. 1.9 (per rad) or '0.033 / deg'"),
    "static_margin": ("length", "positive",
                      "a positive static margin (centre of pressure behind the centre of "
                      "mass), e.g. '0.2 ft'"),
    "pitch_damping_sum": ("per_angle", "finite", "a finite number per rad, e.g. -0.5"),
}

_MAX_ROWS = 200


@dataclass(frozen=True)
class MachTables:
    """Aerodynamic coefficients tabulated against Mach number (SI), with column scales.

    Parameters
    ----------
    mach : tuple of float
        Strictly increasing Mach numbers [-], at least two.
    columns : tuple of str
        The tabulated coefficients, a subset of :data:`TABLE_COLUMNS`, in that order.
    values : tuple of tuple of float
        One row of values per column, SI (C_A [-], C_Nα [1/rad], x_st [m],
        C_mq + C_mα̇ [1/rad]).
    scales : tuple of float
        A factor on each whole column [-] (1 by default; the study fields
        ``aerodynamics.<column>_scale`` set them).

    Attributes
    ----------
    slopes : tuple of tuple of float
        The Fritsch-Carlson slopes of each column (:func:`~rvcomp.models.mach_table.pchip_slopes`),
        computed when the tables are made.
    """

    mach: tuple
    columns: tuple
    values: tuple
    scales: tuple = ()
    slopes: tuple = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        object.__setattr__(self, "mach", tuple(float(m) for m in self.mach))
        object.__setattr__(self, "columns", tuple(self.columns))
        object.__setattr__(self, "values", tuple(tuple(float(v) for v in row)
                                                 for row in self.values))
        if not self.scales:
            object.__setattr__(self, "scales", (1.0,) * len(self.columns))
        object.__setattr__(self, "scales", tuple(float(s) for s in self.scales))
        self.validate()
        object.__setattr__(self, "slopes", tuple(tuple(pchip_slopes(self.mach, row).tolist())
                                                 for row in self.values))

    def validate(self, prefix: str = "aerodynamics", source: str | None = None) -> None:
        """Check the table; raise :class:`~rvcomp.errors.CaseError` naming the field and row.

        Parameters
        ----------
        prefix : str
            Section name the errors put before the column (``aerodynamics.mach``).
        source : str, optional
            The case file named in the error.

        Raises
        ------
        CaseError
            Fewer than two rows, Mach numbers that are negative, not finite or
            not strictly increasing, columns of another length, an unknown or
            repeated column, a value outside its rule (those of
            :class:`~rvcomp.case.vehicle.Vehicle`), or a scale that is not
            positive and finite.
        """
        _check_mach(self.mach, prefix, source)
        if not self.columns:
            raise CaseError(prefix, "(no coefficient column)",
                            f"give at least one of {', '.join(TABLE_COLUMNS)}", source)
        if len(set(self.columns)) != len(self.columns) or len(self.values) != len(self.columns):
            raise CaseError(prefix, list(self.columns), "names each column once, with its values",
                            source)
        for name, row in zip(self.columns, self.values, strict=True):
            if name not in TABLE_COLUMNS:
                raise CaseError(f"{prefix}.{name}", list(row),
                                f"unknown column; allowed: mach, {', '.join(TABLE_COLUMNS)}",
                                source)
            _check_column(name, row, row, self.mach, prefix, source)
        if len(self.scales) != len(self.columns):
            raise CaseError(f"{prefix}.scales", list(self.scales), "one scale per column", source)
        for name, scale in zip(self.columns, self.scales, strict=True):
            if not (math.isfinite(scale) and scale > 0):
                raise CaseError(f"{prefix}.{name}_scale", scale, "must be a positive factor",
                                source)

    def scale_of(self, column: str) -> float:
        """The factor on ``column`` [-].

        Parameters
        ----------
        column : str
            A tabulated column.

        Returns
        -------
        float
            Its scale.
        """
        return self.scales[self._index(column)]

    def with_scale(self, column: str, scale: float) -> "MachTables":
        """A copy with the factor on ``column`` set to ``scale``.

        Parameters
        ----------
        column : str
            A tabulated column.
        scale : float
            The new factor [-], positive.

        Returns
        -------
        MachTables
        """
        scales = list(self.scales)
        scales[self._index(column)] = float(scale)
        return replace(self, scales=tuple(scales))

    def coefficients_at(self, mach) -> dict:
        """Each scaled column at ``mach`` (numpy), held at the end values beyond the table.

        Parameters
        ----------
        mach : float or array_like
            Mach number(s) [-].

        Returns
        -------
        dict
            Column -> value(s) in SI.
        """
        values = evaluate_tables(mach, self.mach, self.values, self.slopes)
        return {name: scale * v
                for name, scale, v in zip(self.columns, self.scales, values, strict=True)}

    def _index(self, column: str) -> int:
        try:
            return self.columns.index(column)
        except ValueError:
            raise CaseError(f"aerodynamics.{column}_scale", column,
                            "the case's [aerodynamics] section has no such column; it tabulates "
                            f"{', '.join(self.columns)}") from None


def _check_mach(mach, prefix, source) -> None:
    if not 2 <= len(mach) <= _MAX_ROWS:
        raise CaseError(f"{prefix}.mach", list(mach),
                        f"must hold 2 to {_MAX_ROWS} Mach numbers, in increasing order", source)
    for i, m in enumerate(mach):
        if not (math.isfinite(m) and m >= 0):
            raise CaseError(f"{prefix}.mach[{i}]", m,
                            f"(row {i + 1} of {len(mach)}) must be a finite Mach number >= 0",
                            source)
        if i and not m > mach[i - 1]:
            raise CaseError(f"{prefix}.mach[{i}]", m,
                            f"(row {i + 1} of {len(mach)}) the table must be strictly "
                            f"increasing in Mach: {m:g} follows {mach[i - 1]:g}", source)


def _check_column(name, written, values, mach, prefix, source) -> None:
    """Apply the vehicle's rule for ``name`` to every entry, naming the row."""
    _, rule, allowed = TABLE_COLUMNS[name]
    if len(values) != len(mach):
        raise CaseError(f"{prefix}.{name}", list(written),
                        f"has {len(values)} entries; every column must have one per Mach number "
                        f"({len(mach)})", source)
    for i, (given, value) in enumerate(zip(written, values, strict=True)):
        ok = math.isfinite(value) and {"positive": value > 0, "non-negative": value >= 0,
                                       "finite": True}[rule]
        if not ok:
            raise CaseError(f"{prefix}.{name}[{i}]", given,
                            f"(row {i + 1} of {len(mach)}, mach = {mach[i]:g}) must be "
                            f"{allowed}", source)


def _parse_row(name: str, kind: str, items, source) -> tuple:
    return parse_row(f"aerodynamics.{name}", kind, items, "Mach number",
                     '[0.16, 0.145] or ["0.14 ft", "0.15 ft"]', source)


def parse_aerodynamics_section(mapping, source: str | None = None) -> MachTables:
    """Parse the ``[aerodynamics]`` section of a case file.

    Keys (``mach`` and at least one coefficient)::

        mach = [2, 3, 5, 8, 12, 16, 20, 25, 30]
        axial_force_coefficient = [0.16, 0.145, 0.13, ...]     # C_A
        normal_force_slope = [1.62, 1.68, 1.75, ...]           # C_N_alpha, per rad
        static_margin = ["0.14 ft", "0.15 ft", ...]            # x_st
        pitch_damping_sum = [-0.5, -0.5, ...]                  # C_mq + C_malphadot, per rad

    Each column is an array of numbers or of quantity strings with units,
    one entry per Mach number.

    Parameters
    ----------
    mapping : dict
        The section as read from TOML.
    source : str, optional
        The case file, named in errors.

    Returns
    -------
    MachTables
        In SI.

    Raises
    ------
    CaseError
        Naming the first bad key, or the column and row of the first bad entry.
    """
    check_section_keys("aerodynamics", mapping, ("mach", *TABLE_COLUMNS), source)
    if "mach" not in mapping:
        raise CaseError("aerodynamics.mach", "(missing)",
                        "is required: the Mach numbers of the table, increasing", source)
    mach = _parse_row("mach", "dimensionless", mapping["mach"], source)
    _check_mach(mach, "aerodynamics", source)
    columns, values = [], []
    for name, (kind, _, _) in TABLE_COLUMNS.items():
        if name in mapping:
            row = _parse_row(name, kind, mapping[name], source)
            _check_column(name, mapping[name], row, mach, "aerodynamics", source)
            columns.append(name)
            values.append(row)
    if not columns:
        raise CaseError("aerodynamics", "(no coefficient column)",
                        f"give at least one of {', '.join(TABLE_COLUMNS)} beside mach", source)
    return MachTables(np.asarray(mach).tolist(), tuple(columns), tuple(values))
