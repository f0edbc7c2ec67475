"""Quantities with units: parsing user input with pint, SI inside.

Case files and command-line options give quantities as strings such as
``"23 kft/s"`` or ``"8.703 slug"``. :func:`parse_quantity` turns one into a
float in SI units after checking its dimension, and names the field when it
cannot. Angles are radians inside; rates of rotation are rad/s.
"""

from __future__ import annotations

import math
import numbers

import pint

from .errors import CaseError

ureg = pint.UnitRegistry()
ureg.define("rev = revolution")
Quantity = ureg.Quantity

#: The international foot [m] (exact), and a thousand of them: the paper's units.
FOOT = 0.3048
KILOFOOT = 1000 * FOOT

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
    elif isinstance(value, (str, pint.Quantity)):
        if isinstance(value, str):
            text = value.strip()
            if not text:
                raise CaseError(field, value, allowed, source)
            if kind == "angular_rate" and any(u in text for u in _AMBIGUOUS_RATE_UNITS):
                raise CaseError(
                    field, value,
                    "Hz is ambiguous for a rotation rate (pint reads it as rad/s); "
                    "write 'rev/s', 'rps', 'rpm', 'rad/s' or 'deg/s'", source)
            try:
                quantity = Quantity(text)
            except Exception as exc:  # pint raises many unrelated types here
                raise CaseError(field, value, f"not a quantity pint can read ({exc}); {allowed}",
                                source) from None
        else:
            quantity = value
        if not isinstance(quantity, pint.Quantity):
            quantity = Quantity(quantity)
        if kind in ("dimensionless", "per_angle", "angle") and not quantity.dimensionless:
            raise CaseError(field, value, f"wrong dimension {quantity.dimensionality}; {allowed}",
                            source)
        try:
            result = float(quantity.to(si_unit or "dimensionless").magnitude)
        except pint.DimensionalityError:
            raise CaseError(field, value, f"wrong dimension {quantity.dimensionality}; {allowed}",
                            source) from None
    else:
        raise CaseError(field, value, allowed, source)
    if not math.isfinite(result):
        raise CaseError(field, value, f"must be finite; {allowed}", source)
    return result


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
    """
    si_unit = KINDS[kind][0] or "dimensionless"
    magnitude = Quantity(value_si, si_unit).to(unit).magnitude
    return f"{magnitude:.{digits}g} {unit}"


def display_unit(text) -> str | None:
    """The unit a user wrote in a quantity string, for showing results in it."""
    if not isinstance(text, str):
        return None
    try:
        quantity = Quantity(text.strip())
    except Exception:
        return None
    if not isinstance(quantity, pint.Quantity):
        return None
    return f"{quantity.units:~C}" if str(quantity.units) != "dimensionless" else None
