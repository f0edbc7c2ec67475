"""The closed forms evaluated for a :class:`~rvcomp.case.Case` (Eqs. 12, 21-31, B4).

Each ``case_*`` function reads the vehicle, entry and atmosphere of a case
and evaluates one of the paper's closed forms for it. The theory's
exponential atmosphere (Eq. 12) is fitted to the case atmosphere over the
band where the trajectory deflection occurs (:func:`case_deflection_band`):
the scale height H, and with it K (Eq. 21), b (Eq. B4) and h_1 (Eqs. 28-30).
"""

from __future__ import annotations

import collections
import math
import threading

import numpy as np

from ..case.atmosphere import Atmosphere
from ..models.aerodynamics import pitch_frequency_squared
from ..units import KILOFOOT, as_si
from .cross_range import deflection_altitude, deflection_density, table1
from .damping import damping_exponent_b
from .dispersion import (
    dispersion_integral_average,
    dispersion_velocity_eq23,
    dispersion_velocity_eq26,
    dispersion_velocity_from_integral,
)
from .parameters import k_parameter, reduced_roll_rate, x_variable, xi_parameter
from .precession import quarter_cycle_x

__all__ = ["fitted_scale_height", "altitude_of_density", "case_reduced_roll_rate",
           "case_entry_x", "case_deflection_band", "case_k_parameter",
           "case_dispersion_velocity_eq23", "case_dispersion_velocity_eq26",
           "case_damping_exponent_b", "case_dispersion_integral_average",
           "case_dispersion_velocity_corrected", "case_deflection_altitude", "case_table1"]

#: First guess of the deflection band: from 60 kft below the entry altitude up to it.
_FIRST_BAND_DEPTH = 60 * KILOFOOT
#: The band's fixed point is reached when h_1 moves by less than this [m].
_BAND_TOLERANCE = 0.1


# --- the atmosphere of the theory (Eq. 12) ----------------------------------------------


def fitted_scale_height(atmosphere: Atmosphere, altitude_low: float, altitude_high: float,
                        points: int = 201) -> float:
    """Scale height H [m] of the exponential atmosphere (Eq. 12) fitted over a band.

    The least-squares straight line through ln ρ(h) on ``points`` altitudes
    from ``altitude_low`` to ``altitude_high`` [m]; H is minus the reciprocal
    of its slope. The paper represents the standard atmosphere between 220
    and 300 kft, where the trajectory deflection occurs, by H ≈ 20 kft.

    Parameters
    ----------
    atmosphere : Atmosphere
        The atmosphere model.
    altitude_low, altitude_high : float
        The band fitted [m].
    points : int
        Number of altitudes sampled in the band.

    Returns
    -------
    float
        H [m].
    """
    altitude_low = as_si(altitude_low, "length", "altitude_low")
    altitude_high = as_si(altitude_high, "length", "altitude_high")
    return float(atmosphere.scale_height(altitude_low, altitude_high, points))


def altitude_of_density(atmosphere: Atmosphere, density, low: float | None = None,
                        high: float | None = None):
    """The altitude [m] where ``atmosphere`` has ``density`` [kg/m³].

    Inverts ρ(h) with :meth:`~rvcomp.case.atmosphere.Atmosphere.altitude_at_density`
    and clips the result to the interval (low, high) (default: the model's
    range, capped at 200 km), over which the density must decrease with
    altitude.

    Parameters
    ----------
    atmosphere : Atmosphere
        The atmosphere model.
    density : array_like
        ρ [kg/m³].
    low, high : float, optional
        Bounds of the altitude returned [m].

    Returns
    -------
    ndarray
        h [m], at least one-dimensional.
    """
    density = as_si(density, "density", "density")
    low, high = as_si(low, "length", "low"), as_si(high, "length", "high")
    density = np.atleast_1d(np.asarray(density, dtype=float))
    low = atmosphere.bottom_altitude if low is None else low
    high = min(atmosphere.top_altitude, 200e3) if high is None else high
    return np.clip(atmosphere.altitude_at_density(density), low, high)


# --- the parameters of a case -----------------------------------------------------------


def case_reduced_roll_rate(case) -> float:
    """p_r of a case [rad/s]."""
    return float(reduced_roll_rate(case.entry.roll_rate, case.vehicle.roll_inertia,
                                   case.vehicle.transverse_inertia))


def case_entry_x(case) -> float:
    """X = sqrt(1 + ξ) at the case's entry altitude [-] (ξ from the case's atmosphere).

    The theory starts at x = 1 (ξ = 0, no air); a real entry altitude has
    ξ_0 > 0 (0.26 for the paper case at 300 kft).
    """
    v, e = case.vehicle, case.entry
    omega2 = pitch_frequency_squared(float(case.atmosphere.density(e.altitude)), e.speed,
                                     v.normal_force_slope, v.reference_area, v.static_margin,
                                     v.transverse_inertia)
    pr = case_reduced_roll_rate(case)
    if pr == 0:
        return math.inf
    return float(x_variable(xi_parameter(omega2, pr)))


