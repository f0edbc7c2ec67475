"""The closed-form theory of the paper, as vectorised functions of plain numbers.

Every function takes and returns SI quantities (numpy arrays broadcast), and
cites the equation it evaluates. Functions whose name starts with ``case_``
take a :class:`~rvcomp.case.Case` instead and evaluate the same physics for
it.
"""

from __future__ import annotations

import math

import numpy as np

from ..case.atmosphere import Atmosphere
from ..models.aerodynamics import damping_rate, pitch_frequency_squared  # noqa: F401  (re-exported)

# --- parameters of the motion -----------------------------------------------------------


def reduced_roll_rate(roll_rate, roll_inertia, transverse_inertia):
    """Reduced roll rate p_r = μ p / 2 with μ = I_x / I [rad/s] (nomenclature).

    Parameters
    ----------
    roll_rate : array_like
        p [rad/s].
    roll_inertia : array_like
        I_x [kg m²].
    transverse_inertia : array_like
        I, the pitch (= yaw) moment of inertia [kg m²].

    Returns
    -------
    ndarray
        p_r [rad/s].
    """
    return 0.5 * np.asarray(roll_inertia) / np.asarray(transverse_inertia) * np.asarray(roll_rate)


def xi_parameter(omega_squared, reduced_roll_rate_):
    """ξ = ω² / p_r² [-] (nomenclature).

    Parameters
    ----------
    omega_squared : array_like
        ω² [rad²/s²] (Eq. 5, :func:`pitch_frequency_squared`).
    reduced_roll_rate_ : array_like
        p_r [rad/s], non-zero.

    Returns
    -------
    ndarray
        ξ [-].
    """
    return np.asarray(omega_squared) / np.asarray(reduced_roll_rate_)**2


def x_variable(xi):
    """x = sqrt(1 + ξ) [-] (Eq. 16)."""
    return np.sqrt(1.0 + np.asarray(xi))


def characteristic_length(transverse_inertia, mass, static_margin):
    """Characteristic length l = I / (m x_st) [m] (Eq. 14).

    Parameters
    ----------
    transverse_inertia : array_like
        I [kg m²].
    mass : array_like
        m [kg].
    static_margin : array_like
        x_st [m].

    Returns
    -------
    ndarray
        l [m].
    """
    return np.asarray(transverse_inertia) / (np.asarray(mass) * np.asarray(static_margin))


def k_parameter(scale_height, reduced_roll_rate_, speed, flight_path_angle):
    """K = 2 H p_r / (u sin γ) [-] (Eq. 21).

    Parameters
    ----------
    scale_height : array_like
        H [m].
    reduced_roll_rate_ : array_like
        p_r [rad/s].
    speed : array_like
        u [m/s].
    flight_path_angle : array_like
        γ, below the horizontal [rad].

    Returns
    -------
    ndarray
        K [-].
    """
    return (2.0 * np.asarray(scale_height) * np.asarray(reduced_roll_rate_)
            / (np.asarray(speed) * np.sin(flight_path_angle)))


# --- dispersion velocity ----------------------------------------------------------------


def dispersion_velocity_eq23(roll_inertia, roll_rate, angle_of_attack, mass, static_margin):
    """Net dispersion velocity V̄− = −I_x p θ_0 / (m x_st) (Eq. 23), negative precession.

    Parameters
    ----------
    roll_inertia : array_like
        I_x [kg m²].
    roll_rate : array_like
        p [rad/s].
    angle_of_attack : array_like
        Entry angle of attack θ_0 [rad].
    mass : array_like
        m [kg].
    static_margin : array_like
        x_st [m].

    Returns
    -------
    ndarray
        V̄− [m/s].
    """
    return (-np.asarray(roll_inertia) * np.asarray(roll_rate) * np.asarray(angle_of_attack)
            / (np.asarray(mass) * np.asarray(static_margin)))


def dispersion_velocity_eq26(roll_inertia, roll_rate, angle_of_attack, mass, static_margin,
                             axial_force_coefficient, normal_force_slope):
    """V̄− = −(I_x p θ_0 / m x_st)(1 − C_A / C_Nα) (Eq. 26): Eq. 23 with Eq. 24's lift.

    Parameters
    ----------
    roll_inertia, roll_rate, angle_of_attack, mass, static_margin : array_like
        I_x [kg m²], p [rad/s], θ_0 [rad], m [kg], x_st [m], as in
        :func:`dispersion_velocity_eq23`.
    axial_force_coefficient : array_like
        C_A [-].
    normal_force_slope : array_like
        C_Nα [1/rad].

    Returns
    -------
    ndarray
        V̄− [m/s].
    """
    return dispersion_velocity_eq23(roll_inertia, roll_rate, angle_of_attack, mass,
                                    static_margin) * (
        1.0 - np.asarray(axial_force_coefficient) / np.asarray(normal_force_slope))


# --- the altitude of trajectory deflection ----------------------------------------------


