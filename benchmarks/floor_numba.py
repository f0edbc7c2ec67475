"""The compiled floor: rvcomp's 3-D trajectory model in numba with an adaptive DOP853.

The strongest baseline a user could write in an afternoon, against which
rvcomp's speed is measured (issue 14). It is an independent implementation of
the equations of :mod:`rvcomp.models.trajectory` (``_time_derivatives``,
``_entry_state``) and :mod:`rvcomp.models.earth` (``local_up_and_gravity``,
``ground_point``): the same
14 scaled states (:data:`rvcomp.models.trajectory.STATES`, ascent measure
included), the same independent variable, the normalised altitude drop
σ = (h_0 − h)/(h_0 − h_impact) ∈ [0, 1], so the end of the integration is the
impact exactly, flat and spherical Earth, the US 1976 and the exponential
atmospheres. Only rvcomp's parameter vector
(:func:`rvcomp.models.trajectory.trajectory_parameters`, SI) and the shipped
density table are shared; nothing of rvcomp's CasADi graph is used.

- Density: ln ρ(h) is the not-a-knot cubic spline through the shipped table
  ``rvcomp/data/us76_density.csv`` (2001 knots every 100 m), built once with
  scipy's ``CubicSpline`` and evaluated by direct index arithmetic on the
  uniform grid. CasADi's ``bspline`` interpolant that rvcomp uses is the same
  not-a-knot spline: the two agree to 1.2e-14 in ln ρ below 100 km (measured
  on 400,001 altitudes), so the floor and rvcomp integrate the same function.
- Integrator: DOP853 of Hairer, Nørsett & Wanner (the 8(5,3) Dormand-Prince
  pair, 12 stages per step, the last stage of a step is the first of the next),
  with the coefficients of scipy's ``dop853_coefficients`` and Hairer's step-size
  control (``DOP853`` in ``dop853.f``: safety 0.9, step ratio within [1/6, 3],
  no increase right after a rejection, his initial-step guess). The error norm is
  Hairer's on the scaled states with sk = atol + rtol max(|y_n|, |y_{n+1}|).
- numba ``@njit`` with fastmath off (``error_model="numpy"``: a division by zero
  gives inf/nan instead of raising), compiled once and cached on disk in
  :data:`CACHE_DIR`, so a later process loads the machine code (about 0.2 s)
  instead of compiling it again (about 4-8 s).

Run ``python benchmarks/floor_numba.py`` for its accuracy check and timing.
"""

from __future__ import annotations

import math
import os
import pathlib
import sys
import tempfile
import time

import numba
import numpy as np
from numba import njit
from scipy.integrate._ivp import dop853_coefficients as _dop853
from scipy.interpolate import CubicSpline

from rvcomp.case.atmosphere import us76_table
from rvcomp.models import parameters as _parameters
from rvcomp.models import trajectory as _trajectory
from rvcomp.models.earth import Earth

# numba reads its cache folder when a cached function is decorated: point it at this
# benchmark's folder unless the user chose one for the whole process (NUMBA_CACHE_DIR).
if not numba.config.CACHE_DIR:
    numba.config.CACHE_DIR = os.environ.get(
        "RVCOMP_FLOOR_CACHE", str(pathlib.Path(tempfile.gettempdir()) / "rvcomp-floor-numba-cache"))
#: Where numba keeps the compiled floor between processes ($RVCOMP_FLOOR_CACHE, by default
#: ``rvcomp-floor-numba-cache`` in the temporary directory; $NUMBA_CACHE_DIR if set).
CACHE_DIR = pathlib.Path(numba.config.CACHE_DIR)

__all__ = ["CACHE_DIR", "DEFAULT_RTOL", "DEFAULT_ATOL", "TIGHT_TOLERANCE", "floor_impact",
           "floor_impacts", "impact_from_parameters", "parameter_rows", "warm_up",
           "log_density"]

