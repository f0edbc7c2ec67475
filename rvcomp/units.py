"""Quantities with units: parsing user input with pint, SI inside.

Case files and command-line options give quantities as strings such as
``"23 kft/s"`` or ``"8.703 slug"``. :func:`parse_quantity` turns one into a
float in SI units after checking its dimension, and names the field when it
cannot. Angles are radians inside; rates of rotation are rad/s.

pint is imported, and its registry built, only when a quantity is first read
or converted (about a second of start-up). What pint answered for a valid
quantity string or a unit conversion is remembered in memory and in a small
JSON file in the user's cache folder (:func:`rvcomp.caching.cache_folder`), so
a command run again on the same case file starts without pint. Invalid input
is never remembered: its message always comes from pint.
"""

from __future__ import annotations

import math
import numbers
import threading

from . import caching
from .errors import CaseError

# ``ureg`` and ``Quantity`` are also available, built on first access (see __getattr__).
__all__ = ["FOOT", "KILOFOOT", "KINDS", "registry", "parse_quantity", "convert",
           "format_quantity", "display_unit"]

#: The international foot [m] (exact), and a thousand of them: the paper's units.
FOOT = 0.3048
KILOFOOT = 1000 * FOOT

_REGISTRY = None
_REGISTRY_LOCK = threading.Lock()


def registry():
    """The pint ``UnitRegistry`` rvcomp reads quantities with, built on first use.

    Returns
    -------
    pint.UnitRegistry
        The default registry plus ``rev`` (one revolution).
    """
    global _REGISTRY
    with _REGISTRY_LOCK:
        if _REGISTRY is None:
            import pint

            ureg = pint.UnitRegistry()
            ureg.define("rev = revolution")
            _REGISTRY = ureg
    return _REGISTRY


def __getattr__(name):
    # ``units.ureg`` and ``units.Quantity`` build the registry when first asked for.
    if name == "ureg":
        return registry()
    if name == "Quantity":
        return registry().Quantity
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


_MEMO = caching.PersistentMemo("units")


#: Named kinds of quantity: SI unit, its dimension, an example for messages.
KINDS = {
    "length": ("m", "[length]", "300 kft"),
    "speed": ("m/s", "[length] / [time]", "23 kft/s"),
    "mass": ("kg", "[mass]", "8.703 slug"),
    "inertia": ("kg*m**2", "[mass] * [length] ** 2", "15 slug*ft**2"),
    "area": ("m**2", "[length] ** 2", "1.767 ft**2"),
    "density": ("kg/m**3", "[mass] / [length] ** 3", "1.2e-6 slug/ft**3"),
    "angle": ("rad", "", "20 deg"),
    "angular_rate": ("rad/s", "1 / [time]", "2 rev/s"),
    "per_angle": ("1/rad", "", "1.9 / rad"),
    "dimensionless": ("", "", "0.1"),
    "time": ("s", "[time]", "10 s"),
}

# pint treats an angle as dimensionless, so "2 Hz" would silently become
# 2 rad/s; a user who writes Hz almost always means revolutions per second.
_AMBIGUOUS_RATE_UNITS = ("hertz", "Hz")


def _is_number(value) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def parse_quantity(value, kind: str, field: str, source: str | None = None) -> float:
    """Parse a quantity given with units into a float in SI units.

    Parameters
    ----------
    value : str or float or pint.Quantity
        The quantity, e.g. ``"23 kft/s"``. A bare number is accepted only for
        dimensionless kinds and angles' reciprocals (``per_angle``, read as
        per radian) and is otherwise rejected, because the unit would be a
        guess.
    kind : str
        One of the keys of :data:`KINDS`.
    field : str
        Dotted field name used in error messages.
    source : str, optional
        Where the value came from, for error messages.

    Returns
    -------
    float
        The value in the SI unit of ``kind`` (angles in [rad]).

    Raises
    ------
    CaseError
        When the value is not a quantity of the right dimension or not finite.
    """
    si_unit, _, example = KINDS[kind]
    if kind == "dimensionless":
        allowed = f"expected a plain number, e.g. {example}"
    else:
        noun = kind.replace("_", " ")
        article = "an" if noun[0] in "aeiou" else "a"
        allowed = f"expected {article} {noun} with units, e.g. {example!r}"
    if _is_number(value):
        if kind not in ("dimensionless", "per_angle"):
            raise CaseError(field, value, f"a bare number has no unit; {allowed}", source)
        result = float(value)
    elif isinstance(value, str):
        text = value.strip()
        if not text:
            raise CaseError(field, value, allowed, source)
        if kind == "angular_rate" and any(u in text for u in _AMBIGUOUS_RATE_UNITS):
            raise CaseError(
                field, value,
                "Hz is ambiguous for a rotation rate (pint reads it as rad/s); "
                "write 'rev/s', 'rps', 'rpm', 'rad/s' or 'deg/s'", source)
        key = f"si|{kind}|{text}"
        result = _MEMO.get(key)
        if result is None:
            try:
                quantity = registry().Quantity(text)
            except Exception as exc:  # pint raises many unrelated types here
                raise CaseError(field, value, f"not a quantity pint can read ({exc}); {allowed}",
                                source) from None
            result = _to_si(quantity, value, kind, si_unit, field, source, allowed)
            if math.isfinite(result):
                _MEMO.put(key, result)
    elif _is_pint_quantity(value):
        result = _to_si(value, value, kind, si_unit, field, source, allowed)
    else:
        raise CaseError(field, value, allowed, source)
    if not math.isfinite(result):
        raise CaseError(field, value, f"must be finite; {allowed}", source)
    return result