def quarter_cycle_x(k):
    """x_1 where the lift vector has precessed through its first quarter cycle (Eq. 29).

    Solves ``ln[(x_1 + 1)/2] − x_1 = −π/(2K) − 1``, i.e. Δψ−(x_1) = −π/2 with
    Eq. 19, for x_1 > 1 (:func:`x_of_precession_angle` with angle π/2).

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
    return x_of_precession_angle(np.pi / 2, k, "negative")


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
        x_1 at the deflection [-] (Eq. 29, :func:`quarter_cycle_x`).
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
    density = np.atleast_1d(np.asarray(density, dtype=float))
    low = atmosphere.bottom_altitude if low is None else low
    high = min(atmosphere.top_altitude, 200e3) if high is None else high
    return np.clip(atmosphere.altitude_at_density(density), low, high)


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


# --- the atmosphere of the theory -------------------------------------------------------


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
    return float(atmosphere.scale_height(altitude_low, altitude_high, points))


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
    if scale_height is None:
        return case_deflection_band(case)["K"]
    e = case.entry
    return float(k_parameter(scale_height, abs(case_reduced_roll_rate(case)), e.speed,
                             e.flight_path_angle))


# --- quasi-steady precession and angle-of-attack convergence (Eqs. 8-11) ----------------

MODES = ("positive", "negative")


def _mode_sign(mode: str) -> float:
    if mode == "positive":
        return 1.0
    if mode == "negative":
        return -1.0
    raise ValueError(f"mode = {mode!r}: must be 'positive' or 'negative' precession")


def precession_rate_exact(xi, theta, reduced_roll_rate_, mode: str = "negative"):
    """Quasi-steady precession rate, exact for large angles (Eq. 8) [rad/s].

    ψ̇± = (p_r / cos θ)(1 ± sqrt(1 + ξ cos θ)), from Eq. 2 with θ̈ = θ̇ = 0 and
    the static moment of Eq. 5.

    Parameters
    ----------
    xi : array_like
        ξ = ω²/p_r² [-], ξ ≥ 0.
    theta : array_like
        Total angle of attack θ [rad], |θ| < π/2.
    reduced_roll_rate_ : array_like
        p_r = μp/2 [rad/s].
    mode : {"negative", "positive"}
        Precession mode (upper sign: positive).
    """
    sign = _mode_sign(mode)
    cos_theta = np.cos(np.asarray(theta, dtype=float))
    return (np.asarray(reduced_roll_rate_) / cos_theta
            * (1.0 + sign * np.sqrt(1.0 + np.asarray(xi, dtype=float) * cos_theta)))


def precession_rate_small_angle(xi, reduced_roll_rate_, mode: str = "negative"):
    """Quasi-steady precession rate, small-angle form (Eq. 11) [rad/s].

    ψ̇± = p_r (1 ± sqrt(1 + ξ)).

    Parameters
    ----------
    xi : array_like
        ξ = ω²/p_r² [-], ξ ≥ 0.
    reduced_roll_rate_ : array_like
        p_r = μp/2 [rad/s].
    mode : {"negative", "positive"}
        Precession mode (upper sign: positive).

    Returns
    -------
    ndarray
        ψ̇± [rad/s].
    """
    sign = _mode_sign(mode)
    return np.asarray(reduced_roll_rate_) * (1.0 + sign * np.sqrt(1.0 + np.asarray(xi,
                                                                                  dtype=float)))


def angle_of_attack_exact(xi, theta0, mode: str = "negative"):
    """Quasi-steady angle of attack θ(ξ), exact for large angles (Eq. 9 solved for θ) [rad].

    Eq. 9, 2 cos θ (cos θ_0)^(∓1) = 1 + cos²θ ± sqrt(1 + ξ cos θ) sin²θ, is
    Eq. 8 substituted in the angular-momentum integral (Eq. 7). Its root
    θ ∈ [0, θ_0] is found by bisection in cos θ on [cos θ_0, 1], where the
    residual changes sign (it is ≤ 0 at cos θ_0 and > 0 at 1 for the negative
    mode, the reverse for the positive mode), to machine precision.

    Parameters
    ----------
    xi : array_like
        ξ ≥ 0 [-].
    theta0 : array_like
        Entry angle of attack θ_0 [rad], 0 ≤ θ_0 < π/2.
    mode : {"negative", "positive"}

    Returns
    -------
    ndarray
        θ [rad].
    """
    sign = _mode_sign(mode)
    xi, theta0 = np.broadcast_arrays(np.asarray(xi, dtype=float), np.asarray(theta0, dtype=float))
    if np.any(~(xi >= 0)) or not np.all(np.isfinite(xi)):
        raise ValueError("xi must be finite and >= 0")
    if np.any(~((theta0 >= 0) & (theta0 < np.pi / 2))):
        raise ValueError("theta0 must be in [0, pi/2) rad")
    c0 = np.cos(theta0)
    factor = c0 if sign < 0 else 1.0 / c0

    def residual(c):
        return 1.0 + c * c + sign * np.sqrt(1.0 + xi * c) * (1.0 - c * c) - 2.0 * c * factor

    lo, hi = c0.copy(), np.ones_like(c0)
    # residual(lo) has the sign -sign·(…) ≤ 0 (negative mode) and residual(1) > 0.
    lo_sign = np.sign(residual(lo)) if sign > 0 else -np.ones_like(c0)
    for _ in range(64):
        mid = 0.5 * (lo + hi)
        r = residual(mid)
        same = np.sign(r) == lo_sign
        lo = np.where(same, mid, lo)
        hi = np.where(same, hi, mid)
    c = 0.5 * (lo + hi)
    return np.arccos(np.clip(c, -1.0, 1.0))


def angle_of_attack_small_angle(xi, theta0):
    """Quasi-steady angle-of-attack convergence, small-angle form (Eq. 10) [rad].

    θ = θ_0 (1 + ξ)^(-1/4), the same for both precession modes.

    Parameters
    ----------
    xi : array_like
        ξ = ω²/p_r² [-], ξ ≥ 0.
    theta0 : array_like
        Entry angle of attack θ_0 [rad].

    Returns
    -------
    ndarray
        θ [rad].
    """
    return np.asarray(theta0, dtype=float) * (1.0 + np.asarray(xi, dtype=float))**-0.25


def damping_exponent(x, damping_b, mode: str = "negative", form: str = "derived"):
    """The exponent of the damping factor of θ/θ_0 (Eq. B3) [-].

    ``form="derived"`` (the default) is what Eqs. 2-3 with the damping of
    Eqs. B1-B2 give on the quasi-steady modes (see
    :func:`rvcomp.derivations.derive_appendix_b_damping`): the amplitude decays
    at (ν/2)(1 ∓ 1/x), which integrates with Eq. 13 to −b(x − 1)² for negative
    precession and −b(x − 1)(x + 3) for positive precession. ``form="printed"``
    is the paper's −b(x² − 1) = −bξ, the mean of the two (the spin-free rate
    ν/2). b is Eq. B4's either way.

    Parameters
    ----------
    x : array_like
        x = sqrt(1 + ξ) [-].
    damping_b : float
        b of Eq. B4 [-].
    mode : {"negative", "positive"}
    form : {"derived", "printed"}
    """
    x = np.asarray(x, dtype=float)
    b = float(damping_b)
    if form == "printed":
        return -b * (x * x - 1.0)
    if form != "derived":
        raise ValueError(f"form must be 'derived' or 'printed', got {form!r}")
    if _mode_sign(mode) < 0:
        return -b * (x - 1.0)**2
    return -b * (x - 1.0) * (x + 3.0)


def angle_of_attack_damped(x, theta0, damping_b, mode: str = "negative", form: str = "derived"):
    """Angle-of-attack convergence with damping (Eq. B3) [rad].

    θ = θ_0 x^(-1/2) exp(E) with E from :func:`damping_exponent`; the
    printed B3 has (1 + ξ)^(−1/2) where x^(-1/2) = (1 + ξ)^(−1/4) is right.

    Parameters
    ----------
    x : array_like
        x = sqrt(1 + ξ) [-].
    theta0 : array_like
        Entry angle of attack θ_0 [rad].
    damping_b : float
        b of Eq. B4 [-].
    mode : {"negative", "positive"}
        Precession mode (the derived exponent differs between them).
    form : {"derived", "printed"}
        Exponent of :func:`damping_exponent`.

    Returns
    -------
    ndarray
        θ [rad].
    """
    x = np.asarray(x, dtype=float)
    return np.asarray(theta0) * x**-0.5 * np.exp(damping_exponent(x, damping_b, mode, form))


# --- precession angle (Eqs. 18-20) --------------------------------------------------------

#: Default ε of Eq. 20: the positive mode is integrated from x = 1 + ε.
DEFAULT_EPSILON = 1e-6


def _check_epsilon(epsilon: float) -> float:
    epsilon = float(epsilon)
    if not (epsilon > 0 and math.isfinite(epsilon)):
        raise ValueError(f"epsilon = {epsilon!r}: must be a positive, finite number "
                         "(the positive mode starts at x = 1 + epsilon, Eq. 20)")
    return epsilon


def _check_k(k) -> np.ndarray:
    k = np.asarray(k, dtype=float)
    if np.any(~(k > 0)) or not np.all(np.isfinite(k)):
        raise ValueError(f"K = {k!r}: must be positive and finite (Eq. 21)")
    return k


def precession_angle_derivative(x, k, mode: str = "negative"):
    """dψ±/dx = ±K x / (x ∓ 1) [rad] (Eq. 18, from Eqs. 11, 13 and 16).

    The positive mode is singular at x = 1: the exoatmospheric coning lasts an
    infinite time before ξ grows from 0.

    Parameters
    ----------
    x : array_like
        x = sqrt(1 + ξ) [-]; x ≠ 1 for the positive mode.
    k : array_like
        K (Eq. 21) [-].
    mode : {"negative", "positive"}
        Precession mode (upper sign: positive).

    Returns
    -------
    ndarray
        dψ±/dx [rad] per unit x.
    """
    sign = _mode_sign(mode)
    x = np.asarray(x, dtype=float)
    return sign * np.asarray(k) * x / (x - sign)


def precession_angle(x, k, mode: str = "negative", epsilon: float = DEFAULT_EPSILON):
    """Precession angle turned since entry, Δψ±(x) [rad] (Eqs. 19-20).

    Negative mode (Eq. 19), from x = 1:
    Δψ−(x) = −K [ln 2 − 1 + x − ln(1 + x)].
    Positive mode (Eq. 20), from x = 1 + ε because of the singularity at 1:
    Δψ+(x) = K [x − 1 + ln(x − 1) − ε − ln ε].

    Parameters
    ----------
    x : array_like
        x = sqrt(1 + ξ) [-]; x ≥ 1 (negative), x > 1 (positive).
    k : array_like
        K (Eq. 21) [-].
    mode : {"negative", "positive"}
    epsilon : float
        ε of Eq. 20 [-] (positive mode only).
    """
    sign = _mode_sign(mode)
    x = np.asarray(x, dtype=float)
    k = np.asarray(k, dtype=float)
    if sign < 0:
        return -k * (math.log(2.0) - 1.0 + x - np.log1p(x))
    epsilon = _check_epsilon(epsilon)
    return k * (x - 1.0 + np.log(x - 1.0) - epsilon - math.log(epsilon))


def x_of_precession_angle(angle, k, mode: str = "negative", epsilon: float = DEFAULT_EPSILON):
    """The x at which the lift vector has turned through ``angle`` [rad] (inverse of Eqs. 19-20).

    Solves |Δψ±(x)| = angle for x by Newton's method. Eq. 29 is the negative
    mode with angle = π/2 (:func:`quarter_cycle_x`); the precession cycles of
    :func:`dispersion_integral_cycle_means` end at angle = 2πn.

    Parameters
    ----------
    angle : array_like
        Precession angle turned, ≥ 0 [rad].
    k : array_like
        K > 0 [-].
    mode : {"negative", "positive"}
    epsilon : float
        ε of Eq. 20 (positive mode).

    Returns
    -------
    ndarray
        x [-].
    """
    sign = _mode_sign(mode)
    angle, k = np.broadcast_arrays(np.asarray(angle, dtype=float), _check_k(k))
    if np.any(~(angle >= 0)) or not np.all(np.isfinite(angle)):
        raise ValueError("angle must be finite and >= 0 rad")
    c = angle / k
    if sign < 0:
        # g(x) = x − 1 − ln((1+x)/2) − c is convex and increasing on x ≥ 1:
        # Newton from the right of the root converges monotonically.
        x = 3.0 + 2.0 * c
        for _ in range(200):
            g = x - 1.0 - np.log((1.0 + x) / 2.0) - c
            step = g / (1.0 - 1.0 / (1.0 + x))
            x = x - step
            if np.all(np.abs(step) <= 1e-15 * x):
                break
        return x
    epsilon = _check_epsilon(epsilon)
    # In u = ln(x − 1): e^u + u = ε + ln ε + c, convex and increasing in u.
    target = epsilon + math.log(epsilon) + c
    u = np.where(target > 1.0, np.log(np.maximum(target, 1.0)), 1.0)
    for _ in range(200):
        g = np.exp(u) + u - target
        step = g / (np.exp(u) + 1.0)
        u = u - step
        if np.all(np.abs(step) <= 1e-15 * np.maximum(1.0, np.abs(u))):
            break
    return 1.0 + np.exp(u)


# --- the dispersion integral (Eq. 22, with Eqs. 25 and B5) --------------------------------


def lift_curve_factor(x, theta0=None, axial_over_normal=None):
    """C_L/C_N per unit angle along the convergence (Eqs. 24-25) [-].

    cos(θ_0/sqrt(x)) − C_A/C_Nα, with θ = θ_0/sqrt(x) from Eqs. 10 and 16.
    With ``theta0=None`` the cosine is 1 (Eq. 26: 1 − C_A/C_Nα); with both
    None the factor is 1 (Eq. 22 as printed).

    Parameters
    ----------
    x : array_like
        x = sqrt(1 + ξ) [-].
    theta0 : float, optional
        Entry angle of attack θ_0 [rad].
    axial_over_normal : float, optional
        C_A / C_Nα [-] (C_Nα per radian); None means 0.

    Returns
    -------
    ndarray
        The factor [-], shaped like ``x``.
    """
    x = np.asarray(x)
    a = 0.0 if axial_over_normal is None else float(axial_over_normal)
    if theta0 is None:
        return np.full(np.shape(x), 1.0 - a)
    return np.cos(float(theta0) / np.sqrt(x)) - a


def _lift_curve_factor_log_derivative(x, theta0, axial_over_normal):
    """d ln(lift_curve_factor)/dx."""
    if theta0 is None:
        return np.zeros(np.shape(x))
    a = 0.0 if axial_over_normal is None else float(axial_over_normal)
    arg = float(theta0) / np.sqrt(x)
    return np.sin(arg) * 0.5 * arg / x / (np.cos(arg) - a)


def damping_factor(x, damping_b=0.0, mode: str = "negative", form: str = "derived"):
    """exp(E) [-], the damping factor of the integrand (Eqs. B3, B5); E from :func:`damping_exponent`.

    Parameters
    ----------
    x : array_like
        x = sqrt(1 + ξ) [-].
    damping_b : float
        b of Eq. B4 [-]; 0 gives a factor of 1.
    mode : {"negative", "positive"}
        Precession mode.
    form : {"derived", "printed"}
        Exponent of :func:`damping_exponent`.

    Returns
    -------
    ndarray
        exp(E) [-].
    """
    return np.exp(damping_exponent(x, damping_b, mode, form))


#: Gauss-Legendre rule used on every panel of the dispersion integral.
_GL_NODES, _GL_WEIGHTS = np.polynomial.legendre.leggauss(10)
#: Largest change of precession angle on one quadrature panel [rad].
_PANEL_PHASE = 0.5
#: Largest panel width in the integration variable [-].
_PANEL_WIDTH = 0.25


class _Integrand:
    """G'(x) = −iK sqrt(x) F(x) exp[iΔψ(x)] and its pieces for one (K, mode, factors)."""

    def __init__(self, k, mode, theta0, axial_over_normal, damping_b, epsilon):
        self.k = float(_check_k(k))
        self.sign = _mode_sign(mode)
        self.mode = mode
        self.theta0 = None if theta0 is None else float(theta0)
        self.a = None if axial_over_normal is None else float(axial_over_normal)
        self.b = float(damping_b)
        if not math.isfinite(self.b):
            raise ValueError("damping_b must be finite")
        self.epsilon = _check_epsilon(epsilon) if self.sign > 0 else 0.0
        self.start = 1.0 + self.epsilon

    def phase(self, x, xm1=None):
        """Δψ at x (complex x allowed); ``xm1`` = x − 1 given exactly near the singularity."""
        k = self.k
        if self.sign < 0:
            return -k * (math.log(2.0) - 1.0 + x - np.log(1.0 + x))
        xm1 = x - 1.0 if xm1 is None else xm1
        return k * (xm1 + np.log(xm1) - self.epsilon - math.log(self.epsilon))

    def amplitude(self, x):
        """q(x) = K sqrt(x) F(x): G' = −i q e^{iΔψ}."""
        return (self.k * np.sqrt(x) * lift_curve_factor(x, self.theta0, self.a)
                * np.exp(self._damping(x)))

    def _damping(self, x):
        # The derived factor of damping_exponent, written for complex x (contour paths).
        if self.sign < 0:
            return -self.b * (x - 1.0)**2
        return -self.b * (x - 1.0) * (x + 3.0)

    def __call__(self, x, xm1=None):
        return -1j * self.amplitude(x) * np.exp(1j * self.phase(x, xm1))

    def amplitude_log_derivative(self, x):
        damping_slope = -2.0 * self.b * (x - 1.0) if self.sign < 0 else -2.0 * self.b * (x + 1.0)
        return (0.5 / x + _lift_curve_factor_log_derivative(x, self.theta0, self.a)
                + damping_slope)

    def phase_derivative(self, x):
        return self.sign * self.k * x / (x - self.sign)


