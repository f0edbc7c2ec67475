"""Closed forms of a rolling body's response to a body-fixed trim: resonance and nonaveraging.

These are the analytic side of the roll-rate trade (:mod:`rvcomp.studies.trade`),
beside the simulated trim model of :mod:`rvcomp.models.trim`. They are not the
paper's equations (its conclusion only names the 1/p law of body-fixed
asymmetries), so they are kept apart from :mod:`rvcomp.theory`, which holds
the paper's closed forms, and apart from the trade itself, which uses them
but is a design study, not a law.

Once trimmed (below roll resonance, ω² > (1 − μ) p²: the vehicle follows its
trim), the lift per unit mass A = C_L(θ_T) q S / m turns with the body at
about p, and the transverse velocity runs round a circle of radius A/p: the
lift-nonaveraging velocity (:func:`lift_nonaveraging_velocity`), which falls
as 1/p. Near roll resonance ω² ≈ (1 − μ)p² (:func:`roll_resonance_density`)
the trim angle is amplified (:func:`trim_amplification`); above it (p large
against ω) gyroscopic stiffness keeps the axis on the velocity and the trim
angle is only ≈ θ_T ω²/((1 − μ)p²).
"""

from __future__ import annotations

import numpy as np

from ..models import aerodynamics

__all__ = ["roll_resonance_density", "trim_amplification", "lift_nonaveraging_velocity"]


def roll_resonance_density(roll_rate, inertia_ratio, speed, normal_force_slope, reference_area,
                           static_margin, transverse_inertia):
    """ρ [kg/m³] where ω² = (1 − μ) p², the roll resonance of a body-fixed trim.

    The forced response of the axis to a trim turning with the body at p is
    θ/θ_T ≈ ω² / (ω² − (1 − μ) p²) (undamped, quasi-steady), which is
    singular there. ω² of Eq. 5 is proportional to ρ, so
    ρ = (1 − μ) p² / (ω² at ρ = 1 kg/m³) = 2 (1 − μ) p² I / (C_Nα u² S x_st).

    Parameters
    ----------
    roll_rate : array_like
        p [rad/s].
    inertia_ratio : array_like
        μ = I_x / I [-].
    speed : array_like
        u [m/s].
    normal_force_slope : float
        C_Nα [1/rad].
    reference_area : float
        S [m²].
    static_margin : float
        x_st [m].
    transverse_inertia : array_like
        I [kg m²].

    Returns
    -------
    ndarray
        ρ [kg/m³].
    """
    omega_squared_per_density = aerodynamics.pitch_frequency_squared(
        1.0, np.asarray(speed), normal_force_slope, reference_area, static_margin,
        np.asarray(transverse_inertia))
    return ((1 - np.asarray(inertia_ratio)) * np.asarray(roll_rate)**2
            / omega_squared_per_density)


def trim_amplification(omega_squared, roll_rate, inertia_ratio):
    """θ/θ_T ≈ ω² / (ω² − (1 − μ) p²) [-]: the quasi-steady trim response of a rolling body.

    Parameters
    ----------
    omega_squared : array_like
        ω² of Eq. 5 [rad²/s²].
    roll_rate : array_like
        p [rad/s].
    inertia_ratio : array_like
        μ = I_x / I [-].

    Returns
    -------
    ndarray
        θ/θ_T [-]; negative above the resonance (:func:`roll_resonance_density`).
    """
    omega_squared = np.asarray(omega_squared, dtype=float)
    return omega_squared / (omega_squared - (1 - np.asarray(inertia_ratio))
                            * np.asarray(roll_rate)**2)


def lift_nonaveraging_velocity(trim_angle, dynamic_pressure, roll_rate, mass, reference_area,
                               normal_force_slope, axial_force_coefficient):
    """A/|p| with A = C_L(θ_T) q S / m [m/s]: the radius of the velocity circle of a trim lift.

    A lift of constant magnitude turning at p in the cross plane drives the
    transverse velocity round a circle of radius A/|p|: the velocity error a
    trimmed vehicle carries at a random roll phase, which falls as 1/p.
    C_L(θ_T) = (C_Nα cos θ_T − C_A) sin θ_T (Eq. 24).

    Parameters
    ----------
    trim_angle : float
        θ_T [rad].
    dynamic_pressure : array_like
        q = ρu²/2 [Pa].
    roll_rate : array_like
        p [rad/s], non-zero; 1 rad/s gives A itself, in m/s².
    mass : float
        m [kg].
    reference_area : float
        S [m²].
    normal_force_slope : float
        C_Nα [1/rad].
    axial_force_coefficient : float
        C_A [-].

    Returns
    -------
    ndarray
        A/|p| [m/s].
    """
    lift_coefficient = aerodynamics.lift_coefficient_per_sin(
        np.cos(trim_angle), normal_force_slope, axial_force_coefficient) * np.sin(trim_angle)
    return (lift_coefficient * np.asarray(dynamic_pressure) * reference_area / mass
            / np.abs(np.asarray(roll_rate)))