#: The uniform grid of the band's fit, as :meth:`~rvcomp.case.atmosphere.Atmosphere.scale_height`.
_FIT_POINTS = 201
_FIT_GRID = np.linspace(0.0, 1.0, _FIT_POINTS)
_FIT_OFFSETS = _FIT_GRID - _FIT_GRID.mean()


def _band_scale_height(atmosphere: Atmosphere, altitude_low: float, altitude_high: float):
    """H fitted over [h_1, h_0], or over the kilometre below h_0 when the band is empty.

    The least-squares line through ln ρ on the uniform grid of
    :meth:`~rvcomp.case.atmosphere.Atmosphere.scale_height`, in closed form
    (slope = Σ(h − h̄)(ln ρ − mean) / Σ(h − h̄)²) instead of ``numpy.polyfit``:
    the same H to rounding (1e-15 relative), for a tenth of the cost, which
    matters because the band is fitted again at every fixed-point iteration.
    """
    if not altitude_low < altitude_high:
        altitude_low = altitude_high - 1e3
    width = altitude_high - altitude_low
    log_density = np.log(atmosphere.density(altitude_low + width * _FIT_GRID))
    offsets = width * _FIT_OFFSETS
    slope = np.dot(offsets, log_density - log_density.mean()) / np.dot(offsets, offsets)
    return -1.0 / float(slope)


def _quarter_cycle_altitude(case, reduced_roll_rate_: float, scale_height: float,
                            low: float, entry_density: float) -> tuple[float, float]:
    """K for this H (Eq. 21), and the altitude where the case atmosphere has ρ_1 (Eqs. 28-29).

    h_1 is the entry altitude when ρ_1 is already reached there (``entry_density``
    [kg/m³] is the density at entry), and is kept above ``low`` [m].
    """
    v, e, atm = case.vehicle, case.entry, case.atmosphere
    k = float(k_parameter(scale_height, reduced_roll_rate_, e.speed, e.flight_path_angle))
    x1 = float(quarter_cycle_x(k))
    rho1 = float(deflection_density(reduced_roll_rate_, v.transverse_inertia, x1,
                                    v.normal_force_slope, e.speed, v.reference_area,
                                    v.static_margin))
    if rho1 <= entry_density:
        return k, e.altitude
    return k, float(altitude_of_density(atm, rho1, low=low, high=e.altitude)[0])


#: Deflection bands already computed, by the inputs they depend on (at most _BAND_MEMO_SIZE).
_BAND_MEMO: collections.OrderedDict = collections.OrderedDict()
_BAND_MEMO_SIZE = 256
_BAND_LOCK = threading.Lock()


def _band_inputs(case, iterations: int):
    """What the deflection band depends on: vehicle, atmosphere, entry altitude, speed, γ, p."""
    e = case.entry
    return (case.vehicle, case.atmosphere, e.altitude, e.speed, e.flight_path_angle,
            e.roll_rate, iterations)


def case_deflection_band(case, iterations: int = 20) -> dict:
    """The scale height fitted where the deflection occurs, and K with it.

    The trajectory deflection of the negative precession mode is complete
    when the lift vector has turned through its first quarter cycle (Eq. 29),
    at the altitude h_1 where the density reaches ρ_1 (Eq. 28). The scale
    height H is the least-squares fit of ln ρ over [h_1, h_0]; since h_1
    itself depends on K and so on H, the two are iterated to a fixed point
    (a few iterations suffice).

    Parameters
    ----------
    case : Case
        The vehicle, entry and atmosphere.
    iterations : int
        Largest number of fixed-point iterations; they stop earlier once h_1
        moves by less than 0.1 m.

    Returns
    -------
    dict
        ``scale_height_m`` (H [m]), ``K`` (Eq. 21 [-]), ``x1`` (Eq. 29 [-]),
        ``deflection_altitude_m`` (h_1 [m]) and ``band_m`` (the list
        h_1, h_0 [m]).
    """
    # simulate(), its warnings, K, b and h_1 each want the band of the same case, and a
    # Monte Carlo the band of samples that differ only in θ_0 and the plane: a fixed-point
    # iteration of fits and density inversions (about 1 ms), the same for equal inputs.
    key = _band_inputs(case, iterations)
    try:
        with _BAND_LOCK:
            band = _BAND_MEMO.get(key)
    except TypeError:               # an input that does not hash: compute, do not keep
        return _as_band_dict(_deflection_band(case, iterations))
    if band is None:
        band = _deflection_band(case, iterations)
        with _BAND_LOCK:
            _BAND_MEMO[key] = band
            while len(_BAND_MEMO) > _BAND_MEMO_SIZE:
                _BAND_MEMO.popitem(last=False)
    return _as_band_dict(band)


