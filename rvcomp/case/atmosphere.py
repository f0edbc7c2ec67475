"""Atmosphere models: density against altitude, numeric and symbolic.

Two models are available:

* :class:`US76Atmosphere`, the U.S. Standard Atmosphere 1976. Its density is
  computed with the maintained ``ussa1976`` package by
  ``tools/generate_us76_table.py`` and shipped as a table (0 to 200 km every
  100 m) so that the run-time install stays light; ``ln ρ`` is interpolated by
  the not-a-knot cubic spline (C², smooth enough for CVODES and differentiable
  for CasADi), looked up in constant time (:mod:`rvcomp.interpolation`).
* :class:`ExponentialAtmosphere`, the paper's Eq. 12,
  ρ = ρ_0 exp(−(h − h_ref)/H).

Both give the same density to numpy (:meth:`Atmosphere.density`) and to
CasADi expressions (:meth:`Atmosphere.casadi_density`), so the simulation and
the closed-form theory see one atmosphere.
"""

from __future__ import annotations

import importlib.resources
import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..caching import built_once
from ..errors import CaseError
from ..interpolation import UniformCubicSpline, not_a_knot_coefficients


class Atmosphere:
    """Base class: density ρ(h) [kg/m³] over ``[bottom_altitude, top_altitude]`` [m].

    An atmosphere is a small frozen value: the CasADi Functions and grids that
    evaluate and invert it are cached at module level, keyed by its structure
    (:meth:`_functions`), so that a case that has been used still pickles to a
    few kilobytes for worker processes and Dask tasks.
    """

    bottom_altitude: float = 0.0
    top_altitude: float = math.inf

    def casadi_density(self, altitude):
        """Density [kg/m³] as a CasADi expression of ``altitude`` [m]."""
        raise NotImplementedError

    def _functions(self) -> "_DensityFunctions":
        """The cached numeric Functions of the density shape (see :meth:`_scale`)."""
        return _density_functions(self._shape())

    def _shape(self) -> "Atmosphere":
        """The atmosphere whose density, times :meth:`_scale`, is this one's."""
        return self

    def _scale(self) -> float:
        """A constant factor on the density of :meth:`_shape` [-]."""
        return 1.0

    def density(self, altitude):
        """Density [kg/m³] at ``altitude`` [m] (scalar or array)."""
        altitude = np.asarray(altitude, dtype=float)
        values = np.asarray(self._functions().density(altitude.reshape(1, -1)))
        return self._scale() * values.reshape(altitude.shape)

    def altitude_at_density(self, density):
        """The altitude [m] where the density equals ``density`` [kg/m³] (inverse of ρ(h)).

        Newton's method on ln ρ(h), started from linear interpolation of
        ln ρ on a grid over the model's range (capped at 200 km), where ρ
        decreases with altitude.

        Parameters
        ----------
        density : array_like
            Densities [kg/m³] within the model's range.

        Returns
        -------
        ndarray
            Altitudes [m].
        """
        # A constant factor on the density is a constant shift of ln ρ: invert the shape.
        target = np.log(np.asarray(density, dtype=float) / self._scale())
        grid, log_rho = self._inverse_grid()
        # np.interp needs increasing abscissae; ln ρ decreases with altitude.
        h = np.interp(target, log_rho[::-1], grid[::-1])
        for _ in range(4):
            value, slope = self._shape_log_density_and_slope(h)
            h = np.clip(h - (value - target) / slope, grid[0], grid[-1])
        return h

    def _inverse_grid(self) -> tuple:
        """Altitudes [m] and ln ρ of the shape on a grid, where Newton starts from."""
        return self._functions().inverse_grid

    def _shape_log_density_and_slope(self, altitude) -> tuple:
        """Ln ρ of the shape and d ln ρ/dh [1/m] at ``altitude`` [m]."""
        value, slope = self._functions().log_density_and_slope(np.reshape(altitude, (1, -1)))
        return (np.asarray(value).reshape(np.shape(altitude)),
                np.asarray(slope).reshape(np.shape(altitude)))

    def covers(self, altitude: float) -> bool:
        """Whether ``altitude`` [m] is inside the model's range."""
        return self.bottom_altitude <= altitude <= self.top_altitude

    def scale_height(self, altitude_low: float, altitude_high: float, points: int = 201) -> float:
        """Scale height H [m] of the exponential fit of Eq. 12 over an altitude band.

        The fit is the least-squares straight line through ln ρ(h) on a
        uniform grid of ``points`` altitudes from ``altitude_low`` to
        ``altitude_high`` [m]; H is minus the reciprocal of its slope.

        Parameters
        ----------
        altitude_low, altitude_high : float
            The band [m], ``altitude_low < altitude_high``.
        points : int
            Number of sample altitudes.

        Returns
        -------
        float
            Scale height H [m].
        """
        if not altitude_low < altitude_high:
            raise ValueError(
                f"scale height band must have altitude_low < altitude_high, got "
                f"{altitude_low} and {altitude_high} m")
        h = np.linspace(altitude_low, altitude_high, points)
        slope = np.polyfit(h, np.log(self.density(h)), 1)[0]
        return -1.0 / slope