#: The loosest tolerances (rtol = atol on the scaled states, half-decade steps) whose impact
#: point is within 1 mm of the floor's own rtol = atol = 1e-13 solution, and every tighter one
#: too, over 52 cases around the paper case (θ_0 0/5/20/40 deg, planes 0/90/180/270 deg, roll
#: rate 1-4 rev/s), each on a flat and a spherical Earth: worst 0.30 mm at 1e-7 (paper case
#: 0.028 mm, 6742 RHS evaluations, 563 steps); 3.2e-7 reaches 1.01 mm. atol matters more than
#: rtol: rtol 1e-6 with atol 1e-7 gives 0.77 mm but 1.7 mm with atol 1e-8, so no looser pair
#: is safe.
DEFAULT_RTOL = 1e-7
DEFAULT_ATOL = 1e-7
#: The floor's own tight solution.
TIGHT_TOLERANCE = 1e-13

# The floor reads rvcomp's parameter vector and states by position: refuse to run if their
# layout changed, rather than integrate the wrong numbers.
_EXPECTED_PARAMETERS = (
    "mass", "roll_inertia", "transverse_inertia", "static_margin", "reference_area",
    "reference_diameter", "axial_force_coefficient", "normal_force_slope", "pitch_damping_sum",
    "damping_enabled",
    "entry_altitude", "speed", "flight_path_angle", "heading", "roll_rate", "angle_of_attack",
    "misalignment_orientation", "pitch_rate", "precession_rate", "symmetric_coning",
    "impact_altitude", "surface_gravity", "earth_radius",
    "atmosphere_0", "atmosphere_1", "atmosphere_2",
)
if _trajectory.TRAJECTORY_PARAMETERS != _EXPECTED_PARAMETERS:
    raise ImportError("rvcomp's TRAJECTORY_PARAMETERS changed; update floor_numba.py")
_SCALE_TIME, _SCALE_POSITION, _SCALE_VELOCITY = 10.0, 1e5, 1e3
if not np.array_equal(_trajectory.STATE_SCALE, [_SCALE_TIME] + [_SCALE_POSITION] * 3
                      + [_SCALE_VELOCITY] * 3 + [1.0] * 7):
    raise ImportError("rvcomp's STATE_SCALE changed; update floor_numba.py")
_MINIMUM_DESCENT_RATE = _trajectory.MINIMUM_DESCENT_RATE
N_STATES = 14
EARTH_FLAGS = {"flat": 0, "spherical": 1}
ATMOSPHERE_FLAGS = {"us76": 0, "exponential": 1}

# Status codes of the integration.
OK, TOO_MANY_STEPS, STEP_TOO_SMALL, ASCENT, NOT_FINITE = 0, 1, 2, 3, 4
STATUS_TEXT = {OK: "ok", TOO_MANY_STEPS: "step budget exhausted", STEP_TOO_SMALL:
               "step size underflow", ASCENT: "the path does not descend to impact",
               NOT_FINITE: "non-finite state"}


# --- the density table ---------------------------------------------------------------------


def _log_density_spline():
    altitude, density = us76_table()
    step = altitude[1] - altitude[0]
    if not np.allclose(np.diff(altitude), step, rtol=0, atol=1e-9):
        raise ImportError("the US 1976 table is not on a uniform grid")
    spline = CubicSpline(altitude, np.log(density))  # not-a-knot, as CasADi's bspline
    # Rows: the cubic, quadratic, linear and constant coefficients of each interval.
    return np.ascontiguousarray(spline.c), float(altitude[0]), float(step)


_SPLINE, _SPLINE_START, _SPLINE_STEP = _log_density_spline()


@njit(cache=True, error_model="numpy")
def _spline_value(c, start, step, h):
    """The spline's ln ρ(h): a uniform-grid cubic with coefficients ``c`` (4, n)."""
    i = int((h - start) / step)
    n = c.shape[1]
    if i < 0:
        i = 0
    elif i > n - 1:
        i = n - 1
    dx = h - (start + i * step)
    return ((c[0, i] * dx + c[1, i]) * dx + c[2, i]) * dx + c[3, i]


