"""Quantities with units: parsing user input with pint, SI inside.

Case files and command-line options give quantities as strings such as
``"23 kft/s"`` or ``"8.703 slug"``. :func:`parse_quantity` turns one into a
float in SI units after checking its dimension, and names the field when it
cannot. Angles are radians inside; rates of rotation are rad/s.

Every error echoes the value as the user wrote it (:class:`Written`: the text
between double quotes) and names the field or flag. :func:`parse_bounded`
adds a range check whose bounds are shown in the user's unit (degrees for
angles, not radians: :func:`range_message`); :func:`as_si` is the same at the
boundary of a public function, where an SI float passes as it is and a
string with units or a pint quantity is converted.

pint is imported, and its registry built, only when a quantity is first read
or converted (about a second of start-up). What pint answered for a valid
quantity string or a unit conversion is remembered in memory and in a small
JSON file in the user's cache folder (:func:`rvcomp.caching.cache_folder`), so
a command run again on the same case file starts without pint. Invalid input
is never remembered: its message always comes from pint.
"""

from __future__ import annotations

import json
import math
import numbers
import re
import threading

from . import caching
from .errors import CaseError

# ``ureg`` and ``Quantity`` are also available, built on first access (see __getattr__).
__all__ = ["FOOT", "KILOFOOT", "KINDS", "NATURAL_UNITS", "registry", "parse_quantity", "as_si",
           "parse_bounded", "range_text", "range_message", "in_range", "written_unit",
           "bound_unit", "Written", "written", "convert", "display_unit"]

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

#: The unit a bound is shown in when the user wrote none (an SI float, a bare number):
#: degrees for angles, which people read in degrees; the SI unit otherwise.
NATURAL_UNITS = {"angle": "deg"}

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
    shown = written(value)
    if kind == "dimensionless":
        allowed = f"expected a plain number, e.g. {example}"
    else:
        noun = kind.replace("_", " ")
        article = "an" if noun[0] in "aeiou" else "a"
        allowed = f"expected {article} {noun} with units, e.g. {example!r}"
    if _is_number(value):
        if kind not in ("dimensionless", "per_angle"):
            raise CaseError(field, shown, f"a bare number has no unit; {allowed}", source)
        result = float(value)
    elif isinstance(value, str):
        text = value.strip()
        if not text:
            raise CaseError(field, shown, allowed, source)
        if kind == "angular_rate" and any(u in text for u in _AMBIGUOUS_RATE_UNITS):
            raise CaseError(
                field, shown,
                "Hz is ambiguous for a rotation rate (pint reads it as rad/s); "
                "write 'rev/s', 'rps', 'rpm', 'rad/s' or 'deg/s'", source)
        key = f"si|{kind}|{text}"
        result = _MEMO.get(key)
        if result is None:
            try:
                quantity = registry().Quantity(text)
            except Exception as exc:  # pint raises many unrelated types here
                raise CaseError(field, shown, f"not a quantity pint can read ({exc}); {allowed}",
                                source) from None
            result = _to_si(quantity, shown, kind, si_unit, field, source, allowed)
            if math.isfinite(result):
                _MEMO.put(key, result)
    elif _is_pint_quantity(value):
        result = _to_si(value, shown, kind, si_unit, field, source, allowed)
    else:
        raise CaseError(field, shown, allowed, source)
    if not math.isfinite(result):
        raise CaseError(field, shown, f"must be finite; {allowed}", source)
    return result


class Written(str):
    """A value as the user wrote it, shown in messages between double quotes as in TOML.

    ``CaseError`` shows its value with ``repr``; for this text that is
    ``"-8.703 slug"``, the way the case file and the shell spell it.
    """

    __slots__ = ()

    def __repr__(self) -> str:
        return json.dumps(str(self), ensure_ascii=False)


def written(value):
    """What an error message echoes for ``value``: text as written, anything else as given.

    Parameters
    ----------
    value : object
        A value from a case file, a setter or a command-line flag.

    Returns
    -------
    Written or object
        A string (or a pint quantity, as its text) as :class:`Written`; numbers,
        lists and the rest unchanged.
    """
    if isinstance(value, Written):
        return value
    if isinstance(value, str):
        return Written(value)
    if _is_pint_quantity(value):
        return Written(f"{value:~}")
    return value