def _cumulative(edges, f):
    """∫ f dt from edges[0] to every edge, by 10-point Gauss-Legendre on each panel."""
    a, b = edges[:-1], edges[1:]
    half = 0.5 * (b - a)
    t = (0.5 * (a + b))[:, None] + half[:, None] * _GL_NODES[None, :]
    panels = half * (f(t) @ _GL_WEIGHTS)
    return np.concatenate([[0.0], np.cumsum(panels)])


def _panel_edges(lo, hi, width, targets):
    n = max(1, int(math.ceil((hi - lo) / width)))
    grid = np.linspace(lo, hi, n + 1)
    return np.unique(np.concatenate([grid, targets[(targets > lo) & (targets < hi)]]))


def _integral_to(integrand: _Integrand, x, weight=None):
    """∫ from the start (1 or 1 + ε) to each x of integrand·weight dx (complex ndarray).

    The integrand oscillates with dΔψ/dx (Eq. 18); panels are sized so that
    Δψ changes by at most 0.5 rad on each, and the 10-point Gauss-Legendre
    rule is then exact to rounding. The positive mode, whose phase rate
    K x/(x − 1) is unbounded at x = 1, is integrated over [1 + ε, 2] in
    s = ln(x − 1), where dΔψ/ds = K (1 + e^s) ≤ 2K, and beyond 2 in x.
    """
    x = np.asarray(x, dtype=float)
    flat = x.ravel()
    if flat.size == 0:
        return np.zeros(x.shape, dtype=complex)
    if not np.all(np.isfinite(flat)):
        raise ValueError("x must be finite")
    start = integrand.start
    if np.any(flat < start * (1.0 - 1e-15)):
        raise ValueError(f"x must be >= {start:g} for {integrand.mode} precession")
    flat = np.maximum(flat, start)
    k = integrand.k
    w = (lambda xx, xm1=None: 1.0) if weight is None else weight
    out = np.zeros(flat.shape, dtype=complex)
    top = float(flat.max())
    width = min(_PANEL_WIDTH, _PANEL_PHASE / k)
    if integrand.sign < 0:
        edges = _panel_edges(1.0, top, width, flat)
        cum = _cumulative(edges, lambda t: integrand(t) * w(t))
        out = cum[np.searchsorted(edges, flat)]
        return out.reshape(x.shape)
    # positive mode: s = ln(x − 1) on [ln ε, 0], then x on [2, top]
    eps = integrand.epsilon
    s_lo, s_hi = math.log(eps), min(0.0, math.log(top - 1.0)) if top > 1.0 + eps else math.log(eps)
    near = flat <= 2.0
    s_targets = np.log(np.maximum(flat[near] - 1.0, eps))
    s_edges = _panel_edges(s_lo, max(s_hi, s_lo), min(_PANEL_WIDTH, _PANEL_PHASE / (2 * k)),
                           s_targets)

    def in_s(s):
        xm1 = np.exp(s)
        xx = 1.0 + xm1
        return integrand(xx, xm1) * w(xx, xm1) * xm1

    cum_s = _cumulative(s_edges, in_s) if s_edges.size > 1 else np.zeros(1, dtype=complex)
    out[near] = cum_s[np.searchsorted(s_edges, s_targets)]
    if np.any(~near):
        far = flat[~near]
        x_edges = _panel_edges(2.0, top, min(_PANEL_WIDTH, _PANEL_PHASE / (2 * k)), far)
        cum_x = _cumulative(x_edges, lambda t: integrand(t) * w(t))
        out[~near] = cum_s[-1] + cum_x[np.searchsorted(x_edges, far)]
    return out.reshape(x.shape)