def log_density(altitude):
    """The floor's US 1976 ln ρ [ln(kg/m³)] at ``altitude`` [m] (array or float)."""
    h = np.atleast_1d(np.asarray(altitude, dtype=float))
    out = np.array([_spline_value(_SPLINE, _SPLINE_START, _SPLINE_STEP, x) for x in h.ravel()])
    return out.reshape(np.shape(altitude))


# --- the model -----------------------------------------------------------------------------

# Positions in the constants vector of one trajectory (computed once per trajectory).
(K_H0, K_DROP, K_MASS, K_AREA, K_CNA, K_CA, K_MUP, K_W2, K_NU, K_G0, K_R, K_MU, K_EARTH,
 K_ATM, K_ATM0, K_ATM1, K_ATM2, N_CONSTANTS) = range(18)


@njit(cache=True, error_model="numpy")
def _constants(p, earth, atmosphere):
    """The per-trajectory constants of the right-hand side from the parameter vector ``p``."""
    k = np.empty(N_CONSTANTS)
    mass, roll_inertia, inertia = p[0], p[1], p[2]
    static_margin, area, diameter = p[3], p[4], p[5]
    axial, slope, damping_sum, damping = p[6], p[7], p[8], p[9]
    k[K_H0] = p[10]
    k[K_DROP] = p[10] - p[20]
    k[K_MASS] = mass
    k[K_AREA] = area
    k[K_CNA] = slope
    k[K_CA] = axial
    k[K_MUP] = roll_inertia / inertia * p[14]
    # ω² = C_Nα q S x_st / I (Eq. 5) = K_W2 q; ν = K_NU ρ u, the moment part of Eq. B2 only.
    k[K_W2] = slope * area * static_margin / inertia
    k[K_NU] = damping * area / (2.0 * mass) * (-mass * diameter**2 / (2.0 * inertia)
                                               * damping_sum)
    k[K_G0] = p[21]
    k[K_R] = p[22]
    k[K_MU] = p[21] * p[22]**2
    k[K_EARTH] = earth
    k[K_ATM] = atmosphere
    k[K_ATM0], k[K_ATM1], k[K_ATM2] = p[23], p[24], p[25]
    return k


@njit(cache=True, error_model="numpy")
def _entry_state(p):
    """The scaled entry state (rvcomp's ``_entry_state`` divided by STATE_SCALE)."""
    gamma, chi = p[12], p[13]
    sg, cg, sc, cc = math.sin(gamma), math.cos(gamma), math.sin(chi), math.cos(chi)
    u = (cg * cc, cg * sc, sg)
    up = (sg * cc, sg * sc, -cg)
    right = (-sc, cc, 0.0)
    theta, psi = p[15], p[16]
    cp, sp, ct, st = math.cos(psi), math.sin(psi), math.cos(theta), math.sin(theta)
    mu_p = p[1] / p[2] * p[14]
    psi_rate = p[18] + p[19] * mu_p / ct
    pitch_rate = p[17]
    y = np.zeros(N_STATES)
    for j in range(3):
        e_psi = cp * up[j] + sp * right[j]
        e_psi_normal = -sp * up[j] + cp * right[j]
        y[4 + j] = p[11] * u[j] / _SCALE_VELOCITY
        y[7 + j] = ct * u[j] + st * e_psi
        y[10 + j] = pitch_rate * (-st * u[j] + ct * e_psi) + psi_rate * st * e_psi_normal
    return y