def as_si(value, kind: str, field: str, minimum: float | None = None,
          maximum: float | None = None, *, unit: str | None = None, inclusive=(True, True),
          source: str | None = None):
    """A public function's physical argument in SI: a float as it is, or a quantity converted.

    Numbers (and arrays, and None) pass unchanged, read as SI; a string with
    units (``"1 rev/s"``) or a pint quantity is converted by
    :func:`parse_quantity`, so an error names ``field`` and echoes the value.
    With bounds, a scalar is also range-checked as by :func:`parse_bounded`.

    Parameters
    ----------
    value : float, str, pint.Quantity, array_like or None
        The argument.
    kind : str
        One of the keys of :data:`KINDS`.
    field : str
        The argument's name, e.g. ``"theta0"`` or ``"entry.roll_rate"``.
    minimum, maximum : float, optional
        Bounds of a scalar, in ``unit`` (in SI without one); None for none.
    unit : str, optional
        The unit of the bounds, e.g. ``"deg"``.
    inclusive : tuple of bool
        Whether each bound is allowed.
    source : str, optional
        Where the value came from, for error messages.

    Returns
    -------
    float or object
        The value in the SI unit of ``kind``, or ``value`` itself when it was
        not a quantity.

    Raises
    ------
    CaseError
        A quantity of the wrong dimension, or a scalar outside the bounds.
    """
    if isinstance(value, str) or _is_pint_quantity(value):
        result = parse_quantity(value, kind, field, source)
    else:
        result = value
    if (minimum is not None or maximum is not None) and _is_number(result):
        _check_bounds(value, result, kind, field, minimum, maximum, unit, inclusive, source)
    return result


def bound_unit(kind: str, value=None) -> str:
    """The unit to show a bound of ``value`` in: the user's own, else a natural one.

    Parameters
    ----------
    kind : str
        One of the keys of :data:`KINDS`.
    value : object, optional
        The value as written: the unit of a quantity string (``"300 kft"``) is
        used when it has one.

    Returns
    -------
    str
        A pint unit expression: the user's unit, or :data:`NATURAL_UNITS`
        (degrees for angles), or the SI unit of ``kind`` (``""`` when
        dimensionless).
    """
    unit = None
    if isinstance(value, str):
        unit = written_unit(value)
    elif _is_pint_quantity(value):
        unit = display_unit(f"{value:~}")
    # Radians are what the user wrote but not how a range of angles reads: degrees do.
    if unit and kind != "dimensionless" and not (kind == "angle" and unit in _RADIANS):
        return unit
    return NATURAL_UNITS.get(kind, KINDS[kind][0])


_RADIANS = ("rad", "radian", "radians")


# A number at the start of a quantity string: what follows it is the unit as written.
_LEADING_NUMBER = re.compile(r"\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*")


def written_unit(text: str) -> str | None:
    """The unit of a quantity string as the user spelled it (``"slug*ft**2"``).

    Parameters
    ----------
    text : str
        A quantity such as ``"15 slug*ft**2"``.

    Returns
    -------
    str or None
        The text after the number when pint reads it as a unit, else pint's
        short form of the unit (:func:`display_unit`); None without a unit.
    """
    unit = display_unit(text)
    if unit is None:
        return None
    match = _LEADING_NUMBER.match(text)
    spelled = text[match.end():].strip() if match else ""
    if spelled and spelled.replace(" ", "") != unit.replace(" ", ""):
        try:
            convert(1.0, spelled, unit)
        except Exception:  # pint raises many unrelated types for what it cannot read
            return unit
        return spelled
    return unit


def _number(value: float) -> str:
    # Conversions leave rounding noise (91440 m is 299.99999999999994 kft): 6 digits hide it.
    return f"{value:.6g}"


def range_text(kind: str, unit: str, minimum: float | None = None,
               maximum: float | None = None, inclusive=(True, True)) -> str:
    """What a range of SI bounds allows, in ``unit``: ``"in [0, 90) deg"``, ``"> 0 kft"``.

    Parameters
    ----------
    kind : str
        One of the keys of :data:`KINDS`.
    unit : str
        The unit to show the bounds in (``""`` for none).
    minimum, maximum : float, optional
        The bounds in the SI unit of ``kind``; None for no bound.
    inclusive : tuple of bool
        Whether each bound is allowed.

    Returns
    -------
    str
        The range, e.g. ``"in [0, 90) deg"``, ``">= 0 m"`` or ``"< 1"``.
    """
    si_unit = KINDS[kind][0] or "dimensionless"
    show = unit or "dimensionless"

    def shown(bound):
        return _number(float(convert(bound, si_unit, show)))

    suffix = f" {unit}" if unit else ""
    low_closed, high_closed = inclusive
    if minimum is not None and maximum is not None:
        return (f"in {'[' if low_closed else '('}{shown(minimum)}, {shown(maximum)}"
                f"{']' if high_closed else ')'}{suffix}")
    if minimum is not None:
        return f"{'>=' if low_closed else '>'} {shown(minimum)}{suffix}"
    if maximum is not None:
        return f"{'<=' if high_closed else '<'} {shown(maximum)}{suffix}"
    return "finite"


def in_range(value: float, minimum: float | None = None, maximum: float | None = None,
             inclusive=(True, True)) -> bool:
    """Whether ``value`` is finite and within the bounds (see :func:`range_text`).

    Parameters
    ----------
    value : float
        The value [SI].
    minimum, maximum : float, optional
        The bounds [SI]; None for no bound.
    inclusive : tuple of bool
        Whether each bound is allowed.

    Returns
    -------
    bool
    """
    if not math.isfinite(value):
        return False
    low_closed, high_closed = inclusive
    if minimum is not None and not (value >= minimum if low_closed else value > minimum):
        return False
    return maximum is None or (value <= maximum if high_closed else value < maximum)


