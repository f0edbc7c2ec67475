"""Atmosphere models: density and temperature against altitude, numeric and symbolic.

Two models are available:

* :class:`US76Atmosphere`, the U.S. Standard Atmosphere 1976. Its density and
  temperature are computed with the maintained ``ussa1976`` package by
  ``tools/generate_us76_table.py`` and shipped as tables (0 to 200 km every
  100 m) so that the run-time install stays light; ``ln ρ`` and T are
  interpolated by the not-a-knot cubic spline (C², smooth enough for CVODES
  and differentiable for CasADi), looked up in constant time
  (:mod:`rvcomp.interpolation`), and the same spline is evaluated in numpy.
* :class:`ExponentialAtmosphere`, the paper's Eq. 12,
  ρ = ρ_0 exp(−(h − h_ref)/H), isothermal at an optional temperature.

Both give the same density to numpy (:meth:`Atmosphere.density`) and to
CasADi expressions (:meth:`Atmosphere.casadi_density`), so the simulation and
the closed-form theory see one atmosphere. The temperature gives the speed
of sound a = sqrt(γ R T) (:func:`speed_of_sound`) and so the Mach number of
Mach-dependent aerodynamics.
"""

from __future__ import annotations

import dataclasses
import importlib.resources
import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..caching import built_once
from ..errors import CaseError
from ..interpolation import UniformCubicSpline, evaluate_cubic, not_a_knot_coefficients

__all__ = ["Atmosphere", "US76Atmosphere", "ExponentialAtmosphere", "STANDARD_GRAVITY",
           "HEAT_CAPACITY_RATIO", "AIR_GAS_CONSTANT", "speed_of_sound", "parse_temperature",
           "us76_table", "us76_temperature_table"]

#: γ [-], the ratio of specific heats of air (the speed of sound a = sqrt(γ R T)).
HEAT_CAPACITY_RATIO = 1.4
#: R [J/(kg K)], the specific gas constant of dry air of the US 1976 standard atmosphere.
AIR_GAS_CONSTANT = 287.05287


def speed_of_sound(temperature):
    """A = sqrt(γ R T) [m/s] for CasADi expressions and numpy arrays alike.

    Parameters
    ----------
    temperature : casadi.SX, casadi.MX, float or ndarray
        T [K].

    Returns
    -------
    same type
        a [m/s].
    """
    return (HEAT_CAPACITY_RATIO * AIR_GAS_CONSTANT * temperature) ** 0.5


def parse_temperature(value, field: str, source: str | None = None) -> float:
    """An absolute temperature with units (``"240 K"``, ``"-33 degC"``) in kelvin.

    Parameters
    ----------
    value : str
        The temperature as written.
    field : str
        Dotted field name for errors.
    source : str, optional
        The case file, named in errors.

    Returns
    -------
    float
        T [K], positive and finite.

    Raises
    ------
    CaseError
        Not a temperature with units, or not above absolute zero.
    """
    from ..units import Quantity, written

    allowed = "expected an absolute temperature with units, e.g. '240 K' or '-33 degC'"
    value = written(value)
    if not isinstance(value, str) or not value.strip():
        raise CaseError(field, value, allowed, source)
    # pint cannot multiply a number by an offset unit (degC), so the two are read apart.
    number, _, unit = value.strip().partition(" ")
    try:
        kelvin = float(Quantity(float(number), unit.strip() or "dimensionless")
                       .to("kelvin").magnitude)
    except Exception:  # pint raises many unrelated types for junk
        raise CaseError(field, value, allowed, source) from None
    if not (math.isfinite(kelvin) and kelvin > 0):
        raise CaseError(field, value, "must be above absolute zero and finite", source)
    return kelvin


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

    @property
    def has_temperature(self) -> bool:
        """Whether the model gives a temperature (and so a speed of sound and a Mach number)."""
        return True

    def temperature(self, altitude):
        """Temperature [K] at ``altitude`` [m] (scalar or array)."""
        raise NotImplementedError

    def speed_of_sound(self, altitude):
        """A = sqrt(γ R T(h)) [m/s] at ``altitude`` [m] (scalar or array)."""
        return speed_of_sound(self.temperature(altitude))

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
        """The shape's ln ρ and d ln ρ/dh [1/m] at ``altitude`` [m]."""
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


def us76_temperature_table() -> tuple[np.ndarray, np.ndarray]:
    """The shipped US 1976 table: altitude [m] and temperature [K]."""
    path = importlib.resources.files("rvcomp") / "data" / "us76_temperature.csv"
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


