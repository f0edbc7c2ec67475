"""How a case's validation errors show a value: as the user wrote it, bounds in their unit.

Every range check of a case (the vehicle's, the entry's, the sections') runs
on SI values; the user wrote ``"-8.703 slug"`` or ``"95 deg"``. The parser
and the :class:`~rvcomp.case.Case` setters run validation inside
:func:`as_written`, which knows what was written for each dotted field:

* an error about a field that was written echoes the text written, not its SI
  value (``vehicle.mass = "-8.703 slug"``), whichever check raised it;
* a check that states a bound formats it with :func:`bound` or
  :func:`out_of_range`, in the unit the user wrote the field in (else degrees
  for angles, else SI).

Outside :func:`as_written` (a :class:`~rvcomp.case.vehicle.Vehicle` built from
SI floats) the SI value is echoed and the bounds are shown in the natural unit.
"""

from __future__ import annotations

import contextlib
import contextvars
from collections.abc import Mapping

from ..errors import CaseError
from ..units import KINDS, bound_unit, convert, in_range, range_message, written

__all__ = ["as_written", "written_fields", "unit_of", "bound", "out_of_range"]

# (written values, display units) of the validation under way: dotted field -> value / unit.
_WRITTEN: contextvars.ContextVar = contextvars.ContextVar("rvcomp_case_written",
                                                          default=({}, {}))


def written_fields(data, prefix: str = "") -> dict:
    """The values of a case-file mapping by dotted field: ``{"vehicle.mass": "8.703 slug"}``.

    Parameters
    ----------
    data : dict
        Sections (or one section) as read from TOML.
    prefix : str
        The dotted name of ``data`` itself (``""`` for a whole case).

    Returns
    -------
    dict
        Every value at any depth that is not a table (the errors about a whole
        table or section say what in it is wrong), and every entry of an array
        also as ``name[i]``.
    """
    fields = {}
    if not isinstance(data, Mapping):
        return fields
    for key, value in data.items():
        name = f"{prefix}.{key}" if prefix else str(key)
        if isinstance(value, Mapping):
            fields.update(written_fields(value, name))
            continue
        fields[name] = value
        if isinstance(value, list):
            fields.update({f"{name}[{i}]": item for i, item in enumerate(value)})
    return fields


@contextlib.contextmanager
def as_written(values: Mapping, units: Mapping | None = None, source: str | None = None):
    """Validate inside this: errors echo what was written and name ``source``.

    Parameters
    ----------
    values : Mapping
        Dotted field -> the value as the user gave it (a unit string, a pint
        quantity, a float).
    units : Mapping, optional
        Dotted field -> the unit to show that field's bounds in (a case's
        :attr:`~rvcomp.case.Case.units`); by default the unit of the value written.
    source : str, optional
        The case file, put in errors that do not name one.

    Raises
    ------
    CaseError
        Any raised inside, its value replaced by the one written for its field.
    """
    outer_values, outer_units = _WRITTEN.get()
    all_values = {**outer_values, **values}
    token = _WRITTEN.set((all_values, {**outer_units, **(units or {})}))
    try:
        yield
    except CaseError as exc:
        known = exc.field in all_values
        if not known and (exc.source is not None or source is None):
            raise
        value = written(all_values[exc.field]) if known else exc.value
        raise CaseError(exc.field, value, exc.allowed, exc.source or source) from None
    finally:
        _WRITTEN.reset(token)


def unit_of(field: str, kind: str, *others: str) -> str:
    """The unit to show bounds on ``field`` in: the user's, else the natural one.

    Parameters
    ----------
    field : str
        The dotted field whose bound is shown.
    kind : str
        Its unit kind (:data:`rvcomp.units.KINDS`).
    *others : str
        Fields of the same kind whose written unit serves when ``field`` has none.

    Returns
    -------
    str
        A pint unit expression (``""`` when dimensionless).
    """
    values, units = _WRITTEN.get()
    for name in (field, *others):
        if isinstance(values.get(name), str):
            return bound_unit(kind, values[name])
        if units.get(name):
            return bound_unit(kind, f"1 {units[name]}")
    return bound_unit(kind)


def bound(value_si: float, kind: str, field: str, *others: str) -> str:
    """A bound on ``field`` [SI] in the unit the user wrote it in, e.g. ``"300 kft"``.

    Parameters
    ----------
    value_si : float
        The bound [SI unit of ``kind``].
    kind : str
        Its unit kind.
    field : str
        The dotted field the bound applies to.
    *others : str
        Fields whose unit serves when ``field`` was not written with one.

    Returns
    -------
    str
        The bound and its unit.
    """
    unit = unit_of(field, kind, *others)
    number = convert(value_si, KINDS[kind][0] or "dimensionless", unit or "dimensionless")
    return f"{float(number):.6g}{' ' + unit if unit else ''}"


def out_of_range(field: str, value_si: float, kind: str, minimum: float | None = None,
                 maximum: float | None = None, inclusive=(True, True), what: str = "",
                 source: str | None = None, *, note: str = "") -> None:
    """Raise :class:`CaseError` unless ``value_si`` is finite and within the bounds [SI].

    The message is ``field = <value as written>: must be [what ]in [lo, hi) <unit>``,
    the bounds in the unit the user wrote the field in (:func:`unit_of`). A
    value given in SI (a float) is echoed as given, and also in that unit
    when it differs from SI.

    Parameters
    ----------
    field : str
        The dotted field.
    value_si : float
        Its value [SI].
    kind : str
        Its unit kind.
    minimum, maximum : float, optional
        The bounds [SI]; None for none.
    inclusive : tuple of bool
        Whether each bound is allowed.
    what : str
        What the field is, put before the range (``"a positive mass"``).
    source : str, optional
        The case file named in the error.
    note : str
        Said after the range (why the bound holds).

    Raises
    ------
    CaseError
        When the value is outside.
    """
    if in_range(value_si, minimum, maximum, inclusive):
        return
    values, _ = _WRITTEN.get()
    allowed = range_message(kind, values.get(field, value_si), value_si, minimum, maximum,
                            inclusive, unit_of(field, kind), what)
    if note:
        allowed += f" {note}"
    raise CaseError(field, value_si, allowed, source)