def dispersion_integral(x, k, mode: str = "negative", theta0=None, axial_over_normal=None,
                        damping_b: float = 0.0, epsilon: float = DEFAULT_EPSILON):
    """The dispersion integral G as a function of its upper limit [-] (Eqs. 22, 25, B5).

    G(X) = −iK ∫ sqrt(x) F(x) exp[iΔψ±(x)] dx from 1 (negative mode) or
    1 + ε (positive mode, Eq. 20) to X, with the optional factor
    F(x) = [cos(θ_0/sqrt x) − C_A/C_Nα] exp[−b(x² − 1)] (Eqs. 25 and B5).
    The transverse velocity is V = l p_r θ_0 G (Eq. 17 with Eq. 21); see
    :func:`dispersion_velocity_from_integral`.

    The integrand oscillates ever faster in ψ while its amplitude grows as
    sqrt(x); it is integrated by a composite 10-point Gauss-Legendre rule on
    panels over which Δψ changes by at most 0.5 rad (accurate to about 1e-13),
    with the positive mode's logarithmic singularity at x = 1 removed by the
    substitution s = ln(x − 1).

    Parameters
    ----------
    x : array_like
        Upper limits X [-], ≥ 1 (≥ 1 + ε for the positive mode).
    k : float or array_like
        K (Eq. 21) [-], broadcast against ``x``.
    mode : {"negative", "positive"}
    theta0 : float, optional
        θ_0 [rad] for the lift-curve factor of Eq. 25.
    axial_over_normal : float, optional
        C_A / C_Nα [-] for Eq. 25 (or Eq. 26 when ``theta0`` is None).
    damping_b : float
        b of Eq. B4 [-]; 0 for no damping.
    epsilon : float
        ε of Eq. 20 (positive mode only).

    Returns
    -------
    ndarray of complex
        G [-], shaped like the broadcast of ``x`` and ``k``.
    """
    x, k = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(k, dtype=float))
    out = np.zeros(x.shape, dtype=complex)
    for kk in np.unique(k):
        sel = k == kk
        out[sel] = _integral_to(_Integrand(kk, mode, theta0, axial_over_normal, damping_b,
                                           epsilon), x[sel])
    return out