def _as_band_dict(band: tuple) -> dict:
    H, K, x1, h1, h0 = band
    return {"scale_height_m": H, "K": K, "x1": x1, "deflection_altitude_m": h1,
            "band_m": [h1, h0]}


def _deflection_band(case, iterations: int) -> tuple:
    """(H, K, x_1, h_1, h_0) of :func:`case_deflection_band`, computed."""
    atm = case.atmosphere
    pr = abs(case_reduced_roll_rate(case))
    h0 = case.entry.altitude
    low = max(atm.bottom_altitude, 0.0)
    h1 = max(h0 - _FIRST_BAND_DEPTH, low)
    entry_density = float(atm.density(h0))
    for _ in range(iterations):
        H = _band_scale_height(atm, h1, h0)
        if pr == 0:
            K = 0.0
            break
        K, h1_new = _quarter_cycle_altitude(case, pr, H, low, entry_density)
        converged = abs(h1_new - h1) < _BAND_TOLERANCE
        h1 = h1_new
        if converged:
            break
    x1 = float(quarter_cycle_x(K)) if K > 0 else math.inf
    return float(H), float(K), x1, float(h1), float(h0)


def case_k_parameter(case, scale_height: float | None = None) -> float:
    """K of a case (Eq. 21) [-], with H fitted over the deflection band unless given.

    Parameters
    ----------
    case : Case
        The vehicle, entry and atmosphere.
    scale_height : float, optional
        H [m]; default: :func:`case_deflection_band`'s fit.

    Returns
    -------
    float
        K [-], with the magnitude of p_r.
    """
    scale_height = as_si(scale_height, "length", "scale_height")
    if scale_height is None:
        return case_deflection_band(case)["K"]
    e = case.entry
    return float(k_parameter(scale_height, abs(case_reduced_roll_rate(case)), e.speed,
                             e.flight_path_angle))


def _scale_height_or_band(case, scale_height: float | None) -> float:
    """``scale_height``, or the one fitted over the case's deflection band when None."""
    if scale_height is None:
        return case_deflection_band(case)["scale_height_m"]
    return scale_height


def _reference_density_or_entry(case, reference_density: float | None) -> float:
    """``reference_density``, or the case atmosphere's density at h_0 when None."""
    if reference_density is None:
        return float(case.atmosphere.density(case.entry.altitude))
    return reference_density


# --- the dispersion velocity of a case (Eqs. 22-26, B4-B5) ------------------------------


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


def case_damping_exponent_b(case, pitch_damping_sum: float | None = None,
                            scale_height: float | None = None) -> float:
    """B of Eq. B4 for a case [-] (C_mq + C_mα̇ and H from the case unless given).

    Parameters
    ----------
    case : Case
        The vehicle, entry and atmosphere; p_r enters by its magnitude.
    pitch_damping_sum : float, optional
        C_mq + C_mα̇ [1/rad]; default: the vehicle's.
    scale_height : float, optional
        H [m]; default: :func:`case_deflection_band`'s fit.

    Returns
    -------
    float
        b [-].
    """
    pitch_damping_sum = as_si(pitch_damping_sum, "per_angle", "pitch_damping_sum")
    scale_height = as_si(scale_height, "length", "scale_height")
    v, e = case.vehicle, case.entry
    H = _scale_height_or_band(case, scale_height)
    damping = v.pitch_damping_sum if pitch_damping_sum is None else pitch_damping_sum
    return float(damping_exponent_b(abs(case_reduced_roll_rate(case)), v.transverse_inertia, H,
                                    e.speed, v.mass, v.static_margin, e.flight_path_angle,
                                    v.reference_diameter, damping, v.normal_force_slope))


def case_dispersion_integral_average(case, method: str = "limit", lift_curve: bool = True,
                                     scale_height: float | None = None, **kwargs) -> complex:
    """Ḡ for a case's negative precession [-], with the Eq. 25 and B5 factors.

    K comes from the case, the Eq. 25 factor from its θ_0 and C_A/C_Nα
    (``lift_curve=False``: Eq. 22 as printed), and the Eq. B5 factor applies
    when the vehicle has pitch damping.

    Parameters
    ----------
    case : Case
        The vehicle, entry and atmosphere.
    method : {"limit", "inflection", "cycle"}
        Estimate of the average, as in
        :func:`~rvcomp.theory.dispersion.dispersion_integral_average`.
    lift_curve : bool
        Include the Eq. 25 factor cos(θ_0/sqrt x) − C_A/C_Nα.
    scale_height : float, optional
        H [m] for K and b; default: :func:`case_deflection_band`'s fit.
    **kwargs
        Passed to :func:`~rvcomp.theory.dispersion.dispersion_integral_average`
        (e.g. ``count``).

    Returns
    -------
    complex
        Ḡ = v̄ + i w̄ [-], for a positive roll rate (not mirrored).
    """
    scale_height = as_si(scale_height, "length", "scale_height")
    v, e = case.vehicle, case.entry
    k = case_k_parameter(case, scale_height)
    b = case_damping_exponent_b(case, scale_height=scale_height) if v.damping_enabled else 0.0
    extra = dict(theta0=e.angle_of_attack,
                 axial_over_normal=v.axial_force_coefficient / v.normal_force_slope
                 ) if lift_curve else {}
    return complex(dispersion_integral_average(k, "negative", method, damping_b=b, **extra,
                                               **kwargs))


