"""Trajectory deflection and cross range (Eqs. 27-31, Table 1).

The lift of the negative precession mode deflects the trajectory until the
lift vector has turned through its first quarter cycle (Eq. 29), at the
density ρ_1 of Eq. 28 and so at the altitude h_1 of Eq. 30 in the
exponential atmosphere of Eq. 12. From there the vehicle flies straight on
at the angle V̄/u to its original path, and misses by the cross range of
Eq. 27 (Eq. 31 with Eqs. 21 and 23). Table 1 lists h_1 and CR/θ_0 against K.

:func:`cross_range` is the one home of Eq. 27; the rest of rvcomp calls it.
"""

from __future__ import annotations

import math

import numpy as np

from .parameters import _check_k
from .precession import quarter_cycle_x

__all__ = ["deflection_lead_angle", "EQ28_FORMS", "deflection_density", "deflection_density_k",
           "deflection_altitude",
           "reference_density_from_deflection_altitude", "cross_range",
           "cross_range_per_unit_angle", "table1"]

EQ28_FORMS = {"corrected": 2.0, "printed": 1.0}
"""Forms of Eq. 28 and their factor: "corrected" carries the 2 of q = ρu²/2, "printed" is as
printed."""


def _eq28_factor(eq28: str) -> float:
    """The factor c of Eq. 28 for its form (2: corrected, 1: printed)."""
    try:
        return EQ28_FORMS[eq28]
    except KeyError:
        raise ValueError(f"eq28 = {eq28!r}: must be 'corrected' (with the factor 2 of "
                         "q = ρu²/2) or 'printed'") from None


def deflection_density(reduced_roll_rate_, transverse_inertia, x1, normal_force_slope, speed,
                       reference_area, static_margin):
    """ρ_1 = 2 p_r² I (x_1² − 1) / (C_Nα u² S x_st) [kg/m³] (Eq. 28, with q = ρu²/2).

    From ξ = ω²/p_r² = x² − 1 and ω² = C_Nα (ρu²/2) S x_st / I. The printed
    Eq. 28 lacks the factor 2 that q = ρu²/2 brings (see
    :mod:`rvcomp.derivations`).

    Parameters
    ----------
    reduced_roll_rate_ : array_like
        p_r [rad/s].
    transverse_inertia : float
        I [kg m²].
    x1 : array_like
        x_1 at the deflection [-] (Eq. 29,
        :func:`~rvcomp.theory.precession.quarter_cycle_x`).
    normal_force_slope : float
        C_Nα [1/rad].
    speed : array_like
        u [m/s].
    reference_area : float
        S [m²].
    static_margin : float
        x_st [m].

    Returns
    -------
    ndarray
        ρ_1 [kg/m³].
    """
    return (2.0 * np.asarray(reduced_roll_rate_)**2 * transverse_inertia
            * (np.asarray(x1)**2 - 1.0)
            / (normal_force_slope * np.asarray(speed)**2 * reference_area * static_margin))


def deflection_density_k(k, scale_height, flight_path_angle, transverse_inertia,
                         normal_force_slope, reference_area, static_margin,
                         eq28: str = "corrected"):
    """ρ_1 at the trajectory deflection in terms of K [kg/m³] (Eqs. 28-29, as used in Eq. 31).

    With p_r/u = K sin γ / (2H) (Eq. 21) in Eq. 28 and x_1 from Eq. 29:
    ρ_1 = c K² (x_1² − 1) I sin²γ / (4 H² C_Nα S x_st), where c = 2 for the
    corrected form (ξ = ω²/p_r² with ω² = C_Nα (ρu²/2) S x_st / I) and c = 1
    as printed.

    Parameters
    ----------
    k : array_like
        K > 0 [-].
    scale_height : array_like
        H [m].
    flight_path_angle : float
        γ [rad].
    transverse_inertia, normal_force_slope, reference_area, static_margin : float
        I [kg m²], C_Nα [1/rad], S [m²], x_st [m].
    eq28 : {"corrected", "printed"}
        Form of Eq. 28.

    Returns
    -------
    ndarray
        ρ_1 [kg/m³].
    """
    k = _check_k(k)
    x1 = quarter_cycle_x(k)
    return (_eq28_factor(eq28) * k**2 * (x1**2 - 1.0) * transverse_inertia
            * np.sin(flight_path_angle)**2
            / (4.0 * np.asarray(scale_height)**2 * normal_force_slope * reference_area
               * static_margin))