def _contour_limit(integrand: _Integrand) -> complex:
    """The mean value of G about which it oscillates: the Abel limit of G(X), X → ∞.

    lim_{δ→0+} of the integral with exp(−δx) is, by Cauchy's theorem, the
    integral along a ray into the half-plane where exp[iΔψ] decays
    (Δψ ≈ ∓Kx): x = x_a + r exp(∓iπ/8), from x_a = 1 (negative) or from 2
    after the real segment [1 + ε, 2] (positive). The ray stays inside
    |arg(x − x_a)| < π/4, where the damping factor exp(−b x²) decays too, so
    for b > 0 this is also the ordinary, convergent integral to infinity.
    """
    k = integrand.k
    direction = np.exp(integrand.sign * 1j * np.pi / 8)
    x_a = 1.0 if integrand.sign < 0 else 2.0
    decay = k * math.sin(math.pi / 8)
    # |integrand| ~ sqrt(r) exp(−decay·r): stop where it is below 1e-18 of its scale.
    r_top = (45.0 + math.log(1.0 + 1.0 / decay)) / decay
    if integrand.b > 0:
        r_top = min(r_top, 45.0 / math.sqrt(integrand.b * math.cos(math.pi / 4)) + 10.0)
    # Panels of at most 0.5 rad of phase, 0.25 wide near the start (the nearest
    # singularities, of sqrt and log at x = 0 and −1, are about 1 away), widening
    # with r where the amplitude varies ever more slowly.
    widest = _PANEL_PHASE / k
    edges = [0.0]
    while edges[-1] < r_top:
        edges.append(edges[-1] + min(widest, _PANEL_WIDTH * (1.0 + 0.4 * edges[-1])))
    edges = np.array(edges)
    ray = _cumulative(edges, lambda r: integrand(x_a + r * direction) * direction)[-1]
    head = 0.0 if integrand.sign < 0 else complex(_integral_to(integrand, np.array([2.0]))[0])
    return complex(head + ray)