@njit(cache=True, error_model="numpy")
def _rhs(sigma, y, k, spline, start, step, out):
    """dy/dσ of the scaled states into ``out``; returns nothing."""
    drop = k[K_DROP]
    h = k[K_H0] - sigma * drop
    if k[K_ATM] == 0.0:
        rho = k[K_ATM0] * math.exp(_spline_value(spline, start, step, h))
    else:
        rho = k[K_ATM0] * math.exp(-(h - k[K_ATM2]) / k[K_ATM1])
    vx, vy, vz = y[4] * _SCALE_VELOCITY, y[5] * _SCALE_VELOCITY, y[6] * _SCALE_VELOCITY
    nx, ny, nz = y[7], y[8], y[9]
    rx, ry, rz = y[10], y[11], y[12]
    if k[K_EARTH] == 0.0:
        gx, gy, gz = 0.0, 0.0, k[K_G0]
        hdot = -vz
    else:
        px = y[1] * _SCALE_POSITION
        py = y[2] * _SCALE_POSITION
        pz = y[3] * _SCALE_POSITION - (k[K_R] + k[K_H0])
        r = math.sqrt(px * px + py * py + pz * pz)
        g_over_r = -k[K_MU] / (r * r * r)
        gx, gy, gz = g_over_r * px, g_over_r * py, g_over_r * pz
        hdot = (px * vx + py * vy + pz * vz) / r
    speed = math.sqrt(vx * vx + vy * vy + vz * vz)
    ux, uy, uz = vx / speed, vy / speed, vz / speed
    q = 0.5 * rho * speed * speed
    cos_theta = nx * ux + ny * uy + nz * uz
    ax, ay, az = nx - cos_theta * ux, ny - cos_theta * uy, nz - cos_theta * uz
    sin2 = ax * ax + ay * ay + az * az
    cna, cax = k[K_CNA], k[K_CA]
    qs_m = q * k[K_AREA] / k[K_MASS]
    lift = qs_m * (cna * cos_theta - cax)           # C_L / sin θ (Eq. 24) along n⊥
    drag = qs_m * (cax * cos_theta + cna * sin2)    # along −û
    omega2 = k[K_W2] * q
    nu = k[K_NU] * rho * speed
    mu_p = k[K_MUP]
    # M/I = ω² n × û − ν n × ṅ − μp ṅ;  n̈ = −|ṅ|² n − n × M/I.
    mx = omega2 * (ny * uz - nz * uy) - nu * (ny * rz - nz * ry) - mu_p * rx
    my = omega2 * (nz * ux - nx * uz) - nu * (nz * rx - nx * rz) - mu_p * ry
    mz = omega2 * (nx * uy - ny * ux) - nu * (nx * ry - ny * rx) - mu_p * rz
    rate2 = rx * rx + ry * ry + rz * rz
    descent = -hdot if -hdot > _MINIMUM_DESCENT_RATE else _MINIMUM_DESCENT_RATE
    ascent = hdot + _MINIMUM_DESCENT_RATE
    f = drop / descent
    fv = f / _SCALE_VELOCITY
    fp = f / _SCALE_POSITION
    out[0] = f / _SCALE_TIME
    out[1] = vx * fp
    out[2] = vy * fp
    out[3] = vz * fp
    out[4] = (lift * ax - drag * ux + gx) * fv
    out[5] = (lift * ay - drag * uy + gy) * fv
    out[6] = (lift * az - drag * uz + gz) * fv
    out[7] = rx * f
    out[8] = ry * f
    out[9] = rz * f
    out[10] = (-rate2 * nx - (ny * mz - nz * my)) * f
    out[11] = (-rate2 * ny - (nz * mx - nx * mz)) * f
    out[12] = (-rate2 * nz - (nx * my - ny * mx)) * f
    out[13] = ascent if ascent > 0.0 else 0.0


@njit(cache=True, error_model="numpy")
def _ground_point(y, k):
    """(downrange, crossrange) [m] of the scaled state ``y`` (rvcomp's ``_ground_point``)."""
    px, py, pz = y[1] * _SCALE_POSITION, y[2] * _SCALE_POSITION, y[3] * _SCALE_POSITION
    if k[K_EARTH] == 0.0:
        return px, py
    pz -= k[K_R] + k[K_H0]
    r = math.sqrt(px * px + py * py + pz * pz)
    return k[K_R] * math.atan2(px, -pz), k[K_R] * math.asin(py / r)


# --- DOP853 --------------------------------------------------------------------------------