def case_dispersion_velocity_corrected(case, method: str = "limit", **kwargs) -> complex:
    """The corrected net dispersion velocity V̄ = l p_r θ_0 Ḡ of a case [m/s] (complex).

    Ḡ with the lift-curve factor of Eq. 25 (the paper's −1.78 → −2.59 ft/s).
    The result is turned by the misalignment orientation ψ(0), and mirrored
    (complex conjugate) for a negative roll rate, which reverses the
    precession (Eqs. 19 and 21 with p_r < 0).

    Parameters
    ----------
    case : Case
        The vehicle, entry and atmosphere.
    method : {"limit", "inflection", "cycle"}
        Estimate of Ḡ, as in
        :func:`~rvcomp.theory.dispersion.dispersion_integral_average`.
    **kwargs
        Passed to :func:`case_dispersion_integral_average` (``lift_curve``,
        ``scale_height``, ``count``, ...).

    Returns
    -------
    complex
        V̄ = v̄ + i w̄ [m/s].
    """
    v, e = case.vehicle, case.entry
    g = case_dispersion_integral_average(case, method, **kwargs)
    if e.roll_rate < 0:
        g = g.conjugate()
    velocity = dispersion_velocity_from_integral(g, v.roll_inertia, e.roll_rate,
                                                 e.angle_of_attack, v.mass, v.static_margin)
    return complex(velocity * np.exp(1j * e.misalignment_orientation))


# --- the deflection and Table 1 of a case (Eqs. 27-31) ----------------------------------


def case_deflection_altitude(case, reference_density: float | None = None,
                             scale_height: float | None = None,
                             eq28: str = "corrected") -> float:
    """h_1 of Eq. 30 for a case [m].

    ρ_0 is the case atmosphere's density at h_0 and H the scale height fitted
    over the deflection band, unless given.

    Parameters
    ----------
    case : Case
        The vehicle, entry and atmosphere.
    reference_density : float, optional
        ρ_0 at the entry altitude h_0 [kg/m³].
    scale_height : float, optional
        H [m].
    eq28 : {"corrected", "printed"}
        Form of Eq. 28.

    Returns
    -------
    float
        h_1 [m].
    """
    reference_density = as_si(reference_density, "density", "reference_density")
    scale_height = as_si(scale_height, "length", "scale_height")
    v, e = case.vehicle, case.entry
    H = _scale_height_or_band(case, scale_height)
    rho0 = _reference_density_or_entry(case, reference_density)
    k = case_k_parameter(case, H)
    return float(deflection_altitude(k, rho0, e.altitude, H, e.flight_path_angle,
                                     v.transverse_inertia, v.normal_force_slope,
                                     v.reference_area, v.static_margin, eq28))


def case_table1(case, k_values=(0.5, 1.0, 2.0, 4.0, 8.0), reference_density: float | None = None,
                scale_height: float | None = None, eq28: str = "corrected") -> list[dict]:
    """Table 1 for a case's vehicle and entry (see :func:`~rvcomp.theory.cross_range.table1`).

    ρ_0 defaults to the case atmosphere's density at h_0 and H to the scale
    height fitted over the deflection band.

    Parameters
    ----------
    case : Case
        The vehicle, entry and atmosphere.
    k_values : array_like
        K values [-] (default: the paper's).
    reference_density : float, optional
        ρ_0 at the entry altitude h_0 [kg/m³].
    scale_height : float, optional
        H [m].
    eq28 : {"corrected", "printed"}
        Form of Eq. 28.

    Returns
    -------
    list of dict
        The rows of :func:`~rvcomp.theory.cross_range.table1`, in SI.
    """
    reference_density = as_si(reference_density, "density", "reference_density")
    scale_height = as_si(scale_height, "length", "scale_height")
    v, e = case.vehicle, case.entry
    H = _scale_height_or_band(case, scale_height)
    rho0 = _reference_density_or_entry(case, reference_density)
    return table1(k_values, rho0, e.altitude, H, e.flight_path_angle, v.transverse_inertia,
                  v.mass, v.static_margin, v.normal_force_slope, v.reference_area, eq28)
