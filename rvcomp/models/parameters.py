"""The parameter vector every CasADi model takes, and the atmosphere inside the graph.

A model is built once per structure (formulation, Earth, atmosphere kind) and
takes everything else, the vehicle, the entry and the atmosphere's numbers, as
one parameter vector (:data:`PARAMETERS`), so one compiled Function serves
every case of that structure.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from ..case.atmosphere import (
    STANDARD_GRAVITY,
    Atmosphere,
    ExponentialAtmosphere,
    US76Atmosphere,
)

__all__ = ["PARAMETERS", "atmosphere_kind", "atmosphere_parameters", "symbolic_density",
           "symbolic_density_and_temperature", "case_parameters"]

#: Names of the entries of the parameter vector every model takes, in order (SI).
PARAMETERS = (
    "mass", "roll_inertia", "transverse_inertia", "static_margin", "reference_area",
    "reference_diameter", "axial_force_coefficient", "normal_force_slope",
    "pitch_damping_sum", "damping_enabled", "flight_path_angle", "roll_rate",
    "entry_altitude", "altitude_drop", "gravity",
    "atmosphere_0", "atmosphere_1", "atmosphere_2",
)


def atmosphere_kind(atmosphere: Atmosphere) -> str:
    """The structural kind of an atmosphere, part of a model's cache key."""
    if isinstance(atmosphere, US76Atmosphere):
        return "us76"
    if isinstance(atmosphere, ExponentialAtmosphere):
        return "exponential"
    raise TypeError(f"unsupported atmosphere {type(atmosphere).__name__}")


def atmosphere_parameters(atmosphere: Atmosphere) -> list[float]:
    """The three numbers that parametrise an atmosphere of its kind."""
    if isinstance(atmosphere, US76Atmosphere):
        return [atmosphere.density_scale, 0.0, 0.0]
    return [atmosphere.reference_density, atmosphere.scale_height_m,
            atmosphere.reference_altitude]


def symbolic_density(kind: str, altitude, atm):
    """Density [kg/m³] at ``altitude`` for an atmosphere of ``kind`` with parameters ``atm``.

    Parameters
    ----------
    kind : {"us76", "exponential"}
        Atmosphere structure.
    altitude : casadi.SX
        h [m].
    atm : sequence of casadi.SX
        The three numbers of :func:`atmosphere_parameters`: the density scale
        [-] (US76; the other two unused), or ρ_0 [kg/m³], H [m] and h_ref [m]
        (exponential, Eq. 12).

    Returns
    -------
    casadi.SX
        ρ(h) [kg/m³].
    """
    if kind == "us76":
        return atm[0] * US76Atmosphere().casadi_density(altitude)
    return atm[0] * ca.exp(-(altitude - atm[2]) / atm[1])


def symbolic_density_and_temperature(kind: str, altitude, atm, temperature=None):
    """Density [kg/m³] and temperature [K] at ``altitude`` for an atmosphere of ``kind``.

    Parameters
    ----------
    kind : {"us76", "exponential"}
        Atmosphere structure.
    altitude : casadi.SX
        h [m].
    atm : sequence of casadi.SX
        The three numbers of :func:`atmosphere_parameters`.
    temperature : casadi.SX, optional
        T [K] of the isothermal exponential atmosphere (required for it).

    Returns
    -------
    tuple of casadi.SX
        ρ(h) [kg/m³] (the same as :func:`symbolic_density`) and T(h) [K]:
        US76 through one B-spline of both (one knot search).
    """
    if kind == "us76":
        rho, t = US76Atmosphere().casadi_density_and_temperature(altitude)
        return atm[0] * rho, t
    if temperature is None:
        raise ValueError("an exponential atmosphere needs its temperature for a Mach number")
    return symbolic_density(kind, altitude, atm), temperature


def case_parameters(case) -> np.ndarray:
    """The parameter vector (:data:`PARAMETERS`) of a case, SI."""
    v, e = case.vehicle, case.entry
    return np.array([
        v.mass, v.roll_inertia, v.transverse_inertia, v.static_margin, v.reference_area,
        v.reference_diameter, v.axial_force_coefficient, v.normal_force_slope,
        v.pitch_damping_sum, float(v.damping_enabled), e.flight_path_angle, e.roll_rate,
        e.altitude, e.altitude - case.simulation.stop_altitude, STANDARD_GRAVITY,
        *atmosphere_parameters(case.atmosphere),
    ], dtype=float)


# --- the straight-path model ------------------------------------------------------------