def parse_bounded(value, kind: str, field: str, minimum: float | None = None,
                  maximum: float | None = None, *, unit: str | None = None,
                  inclusive=(True, True), source: str | None = None) -> float:
    """:func:`parse_quantity`, then a range check whose message echoes the value as written.

    ``parse_bounded("95 deg", "angle", "--theta0", 0, 90, unit="deg",
    inclusive=(True, False))`` raises ``--theta0 = "95 deg": must be in [0,
    90) deg``.

    Parameters
    ----------
    value : str or float or pint.Quantity
        The quantity as the user gave it.
    kind : str
        One of the keys of :data:`KINDS`.
    field : str
        The field or flag named in errors (``"entry.angle_of_attack"``, ``"--theta0"``).
    minimum, maximum : float, optional
        The bounds, in ``unit`` (in SI without one); None for no bound.
    unit : str, optional
        The unit of the bounds, e.g. ``"deg"``.
    inclusive : tuple of bool
        Whether each bound is allowed.
    source : str, optional
        Where the value came from, for error messages.

    Returns
    -------
    float
        The value in the SI unit of ``kind``.

    Raises
    ------
    CaseError
        Not a quantity of ``kind``, or outside the bounds; the bounds are
        shown in the unit the user wrote, else in ``unit`` or the natural one.
    """
    result = parse_quantity(value, kind, field, source)
    _check_bounds(value, result, kind, field, minimum, maximum, unit, inclusive, source)
    return result


def _check_bounds(value, result, kind, field, minimum, maximum, unit, inclusive, source):
    """Raise the :func:`parse_bounded` error unless ``result`` [SI] is within the bounds."""
    si_unit = KINDS[kind][0] or "dimensionless"
    low, high = ((None if b is None else float(convert(b, unit, si_unit)) if unit else b)
                 for b in (minimum, maximum))
    if not in_range(float(result), low, high, inclusive):
        shown_unit = (bound_unit(kind, value) if isinstance(value, str)
                      or _is_pint_quantity(value) else None)
        raise CaseError(field, written(value),
                        range_message(kind, written(value), float(result), low, high, inclusive,
                                      shown_unit or unit or bound_unit(kind)), source)


def range_message(kind: str, given, value_si: float, minimum: float | None = None,
                  maximum: float | None = None, inclusive=(True, True), unit: str | None = None,
                  what: str = "") -> str:
    """What an out-of-range message allows: ``"must be in [0, 90) deg (1.7 rad is 97.4 deg)"``.

    Parameters
    ----------
    kind : str
        One of the keys of :data:`KINDS`.
    given : object
        The value as the user gave it (a quantity string or an SI float).
    value_si : float
        The value [SI].
    minimum, maximum : float, optional
        The bounds [SI]; None for none.
    inclusive : tuple of bool
        Whether each bound is allowed.
    unit : str, optional
        The unit of the bounds shown; by default :func:`bound_unit` of ``given``.
    what : str
        What the field is, put before the range (``"a finite altitude"``).

    Returns
    -------
    str
        ``must be [what ]<range>``, and the value in the bounds' unit when it
        was given in another.
    """
    si_unit = KINDS[kind][0]
    unit = bound_unit(kind, given) if unit is None else unit
    text = f"must be {what + ' ' if what else ''}"
    text += range_text(kind, unit, minimum, maximum, inclusive)
    given_unit = written_unit(given) if isinstance(given, str) else si_unit
    if given_unit != unit and math.isfinite(value_si):
        shown = given if isinstance(given, str) else f"{value_si:g} {si_unit}".rstrip()
        converted = convert(value_si, si_unit or "dimensionless", unit or "dimensionless")
        text += f" ({shown} is {_number(float(converted))} {unit})"
    return text


def _is_pint_quantity(value) -> bool:
    # Only a value made by pint can be a pint quantity, so pint need not be imported to ask.
    return type(value).__module__.startswith("pint") and hasattr(value, "dimensionality")


def _to_si(quantity, shown, kind, si_unit, field, source, allowed) -> float:
    """A pint quantity's magnitude in ``si_unit``, its dimension checked against ``kind``."""
    import pint

    if not isinstance(quantity, pint.Quantity):
        quantity = registry().Quantity(quantity)
    if kind in ("dimensionless", "per_angle", "angle") and not quantity.dimensionless:
        raise CaseError(field, shown, f"wrong dimension {quantity.dimensionality}; {allowed}",
                        source)
    try:
        return float(quantity.to(si_unit or "dimensionless").magnitude)
    except pint.DimensionalityError:
        raise CaseError(field, shown, f"wrong dimension {quantity.dimensionality}; {allowed}",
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