def _inflection_points(integrand: _Integrand, count: int, part: str):
    """The first ``count`` x where the real (or imaginary) part of G has v'' = 0 (Eqs. A4-A5)."""
    if part not in ("real", "imag"):
        raise ValueError(f"part = {part!r}: must be 'real' or 'imag'")
    # With G' = −i q e^{iψ}: v' = q sin ψ, w' = −q cos ψ.
    # v'' ∝ (q'/q) sin ψ + ψ' cos ψ;  w'' ∝ −(q'/q) cos ψ + ψ' sin ψ.
    # The positive mode's phase spins without bound as x → 1 (Eq. 20); its
    # inflection points are counted from x = 2, past that singular region.
    lo = 1.0 if integrand.sign < 0 else 2.0
    turned_lo = abs(float(integrand.phase(lo))) if integrand.sign > 0 else 0.0
    hi = float(x_of_precession_angle(turned_lo + (count + 2) * np.pi, integrand.k,
                                     integrand.mode, integrand.epsilon or DEFAULT_EPSILON))

    def second(xx):
        psi = integrand.phase(xx)
        g = integrand.amplitude_log_derivative(xx)
        dpsi = integrand.phase_derivative(xx)
        if part == "real":
            return g * np.sin(psi) + dpsi * np.cos(psi)
        return -g * np.cos(psi) + dpsi * np.sin(psi)

    n = int(math.ceil((hi - lo) * max(integrand.k, 1.0) / 0.05)) + 2
    grid = np.linspace(lo, hi, n)
    values = second(grid)
    idx = np.nonzero(np.sign(values[:-1]) * np.sign(values[1:]) < 0)[0][:count]
    if idx.size < count:
        raise ValueError(f"found only {idx.size} inflection points up to x = {hi:g}")
    a, b = grid[idx], grid[idx + 1]
    fa = values[idx]
    for _ in range(60):
        m = 0.5 * (a + b)
        fm = second(m)
        left = np.sign(fm) == np.sign(fa)
        a, fa = np.where(left, m, a), np.where(left, fm, fa)
        b = np.where(left, b, m)
    return 0.5 * (a + b)


def dispersion_integral_inflection_points(k, mode: str = "negative", count: int = 12,
                                          part: str = "real", theta0=None,
                                          axial_over_normal=None, damping_b: float = 0.0,
                                          epsilon: float = DEFAULT_EPSILON):
    """Appendix A's average points: where v = Re G (or w = Im G) has an inflection.

    Appendix A defines the average value of v as occurring where v''(y) = 0
    (Eqs. A4-A5, Fig. A1): with v' = f sin ψ, at tan ψ(y_n) = −f ψ'/f'. The
    roots are bracketed on a fine grid and refined by bisection.

    Parameters
    ----------
    k : float
        K [-].
    mode : {"negative", "positive"}
        Appendix A treats the negative mode; for the positive mode the points
        are counted from x = 2, past the singular start of Eq. 20.
    count : int
        Number of inflection points.
    part : {"real", "imag"}
        Inflection points of v (real) or of w (imaginary part).
    theta0, axial_over_normal, damping_b, epsilon
        As in :func:`dispersion_integral`.

    Returns
    -------
    x : ndarray
        x_n = 1 + y_n [-].
    g : ndarray of complex
        G(x_n) [-]; its real (or imaginary) part is the sequence of Fig. A1.
    """
    integrand = _Integrand(k, mode, theta0, axial_over_normal, damping_b, epsilon)
    if not (isinstance(count, (int, np.integer)) and count >= 1):
        raise ValueError(f"count = {count!r}: must be a positive integer")
    x = _inflection_points(integrand, int(count), part)
    return x, _integral_to(integrand, x)