def _is_pint_quantity(value) -> bool:
    # Only a value made by pint can be a pint quantity, so pint need not be imported to ask.
    return type(value).__module__.startswith("pint") and hasattr(value, "dimensionality")


def _to_si(quantity, value, kind, si_unit, field, source, allowed) -> float:
    """A pint quantity's magnitude in ``si_unit``, its dimension checked against ``kind``."""
    import pint

    if not isinstance(quantity, pint.Quantity):
        quantity = registry().Quantity(quantity)
    if kind in ("dimensionless", "per_angle", "angle") and not quantity.dimensionless:
        raise CaseError(field, value, f"wrong dimension {quantity.dimensionality}; {allowed}",
                        source)
    try:
        return float(quantity.to(si_unit or "dimensionless").magnitude)
    except pint.DimensionalityError:
        raise CaseError(field, value, f"wrong dimension {quantity.dimensionality}; {allowed}",
                        source) from None


def convert(value, unit_from: str, unit_to: str):
    """``value`` in ``unit_from`` expressed in ``unit_to`` (scalars or numpy arrays).

    Every unit rvcomp converts between is affine in the other (y = a x + b; b
    is zero but for temperatures), so the two coefficients are asked of pint
    once and remembered.

    Parameters
    ----------
    value : float or ndarray
        Magnitude(s) in ``unit_from``.
    unit_from, unit_to : str
        pint unit expressions of the same dimension, e.g. ``"m"`` and ``"kft"``.

    Returns
    -------
    float or ndarray
        The magnitude(s) in ``unit_to``.
    """
    if unit_from == unit_to:
        return value
    key = f"convert|{unit_from}|{unit_to}"
    coefficients = _MEMO.get(key)
    if coefficients is None:
        quantity = registry().Quantity
        offset = float(quantity(0.0, unit_from).to(unit_to).magnitude)
        slope = float(quantity(1.0, unit_from).to(unit_to).magnitude) - offset
        coefficients = [slope, offset]
        _MEMO.put(key, coefficients)
    slope, offset = coefficients
    return value * slope + offset if offset else value * slope


def format_quantity(value_si: float, unit: str, kind: str, digits: int = 4) -> str:
    """Format an SI value in a display unit, e.g. ``format_quantity(7010.4, "kft/s", "speed")``.

    Parameters
    ----------
    value_si : float
        Value in the SI unit of ``kind``.
    unit : str
        Unit to display it in.
    kind : str
        One of the keys of :data:`KINDS`.
    digits : int
        Significant digits.

    Returns
    -------
    str
        E.g. ``"23 kft/s"``.
    """
    si_unit = KINDS[kind][0] or "dimensionless"
    return f"{convert(value_si, si_unit, unit):.{digits}g} {unit}"


def display_unit(text) -> str | None:
    """The unit a user wrote in a quantity string, for showing results in it.

    Parameters
    ----------
    text : str or object
        A quantity string such as ``"23 kft/s"``; anything else has no unit.

    Returns
    -------
    str or None
        The unit in pint's short form (``"kft / s"``), or None for a plain
        number, a dimensionless quantity or text pint cannot read.
    """
    if not isinstance(text, str):
        return None
    key = f"display|{text.strip()}"
    known = _MEMO.get(key)
    if known is not None:
        return known or None
    try:
        quantity = registry().Quantity(text.strip())
    except Exception:
        return None
    import pint

    if not isinstance(quantity, pint.Quantity):
        return None
    unit = f"{quantity.units:~C}" if str(quantity.units) != "dimensionless" else None
    _MEMO.put(key, unit or "")
    return unit
