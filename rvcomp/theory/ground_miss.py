"""The closed-form ground miss of a misaligned entry: Eq. 27 with the h_1 of Eq. 30.

The paper's crossrange (Eq. 27) is the horizontal deflection Δv h_1/(u sin γ);
a deflection in the vertical plane moves the impact downrange 1/sin γ times
more (``docs/frames.md``). :func:`closed_form_miss` turns the paper's V̄ of
Eq. 23 by the misalignment plane and maps it onto the ground in the frame of
the 3-D trajectory, for comparison with its exact miss.

The closed form knows constant coefficients only. For a case with Mach
tables (``[aerodynamics]``) it is evaluated with the coefficients at the
deflection altitude (:func:`idealised_case`), where the dispersion is made;
the Earth's rotation, its oblateness and a wind are outside it, as they are
outside the paper.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..errors import CaseError
from ..results import ResultMixin
from ..units import as_si
from .case import case_deflection_altitude, case_dispersion_velocity_eq23
from .cross_range import cross_range

__all__ = ["ClosedFormMiss", "closed_form_miss", "deflection_mach", "idealised_deflection",
           "idealised_case"]

#: The fixed-point iteration of :func:`idealised_case` stops when h_1 moves less than this [m].
DEFLECTION_ALTITUDE_TOLERANCE = 1.0


def deflection_mach(case, altitude: float) -> float:
    """M_1 = u_0 / a(h_1): the entry speed over the speed of sound at ``altitude`` [-].

    The closed form assumes a constant speed (the deceleration above the
    deflection altitude is a few per cent), so the Mach number there is the
    entry speed's.

    Parameters
    ----------
    case : Case
        The entry and the atmosphere (with a temperature).
    altitude : float
        h [m].

    Returns
    -------
    float
        M [-].
    """
    return float(case.entry.speed / case.atmosphere.speed_of_sound(altitude))


def idealised_deflection(case, iterations: int = 12) -> tuple:
    """The case with constant coefficients, its deflection altitude and the Mach number there.

    h_1 (Eq. 30) depends on the coefficients and they on the Mach number at
    h_1, so both are found by a fixed-point iteration from the coefficients
    at the entry Mach number, until h_1 moves less than
    :data:`DEFLECTION_ALTITUDE_TOLERANCE` (two or three steps: the tables
    change slowly with Mach, and Mach slowly with altitude).

    Parameters
    ----------
    case : Case
        A case, with or without ``[aerodynamics]``.
    iterations : int
        At most this many steps.

    Returns
    -------
    case : Case
        The case itself without tables; otherwise a copy without the
        ``[aerodynamics]`` section whose vehicle constants are the tabulated
        coefficients at M_1 = u_0 / a(h_1).
    deflection_altitude : float or None
        h_1 [m] (None without tables).
    mach : float or None
        M_1 [-] (None without tables).
    """
    tables = case.aerodynamics
    if tables is None:
        return case, None, None
    plain = replace(case, sections={k: v for k, v in case.sections.items()
                                    if k != "aerodynamics"})

    def at(altitude):
        values = tables.coefficients_at(deflection_mach(case, altitude))
        return plain.with_vehicle(**{k: float(v) for k, v in values.items()})

    current, h1 = at(case.entry.altitude), case.entry.altitude
    for _ in range(iterations):
        previous = h1
        h1 = (case_deflection_altitude(current) if case.entry.roll_rate != 0
              else case.entry.altitude)
        current = at(h1)
        if abs(h1 - previous) < DEFLECTION_ALTITUDE_TOLERANCE:
            break
    return current, float(h1), deflection_mach(case, h1)


def idealised_case(case, iterations: int = 12):
    """The case with constant coefficients: its Mach tables at the deflection altitude.

    Parameters
    ----------
    case : Case
        A case, with or without ``[aerodynamics]``.
    iterations : int
        At most this many steps of :func:`idealised_deflection`.

    Returns
    -------
    Case
        See :func:`idealised_deflection`.
    """
    return idealised_deflection(case, iterations)[0]


@dataclass(frozen=True, repr=False)
class ClosedFormMiss(ResultMixin):
    """The paper's prediction of the ground miss (Eq. 27 with h_1 of Eq. 30), SI.

    Attributes
    ----------
    downrange, crossrange : float
        Ground miss [m]: the in-plane (vertical) part of the deflection
        stretched by 1/sin γ onto the ground, the horizontal part as Eq. 27.
    magnitude : float
        |V̄| h_1 / (u sin γ) [m], Eq. 27 (the miss of a horizontal deflection).
    dispersion_velocity : float
        V̄− of Eq. 23 [m/s].
    deflection_altitude : float
        h_1 of Eq. 30 [m].
    deflection_direction : float
        Direction of the deflection in the cross plane, from the up direction
        e_2 toward the right e_3 [rad]: ψ_0 − 90 deg for p > 0.
    """

    downrange: float
    crossrange: float
    magnitude: float
    dispersion_velocity: float
    deflection_altitude: float
    deflection_direction: float

    @property
    def vector(self) -> np.ndarray:
        """(downrange, crossrange) ground miss [m]."""
        return np.array([self.downrange, self.crossrange])

    def _case_for_units(self):
        return None

    def _report(self, units) -> str:
        from ..reports.targeting import closed_form_report

        return closed_form_report(self, units)

    def to_dict(self) -> dict:
        """The fields in SI, each key the attribute's name with its unit suffix."""
        return {"downrange_m": self.downrange, "crossrange_m": self.crossrange,
                "magnitude_m": self.magnitude, "dispersion_velocity_m_s": self.dispersion_velocity,
                "deflection_altitude_m": self.deflection_altitude,
                "deflection_direction_rad": self.deflection_direction}


