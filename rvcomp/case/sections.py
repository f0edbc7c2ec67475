"""The shape of a case file's sections: a table of known keys, and rows of quantities.

Every section parser (``[vehicle]``, ``[entry]``, ``[atmosphere]``,
``[simulation]``, ``[targeting]``, ``[aerodynamics]``, ``[wind]``) checks its
table the same way, with the same messages, through these two functions.
"""

from __future__ import annotations

from ..errors import CaseError
from ..units import parse_quantity

__all__ = ["check_section_keys", "parse_row"]


def check_section_keys(section: str, mapping, allowed, source: str | None = None) -> None:
    """Refuse a section that is not a TOML table, or that has a key not in ``allowed``.

    Parameters
    ----------
    section : str
        The section's dotted name (``"targeting.robust"``).
    mapping : object
        The section as read from TOML.
    allowed : iterable of str
        Its keys.
    source : str, optional
        The case file, named in errors.

    Raises
    ------
    CaseError
        ``<section> = ...: must be a TOML table ([<section>])``, or naming the
        first unknown key with the allowed ones, sorted.
    """
    if not isinstance(mapping, dict):
        raise CaseError(section, mapping, f"must be a TOML table ([{section}])", source)
    for key in mapping:
        if key not in allowed:
            raise CaseError(f"{section}.{key}", mapping[key],
                            f"unknown key; allowed keys are {', '.join(sorted(allowed))}",
                            source)


def parse_row(field: str, kind: str, items, per: str, example: str,
              source: str | None = None) -> tuple:
    """A row of a table section: an array of quantities [SI], each entry named in errors.

    Parameters
    ----------
    field : str
        The row's dotted name (``"wind.altitude"``); entry i is ``field[i]``.
    kind : str
        Unit kind (:data:`rvcomp.units.KINDS`).
    items : object
        The row as read from TOML.
    per : str
        What one entry stands for, in the message (``"Mach number"``).
    example : str
        An example array, in the message.
    source : str, optional
        The case file, named in errors.

    Returns
    -------
    tuple of float
    """
    if not isinstance(items, list):
        raise CaseError(field, items, f"must be an array, one entry per {per}, e.g. {example}",
                        source)
    return tuple(parse_quantity(v, kind, f"{field}[{i}]", source) for i, v in enumerate(items))