def dispersion_integral_cycle_means(k, mode: str = "negative", cycles: int = 10, theta0=None,
                                    axial_over_normal=None, damping_b: float = 0.0,
                                    epsilon: float = DEFAULT_EPSILON):
    """Mean of G over each precession cycle, (1/Δψ) ∫ G dψ over |Δψ| = 2π [-].

    The same lift-angle average as the exact simulation's per-cycle means
    (:mod:`rvcomp.simulation`). Cycle n runs from |Δψ| = 2π(n − 1) to 2πn
    (Eqs. 19-20); the integral is evaluated by parts,
    ∫ G dψ = [G Δψ] − ∫ Δψ G'(x) dx, with the quadrature of
    :func:`dispersion_integral`.

    Parameters
    ----------
    k : float
        K (Eq. 21) [-].
    mode : {"negative", "positive"}
        Precession mode.
    cycles : int
        Number of precession cycles, ≥ 1.
    theta0, axial_over_normal, damping_b, epsilon
        θ_0 [rad], C_A/C_Nα [-], b of Eq. B4 [-] and ε of Eq. 20 [-], as in
        :func:`dispersion_integral`.

    Returns
    -------
    edges : ndarray
        x at the cycle ends, ``cycles + 1`` values [-].
    means : ndarray of complex
        The per-cycle means [-].
    """
    integrand = _Integrand(k, mode, theta0, axial_over_normal, damping_b, epsilon)
    if not (isinstance(cycles, (int, np.integer)) and cycles >= 1):
        raise ValueError(f"cycles = {cycles!r}: must be a positive integer")
    turns = 2.0 * np.pi * np.arange(cycles + 1)
    edges = x_of_precession_angle(turns, integrand.k, mode, epsilon)
    edges[0] = integrand.start
    g = _integral_to(integrand, edges)
    psi_g = _integral_to(integrand, edges, weight=lambda xx, xm1=None: integrand.phase(xx, xm1))
    psi = integrand.sign * turns
    # ∫ G dψ over cycle n = G ψ |  − ∫ ψ G' dx
    integral = (g[1:] * psi[1:] - g[:-1] * psi[:-1]) - (psi_g[1:] - psi_g[:-1])
    return edges, integral / (psi[1:] - psi[:-1])


AVERAGE_METHODS = ("limit", "inflection", "cycle")


def dispersion_integral_average(k, mode: str = "negative", method: str = "limit", theta0=None,
                                axial_over_normal=None, damping_b: float = 0.0,
                                epsilon: float = DEFAULT_EPSILON, count: int = 12):
    """The average value Ḡ of the oscillating dispersion integral [-] (Appendix A, Figs. 5-6).

    G(X) oscillates about a mean level with an amplitude growing as sqrt(X);
    the paper's Ḡ = −2.0 (negative precession, Eq. A15) and −1.78 (with the
    Eq. 25 factor at K = 1.68) are that level. Three estimates are offered;
    all converge to the same value:

    ``"limit"`` (default)
        The level itself: the Abel limit of G(X) as X → ∞, evaluated exactly
        by a contour integral (for b > 0 it is G(∞)).
    ``"inflection"``
        Appendix A's definition: the values of v (w) at the inflection points
        of v (w) (Eqs. A4-A5, Fig. A1). Successive values alternate about the
        mean with a slowly decaying residual (A13 keeps only the first,
        which tends to −2 for large K only); the mean line through them is
        the centred (1/4, 1/2, 1/4) average of the last three of ``count``
        points, which cancels the alternating residual and its slope.
    ``"cycle"``
        The mean of the per-cycle means (1/2π)∫G dψ over the first ``count``
        precession cycles (:func:`dispersion_integral_cycle_means`): the
        quantity the exact simulation reports as the net dispersion velocity.

    Parameters
    ----------
    k : float or array_like
        K (Eq. 21) [-]; an array gives an array of averages.
    mode : {"negative", "positive"}
    method : {"limit", "inflection", "cycle"}
    theta0, axial_over_normal, damping_b, epsilon
        As in :func:`dispersion_integral`.
    count : int
        Inflection points or cycles used (methods "inflection", "cycle").

    Returns
    -------
    complex or ndarray of complex
        Ḡ = v̄ + i w̄ [-].
    """
    if method not in AVERAGE_METHODS:
        raise ValueError(f"method = {method!r}: must be one of {', '.join(AVERAGE_METHODS)}")
    if float(damping_b) < 0:
        raise ValueError("damping_b must be >= 0: with b < 0 the oscillation grows without "
                         "bound and G has no average")
    k_arr = np.asarray(k, dtype=float)
    out = np.empty(k_arr.shape, dtype=complex)
    for idx, kk in np.ndenumerate(k_arr):
        integrand = _Integrand(kk, mode, theta0, axial_over_normal, damping_b, epsilon)
        if method == "limit":
            out[idx] = _contour_limit(integrand)
        elif method == "cycle":
            out[idx] = np.mean(dispersion_integral_cycle_means(
                kk, mode, count, theta0, axial_over_normal, damping_b, epsilon)[1])
        else:
            if count < 3:
                raise ValueError("the inflection average needs count >= 3 points")
            parts = []
            for part in ("real", "imag"):
                xs = _inflection_points(integrand, int(count), part)
                values = getattr(_integral_to(integrand, xs), part)
                parts.append(0.25 * values[-3] + 0.5 * values[-2] + 0.25 * values[-1])
            out[idx] = complex(parts[0], parts[1])
    return complex(out) if out.ndim == 0 else out


def dispersion_velocity_from_integral(g, roll_inertia, roll_rate, angle_of_attack, mass,
                                      static_margin):
    """V = l p_r θ_0 G = I_x p θ_0 G / (2 m x_st) [m/s] (Eq. 17 with Eqs. 21-22).

    With Ḡ = −2 this is Eq. 23; with the average of G including the Eq. 25
    factor it is the paper's corrected value (−1.78 → −2.59 ft/s).

    Parameters
    ----------
    g : complex or array_like
        G or its average Ḡ [-].
    roll_inertia : float
        I_x [kg m²].
    roll_rate : float
        p [rad/s].
    angle_of_attack : float
        θ_0 [rad].
    mass : float
        m [kg].
    static_margin : float
        x_st [m].
    """
    return (np.asarray(g) * np.asarray(roll_inertia) * np.asarray(roll_rate)
            * np.asarray(angle_of_attack) / (2.0 * np.asarray(mass) * np.asarray(static_margin)))


# --- damping (Appendix B) -------------------------------------------------------------