@built_once(maxsize=1)
def _us76_temperature_coefficients() -> tuple[np.ndarray, np.ndarray]:
    altitude, temperature = us76_temperature_table()
    return altitude, not_a_knot_coefficients(altitude[1] - altitude[0], temperature)


def us76_log_density(altitude, slope: bool = False):
    """The natural log of ρ [ln(kg/m³)] on the US 1976 table's cubic spline, in numpy.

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
    return evaluate_cubic(grid[0], grid[1] - grid[0], coefficients, altitude, slope)


@built_once(maxsize=1)
def _us76_air_spline():
    # ln ρ and T through one spline of two outputs, one interval lookup for both (the Mach
    # number of tabulated aerodynamics needs T wherever it needs ρ); each column is the
    # not-a-knot spline of its own table, as numpy evaluates it.
    altitude, density = us76_table()
    altitude_t, temperature = us76_temperature_table()
    if not np.array_equal(altitude, altitude_t):
        raise RuntimeError("the shipped US 1976 density and temperature tables have different "
                           "altitude grids; regenerate them with tools/generate_us76_table.py")
    return UniformCubicSpline.through("us76_air", altitude[0], altitude[1] - altitude[0],
                                      np.column_stack([np.log(density), temperature]))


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

    def casadi_density_and_temperature(self, altitude):
        """ρ(h) [kg/m³] and T(h) [K] as CasADi expressions, through one two-output spline.

        Parameters
        ----------
        altitude : casadi.SX or casadi.MX
            h [m].

        Returns
        -------
        tuple
            ρ(h) times ``density_scale`` [kg/m³] and T(h) [K].
        """
        air = _us76_air_spline()(altitude)
        return self.density_scale * ca.exp(air[0]), air[1]

    def casadi_temperature(self, altitude):
        """T(h) [K] as a CasADi expression of ``altitude`` [m] (the spline of the table)."""
        return _us76_air_spline()(altitude)[1]

    def temperature(self, altitude):
        """T(h) [K] of the US 1976 standard atmosphere at ``altitude`` [m] (scalar or array).

        Parameters
        ----------
        altitude : array_like
            h [m].

        Returns
        -------
        ndarray
            T(h) [K], the table's spline evaluated in numpy.
        """
        grid, coefficients = _us76_temperature_coefficients()
        return evaluate_cubic(grid[0], grid[1] - grid[0], coefficients, altitude)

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
    temperature_k : float, optional
        T [K] of the isothermal atmosphere (the one Eq. 12 describes, with
        H = R T / g): the speed of sound of Mach-dependent aerodynamics.
        Without it the model has no temperature.
    """

    reference_density: float
    scale_height_m: float
    reference_altitude: float = 0.0
    bottom_altitude: float = 0.0
    top_altitude: float = math.inf
    temperature_k: float | None = None

    def __post_init__(self):
        if not (self.reference_density > 0 and math.isfinite(self.reference_density)):
            raise CaseError("atmosphere.density", self.reference_density,
                            "must be a positive, finite density")
        if not (self.scale_height_m > 0 and math.isfinite(self.scale_height_m)):
            raise CaseError("atmosphere.scale_height", self.scale_height_m,
                            "must be a positive, finite length")
        if self.temperature_k is not None and not (math.isfinite(self.temperature_k)
                                                   and self.temperature_k > 0):
            raise CaseError("atmosphere.temperature", self.temperature_k,
                            "must be a positive absolute temperature, e.g. '240 K'")

    def __repr__(self) -> str:
        # Without a temperature the atmosphere reads (and fingerprints studies) as it always has.
        shown = [f"{f.name}={getattr(self, f.name)!r}" for f in dataclasses.fields(self)
                 if f.name != "temperature_k" or self.temperature_k is not None]
        return f"ExponentialAtmosphere({', '.join(shown)})"

    @property
    def has_temperature(self) -> bool:
        """Whether ``temperature_k`` was given."""
        return self.temperature_k is not None

    def temperature(self, altitude):
        """T [K], the same at every altitude (an isothermal atmosphere).

        Parameters
        ----------
        altitude : array_like
            h [m].

        Returns
        -------
        ndarray
            T, the shape of ``altitude`` [K].

        Raises
        ------
        CaseError
            Without ``temperature_k``.
        """
        if self.temperature_k is None:
            raise CaseError("atmosphere.temperature", "(missing)",
                            "is required for a Mach number with model = 'exponential'")
        return np.full(np.shape(altitude), float(self.temperature_k))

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