def closed_form_miss(case, orientation: float | None = None) -> ClosedFormMiss:
    """The closed-form ground miss of a case's misalignment (negative precession).

    The net transverse velocity is Eq. 23, V̄− = −I_x p θ_0 / (m x_st),
    turned by the misalignment plane: V = V̄− e^{iψ_0}, and physically
    ΔV_phys = i V (the −i of Eq. 1), i.e. the deflection lies at the lead
    angle λ = −90 deg from the plane of θ_0 for p > 0 (docs/frames.md: from
    the plane to the deflection, positive toward increasing ψ; +90 deg for
    p < 0). It acts at h_1
    (Eq. 30, the end of the first quarter cycle); from there to the ground the
    path is a straight line of length h_1 / sin γ, so a horizontal velocity
    change Δv gives the crossrange Δv h_1/(u sin γ) of Eq. 27, and a change
    Δv in the vertical plane (normal to the velocity) turns γ by Δv/u and
    moves the impact downrange by Δv h_1/(u sin²γ): 1/sin γ times more.

    Parameters
    ----------
    case : Case
        Entry motion ``"zero-coning"`` (the paper's negative precession);
        with Mach tables, the coefficients at the deflection altitude are used
        (:func:`idealised_case`).
    orientation : float, optional
        ψ_0 [rad] instead of the case's misalignment orientation.

    Raises
    ------
    CaseError
        For another entry motion, which the closed form does not cover.
    """
    orientation = as_si(orientation, "angle", "orientation")
    case = idealised_case(case)
    e = case.entry
    if e.motion != "zero-coning":
        raise CaseError("entry.motion", e.motion,
                        "the closed form (Eqs. 23, 27, 30) is for 'zero-coning' entries "
                        "(negative precession)")
    psi0 = e.misalignment_orientation if orientation is None else orientation
    velocity = case_dispersion_velocity_eq23(case)
    h1 = case_deflection_altitude(case) if e.roll_rate != 0 else e.altitude
    gamma, u = e.flight_path_angle, e.speed
    # ΔV_phys = i V (the −i of Eq. 1), turned into the misalignment plane.
    physical = 1j * velocity * complex(math.cos(psi0), math.sin(psi0))
    horizontal = complex(cross_range(physical, h1, u, gamma))
    return ClosedFormMiss(
        downrange=float(horizontal.real / math.sin(gamma)),
        crossrange=float(horizontal.imag),
        magnitude=float(abs(horizontal)),
        dispersion_velocity=float(velocity),
        deflection_altitude=float(h1),
        deflection_direction=float(math.atan2(physical.imag, physical.real)))