_STAGES = _dop853.N_STAGES
_A = np.ascontiguousarray(_dop853.A[:_STAGES, :_STAGES])
_B = np.ascontiguousarray(_dop853.B)
_C = np.ascontiguousarray(_dop853.C[:_STAGES])
_E3 = np.ascontiguousarray(_dop853.E3)
_E5 = np.ascontiguousarray(_dop853.E5)
#: Hairer's DOP853 defaults: safety factor and the bounds of h_new / h (FAC1, FAC2); the
#: error exponent is 1/8.
SAFETY, MIN_RATIO, MAX_RATIO = 0.9, 0.333, 6.0
MAX_STEPS = 1_000_000


@njit(cache=True, error_model="numpy")
def _error_norm(y, y_new, K, h, rtol, atol, E3, E5):
    """Hairer's combined 5th/3rd-order error estimate of one step (≤ 1 accepts it)."""
    n = y.shape[0]
    err5 = 0.0
    err3 = 0.0
    for i in range(n):
        a, b = abs(y[i]), abs(y_new[i])
        sk = atol + rtol * (a if a > b else b)
        e5 = 0.0
        e3 = 0.0
        for s in range(K.shape[0]):
            e5 += E5[s] * K[s, i]
            e3 += E3[s] * K[s, i]
        err5 += (e5 / sk) ** 2
        err3 += (e3 / sk) ** 2
    if err5 == 0.0 and err3 == 0.0:
        return 0.0
    return abs(h) * err5 / math.sqrt(n * (err5 + 0.01 * err3))


@njit(cache=True, error_model="numpy")
def _initial_step(y0, f0, k, spline, start, step, rtol, atol, work, f1, h_max):
    """Hairer's HINIT: a first step from the sizes of y, f and an estimate of f'."""
    n = y0.shape[0]
    dnf = 0.0
    dny = 0.0
    for i in range(n):
        sk = atol + rtol * abs(y0[i])
        dnf += (f0[i] / sk) ** 2
        dny += (y0[i] / sk) ** 2
    h = 1e-6 if (dnf <= 1e-10 or dny <= 1e-10) else math.sqrt(dny / dnf) * 0.01
    h = min(h, h_max)
    for i in range(n):
        work[i] = y0[i] + h * f0[i]
    _rhs(h, work, k, spline, start, step, f1)
    der2 = 0.0
    for i in range(n):
        sk = atol + rtol * abs(y0[i])
        der2 += ((f1[i] - f0[i]) / sk) ** 2
    der2 = math.sqrt(der2) / h
    der12 = max(abs(der2), math.sqrt(dnf))
    h1 = max(1e-6, h * 1e-3) if der12 <= 1e-15 else (0.01 / der12) ** (1.0 / 8.0)
    return min(100.0 * h, h1, h_max)


