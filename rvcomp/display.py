"""How results are shown: the unit system of printed numbers and plot axes, and number formatting.

Every command prints its numbers, and draws its axes, in one unit system
chosen by ``--units`` (:data:`UNIT_SYSTEMS`):

``case``
    The system the case file is written in: English when its entry altitude
    is in feet (ft, kft, mi, ...), SI otherwise. The paper's case is English.
``si``
    m, km, m/s, km/s, kg, ...
``english``
    ft, kft, ft/s, kft/s, slug, ...

Angles are shown in degrees and rates of rotation in rev/s in both systems.
``--json`` output is always SI, whatever the display system.

A quantity is shown by its *role* (:data:`ROLES`), not its dimension: an
altitude in kft or km, a miss in ft or m, an entry speed in kft/s or km/s, a
dispersion velocity in ft/s or m/s. :func:`format_quantity` prints one value
without the artefacts of plain ``%g`` formatting: no ``+0`` or ``-0``, no
rounding noise such as ``-3.29e-20 ft`` where the value is zero to working
precision, and a large length in the role's larger unit (``501.2 kft``, not
``+5.012e+05 ft``). :func:`format_table` aligns columns.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .errors import CaseError
from .units import convert

__all__ = ["UNIT_SYSTEMS", "ROLES", "DisplayUnits", "SI_UNITS", "ENGLISH_UNITS",
           "display_units", "case_unit_system", "format_number", "significant", "format_quantity",
           "to_display", "axis_label", "format_table", "axis_orientation_deg"]

#: The values of ``--units``.
UNIT_SYSTEMS = ("case", "si", "english")

#: Role -> (SI unit, SI display unit, English display unit, absolute noise floor [SI]).
#: Values smaller in magnitude than the noise floor are shown as 0: they are
#: rounding residue (a miss of 1e-20 m at theta0 = 0), not results.
ROLES = {
    "altitude": ("m", "km", "kft", 1e-9),
    "distance": ("m", "km", "kft", 1e-9),
    "length": ("m", "m", "ft", 1e-12),
    "speed": ("m/s", "km/s", "kft/s", 1e-12),
    "velocity": ("m/s", "m/s", "ft/s", 1e-12),
    "acceleration": ("m/s**2", "m/s**2", "ft/s**2", 1e-12),
    "mass": ("kg", "kg", "slug", 0.0),
    "inertia": ("kg*m**2", "kg*m**2", "slug*ft**2", 0.0),
    "area": ("m**2", "m**2", "ft**2", 0.0),
    "density": ("kg/m**3", "kg/m**3", "slug/ft**3", 0.0),
    "angle": ("rad", "deg", "deg", 1e-15),
    "small_angle": ("rad", "µrad", "µrad", 1e-15),
    "angular_rate": ("rad/s", "rev/s", "rev/s", 1e-15),
    "time": ("s", "s", "s", 0.0),
    "per_angle": ("1/rad", "1/rad", "1/rad", 0.0),
    "length_per_angle": ("m/rad", "m/rad", "ft/rad", 0.0),
}

# A length whose magnitude reaches this many display units is shown in the
# role's larger unit (ft -> kft, m -> km) by format_quantity(autoscale=True).
_LARGE = 1e4
_LARGER_UNIT = {"ft": ("kft", 1000.0), "m": ("km", 1000.0)}


@dataclass(frozen=True)
class DisplayUnits:
    """The display unit of each role (:data:`ROLES`) in one unit system.

    Parameters
    ----------
    system : str
        ``"si"`` or ``"english"``.
    """

    system: str

    def unit(self, role: str) -> str:
        """The unit ``role`` is shown in, e.g. ``"kft"`` for an English altitude."""
        si_display, english_display = _role(role)[1:3]
        return english_display if self.system == "english" else si_display

    def convert(self, value_si, role: str):
        """``value_si`` [SI unit of ``role``] in the display unit of ``role`` (arrays too).

        Parameters
        ----------
        value_si : float or numpy.ndarray
            The value in SI.
        role : str
            A key of :data:`ROLES`.
        """
        return to_display(value_si, role, self)


SI_UNITS = DisplayUnits("si")
ENGLISH_UNITS = DisplayUnits("english")


def _role(role: str) -> tuple:
    try:
        return ROLES[role]
    except KeyError:
        raise ValueError(f"unknown display role {role!r}; known: {', '.join(ROLES)}") from None


def case_unit_system(case) -> str:
    """The unit system a case file is written in: ``"english"`` or ``"si"``.

    English when the entry altitude was written in feet (``ft``, ``kft``) or
    miles, SI otherwise (also for a case built in Python, in SI).

    Parameters
    ----------
    case : rvcomp.Case
        The case; its ``units`` map records the unit each field was written in.
    """
    written = (getattr(case, "units", None) or {}).get("entry.altitude", "")
    words = written.replace("*", " ").replace("/", " ").split()
    english = {"ft", "kft", "foot", "feet", "kilofoot", "mi", "mile", "nmi", "yd", "in"}
    return "english" if any(word in english for word in words) else "si"


def display_units(case=None, system: str = "case") -> DisplayUnits:
    """The display units of ``--units SYSTEM`` for ``case``.

    Parameters
    ----------
    case : rvcomp.Case, optional
        The case whose file decides ``system="case"``; without one, ``case`` means SI.
    system : str
        One of :data:`UNIT_SYSTEMS`.

    Returns
    -------
    DisplayUnits

    Raises
    ------
    CaseError
        For a system not in :data:`UNIT_SYSTEMS`.
    """
    if system not in UNIT_SYSTEMS:
        raise CaseError("--units", system, f"must be one of {', '.join(UNIT_SYSTEMS)}")
    if system == "case":
        system = case_unit_system(case) if case is not None else "si"
    return ENGLISH_UNITS if system == "english" else SI_UNITS


def to_display(value_si, role: str, units: DisplayUnits):
    """``value_si`` [SI] in the display unit of ``role`` (float or numpy array).

    Parameters
    ----------
    value_si : float or numpy.ndarray
        The value in the SI unit of ``role``.
    role : str
        A key of :data:`ROLES`.
    units : DisplayUnits
        The unit system.
    """
    si_unit = _role(role)[0]
    unit = units.unit(role)
    if unit == si_unit:
        return value_si
    if unit == "µrad":
        return value_si * 1e6
    return convert(value_si, si_unit, unit)


def format_number(value: float, digits: int = 4, signed: bool = False) -> str:
    """``value`` to ``digits`` significant digits, without ``-0`` or ``+0``.

    Parameters
    ----------
    value : float
        The number (already in its display unit).
    digits : int
        Significant digits.
    signed : bool
        Prefix ``+`` to a positive value (a signed component, e.g. a miss).

    Returns
    -------
    str
        E.g. ``"+18.43"``, ``"0"``, ``"-2.605"``; ``"nan"`` and ``"inf"`` are kept visible.
    """
    if not math.isfinite(value):
        return str(value)
    text = f"{value:.{digits}g}"
    if float(text) == 0.0:
        return "0"
    if signed and not text.startswith("-"):
        text = "+" + text
    return text


def significant(value: float, digits: int) -> str:
    """``value`` to ``digits`` significant digits, trailing zeros kept (``-0.7900``, ``4.0``).

    How a converted value shows the precision it came with: the paper's ``-2.60 ft/s``
    is ``-0.792 m/s``, its 13 kft is ``4.0 km``.

    Parameters
    ----------
    value : float
        The number.
    digits : int
        Significant digits.
    """
    text = f"{value:#.{digits}g}"
    if "e" not in text:
        text = text.rstrip(".")
    return "0" if float(text) == 0.0 else text


def format_quantity(value_si: float, role: str, units: DisplayUnits, *, digits: int = 4,
                    signed: bool = False, autoscale: bool = True,
                    scale: float | None = None) -> str:
    """One value with its unit, e.g. ``"+18.43 ft"``, ``"501.2 kft"``, ``"0 ft/s"``.

    Parameters
    ----------
    value_si : float
        The value in the SI unit of ``role``.
    role : str
        A key of :data:`ROLES`.
    units : DisplayUnits
        The unit system.
    digits : int
        Significant digits.
    signed : bool
        Show a ``+`` on positive values (signed components).
    autoscale : bool
        Show a length of 10⁴ display units or more in the larger unit (ft -> kft, m -> km).
    scale : float, optional
        The magnitude [SI] the value is compared with to decide that it is
        rounding residue: ``|value| < 1e-12 * scale`` is shown as 0. The
        role's absolute noise floor applies in any case.

    Returns
    -------
    str
    """
    noise = _role(role)[3]
    if scale is not None:
        noise = max(noise, 1e-12 * abs(scale))
    if math.isfinite(value_si) and abs(value_si) < noise:
        value_si = 0.0
    unit = units.unit(role)
    value = to_display(value_si, role, units)
    if autoscale and unit in _LARGER_UNIT and math.isfinite(value) and abs(value) >= _LARGE:
        unit, factor = _LARGER_UNIT[unit]
        value = value / factor
    return f"{format_number(value, digits, signed)} {unit}"


def axis_label(name: str, role: str, units: DisplayUnits) -> str:
    """A plot axis label with its display unit, e.g. ``"downrange [ft]"``.

    Parameters
    ----------
    name : str
        What the axis shows.
    role : str
        A key of :data:`ROLES`.
    units : DisplayUnits
        The unit system.
    """
    return f"{name} [{units.unit(role)}]"


def format_table(header: list, rows: list, indent: str = "  ", align: str | None = None) -> str:
    """Rows of strings as a table whose columns are aligned to their widest cell.

    Parameters
    ----------
    header : list of str
        The column titles.
    rows : list of list of str
        The cells, already formatted.
    indent : str
        Prefix of every line.
    align : str, optional
        One letter per column, ``"l"`` (left: names, units) or ``"r"``
        (right: numbers); default: every column right-aligned.

    Returns
    -------
    str
        The header line, then one line per row.
    """
    align = align or "r" * len(header)
    if len(align) != len(header) or set(align) - {"l", "r"}:
        raise ValueError(f"align {align!r} must have one 'l' or 'r' per column")
    widths = [len(h) for h in header]
    for row in rows:
        if len(row) != len(header):
            raise ValueError(f"a row has {len(row)} cells for {len(header)} columns")
        widths = [max(w, len(cell)) for w, cell in zip(widths, row, strict=True)]
    return "\n".join(
        indent + "  ".join(cell.ljust(w) if side == "l" else cell.rjust(w)
                           for cell, w, side in zip(line, widths, align, strict=True)).rstrip()
        for line in [header, *rows])


def axis_orientation_deg(angle_rad: float) -> float:
    """The orientation of an axis (an ellipse's major axis) in degrees, in (-90, 90].

    An axis has no direction: 180 deg and -179.9 deg are the same axis as 0
    and 0.1 deg, so it is reported in one half-turn and cannot flip sign
    between runs.

    Parameters
    ----------
    angle_rad : float
        The angle of one direction along the axis [rad].
    """
    degrees = math.degrees(angle_rad) % 180.0
    if degrees > 90.0:
        degrees -= 180.0
    return 90.0 if degrees == -90.0 else degrees + 0.0

