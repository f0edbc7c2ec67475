"""An independent flat-Earth reference with Mach tables and a wind: numpy and scipy.

rvcomp's 3-D model on a flat Earth (uniform gravity, ground frame x
downrange, y right, z down) written again by hand and integrated in time by
scipy's DOP853 to the event "altitude = 0". The coefficients are scipy
cubic Hermite splines of the tables with the Fritsch-Carlson slopes of
scipy's ``PchipInterpolator`` inside and zero slopes at the two ends (held
constant beyond them: ``np.clip`` of the Mach number), the speed of sound
comes from a scipy spline of the shipped US 1976 temperature table, and the
wind is ``np.interp`` of the table (which holds the end values). Only the
shipped tables and the case's numbers come from rvcomp.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicHermiteSpline, CubicSpline, PchipInterpolator

from rvcomp.case.atmosphere import us76_table, us76_temperature_table

G0 = 9.80665


def table_spline(mach, values):
    """The monotone C¹ cubic of a column: PCHIP slopes inside, zero at the ends."""
    slopes = PchipInterpolator(mach, values).derivative()(mach)
    slopes[0] = slopes[-1] = 0.0
    return CubicHermiteSpline(mach, values, slopes)


class FlatReference:
    """The vehicle of a case on a flat Earth, with its [aerodynamics] tables and [wind].

    Parameters
    ----------
    case : rvcomp.Case
        Vehicle, entry (heading 0), tables and wind (downrange/crossrange).
    """

    def __init__(self, case):
        self.case = case
        altitude, density = us76_table()
        self.log_density = CubicSpline(altitude, np.log(density))
        altitude_t, temperature = us76_temperature_table()
        self.temperature = CubicSpline(altitude_t, temperature)
        v = case.vehicle
        self.constants = {"axial_force_coefficient": v.axial_force_coefficient,
                          "normal_force_slope": v.normal_force_slope,
                          "static_margin": v.static_margin}
        tables = case.sections.get("aerodynamics")
        self.tables = {}
        if tables is not None:
            for name, values, scale in zip(tables.columns, tables.values, tables.scales,
                                             strict=True):
                self.tables[name] = (table_spline(np.array(tables.mach), np.array(values)),
                                     scale, tables.mach[0], tables.mach[-1])
        self.wind = case.sections.get("wind")
        self.mass, self.area, self.inertia = v.mass, v.reference_area, v.transverse_inertia
        self.mu_p = v.roll_inertia / v.transverse_inertia * case.entry.roll_rate

    def coefficient(self, name, mach):
        if name not in self.tables:
            return self.constants[name]
        spline, scale, low, high = self.tables[name]
        return scale * float(spline(min(max(mach, low), high)))

    def wind_at(self, altitude):
        if self.wind is None:
            return np.zeros(3)
        h = np.array(self.wind.altitude)
        s = self.wind.scale
        return s * np.array([np.interp(altitude, h, self.wind.first),
                             np.interp(altitude, h, self.wind.second), 0.0])

    def entry_state(self, orientation, angle_of_attack=None):
        e = self.case.entry
        theta = e.angle_of_attack if angle_of_attack is None else angle_of_attack
        g = e.flight_path_angle
        u = np.array([math.cos(g), 0.0, math.sin(g)])
        e2 = np.array([math.sin(g), 0.0, -math.cos(g)])
        e3 = np.array([0.0, 1.0, 0.0])
        axis = math.cos(theta) * u + math.sin(theta) * (math.cos(orientation) * e2
                                                         + math.sin(orientation) * e3)
        return np.concatenate([np.zeros(3), e.speed * u, axis, np.zeros(3)])

    def rhs(self, t, y):
        position, velocity, n, nd = y[0:3], y[3:6], y[6:9], y[9:12]
        altitude = self.case.entry.altitude - position[2]
        rho = math.exp(self.log_density(altitude))
        air = velocity - self.wind_at(altitude)
        speed = math.sqrt(air @ air)
        mach = speed / math.sqrt(1.4 * 287.05287 * float(self.temperature(altitude)))
        cna = self.coefficient("normal_force_slope", mach)
        ca_ = self.coefficient("axial_force_coefficient", mach)
        xst = self.coefficient("static_margin", mach)
        u = air / speed
        q = 0.5 * rho * speed**2
        cos_t = n @ u
        n_perp = n - cos_t * u
        sin2 = n_perp @ n_perp
        force = q * self.area * ((cna * cos_t - ca_) * n_perp - (ca_ * cos_t + cna * sin2) * u)
        w2 = cna * q * self.area * xst / self.inertia
        moment = w2 * np.cross(n, u) - self.mu_p * nd
        ndd = -(nd @ nd) * n - np.cross(n, moment)
        return np.concatenate([velocity, force / self.mass + np.array([0.0, 0.0, G0]), nd, ndd])

    def impact(self, y0, rtol=1e-11, atol=1e-9):
        """(downrange, crossrange) [m] and the time of flight [s] of one entry state."""
        h0 = self.case.entry.altitude

        def ground(t, y):
            return h0 - y[2]
        ground.terminal, ground.direction = True, -1
        solution = solve_ivp(self.rhs, (0.0, 200.0), y0, method="DOP853", rtol=rtol, atol=atol,
                             events=ground)
        state = solution.y_events[0][0]
        return state[0:2], float(solution.t_events[0][0])