@njit(cache=True, error_model="numpy")
def _integrate(y0, k, spline, start, step, rtol, atol, A, B, C, E3, E5, max_steps):
    """DOP853 over σ ∈ [0, 1]: (y(1), nfev, accepted steps, rejected steps, status)."""
    n = y0.shape[0]
    stages = B.shape[0]
    K = np.zeros((stages + 1, n))
    y = y0.copy()
    y_new = np.empty(n)
    work = np.empty(n)
    f_new = np.empty(n)
    _rhs(0.0, y, k, spline, start, step, K[0])
    nfev = 1
    h = _initial_step(y, K[0], k, spline, start, step, rtol, atol, work, f_new, 1.0)
    nfev += 1
    t = 0.0
    accepted = 0
    rejected = 0
    just_rejected = False
    while t < 1.0:
        if accepted + rejected >= max_steps:
            return y, nfev, accepted, rejected, TOO_MANY_STEPS
        if 0.1 * h <= abs(t) * 2.220446049250313e-16:
            return y, nfev, accepted, rejected, STEP_TOO_SMALL
        last = t + 1.01 * h >= 1.0
        if last:
            h = 1.0 - t
        for s in range(1, stages):
            for i in range(n):
                acc = 0.0
                for j in range(s):
                    acc += A[s, j] * K[j, i]
                work[i] = y[i] + h * acc
            _rhs(t + C[s] * h, work, k, spline, start, step, K[s])
        for i in range(n):
            acc = 0.0
            for j in range(stages):
                acc += B[j] * K[j, i]
            y_new[i] = y[i] + h * acc
        nfev += stages - 1
        # The weights of the stage at σ + h (the first of the next step) are zero in both
        # error estimators, so a rejected step does not need it (Hairer counts alike).
        err = _error_norm(y, y_new, K, h, rtol, atol, E3, E5)
        # Hairer: h_new = h / fac, fac = err^(1/8) / safety bounded so that
        # MIN_RATIO <= h_new / h <= MAX_RATIO.
        fac11 = err ** 0.125
        fac = min(1.0 / MIN_RATIO, max(1.0 / MAX_RATIO, fac11 / SAFETY))
        if err <= 1.0:
            accepted += 1
            _rhs(t + h, y_new, k, spline, start, step, K[0])
            nfev += 1
            t = 1.0 if last else t + h
            for i in range(n):
                y[i] = y_new[i]
            if not math.isfinite(y_new[0]):
                return y, nfev, accepted, rejected, NOT_FINITE
            h_new = h / fac
            if just_rejected and h_new > h:
                h_new = h
            just_rejected = False
            h = h_new
        else:
            rejected += 1
            just_rejected = True
            h = h / min(1.0 / MIN_RATIO, fac11 / SAFETY)
            if not math.isfinite(h) or h <= 0.0:
                return y, nfev, accepted, rejected, NOT_FINITE
    return y, nfev, accepted, rejected, OK


@njit(cache=True, error_model="numpy")
def _impact(p, earth, atmosphere, spline, start, step, rtol, atol, A, B, C, E3, E5,
            max_steps, out):
    """One trajectory: out = (downrange, crossrange, time of flight, nfev, steps, status)."""
    k = _constants(p, earth, atmosphere)
    y, nfev, accepted, rejected, status = _integrate(_entry_state(p), k, spline, start, step,
                                                     rtol, atol, A, B, C, E3, E5, max_steps)
    if status == OK:
        finite = True
        for i in range(y.shape[0]):
            finite = finite and math.isfinite(y[i])
        if not finite:
            status = NOT_FINITE
        elif y[13] > 0.0:
            status = ASCENT
    downrange, crossrange = _ground_point(y, k)
    out[0] = downrange
    out[1] = crossrange
    out[2] = y[0] * _SCALE_TIME
    out[3] = nfev
    out[4] = accepted + rejected
    out[5] = status


@njit(cache=True, error_model="numpy")
def _impacts(P, earth, atmosphere, spline, start, step, rtol, atol, A, B, C, E3, E5,
             max_steps):
    """The serial compiled loop over the rows of ``P``: one :func:`_impact` row each."""
    out = np.empty((P.shape[0], 6))
    for r in range(P.shape[0]):
        _impact(P[r], earth, atmosphere, spline, start, step, rtol, atol, A, B, C, E3, E5,
                max_steps, out[r])
    return out


# --- the Python API ------------------------------------------------------------------------


def _structure(case, earth):
    return earth.model, _parameters.atmosphere_kind(case.atmosphere)


def impact_from_parameters(p, earth: str = "flat", atmosphere: str = "us76",
                           rtol: float = DEFAULT_RTOL, atol: float = DEFAULT_ATOL,
                           max_steps: int = MAX_STEPS, out=None) -> np.ndarray:
    """One compiled integration from rvcomp's parameter vector, with no case handling.

    Parameters
    ----------
    p : ndarray, shape (26,)
        :func:`rvcomp.models.trajectory.trajectory_parameters` of the case, SI, float64.
    earth, atmosphere : str
        Model structure ("flat"/"spherical", "us76"/"exponential").
    rtol, atol : float
        DOP853 tolerances on the scaled states.
    max_steps : int
        Step budget.
    out : ndarray, shape (6,), optional
        Where to write the result.

    Returns
    -------
    ndarray, shape (6,)
        Downrange [m], crossrange [m], time of flight [s], RHS evaluations, steps, status.
    """
    out = np.empty(6) if out is None else out
    _impact(np.ascontiguousarray(p, dtype=float), EARTH_FLAGS[earth], ATMOSPHERE_FLAGS[atmosphere],
            _SPLINE, _SPLINE_START, _SPLINE_STEP, float(rtol), float(atol), _A, _B, _C, _E3, _E5,
            int(max_steps), out)
    return out