def deflection_altitude(k, reference_density, entry_altitude, scale_height, flight_path_angle,
                        transverse_inertia, normal_force_slope, reference_area, static_margin,
                        eq28: str = "corrected"):
    """Altitude of the trajectory deflection h_1 [m] (Eqs. 28-30, Eq. 29 solved for x_1).

    h_1 = h_0 − H ln(ρ_1/ρ_0) in the exponential atmosphere of Eq. 12 with
    ρ = ρ_0 at h_0: the altitude where the lift vector has precessed through
    its first quarter cycle (negative mode), ρ_1 from
    :func:`deflection_density_k`.

    Parameters
    ----------
    k : array_like
        K [-].
    reference_density : float
        ρ_0 at ``entry_altitude`` [kg/m³].
    entry_altitude : float
        h_0 [m].
    scale_height : float
        H [m].
    flight_path_angle : float
        γ [rad].
    transverse_inertia, normal_force_slope, reference_area, static_margin : float
        I [kg m²], C_Nα [1/rad], S [m²], x_st [m].
    eq28 : {"corrected", "printed"}
        Form of Eq. 28.

    Returns
    -------
    ndarray
        h_1 [m].
    """
    rho1 = deflection_density_k(k, scale_height, flight_path_angle, transverse_inertia,
                                normal_force_slope, reference_area, static_margin, eq28)
    return np.asarray(entry_altitude) - np.asarray(scale_height) * np.log(
        rho1 / np.asarray(reference_density))


def reference_density_from_deflection_altitude(k, deflection_altitude_, entry_altitude,
                                               scale_height, flight_path_angle,
                                               transverse_inertia, normal_force_slope,
                                               reference_area, static_margin,
                                               eq28: str = "corrected"):
    """ρ_0 that makes Eq. 30 give the altitude h_1 [kg/m³] (Eq. 30 solved for ρ_0).

    ρ_0 = ρ_1 exp[−(h_0 − h_1)/H]; used to find the reference density behind
    the paper's Table 1.

    Parameters
    ----------
    k : array_like
        K > 0 [-].
    deflection_altitude_ : array_like
        h_1 [m].
    entry_altitude : float
        h_0 [m].
    scale_height : float
        H [m].
    flight_path_angle : float
        γ [rad].
    transverse_inertia, normal_force_slope, reference_area, static_margin : float
        I [kg m²], C_Nα [1/rad], S [m²], x_st [m].
    eq28 : {"corrected", "printed"}
        Form of Eq. 28.

    Returns
    -------
    ndarray
        ρ_0 at h_0 [kg/m³].
    """
    rho1 = deflection_density_k(k, scale_height, flight_path_angle, transverse_inertia,
                                normal_force_slope, reference_area, static_margin, eq28)
    return rho1 * np.exp(-(np.asarray(entry_altitude) - np.asarray(deflection_altitude_))
                         / np.asarray(scale_height))


def cross_range(dispersion_velocity, deflection_altitude_, speed, flight_path_angle):
    """Cross range CR ≈ V̄ h_1 / (u sin γ) [m], signed (Eq. 27).

    The deflection angle V̄/u times the straight-line path h_1/sin γ from the
    deflection to impact.

    Sign convention: CR is signed and has the sign of V̄, component by
    component, in the paper's convention of Eq. 1 (V̄ = v̄ + i w̄; see the
    frames page of the documentation):

    - Re CR has the sign of v̄, the velocity change along e₃, horizontal and
      to the right looking along the flight path. Re CR is the ground
      crossrange miss, positive to the right. The paper's case has V̄ < 0
      (Eq. 23): a miss to the left.
    - Im CR has the sign of w̄, which is minus the velocity change along e₂
      (up in the cross plane). The impact moves downrange (long) by
      −Im CR / sin γ.

    A real V̄ (Eq. 23's or Eq. 26's) gives a real CR with the sign of v̄.
    The displacement in the cross plane, as the complex number Δe₂ + i Δe₃,
    is i·CR. Pass ``abs(V̄)`` for the magnitude alone.

    Parameters
    ----------
    dispersion_velocity : array_like
        V̄ [m/s], real (v̄) or complex (v̄ + i w̄).
    deflection_altitude_ : array_like
        h_1 above the impact [m].
    speed : array_like
        u [m/s].
    flight_path_angle : array_like
        γ, below the horizontal [rad].

    Returns
    -------
    ndarray
        CR [m], signed like V̄; complex when V̄ is.
    """
    return (np.asarray(dispersion_velocity) * np.asarray(deflection_altitude_)
            / (np.asarray(speed) * np.sin(flight_path_angle)))


