"""An independent numpy implementation of the straight-path model, for scipy's solve_ivp.

The same equations as :mod:`rvcomp.models.straight_path` (complex angle of attack, Eq. 1,
drag and gravity along a straight path), written by hand in numpy with time as
the independent variable and altitude as a state. The US 1976 density is a
scipy cubic spline through the same shipped table (ln ρ), which differs from
rvcomp's CasADi B-spline by under 1e-6 relative between nodes.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.interpolate import CubicSpline

from rvcomp.case.atmosphere import STANDARD_GRAVITY, us76_table


def make_rhs(case):
    """Return ``f(t, y)`` for y = (h, u, ζ_re, ζ_im, ζ̇_re, ζ̇_im, v, w) and the initial state."""
    v, e = case.vehicle, case.entry
    altitude, density = us76_table()
    log_rho = CubicSpline(altitude, np.log(density))
    m, S, xst, I = v.mass, v.reference_area, v.static_margin, v.transverse_inertia  # noqa: E741
    cna, ca_, gamma = v.normal_force_slope, v.axial_force_coefficient, e.flight_path_angle
    mu_p = v.inertia_ratio * e.roll_rate
    sin_g = math.sin(gamma)
    scale = case.atmosphere.density_scale

    def rhs(t, y):
        h, u, a, b, ad, bd = y[0], y[1], y[2], y[3], y[4], y[5]
        rho = scale * math.exp(log_rho(h))
        q = 0.5 * rho * u * u
        w2 = cna * q * S * xst / I
        s2 = a * a + b * b
        c = math.sqrt(1.0 - s2)
        n = np.array([c, a, b])
        nd = np.array([-(a * ad + b * bd) / c, ad, bd])
        moment = w2 * np.cross(n, (1.0, 0.0, 0.0)) - mu_p * nd
        ndd = -nd.dot(nd) * n - np.cross(n, moment)
        lift = (cna * c - ca_) * q * S
        drag = (ca_ * c + cna * s2) * q * S
        return [-u * sin_g, -drag / m + STANDARD_GRAVITY * sin_g, ad, bd, ndd[1], ndd[2],
                lift * b / m, -lift * a / m]

    th, psi = e.angle_of_attack, e.misalignment_orientation
    y0 = [e.altitude, e.speed, math.sin(th) * math.cos(psi), math.sin(th) * math.sin(psi),
          0.0, 0.0, 0.0, 0.0]
    return rhs, y0