def _raise_for(status, what):
    if status != OK:
        raise RuntimeError(f"floor: {what}: {STATUS_TEXT[int(status)]}")


def floor_impact(case, rtol: float = DEFAULT_RTOL, atol: float = DEFAULT_ATOL,
                 earth=None, *, heading: float = 0.0, impact_altitude: float = 0.0,
                 details: bool = False):
    """Impact point of one case by the compiled floor.

    Parameters
    ----------
    case : rvcomp.Case
        Vehicle, entry and atmosphere (US 1976 or exponential).
    rtol, atol : float
        DOP853 tolerances on the scaled states.
    earth : rvcomp.models.trajectory.Earth, optional
        Flat (default) or spherical, non-rotating.
    heading : float
        Entry heading χ [rad].
    impact_altitude : float
        Ground altitude at impact [m].
    details : bool
        Also return the number of steps (accepted + rejected).

    Returns
    -------
    tuple
        (downrange [m], crossrange [m], time of flight [s], RHS evaluations), and the
        number of steps when ``details``.
    """
    earth = Earth() if earth is None else earth
    p = _trajectory.trajectory_parameters(case, earth, heading=heading,
                                          impact_altitude=impact_altitude)
    out = impact_from_parameters(p, *_structure(case, earth), rtol, atol)
    _raise_for(out[5], f"floor_impact({case.name})")
    result = (float(out[0]), float(out[1]), float(out[2]), int(out[3]))
    return result + (int(out[4]),) if details else result


def parameter_rows(cases, earth=None, *, heading: float = 0.0,
                   impact_altitude: float = 0.0) -> np.ndarray:
    """The (N, 26) parameter matrix of a list of cases (rvcomp's trajectory_parameters).

    Parameters
    ----------
    cases : sequence of rvcomp.Case
    earth : rvcomp.models.trajectory.Earth, optional
        Flat by default.
    heading, impact_altitude : float
        Entry heading [rad] and impact altitude [m] of every row.
    """
    earth = Earth() if earth is None else earth
    return np.array([_trajectory.trajectory_parameters(c, earth, heading=heading,
                                                       impact_altitude=impact_altitude)
                     for c in cases], dtype=float)


def floor_impacts(cases_or_parameter_rows, rtol: float = DEFAULT_RTOL,
                  atol: float = DEFAULT_ATOL, earth: str = "flat", atmosphere: str = "us76",
                  max_steps: int = MAX_STEPS) -> np.ndarray:
    """Impact points of many trajectories by one serial compiled loop.

    Parameters
    ----------
    cases_or_parameter_rows : sequence of rvcomp.Case or array_like (N, 26)
        Cases (converted with :func:`parameter_rows`, flat Earth unless ``earth`` says
        otherwise) or rows of rvcomp's trajectory parameter vector, SI.
    rtol, atol : float
        DOP853 tolerances on the scaled states.
    earth, atmosphere : str
        Model structure of every row ("flat"/"spherical", "us76"/"exponential").
    max_steps : int
        Step budget per trajectory.

    Returns
    -------
    ndarray, shape (N, 6)
        Downrange [m], crossrange [m], time of flight [s], RHS evaluations, steps and
        status (0 = ok) per row; rows that failed hold their last state's values.
    """
    rows = cases_or_parameter_rows
    if len(rows) and not isinstance(rows, np.ndarray) and hasattr(rows[0], "entry"):
        atmosphere = _parameters.atmosphere_kind(rows[0].atmosphere)
        rows = parameter_rows(rows, Earth(earth))
    P = np.ascontiguousarray(np.atleast_2d(np.asarray(rows, dtype=float)))
    if P.shape[1] != len(_EXPECTED_PARAMETERS):
        raise ValueError(f"parameter rows must have {len(_EXPECTED_PARAMETERS)} columns")
    return _impacts(P, EARTH_FLAGS[earth], ATMOSPHERE_FLAGS[atmosphere], _SPLINE, _SPLINE_START,
                    _SPLINE_STEP, float(rtol), float(atol), _A, _B, _C, _E3, _E5, int(max_steps))