@dataclass(frozen=True)
class _DensityFunctions:
    """Numeric evaluation of one atmosphere: ρ(h), (ln ρ, d ln ρ/dh), the inverse grid."""

    density: ca.Function
    log_density_and_slope: ca.Function
    inverse_grid: tuple


@built_once(maxsize=64)
def _density_functions(atmosphere: "Atmosphere") -> _DensityFunctions:
    # Keyed by the atmosphere's value (frozen dataclasses hash by their fields).
    h = ca.MX.sym("h")
    rho = atmosphere.casadi_density(h)
    density = ca.Function("density", [h], [rho])
    log_rho = ca.log(rho)
    log_slope = ca.Function("log_density_slope", [h], [log_rho, ca.jacobian(log_rho, h)])
    top = min(atmosphere.top_altitude, 200e3)
    grid = np.linspace(atmosphere.bottom_altitude, top, 801)
    log_grid = np.log(np.asarray(density(grid.reshape(1, -1))).ravel())
    return _DensityFunctions(density, log_slope, (grid, log_grid))


@built_once(maxsize=1)
def us76_table() -> tuple[np.ndarray, np.ndarray]:
    """The shipped US 1976 table: altitude [m] and density [kg/m³]."""
    path = importlib.resources.files("rvcomp") / "data" / "us76_density.csv"
    with importlib.resources.as_file(path) as file:
        data = np.loadtxt(file, delimiter=",", comments="#")
    return data[:, 0].copy(), data[:, 1].copy()


@built_once(maxsize=1)
def _us76_log_density_spline():

    # The coefficients numpy evaluates (us76_log_density), looked up in the CasADi graph.
    altitude, coefficients = _us76_log_density_coefficients()
    return UniformCubicSpline("us76_log_density", altitude[0], altitude[1] - altitude[0],
                              coefficients)


@built_once(maxsize=1)
def _us76_log_density_coefficients() -> tuple[np.ndarray, np.ndarray]:
    altitude, density = us76_table()
    return altitude, not_a_knot_coefficients(altitude[1] - altitude[0], np.log(density))


def us76_log_density(altitude, slope: bool = False):
    """Ln ρ [ln(kg/m³)] of the US 1976 table's cubic spline, in numpy.

    The spline :meth:`US76Atmosphere.casadi_density` evaluates in the CasADi
    graph, evaluated by direct index arithmetic on the uniform table. Outside
    the table, which a valid case never reaches, the end cubics extrapolate.

    Parameters
    ----------
    altitude : array_like
        h [m].
    slope : bool
        Also return d ln ρ/dh.

    Returns
    -------
    ndarray, or tuple of ndarray
        ln ρ(h) of the standard atmosphere, and with ``slope`` its derivative [1/m].
    """
    grid, coefficients = _us76_log_density_coefficients()
    h = np.asarray(altitude, dtype=float)
    step = (grid[-1] - grid[0]) / (len(grid) - 1)
    index = np.clip(np.floor((h - grid[0]) / step).astype(int), 0, len(grid) - 2)
    s = h - grid[index]
    a, b, c, d = coefficients[index].T if h.ndim else coefficients[index]
    value = a + s * (b + s * (c + s * d))
    if not slope:
        return value
    return value, b + s * (2.0 * c + 3.0 * s * d)