def cross_range_per_unit_angle(k, deflection_altitude_, scale_height, transverse_inertia, mass,
                               static_margin):
    """|CR|/θ_0 = I K h_1 / (m H x_st) [m/rad] (Eq. 31, i.e. Eq. 27 with Eqs. 21 and 23).

    Parameters
    ----------
    k : array_like
        K [-].
    deflection_altitude_ : array_like
        h_1 [m] (Eq. 30, :func:`deflection_altitude`).
    scale_height : array_like
        H [m].
    transverse_inertia : float
        I [kg m²].
    mass : float
        m [kg].
    static_margin : float
        x_st [m].

    Returns
    -------
    ndarray
        |CR|/θ_0 [m/rad], a magnitude (the sign is that of Eq. 23's V̄−,
        negative for p > 0: see :func:`cross_range`).
    """
    return (np.asarray(k) * transverse_inertia * np.asarray(deflection_altitude_)
            / (mass * np.asarray(scale_height) * static_margin))


def table1(k_values, reference_density, entry_altitude, scale_height, flight_path_angle,
           transverse_inertia, mass, static_margin, normal_force_slope, reference_area,
           eq28: str = "corrected") -> list[dict]:
    """Table 1: altitude of trajectory deflection and cross range per unit θ_0, against K.

    Parameters
    ----------
    k_values : array_like
        K values [-] (the paper's: 0.5, 1, 2, 4, 8).
    reference_density : float
        ρ_0 at ``entry_altitude`` [kg/m³].
    entry_altitude, scale_height : float
        h_0 and H [m].
    flight_path_angle : float
        γ [rad].
    transverse_inertia, mass, static_margin, normal_force_slope, reference_area : float
        I [kg m²], m [kg], x_st [m], C_Nα [1/rad], S [m²].
    eq28 : {"corrected", "printed"}
        Form of Eq. 28.

    Returns
    -------
    list of dict
        One row per K: ``K``, ``x1`` (Eq. 29), ``rho1_kg_m3`` (Eq. 28),
        ``h1_m`` (Eq. 30) and ``cr_per_theta0_m_per_rad`` (Eq. 31).
    """
    k = _check_k(np.atleast_1d(np.asarray(k_values, dtype=float)))
    args = (scale_height, flight_path_angle, transverse_inertia, normal_force_slope,
            reference_area, static_margin)
    rho1 = deflection_density_k(k, *args, eq28=eq28)
    h1 = deflection_altitude(k, reference_density, entry_altitude, *args, eq28=eq28)
    cr = cross_range_per_unit_angle(k, h1, scale_height, transverse_inertia, mass, static_margin)
    x1 = quarter_cycle_x(k)
    return [{"K": float(k[i]), "x1": float(x1[i]), "rho1_kg_m3": float(rho1[i]),
             "h1_m": float(h1[i]), "cr_per_theta0_m_per_rad": float(cr[i])}
            for i in range(k.size)]


def deflection_lead_angle(deflection: complex, orientation: float) -> float:
    """The lead angle λ [rad] of a deflection over the misalignment plane (docs/frames.md).

    λ is the angle in the cross plane from the misalignment plane ψ_0 to the
    direction of the deflection, the net physical change of the transverse
    velocity ΔV_phys = Δv·e_2 + i Δv·e_3, measured like ψ from e_2 (up)
    toward e_3 (right) and wrapped into (−π, π]. The paper's V is
    ΔV_phys turned by −90 deg: pass ``1j * V``. For the paper's case (p > 0,
    negative precession) the closed form of Eq. 23 gives λ = −π/2: the
    deflection lies 90 deg from the plane in the sense of decreasing ψ, the
    sense of the negative precession; a negative roll rate gives +π/2.

    Parameters
    ----------
    deflection : complex
        ΔV_phys in (e_2, e_3), or anything proportional to it with a
        positive factor (a ground miss mapped back to the cross plane) [any].
    orientation : float
        ψ_0, the misalignment plane [rad].

    Returns
    -------
    float
        λ in (−π, π] [rad].
    """
    turned = complex(deflection) * complex(math.cos(orientation), -math.sin(orientation))
    if turned == 0:
        raise ValueError("a zero deflection has no direction")
    return float(math.atan2(turned.imag, turned.real))
