"""An independent numpy implementation of rvcomp's 3-D entry-to-impact model (flat Earth).

The same equations as :mod:`rvcomp.models.trajectory` written by hand for scipy's
``solve_ivp``: time is the independent variable, impact is a terminal event at
zero altitude. The US 1976 density is a scipy cubic spline through the shipped
table (ln ρ), within 1e-6 relative of rvcomp's CasADi B-spline.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.interpolate import CubicSpline

from rvcomp.case.atmosphere import STANDARD_GRAVITY, us76_table


def make_problem(case):
    """``(rhs, y0, event)`` for the paper-style case on a flat Earth, heading 0."""
    v, e = case.vehicle, case.entry
    altitude, density = us76_table()
    spline = CubicSpline(altitude, np.log(density))
    m, S, xst, I = v.mass, v.reference_area, v.static_margin, v.transverse_inertia  # noqa: E741
    cna, ca_ = v.normal_force_slope, v.axial_force_coefficient
    mu_p = v.inertia_ratio * e.roll_rate
    h0 = e.altitude
    g = np.array([0.0, 0.0, STANDARD_GRAVITY])
    cross = np.cross

    def rhs(t, y):
        # y = displacement (3), velocity (3), axis n (3), axis rate (3); z is down.
        velocity, n, nd = y[3:6], y[6:9], y[9:12]
        h = h0 - y[2]
        rho = math.exp(spline(h))
        speed = math.sqrt(velocity @ velocity)
        u_hat = velocity / speed
        q = 0.5 * rho * speed * speed
        cos_t = n @ u_hat
        n_perp = n - cos_t * u_hat
        sin2 = n_perp @ n_perp
        force = q * S * ((cna * cos_t - ca_) * n_perp - (ca_ * cos_t + cna * sin2) * u_hat)
        w2 = cna * q * S * xst / I
        moment = w2 * cross(n, u_hat) - mu_p * nd
        ndd = -(nd @ nd) * n - cross(n, moment)
        return np.concatenate([velocity, force / m + g, nd, ndd])

    gamma, theta, psi = e.flight_path_angle, e.angle_of_attack, e.misalignment_orientation
    u_hat = np.array([math.cos(gamma), 0.0, math.sin(gamma)])
    e_up = np.array([math.sin(gamma), 0.0, -math.cos(gamma)])
    e_right = np.array([0.0, 1.0, 0.0])
    axis = math.cos(theta) * u_hat + math.sin(theta) * (math.cos(psi) * e_up
                                                        + math.sin(psi) * e_right)
    y0 = np.concatenate([np.zeros(3), e.speed * u_hat, axis, np.zeros(3)])

    def impact(t, y):
        return h0 - y[2]
    impact.terminal = True
    impact.direction = -1
    return rhs, y0, impact