@dataclass(frozen=True)
class US76Atmosphere(Atmosphere):
    """U.S. Standard Atmosphere 1976 density, scaled by ``density_scale``.

    Parameters
    ----------
    density_scale : float
        Multiplies the standard density everywhere [-]; 1 is the standard
        atmosphere. Monte Carlo studies vary it as a log-normal factor.
    """

    density_scale: float = 1.0
    bottom_altitude: float = 0.0
    top_altitude: float = 200_000.0

    def casadi_density(self, altitude):
        """Density [kg/m³] as a CasADi expression of ``altitude`` [m] (log-density spline).

        Parameters
        ----------
        altitude : casadi.SX or casadi.MX
            h [m].

        Returns
        -------
        casadi.SX or casadi.MX
            ρ(h) times ``density_scale`` [kg/m³].
        """
        return self.density_scale * ca.exp(_us76_log_density_spline()(altitude))

    def density(self, altitude):
        """Density [kg/m³] at ``altitude`` [m]: the table's spline, evaluated in numpy.

        Parameters
        ----------
        altitude : array_like
            h [m].

        Returns
        -------
        ndarray
            ρ(h) times ``density_scale`` [kg/m³].
        """
        return self.density_scale * np.exp(us76_log_density(altitude))

    def _shape(self) -> "US76Atmosphere":
        # One cache entry serves every density scale (Monte Carlo studies vary it).
        return _STANDARD_US76

    def _inverse_grid(self) -> tuple:
        altitude, density = us76_table()
        return altitude, np.log(density)

    def _shape_log_density_and_slope(self, altitude) -> tuple:
        return us76_log_density(altitude, slope=True)

    def _scale(self) -> float:
        return self.density_scale



_STANDARD_US76 = US76Atmosphere()


@dataclass(frozen=True)
class ExponentialAtmosphere(Atmosphere):
    """The exponential atmosphere of Eq. 12: ρ = ρ_0 exp(−(h − h_ref)/H).

    Parameters
    ----------
    reference_density : float
        ρ_0, density at ``reference_altitude`` [kg/m³].
    scale_height_m : float
        H [m].
    reference_altitude : float
        h_ref [m] where the density is ρ_0.
    """

    reference_density: float
    scale_height_m: float
    reference_altitude: float = 0.0
    bottom_altitude: float = 0.0
    top_altitude: float = math.inf

    def __post_init__(self):
        if not (self.reference_density > 0 and math.isfinite(self.reference_density)):
            raise CaseError("atmosphere.density", self.reference_density,
                            "must be a positive, finite density")
        if not (self.scale_height_m > 0 and math.isfinite(self.scale_height_m)):
            raise CaseError("atmosphere.scale_height", self.scale_height_m,
                            "must be a positive, finite length")

    def casadi_density(self, altitude):
        """ρ_0 exp(−(h − h_ref)/H) [kg/m³] as a CasADi expression of the altitude (Eq. 12).

        Parameters
        ----------
        altitude : casadi.SX or casadi.MX
            h [m].

        Returns
        -------
        casadi.SX or casadi.MX
            ρ(h) [kg/m³].
        """
        return self.reference_density * ca.exp(-(altitude - self.reference_altitude)
                                               / self.scale_height_m)

    def density(self, altitude):
        """ρ = ρ_0 exp(−(h − h_ref)/H) [kg/m³] (Eq. 12).

        Parameters
        ----------
        altitude : array_like
            h [m].

        Returns
        -------
        ndarray
            ρ(h) [kg/m³].
        """
        altitude = np.asarray(altitude, dtype=float)
        return self.reference_density * np.exp(-(altitude - self.reference_altitude)
                                               / self.scale_height_m)

    def scale_height(self, altitude_low: float, altitude_high: float, points: int = 201) -> float:
        """Scale height H [m]: the model's own, whatever the band (the fit is exact).

        Parameters
        ----------
        altitude_low, altitude_high : float
            The band [m]; unused.
        points : int
            Number of sample altitudes; unused.

        Returns
        -------
        float
            H [m].
        """
        return self.scale_height_m

    def altitude_at_density(self, density):
        """H = h_ref − H ln(ρ/ρ_0) [m] (Eq. 12 inverted)."""
        return self.reference_altitude - self.scale_height_m * np.log(
            np.asarray(density, dtype=float) / self.reference_density)


#: Standard gravitational acceleration of the US 1976 atmosphere [m/s²].
STANDARD_GRAVITY = 9.80665
