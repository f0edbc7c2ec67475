"""The closed-form theory of the paper, as vectorised functions of plain numbers.

Every function takes and returns SI quantities (numpy arrays broadcast), and
cites the equation it evaluates. Functions whose name starts with ``case_``
take a :class:`~rvcomp.case.Case` instead and evaluate the same physics for
it.
"""

from __future__ import annotations

import math

import numpy as np

from .atmosphere import Atmosphere

# --- parameters of the motion -----------------------------------------------------------


def reduced_roll_rate(roll_rate, roll_inertia, transverse_inertia):
    """p_r = μ p / 2 with μ = I_x / I [rad/s] (nomenclature)."""
    return 0.5 * np.asarray(roll_inertia) / np.asarray(transverse_inertia) * np.asarray(roll_rate)


def pitch_frequency_squared(density, speed, normal_force_slope, reference_area, static_margin,
                            transverse_inertia):
    """ω² = C_Nα q S x_st / I with q = ρu²/2 [rad²/s²] (Eq. 5)."""
    return (np.asarray(normal_force_slope) * 0.5 * np.asarray(density) * np.asarray(speed)**2
            * reference_area * static_margin / transverse_inertia)


def xi_parameter(omega_squared, reduced_roll_rate_):
    """ξ = ω² / p_r² [-] (nomenclature)."""
    return np.asarray(omega_squared) / np.asarray(reduced_roll_rate_)**2


def x_variable(xi):
    """x = sqrt(1 + ξ) [-] (Eq. 16)."""
    return np.sqrt(1.0 + np.asarray(xi))


def characteristic_length(transverse_inertia, mass, static_margin):
    """l = I / (m x_st) [m] (Eq. 14)."""
    return np.asarray(transverse_inertia) / (np.asarray(mass) * np.asarray(static_margin))


def k_parameter(scale_height, reduced_roll_rate_, speed, flight_path_angle):
    """K = 2 H p_r / (u sin γ) [-] (Eq. 21)."""
    return (2.0 * np.asarray(scale_height) * np.asarray(reduced_roll_rate_)
            / (np.asarray(speed) * np.sin(flight_path_angle)))


# --- dispersion velocity ----------------------------------------------------------------


def dispersion_velocity_eq23(roll_inertia, roll_rate, angle_of_attack, mass, static_margin):
    """V̄− = −I_x p θ_0 / (m x_st) [m/s] (Eq. 23), negative precession."""
    return (-np.asarray(roll_inertia) * np.asarray(roll_rate) * np.asarray(angle_of_attack)
            / (np.asarray(mass) * np.asarray(static_margin)))


def dispersion_velocity_eq26(roll_inertia, roll_rate, angle_of_attack, mass, static_margin,
                             axial_force_coefficient, normal_force_slope):
    """V̄− = −(I_x p θ_0 / m x_st)(1 − C_A / C_Nα) [m/s] (Eq. 26)."""
    return dispersion_velocity_eq23(roll_inertia, roll_rate, angle_of_attack, mass,
                                    static_margin) * (
        1.0 - np.asarray(axial_force_coefficient) / np.asarray(normal_force_slope))


# --- the altitude of trajectory deflection ----------------------------------------------


def quarter_cycle_x(k):
    """x_1 where the lift vector has precessed through its first quarter cycle (Eq. 29).

    Solves ``ln[(x_1 + 1)/2] − x_1 = −π/(2K) − 1``, i.e. Δψ−(x_1) = −π/2 with
    Eq. 19, for x_1 > 1 by Newton's method (the function is convex and
    increasing, so iterates started to the right of the root converge
    monotonically).

    Parameters
    ----------
    k : array_like
        K > 0 (Eq. 21).

    Returns
    -------
    ndarray
        x_1 [-].
    """
    k = np.asarray(k, dtype=float)
    if np.any(~(k > 0)):
        raise ValueError("K must be positive")
    c = np.pi / (2.0 * k)
    x = 3.0 + 2.0 * c
    for _ in range(100):
        g = x - 1.0 - np.log((1.0 + x) / 2.0) - c
        step = g / (1.0 - 1.0 / (1.0 + x))
        x = x - step
        if np.all(np.abs(step) <= 1e-14 * x):
            break
    return x


