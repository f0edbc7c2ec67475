"""The re-entry vehicle: mass properties and first-order aerodynamics (SI).

The aerodynamics are those of the paper: a normal force C_N = C_Nα sin θ
acting at a static margin x_st behind the centre of mass, a constant axial
force C_A, and optionally the pitch-damping sum C_mq + C_mα̇ of Appendix B.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from ..errors import CaseError
from .messages import bound


@dataclass(frozen=True)
class Vehicle:
    """A statically stable, axially symmetric spinning re-entry vehicle.

    Parameters
    ----------
    mass : float
        m [kg].
    roll_inertia : float
        I_x, moment of inertia about the axis of symmetry [kg m²].
    transverse_inertia : float
        I, pitch (= yaw) moment of inertia [kg m²].
    static_margin : float
        x_st, distance of the centre of pressure behind the centre of mass [m].
    reference_area : float
        S [m²].
    reference_diameter : float
        d [m].
    axial_force_coefficient : float
        C_A [-].
    normal_force_slope : float
        C_Nα [1/rad].
    pitch_damping_sum : float
        C_mq + C_mα̇ [1/rad] (Appendix B). The damping moments of Eqs. B1-B2
        enter Eqs. 2-3 exactly when it is non-zero (:attr:`damping_enabled`);
        with 0, as in the paper's Figs. 7-8, there is no damping at all.
    """

    mass: float
    roll_inertia: float
    transverse_inertia: float
    static_margin: float
    reference_area: float
    reference_diameter: float
    axial_force_coefficient: float
    normal_force_slope: float
    pitch_damping_sum: float = 0.0

    def __post_init__(self):
        self.validate()

    @property
    def damping_enabled(self) -> bool:
        """Whether the damping moments of Eqs. B1-B2 act (a non-zero damping sum)."""
        return self.pitch_damping_sum != 0.0

    def validate(self, prefix: str = "vehicle", source: str | None = None) -> None:
        """Check every field; raise :class:`~rvcomp.errors.CaseError` naming the first bad one.

        Parameters
        ----------
        prefix : str
            Section name the errors put before the field (``vehicle.mass``).
        source : str, optional
            The case file named in the error.

        Raises
        ------
        CaseError
            A field is not finite, not positive where it must be, or I_x ≥ 2 I.
        """
        for f in fields(self):
            value = getattr(self, f.name)
            if not math.isfinite(value):
                raise CaseError(f"{prefix}.{f.name}", value, "must be finite", source)
        positive = {
            "mass": "a positive mass, e.g. '8.703 slug'",
            "roll_inertia": "a positive moment of inertia, e.g. '1.15 slug*ft**2'",
            "transverse_inertia": "a positive moment of inertia, e.g. '15 slug*ft**2'",
            "static_margin": ("a positive static margin (centre of pressure behind the centre "
                              "of mass): the theory assumes a statically stable vehicle"),
            "reference_area": "a positive area, e.g. '1.767 ft**2'",
            "reference_diameter": "a positive length, e.g. '1.5 ft'",
            "normal_force_slope": "a positive normal-force slope, e.g. '1.9 / rad'",
        }
        for name, allowed in positive.items():
            if not getattr(self, name) > 0:
                raise CaseError(f"{prefix}.{name}", getattr(self, name), f"must be {allowed}",
                                source)
        if not self.roll_inertia < 2 * self.transverse_inertia:
            twice = bound(2 * self.transverse_inertia, "inertia", f"{prefix}.roll_inertia",
                          f"{prefix}.transverse_inertia")
            raise CaseError(f"{prefix}.roll_inertia", self.roll_inertia,
                            f"must be less than twice the transverse inertia ({twice}) for a "
                            "physical axially symmetric body", source)
        if self.axial_force_coefficient < 0:
            raise CaseError(f"{prefix}.axial_force_coefficient", self.axial_force_coefficient,
                            "must be zero or positive", source)

    @property
    def inertia_ratio(self) -> float:
        """μ = I_x / I [-]."""
        return self.roll_inertia / self.transverse_inertia

    @property
    def characteristic_length(self) -> float:
        """L = I / (m x_st) [m] (Eq. 14)."""
        return self.transverse_inertia / (self.mass * self.static_margin)

    @property
    def roll_radius_of_gyration(self) -> float:
        """k_x = sqrt(I_x / m) [m]."""
        return math.sqrt(self.roll_inertia / self.mass)
