"""What the paper states: its worked case's numbers and Table 1.

Also the record that pairs each stated number with rvcomp's value.

Every constant is in SI; the paper's own unit is named beside it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..display import ENGLISH_UNITS, DisplayUnits, significant, to_display
from ..units import FOOT, KILOFOOT, convert

__all__ = [
    "APPENDIX_B_DAMPING_SUM",
    "FIGURE4_THETA0",
    "FIGURE56_K",
    "PAPER_CORRECTED_AVERAGE",
    "PAPER_CORRECTED_VELOCITY",
    "PAPER_DAMPING_EXPONENT",
    "PAPER_DEFLECTION_LEAD",
    "PAPER_EQ23_VELOCITY",
    "PAPER_EQ26_VELOCITY",
    "PAPER_FIRST_INFLECTION_VALUE",
    "PAPER_K",
    "PAPER_NEGATIVE_AVERAGE",
    "PAPER_SCALE_HEIGHT",
    "PAPER_SIMULATED_MEAN_VELOCITY",
    "PAPER_TABLE1",
    "PaperNumber",
    "significant",
]

PAPER_TABLE1 = ((0.5, 264.0, 56.9), (1.0, 255.0, 110.0), (2.0, 245.0, 212.0),
                (4.0, 234.0, 403.0), (8.0, 221.0, 763.0))
"""The paper's Table 1: K, h_1 [kft], CR/θ_0 [ft/rad], as printed."""

PAPER_SCALE_HEIGHT = 20.0 * KILOFOOT
"""The scale height the paper uses (Analysis section: 20 kft) [m]."""

PAPER_K = 1.68
"""K of the paper's case as stated (Eq. 21 with H = 20 kft) [-]."""

FIGURE4_THETA0 = math.radians(60.0)
"""θ_0 of Fig. 4 (60 deg) [rad]."""

FIGURE56_K = (0.5, 1.0, 2.0, 4.0, 8.0)
"""The K values of Figs. 5 and 6 [-]."""

APPENDIX_B_DAMPING_SUM = -5.0
"""C_mq + C_mα̇ of Appendix B's example [1/rad]."""

PAPER_EQ23_VELOCITY = -2.90 * FOOT
"""V̄− of Eq. 23 (−2.90 ft/s) [m/s]."""

PAPER_SIMULATED_MEAN_VELOCITY = -2.60 * FOOT
"""The mean v of the exact solution (Fig. 7: −2.60 ft/s) [m/s]."""

PAPER_NEGATIVE_AVERAGE = -2.0
"""Ḡ of negative precession, Eq. 22 (Figs. 6, A15) [-]."""

PAPER_FIRST_INFLECTION_VALUE = -2.0
"""v at the first inflection point (Eq. A13) [-]."""

PAPER_CORRECTED_AVERAGE = -1.78
"""Ḡ with the lift-curve factor of Eq. 25 at K = 1.68 [-]."""

PAPER_CORRECTED_VELOCITY = -2.59 * FOOT
"""V̄− from the corrected Ḡ (−2.59 ft/s) [m/s]."""

PAPER_EQ26_VELOCITY = -2.75 * FOOT
"""V̄− of Eq. 26 (−2.75 ft/s) [m/s]."""

PAPER_DAMPING_EXPONENT = 2.05e-4
"""b of Eq. B4 with C_mq + C_mα̇ = −5 [-]."""

PAPER_DEFLECTION_LEAD = -math.pi / 2
"""The lead angle λ of the deflection over the misalignment plane [rad] (docs/frames.md).

The paper's "about 90 deg" ahead in the sense of the negative precession, which for its
p > 0 is that of decreasing ψ: λ = −90 deg.
"""


@dataclass(frozen=True)
class PaperNumber:
    """A number the paper states beside rvcomp's value (both SI).

    Attributes
    ----------
    name : str
        What the number is, with its equation or figure.
    paper, rvcomp : float
        The paper's value and rvcomp's, in the SI ``unit``.
    unit : str
        SI unit (``""`` for dimensionless).
    display_unit : str
        The paper's unit.
    note : str
        How rvcomp computed it, and why it differs where it does.
    role : str
        The display role of the number (:data:`rvcomp.display.ROLES`), whose unit the
        report shows it in; ``""`` for a dimensionless number.
    paper_digits : int
        The significant digits the paper printed its value with (``-2.60 ft/s``: 3): the
        paper's value converted to another unit is shown with no more.
    """

    name: str
    paper: float
    rvcomp: float
    unit: str
    display_unit: str
    note: str = ""
    role: str = ""
    paper_digits: int = 3

    @property
    def difference(self) -> float:
        """Rvcomp − paper [unit]."""
        return self.rvcomp - self.paper

    @property
    def relative_difference(self) -> float:
        """(rvcomp − paper)/|paper| [-]."""
        return self.difference / abs(self.paper) if self.paper else math.nan

    def display(self, value: float) -> float:
        """``value`` [SI ``unit``] converted to the paper's ``display_unit``.

        Parameters
        ----------
        value : float
            A value in the SI ``unit`` (the paper's, rvcomp's or their difference).

        Returns
        -------
        float
            The same value in ``display_unit``.
        """
        if self.unit == self.display_unit:
            return value
        return convert(value, self.unit or "dimensionless", self.display_unit)

    def shown(self, value: float, units: DisplayUnits = ENGLISH_UNITS) -> float:
        """``value`` [SI ``unit``] in the unit ``units`` shows the number's ``role`` in.

        Parameters
        ----------
        value : float
            A value in the SI ``unit`` (the paper's, rvcomp's or their difference).
        units : rvcomp.display.DisplayUnits
            The unit system (default English, the paper's).
        """
        return to_display(value, self.role, units) if self.role else value

    def shown_unit(self, units: DisplayUnits = ENGLISH_UNITS) -> str:
        """The unit ``units`` shows the number in (``""`` for dimensionless)."""
        return units.unit(self.role) if self.role else self.display_unit

    def is_converted(self, units: DisplayUnits = ENGLISH_UNITS) -> bool:
        """Whether ``units`` shows the number in another unit than the paper printed it in."""
        return self.shown_unit(units) != self.display_unit

    def paper_text(self, units: DisplayUnits = ENGLISH_UNITS) -> str | None:
        """The paper's value converted to ``units`` with the digits it was printed with.

        None when ``units`` shows the number in the paper's own unit: then the
        value is the paper's as printed, and needs no rounding.
        """
        if not self.is_converted(units):
            return None
        return significant(self.shown(self.paper, units), self.paper_digits)

    def to_dict(self) -> dict:
        """The number for JSON: both values, their difference and relative difference (SI)."""
        return {"name": self.name, "paper": self.paper, "rvcomp": self.rvcomp,
                "unit": self.unit, "difference": self.difference,
                "relative_difference": self.relative_difference, "note": self.note}
