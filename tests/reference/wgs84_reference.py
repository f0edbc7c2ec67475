"""An independent rotating-Earth reference: numpy, scipy's DOP853 and pymap3d.

The vehicle of rvcomp's 3-D model written again by hand, in an Earth-centred
inertial frame (aligned with ECEF at entry) with WGS-84 point-mass plus J2
gravity and an atmosphere that rotates with the Earth, integrated in time
with scipy's DOP853 to the event "geodetic height = 0". Nothing here comes
from rvcomp but the shipped US 1976 density table (a scipy not-a-knot cubic
spline of ln ρ, the same spline CasADi's bspline interpolant builds) and the
vehicle's numbers: the geodesy at entry and impact is pymap3d's, the height
inside the right-hand side is Bowring's iteration (a different algorithm
from rvcomp's closed form), the entry frame is built from ENU vectors, the
gravity is the J2 potential's gradient, and the miss frame is pymap3d's
geodetic2enu at the target.

Several trajectories are integrated as one system (one step size, a few
rhs calls for all of them); each impact is a non-terminal event located on
the dense output, and the last one ends the integration.
"""

from __future__ import annotations

import math

import numpy as np
import pymap3d
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline

from rvcomp.case.atmosphere import us76_table

A = 6378137.0
F = 1 / 298.257223563
B = A * (1 - F)
E2 = F * (2 - F)
GM = 3.986004418e14
J2 = 1.08262668e-3
OMEGA = 7.292115e-5


def geodetic_height(r):
    """Geodetic latitude and height of positions (K, 3) by Bowring's iteration."""
    p = np.hypot(r[:, 0], r[:, 1])
    z = r[:, 2]
    latitude = np.arctan2(z, p * (1 - E2))
    for _ in range(6):
        n = A / np.sqrt(1 - E2 * np.sin(latitude) ** 2)
        height = p / np.cos(latitude) - n
        latitude = np.arctan2(z, p * (1 - E2 * n / (n + height)))
    n = A / np.sqrt(1 - E2 * np.sin(latitude) ** 2)
    return latitude, p * np.cos(latitude) + z * np.sin(latitude) - A**2 / n


def gravity(r, j2=J2):
    """−∇ of U = −GM/r (1 − J2 (a/r)² P2(z/r)), rows of positions (K, 3)."""
    radius = np.linalg.norm(r, axis=1, keepdims=True)
    s = (r[:, 2:3] / radius) ** 2
    k = 1.5 * j2 * GM * A**2 / radius**5
    factor = np.concatenate([5 * s - 1, 5 * s - 1, 5 * s - 3], axis=1)
    return -GM * r / radius**3 + k * r * factor


