"""What every rvcomp result shares: a short repr, ``summary()``, ``to_dict()``, ``to_dataframe()``.

Results are dataclasses with named fields. :class:`ResultMixin` gives them:

- a repr of one line listing the scalar fields and the shapes of the arrays
  (a simulation's repr is not its 4,000-point solution);
- ``summary(units="case")``: the text the matching command prints, in the
  unit system of ``--units`` (:mod:`rvcomp.display`), from the result's
  ``_report`` function;
- ``to_dict()``: JSON-ready, SI, keys named as the attributes plus a unit
  suffix where the value has a unit (defined per result).

The ``to_dict()`` key convention
--------------------------------
A key is the attribute's name, followed by its SI unit where it has one:
``_m`` (metres), ``_m_s`` (m/s), ``_rad``, ``_rad_s``, ``_s``, ``_kg_m3``...
(``/`` and ``*`` become ``_``; ``**2`` becomes ``2``). A dimensionless
value (K, a Mach number, a mode name) has no suffix. So ``result.aim_offset``
[m] is ``"aim_offset_m"`` and ``result.closed_form.magnitude`` [m] is
``"magnitude_m"`` under ``"closed_form"``. Two long-standing exceptions are
kept so that ``--json`` files stay readable by existing tools: ``wall_time``
is written ``wall_s`` and a compensation's ``correction`` is written
``entry_correction``. A ground vector (:class:`GroundOffset`) is written as
``{"downrange": ..., "crossrange": ...}`` under its suffixed key.
"""

from __future__ import annotations

import dataclasses
import numbers

import numpy as np

__all__ = ["ResultMixin", "short_repr", "GroundOffset"]

_MAX_FIELDS = 8


def _short_value(value) -> str | None:
    if isinstance(value, bool) or value is None:
        return repr(value)
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return f"{float(value):.6g}"
    if isinstance(value, complex):
        return f"{value:.4g}"
    if isinstance(value, str):
        return repr(value) if len(value) <= 40 else repr(value[:37] + "...")
    if isinstance(value, np.ndarray):
        if value.size <= 3 and value.ndim <= 1:
            return "[" + ", ".join(f"{float(v):.6g}" for v in np.real(value).ravel()) + "]"
        return f"<array {'x'.join(str(n) for n in value.shape)}>"
    if isinstance(value, GroundOffset):
        return repr(value)
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return f"{type(value).__name__}(...)"
    if isinstance(value, (list, tuple, dict)):
        return f"<{type(value).__name__} of {len(value)}>"
    return None


def short_repr(obj, fields: tuple | None = None) -> str:
    """One line: ``ClassName(name=value, ...)`` with scalars, short vectors and array shapes.

    Parameters
    ----------
    obj : dataclass instance
        The result.
    fields : tuple of str, optional
        The fields to show, in order; default: the dataclass's fields that
        have a short form, at most eight.
    """
    names = fields or tuple(f.name for f in dataclasses.fields(obj) if f.repr)
    parts = []
    for name in names:
        text = _short_value(getattr(obj, name, None))
        if text is not None:
            parts.append(f"{name}={text}")
        if len(parts) == _MAX_FIELDS and fields is None:
            parts.append("...")
            break
    return f"{type(obj).__name__}({', '.join(parts)})"


class ResultMixin:
    """Short repr and ``summary()`` for a result dataclass (see the module docstring).

    A subclass sets ``_repr_fields`` (the fields its repr shows) and
    implements ``_report(units)`` returning the summary text for a
    :class:`rvcomp.display.DisplayUnits`.
    """

    _repr_fields: tuple | None = None

    def __repr__(self) -> str:
        return short_repr(self, self._repr_fields)

    def _report(self, units) -> str:
        raise NotImplementedError(f"{type(self).__name__} has no text report")

    def _case_for_units(self):
        return getattr(self, "case", None)

    def summary(self, units: str = "case") -> str:
        """The readable report the matching command prints.

        Parameters
        ----------
        units : str
            ``"case"`` (the case file's own system), ``"si"`` or ``"english"``.

        Returns
        -------
        str
        """
        from .display import display_units

        return self._report(display_units(self._case_for_units(), units))


@dataclasses.dataclass(frozen=True)
class GroundOffset:
    """A vector on the ground: (downrange, crossrange) [m].

    Downrange is along the nominal ground track, crossrange to its right
    (docs/frames.md); both are signed. It behaves as the length-2 array it
    replaces (``offset[0]``, ``np.asarray(offset)``, ``offset - impact``),
    so code written for the array keeps working.

    Parameters
    ----------
    downrange : float
        Along the ground track [m].
    crossrange : float
        To the right of it [m].
    """

    downrange: float
    crossrange: float

    @classmethod
    def of(cls, vector) -> GroundOffset | None:
        """A GroundOffset of a length-2 vector [m] (None stays None)."""
        if vector is None or isinstance(vector, GroundOffset):
            return vector
        down, cross = np.asarray(vector, dtype=float).ravel()
        return cls(float(down), float(cross))

    @property
    def magnitude(self) -> float:
        """|offset| [m]."""
        return float(np.hypot(self.downrange, self.crossrange))

    def to_dict(self) -> dict:
        """``{"downrange": ..., "crossrange": ...}`` [m], for JSON."""
        return {"downrange": self.downrange, "crossrange": self.crossrange}

    def __repr__(self) -> str:
        return f"GroundOffset(downrange={self.downrange:.6g}, crossrange={self.crossrange:.6g})"

    def __array__(self, dtype=None, copy=None):
        return np.array([self.downrange, self.crossrange], dtype=dtype)

    def __len__(self) -> int:
        return 2

    def __iter__(self):
        return iter((self.downrange, self.crossrange))

    def __getitem__(self, index):
        return np.asarray(self)[index]

    def copy(self) -> np.ndarray:
        """The (downrange, crossrange) array [m]."""
        return np.asarray(self)

    def __add__(self, other):
        return np.asarray(self) + np.asarray(other)

    __radd__ = __add__

    def __sub__(self, other):
        return np.asarray(self) - np.asarray(other)

    def __rsub__(self, other):
        return np.asarray(other) - np.asarray(self)

    def __neg__(self):
        return -np.asarray(self)

    def __mul__(self, other):
        return np.asarray(self) * other

    __rmul__ = __mul__

    def __truediv__(self, other):
        return np.asarray(self) / other