def damping_exponent_b(reduced_roll_rate_, transverse_inertia, scale_height, speed, mass,
                       static_margin, flight_path_angle, reference_diameter, pitch_damping_sum,
                       normal_force_slope):
    """b of the damped convergence θ/θ_0 = x^(-1/2) exp(−b(x² − 1)) [-] (Eq. B4).

    b ≈ (p_r² I H / (2 u² m x_st sin γ)) [1 − (m d²/2I)(C_mq + C_mα̇)/C_Nα].
    The paper's case with C_mq + C_mα̇ = −5 gives b = 2.05e-4.

    Parameters
    ----------
    reduced_roll_rate_ : float
        p_r [rad/s].
    transverse_inertia : float
        I [kg m²].
    scale_height : float
        H [m].
    speed : float
        u [m/s].
    mass : float
        m [kg].
    static_margin : float
        x_st [m].
    flight_path_angle : float
        γ [rad].
    reference_diameter : float
        d [m].
    pitch_damping_sum : float
        C_mq + C_mα̇ [1/rad].
    normal_force_slope : float
        C_Nα [1/rad].
    """
    return (np.asarray(reduced_roll_rate_)**2 * transverse_inertia * np.asarray(scale_height)
            / (2.0 * np.asarray(speed)**2 * mass * static_margin * np.sin(flight_path_angle))
            * (1.0 - mass * reference_diameter**2 / (2.0 * transverse_inertia)
               * np.asarray(pitch_damping_sum) / normal_force_slope))


# --- trajectory deflection and cross range (Eqs. 27-31, Table 1) --------------------------

#: Forms of Eq. 28: "corrected" carries the factor 2 of q = ρu²/2; "printed" is as printed.
EQ28_FORMS = {"corrected": 2.0, "printed": 1.0}


def _eq28_factor(eq28: str) -> float:
    try:
        return EQ28_FORMS[eq28]
    except KeyError:
        raise ValueError(f"eq28 = {eq28!r}: must be 'corrected' (with the factor 2 of "
                         "q = ρu²/2) or 'printed'") from None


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
    """CR ≈ V̄ h_1 / (u sin γ) [m] (Eq. 27).

    The deflection angle V̄/u times the straight-line path h_1/sin γ from the
    deflection to impact. The sign (and, for complex V̄, the direction in the
    cross plane) is that of V̄.

    Parameters
    ----------
    dispersion_velocity : array_like
        V̄ [m/s], real or complex (v + i w).
    deflection_altitude_ : array_like
        h_1 above the impact [m].
    speed : array_like
        u [m/s].
    flight_path_angle : array_like
        γ [rad].

    Returns
    -------
    ndarray
        CR [m], complex when V̄ is.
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
        |CR|/θ_0 [m/rad].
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


# --- the same physics for a case -------------------------------------------------------


def case_entry_x(case) -> float:
    """x = sqrt(1 + ξ) at the case's entry altitude [-] (ξ from the case's atmosphere).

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


def case_damping_exponent_b(case, pitch_damping_sum: float | None = None,
                            scale_height: float | None = None) -> float:
    """b of Eq. B4 for a case [-] (C_mq + C_mα̇ and H from the case unless given).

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
    v, e = case.vehicle, case.entry
    H = case_deflection_band(case)["scale_height_m"] if scale_height is None else scale_height
    damping = v.pitch_damping_sum if pitch_damping_sum is None else pitch_damping_sum
    return float(damping_exponent_b(abs(case_reduced_roll_rate(case)), v.transverse_inertia, H,
                                    e.speed, v.mass, v.static_margin, e.flight_path_angle,
                                    v.reference_diameter, damping, v.normal_force_slope))


def case_dispersion_integral_average(case, method: str = "limit", lift_curve: bool = True,
                                     scale_height: float | None = None, **kwargs) -> complex:
    """Ḡ for a case's negative precession [-]: K from the case, the Eq. 25 factor with its θ_0
    and C_A/C_Nα (``lift_curve=False``: Eq. 22 as printed), and the Eq. B5 factor when the
    vehicle has pitch damping.

    Parameters
    ----------
    case : Case
        The vehicle, entry and atmosphere.
    method : {"limit", "inflection", "cycle"}
        Estimate of the average, as in :func:`dispersion_integral_average`.
    lift_curve : bool
        Include the Eq. 25 factor cos(θ_0/sqrt x) − C_A/C_Nα.
    scale_height : float, optional
        H [m] for K and b; default: :func:`case_deflection_band`'s fit.
    **kwargs
        Passed to :func:`dispersion_integral_average` (e.g. ``count``).

    Returns
    -------
    complex
        Ḡ = v̄ + i w̄ [-], for a positive roll rate (not mirrored).
    """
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
        Estimate of Ḡ, as in :func:`dispersion_integral_average`.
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


def case_deflection_altitude(case, reference_density: float | None = None,
                             scale_height: float | None = None,
                             eq28: str = "corrected") -> float:
    """h_1 of Eq. 30 for a case [m]: ρ_0 is the case atmosphere's density at h_0 and H the
    scale height fitted over the deflection band, unless given.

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
    v, e = case.vehicle, case.entry
    H = case_deflection_band(case)["scale_height_m"] if scale_height is None else scale_height
    rho0 = float(case.atmosphere.density(e.altitude)) if reference_density is None \
        else reference_density
    k = case_k_parameter(case, H)
    return float(deflection_altitude(k, rho0, e.altitude, H, e.flight_path_angle,
                                     v.transverse_inertia, v.normal_force_slope,
                                     v.reference_area, v.static_margin, eq28))


def case_table1(case, k_values=(0.5, 1.0, 2.0, 4.0, 8.0), reference_density: float | None = None,
                scale_height: float | None = None, eq28: str = "corrected") -> list[dict]:
    """Table 1 for a case's vehicle and entry (see :func:`table1`).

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
        The rows of :func:`table1`, in SI.
    """
    v, e = case.vehicle, case.entry
    H = case_deflection_band(case)["scale_height_m"] if scale_height is None else scale_height
    rho0 = float(case.atmosphere.density(e.altitude)) if reference_density is None \
        else reference_density
    return table1(k_values, rho0, e.altitude, H, e.flight_path_angle, v.transverse_inertia,
                  v.mass, v.static_margin, v.normal_force_slope, v.reference_area, eq28)