class Reference:
    """The vehicle of a case (constant coefficients) on the rotating WGS-84 Earth.

    Parameters
    ----------
    case : rvcomp.Case
        Its vehicle and entry (speed, γ, p, θ_0; the geodetic entry keys).
    omega : float
        The Earth's rotation rate [rad/s].
    j2 : float
        The J2 coefficient (0 for point-mass gravity).
    """

    def __init__(self, case, omega=OMEGA, j2=J2):
        self.case, self.omega, self.j2 = case, omega, j2
        altitude, density = us76_table()
        self.log_density = CubicSpline(altitude, np.log(density))
        v = case.vehicle
        self.mass, self.area, self.inertia = v.mass, v.reference_area, v.transverse_inertia
        self.cna, self.ca, self.xst = v.normal_force_slope, v.axial_force_coefficient, \
            v.static_margin
        self.mu_p = v.roll_inertia / v.transverse_inertia * case.entry.roll_rate

    def entry_states(self, orientations, angle_of_attack=None):
        """Rows (r, v, n, ṅ) at entry for each misalignment plane ψ_0 [rad]."""
        e = self.case.entry
        theta = e.angle_of_attack if angle_of_attack is None else angle_of_attack
        lat, lon = e.latitude, e.longitude
        r0 = np.array(pymap3d.geodetic2ecef(lat, lon, e.altitude, deg=False))
        g, az = e.flight_path_angle, e.azimuth
        direction = np.array(pymap3d.enu2ecefv(math.cos(g) * math.sin(az),
                                               math.cos(g) * math.cos(az), -math.sin(g),
                                               lat, lon, deg=False))
        up = np.array(pymap3d.enu2ecefv(0.0, 0.0, 1.0, lat, lon, deg=False))
        e2 = up - (up @ direction) * direction
        e2 /= np.linalg.norm(e2)
        e3 = np.cross(direction, e2)
        velocity = e.speed * direction + np.cross([0.0, 0.0, self.omega], r0)
        rows = []
        for psi in np.atleast_1d(orientations):
            axis = math.cos(theta) * direction + math.sin(theta) * (math.cos(psi) * e2
                                                                     + math.sin(psi) * e3)
            rows.append(np.concatenate([r0, velocity, axis, np.zeros(3)]))
        return np.array(rows)

    def rhs(self, t, y):
        s = y.reshape(-1, 12)
        r, v, n, nd = s[:, 0:3], s[:, 3:6], s[:, 6:9], s[:, 9:12]
        _, h = geodetic_height(r)
        rho = np.exp(self.log_density(h))[:, None]
        air = v - self.omega * np.column_stack([-r[:, 1], r[:, 0], np.zeros(len(r))])
        speed = np.linalg.norm(air, axis=1, keepdims=True)
        u = air / speed
        q = 0.5 * rho * speed**2
        cos_t = np.sum(n * u, axis=1, keepdims=True)
        n_perp = n - cos_t * u
        sin2 = np.sum(n_perp * n_perp, axis=1, keepdims=True)
        force = q * self.area * ((self.cna * cos_t - self.ca) * n_perp
                                 - (self.ca * cos_t + self.cna * sin2) * u)
        w2 = self.cna * q * self.area * self.xst / self.inertia
        moment = w2 * np.cross(n, u) - self.mu_p * nd
        ndd = -np.sum(nd * nd, axis=1, keepdims=True) * n - np.cross(n, moment)
        return np.concatenate([v, force / self.mass + gravity(r, self.j2), nd, ndd],
                              axis=1).ravel()

    def impacts(self, y0, rtol=1e-11, atol=1e-9):
        """Impact time, ECEF position and Earth-relative ECEF velocity of each trajectory."""
        count = len(y0)

        def event(k):
            def height(t, y):
                return geodetic_height(y.reshape(-1, 12)[k:k + 1, 0:3])[1][0]
            height.direction = -1
            return height

        events = [event(k) for k in range(count)]

        def last(t, y):
            return np.max(geodetic_height(y.reshape(-1, 12)[:, 0:3])[1])
        last.terminal, last.direction = True, -1
        solution = solve_ivp(self.rhs, (0.0, 200.0), y0.ravel(), method="DOP853", rtol=rtol,
                             atol=atol, events=[*events, last])
        out = []
        for k in range(count):
            t = solution.t_events[k][0]
            state = solution.y_events[k][0].reshape(-1, 12)[k]
            angle = self.omega * t
            rotation = np.array([[math.cos(angle), math.sin(angle), 0.0],
                                 [-math.sin(angle), math.cos(angle), 0.0], [0.0, 0.0, 1.0]])
            r = state[0:3]
            relative = state[3:6] - np.cross([0.0, 0.0, self.omega], r)
            out.append((t, rotation @ r, rotation @ relative))
        return out, solution.nfev


def geodetic(ecef):
    """(latitude, longitude) [rad] of an ECEF point (pymap3d)."""
    lat, lon, _ = pymap3d.ecef2geodetic(*ecef, deg=False)
    return float(lat), float(lon)


def track_azimuth(ecef, velocity):
    """Azimuth [rad] of an ECEF velocity at an ECEF point, clockwise from north (pymap3d)."""
    lat, lon = geodetic(ecef)
    east, north, _ = pymap3d.ecef2enuv(*velocity, lat, lon, deg=False)
    return math.atan2(east, north)


def frame_offset(ecef, origin, azimuth):
    """(downrange, crossrange) [m] of an ECEF point in the tangent frame at ``origin``."""
    lat0, lon0 = origin
    lat, lon, h = pymap3d.ecef2geodetic(*ecef, deg=False)
    east, north, _ = pymap3d.geodetic2enu(lat, lon, h, lat0, lon0, 0.0, deg=False)
    return np.array([east * math.sin(azimuth) + north * math.cos(azimuth),
                     east * math.cos(azimuth) - north * math.sin(azimuth)])