def warm_up() -> float:
    """Compile (or load from :data:`CACHE_DIR`) every floor function; returns seconds taken."""
    import rvcomp
    started = time.perf_counter()
    case = rvcomp.paper_case()
    p = _trajectory.trajectory_parameters(case)
    for earth in EARTH_FLAGS:
        impact_from_parameters(p, earth, "us76", 1e-6, 1e-6)
    floor_impacts(p[None, :], 1e-6, 1e-6)
    log_density(0.0)
    return time.perf_counter() - started


# --- accuracy check and timing ----------------------------------------------------------


def _main() -> None:
    import rvcomp

    print(f"numba {numba.__version__}, cache {CACHE_DIR}")
    print(f"compile or cache load: {warm_up():.2f} s")
    import casadi

    case = rvcomp.paper_case()
    altitude = np.linspace(0.0, 100e3, 100001)
    h = casadi.SX.sym("h")
    density = casadi.Function("rho", [h], [case.atmosphere.casadi_density(h)])
    rvcomp_log = np.log(np.asarray(density(altitude.reshape(1, -1))).ravel())
    print(f"ln rho: floor spline vs rvcomp's CasADi B-spline, max |diff| below 100 km "
          f"{np.max(np.abs(log_density(altitude) - rvcomp_log)):.1e}")
    from rvcomp.models.integration import REFERENCE_INTEGRATOR
    from rvcomp.simulation.trajectory import impact_point

    reference = impact_point(case, settings=REFERENCE_INTEGRATOR)
    tight = floor_impact(case, TIGHT_TOLERANCE, TIGHT_TOLERANCE)
    point = floor_impact(case, details=True)
    gap_ref = math.hypot(tight[0] - reference.downrange, tight[1] - reference.crossrange)
    gap_own = math.hypot(point[0] - tight[0], point[1] - tight[1])
    print(f"paper case: floor at rtol=atol={DEFAULT_RTOL:g}: downrange {point[0]:.4f} m, "
          f"crossrange {point[1]:.4f} m, time of flight {point[2]:.6f} s, "
          f"{point[3]} RHS evaluations, {point[4]} steps")
    print(f"  |floor(1e-13) - rvcomp BDF 1e-11 reference| = {gap_ref:.2e} m")
    print(f"  |floor({DEFAULT_RTOL:g}) - floor(1e-13)|       = {gap_own:.2e} m")
    p = _trajectory.trajectory_parameters(case)
    times = []
    for _ in range(200):
        started = time.perf_counter()
        impact_from_parameters(p)
        times.append(time.perf_counter() - started)
    print(f"one trajectory (compiled call): median {np.median(times) * 1e3:.3f} ms, "
          f"min {np.min(times) * 1e3:.3f} ms; per RHS evaluation "
          f"{np.median(times) / point[3] * 1e9:.0f} ns (integrator included)")
    batch = np.repeat(p[None, :], 200, axis=0)
    batch[:, _trajectory.parameter_index("misalignment_orientation")] = np.linspace(
        0.0, 2 * math.pi, 200, endpoint=False)
    started = time.perf_counter()
    out = floor_impacts(batch)
    seconds = time.perf_counter() - started
    print(f"batch of 200 (planes 0-360 deg): {200 / seconds:.0f} trajectories/s, "
          f"all ok: {bool(np.all(out[:, 5] == OK))}")


if __name__ == "__main__":
    sys.exit(_main())