def deflection_density(reduced_roll_rate_, transverse_inertia, x1, normal_force_slope, speed,
                       reference_area, static_margin):
    """ρ_1 = 2 p_r² I (x_1² − 1) / (C_Nα u² S x_st) [kg/m³] (Eq. 28, with q = ρu²/2).

    From ξ = ω²/p_r² = x² − 1 and ω² = C_Nα (ρu²/2) S x_st / I. The printed
    Eq. 28 lacks the factor 2 that q = ρu²/2 brings (see
    :mod:`rvcomp.derivations`).
    """
    return (2.0 * np.asarray(reduced_roll_rate_)**2 * transverse_inertia
            * (np.asarray(x1)**2 - 1.0)
            / (normal_force_slope * np.asarray(speed)**2 * reference_area * static_margin))


def altitude_of_density(atmosphere: Atmosphere, density, low: float | None = None,
                        high: float | None = None):
    """The altitude [m] where ``atmosphere`` has ``density`` [kg/m³] (bisection).

    The density must decrease with altitude over ``[low, high]`` (default:
    the model's range, capped at 200 km).
    """
    density = np.atleast_1d(np.asarray(density, dtype=float))
    lo = np.full(density.shape, atmosphere.bottom_altitude if low is None else low)
    hi = np.full(density.shape, min(atmosphere.top_altitude, 200e3) if high is None else high)
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        above = atmosphere.density(mid) < density
        hi = np.where(above, mid, hi)
        lo = np.where(above, lo, mid)
    return 0.5 * (lo + hi)


def case_reduced_roll_rate(case) -> float:
    """p_r of a case [rad/s]."""
    return float(reduced_roll_rate(case.entry.roll_rate, case.vehicle.roll_inertia,
                                   case.vehicle.transverse_inertia))


def case_deflection_band(case, iterations: int = 20) -> dict:
    """The scale height fitted where the deflection occurs, and K with it.

    The trajectory deflection of the negative precession mode is complete
    when the lift vector has turned through its first quarter cycle (Eq. 29),
    at the altitude h_1 where the density reaches ρ_1 (Eq. 28). The scale
    height H is the least-squares fit of ln ρ over [h_1, h_0]; since h_1
    itself depends on K and so on H, the two are iterated to a fixed point
    (a few iterations suffice).

    Returns
    -------
    dict
        ``scale_height_m`` (H), ``K`` (Eq. 21), ``x1`` (Eq. 29),
        ``deflection_altitude_m`` (h_1) and ``band_m`` ([h_1, h_0]).
    """
    v, e, atm = case.vehicle, case.entry, case.atmosphere
    pr = abs(case_reduced_roll_rate(case))
    h0 = e.altitude
    low = max(atm.bottom_altitude, 0.0)
    h1 = max(h0 - 60e3 * 0.3048, low)
    for _ in range(iterations):
        H = atm.scale_height(h1, h0) if h1 < h0 else atm.scale_height(h0 - 1e3, h0)
        if pr == 0:
            K = 0.0
            break
        K = float(k_parameter(H, pr, e.speed, e.flight_path_angle))
        x1 = float(quarter_cycle_x(K))
        rho1 = float(deflection_density(pr, v.transverse_inertia, x1, v.normal_force_slope,
                                        e.speed, v.reference_area, v.static_margin))
        if rho1 <= float(atm.density(h0)):
            h1_new = h0
        else:
            h1_new = float(altitude_of_density(atm, rho1, low=low, high=h0)[0])
        if abs(h1_new - h1) < 0.1:
            h1 = h1_new
            break
        h1 = h1_new
    x1 = float(quarter_cycle_x(K)) if K > 0 else math.inf
    return {"scale_height_m": float(H), "K": float(K), "x1": x1,
            "deflection_altitude_m": float(h1), "band_m": [float(h1), float(h0)]}


def case_dispersion_velocity_eq23(case) -> float:
    """Eq. 23 for a case [m/s]."""
    v, e = case.vehicle, case.entry
    return float(dispersion_velocity_eq23(v.roll_inertia, e.roll_rate, e.angle_of_attack, v.mass,
                                          v.static_margin))


def case_dispersion_velocity_eq26(case) -> float:
    """Eq. 26 for a case [m/s]."""
    v, e = case.vehicle, case.entry
    return float(dispersion_velocity_eq26(v.roll_inertia, e.roll_rate, e.angle_of_attack, v.mass,
                                          v.static_margin, v.axial_force_coefficient,
                                          v.normal_force_slope))
