"""The correction model: a smooth CasADi Function fitted to a correction table, and its validation.

:func:`correction_model` turns a table of exact compensations
(:func:`~rvcomp.targeting.tables.correction_table`) into a
``casadi.Function`` from the grid's fields (in grid order, SI) to the entry
correction and the aim-point offset: callable with numpy, differentiable,
vectorised with ``Function.map`` and exported to C by
:func:`~rvcomp.targeting.ccode.write_correction_c_code`.

Two methods:

``"harmonic"`` (the default when the grid has θ_0 and its plane ψ_0)
    A least-squares fit in polynomials of total degree ``degree`` in
    x = θ_0 cos ψ_0, y = θ_0 sin ψ_0 (scaled by the grid's largest θ_0), times
    Legendre polynomials in each other axis (scaled to [-1, 1]); a plane
    axis without θ_0 gets harmonics cos kψ_0, sin kψ_0 instead. The miss of
    a misalignment is nearly a first harmonic in the plane, its size nearly
    linear in θ_0 (Eq. 27), with a plane-independent part even in θ_0 (the
    extra drag); monomials x^a y^b are exactly the harmonics of order
    a + b, a + b - 2, ... times θ_0^(a+b), smooth through θ_0 = 0 where
    every plane is the same entry. Without both axes the basis is the
    Legendre tensor product alone.
``"bspline"``
    ``casadi.interpolant(..., "bspline")`` through the grid values, cubic
    on axes of 4 points or more (a periodic plane axis is handled by the
    grid covering 0-360 deg).

:func:`validate_correction_model` measures the model where it is used: at
points drawn uniformly inside the grid's box (off the grid), it applies the
model's correction to the exact misaligned trajectory and measures the
residual miss by re-simulation with the verification integrator, as
:func:`~rvcomp.targeting.compensate` measures its own residual.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from ..errors import CaseError

__all__ = ["MODEL_METHODS", "correction_model", "model_outputs", "ModelValidation",
           "validate_correction_model", "MISS_FLOOR_FRACTION", "MAX_DEGREE", "harmonic_degree"]

#: The methods of :func:`correction_model`.
MODEL_METHODS = ("harmonic", "bspline")

#: Points whose uncompensated miss is below this fraction of the largest one in the domain
#: are measured against that largest miss (θ_0 → 0: the miss, and any residual, vanish).
MISS_FLOOR_FRACTION = 0.1

_THETA, _PLANE = "entry.angle_of_attack", "entry.misalignment_orientation"

#: The highest default degree of the ``"harmonic"`` basis.
MAX_DEGREE = 5

#: Legendre degree on an axis other than θ_0 and its plane, at most.
_MAX_OTHER_DEGREE = 4


def model_outputs(dataset) -> list:
    """The model's outputs, in order: the corrections, then the aim offset (downrange, crossrange).

    Parameters
    ----------
    dataset : xarray.Dataset
        A correction table.

    Returns
    -------
    list of str
        Variable names of the table.
    """
    corrections = [name for name in dataset.data_vars if name.startswith("delta_")]
    return [*corrections, "aim_offset_downrange", "aim_offset_crossrange"]


def _symbol_name(field_name: str) -> str:
    return field_name.replace(".", "_")


def _legendre(t, degree: int) -> list:
    """P_0(t) ... P_degree(t) (Bonnet's recursion; works on casadi and numpy)."""
    values = [1 + 0 * t, t]
    for n in range(1, degree):
        values.append(((2 * n + 1) * t * values[n] - n * values[n - 1]) / (n + 1))
    return values[:degree + 1]


def _basis(symbols: dict, domain: dict, degree: int):
    """The fit's basis functions of the inputs (casadi expressions), in a fixed order.

    ``domain`` maps each field to (low, high, points) of its grid axis.
    """
    disc = _THETA in symbols and _PLANE in symbols
    factors = []
    if disc:
        scale = domain[_THETA][1] or 1.0
        x = symbols[_THETA] * ca.cos(symbols[_PLANE]) / scale
        y = symbols[_THETA] * ca.sin(symbols[_PLANE]) / scale
        factors.append([x**a * y**(total - a) for total in range(degree + 1)
                        for a in range(total + 1)])
    elif _PLANE in symbols:
        # The plane alone (θ_0 fixed): harmonics, periodic as the plane is.
        plane = symbols[_PLANE]
        factors.append([1] + [f(k * plane) for k in range(1, degree + 1)
                              for f in (ca.cos, ca.sin)])
    for name in symbols:
        if name == _PLANE or (disc and name == _THETA):
            continue
        low, high, points = domain[name]
        t = (2 * symbols[name] - (low + high)) / (high - low)
        factors.append(_legendre(t, min(degree, points - 1, _MAX_OTHER_DEGREE)))
    basis = [1]
    for factor in factors:
        basis = [b * f for b in basis for f in factor]
    return ca.vertcat(*basis)


def _grid_points(dataset, fields) -> np.ndarray:
    """Every grid point as a row of field values [SI], in C order."""
    mesh = np.meshgrid(*[dataset[f].values for f in fields], indexing="ij")
    return np.column_stack([m.ravel() for m in mesh])


def _solved_values(dataset, outputs):
    """The grid's output values (points x outputs) and which points solved."""
    from .tables import STATUS_SOLVED

    values = np.column_stack([dataset[name].values.ravel() for name in outputs])
    solved = dataset["solver_status"].values.ravel() == STATUS_SOLVED
    return values, solved


def correction_model(dataset, method: str | None = None, degree: int | None = None,
                     name: str = "correction_model") -> ca.Function:
    """The correction model of a table: a CasADi Function of the grid's fields.

    Parameters
    ----------
    dataset : xarray.Dataset
        A table of :func:`~rvcomp.targeting.tables.correction_table`.
    method : {"harmonic", "bspline"}, optional
        Default ``"harmonic"``.
    degree : int, optional
        ``"harmonic"``: the total degree in (θ_0 cos ψ_0, θ_0 sin ψ_0) and the
        Legendre degree of the other axes (each at most its points - 1 and
        4). Default: the highest degree up to :data:`MAX_DEGREE` whose basis
        the solved grid points determine (full column rank).
    name : str
        The Function's name (the C symbol of its generated code).

    Returns
    -------
    casadi.Function
        One scalar input per grid field (grid order, SI; named as the field
        with ``_`` for ``.``, e.g. ``entry_angle_of_attack``), one scalar
        output per :func:`model_outputs` name (rad, m/s, m).

    Raises
    ------
    CaseError
        An unknown method, or too few solved points for the basis.
    """
    method = method or "harmonic"
    if method not in MODEL_METHODS:
        raise CaseError("method", method, f"must be one of {', '.join(MODEL_METHODS)}")
    fields = json.loads(dataset.attrs["grid_fields"])
    outputs = model_outputs(dataset)
    inputs = [ca.SX.sym(_symbol_name(f)) for f in fields]
    values, solved = _solved_values(dataset, outputs)
    if method == "bspline":
        expressions = _bspline(dataset, fields, values, solved, inputs)
    else:
        expressions = _harmonic_fit(dataset, fields, values, solved, inputs, degree)
    return ca.Function(name, inputs, expressions, [_symbol_name(f) for f in fields], outputs)


def _design(dataset, fields, solved, inputs, degree: int):
    """The basis (casadi) and its values at the solved grid points (points x functions)."""
    domain = {f: (float(dataset[f].values[0]), float(dataset[f].values[-1]),
                  len(dataset[f].values)) for f in fields}
    basis = _basis(dict(zip(fields, inputs, strict=True)), domain, degree)
    evaluate = ca.Function("basis", inputs, [basis])
    points = _grid_points(dataset, fields)[solved]
    return basis, np.asarray(evaluate.map(len(points))(*points.T), dtype=float).T


def _determined(design: np.ndarray) -> bool:
    return (design.shape[0] >= design.shape[1]
            and np.linalg.matrix_rank(design, tol=1e-10 * np.abs(design).max())
            == design.shape[1])


def harmonic_degree(dataset) -> int:
    """The default degree of the ``"harmonic"`` model of a table.

    The highest degree up to :data:`MAX_DEGREE` whose basis the table's
    solved points determine (the design matrix has full column rank), or 1.

    Parameters
    ----------
    dataset : xarray.Dataset
        A correction table.

    Returns
    -------
    int
    """
    fields = json.loads(dataset.attrs["grid_fields"])
    inputs = [ca.SX.sym(_symbol_name(f)) for f in fields]
    _, solved = _solved_values(dataset, model_outputs(dataset))
    for degree in range(MAX_DEGREE, 1, -1):
        if _determined(_design(dataset, fields, solved, inputs, degree)[1]):
            return degree
    return 1


def _harmonic_fit(dataset, fields, values, solved, inputs, degree) -> list:
    if degree is None:
        degree = harmonic_degree(dataset)
    basis, design = _design(dataset, fields, solved, inputs, int(degree))
    if not _determined(design):
        raise CaseError("degree", degree, f"the grid's {design.shape[0]} solved points do not "
                        f"determine the {design.shape[1]} functions of the basis; lower the "
                        "degree or add points")
    coefficients, *_ = np.linalg.lstsq(design, values[solved], rcond=None)
    return [ca.dot(ca.DM(coefficients[:, k]), basis) for k in range(values.shape[1])]


def _bspline(dataset, fields, values, solved, inputs) -> list:
    if not solved.all():
        raise CaseError("method", "bspline", "needs every grid point solved; use 'harmonic'")
    grid = [list(map(float, dataset[f].values)) for f in fields]
    # CasADi's interpolant wants the first axis fastest (Fortran order).
    shape = tuple(len(g) for g in grid)
    columns = [values[:, k].reshape(shape).ravel(order="F") for k in range(values.shape[1])]
    data = np.column_stack(columns).ravel()
    # Cubic where an axis has 4 points or more; lower where it has fewer.
    spline = ca.interpolant("table", "bspline", grid, data,
                            {"degree": [min(3, len(g) - 1) for g in grid]})
    out = spline(ca.vertcat(*inputs))
    return [out[k] for k in range(values.shape[1])]


@dataclass(frozen=True)
class ModelValidation:
    """The residual miss of a correction model at random points of its domain, by re-simulation.

    Attributes
    ----------
    samples : int
        Points drawn.
    max_residual_m, rms_residual_m, p95_residual_m : float
        Maximum, RMS and 95th percentile of the residual miss [m].
    max_fraction_of_uncompensated : float
        Largest residual / max(|uncompensated miss| at the point,
        :data:`MISS_FLOOR_FRACTION` x the largest |uncompensated miss| over
        the samples) [-].
    worst_point : dict
        The field values [SI] of the point with the largest fraction, its
        ``residual_m`` and ``uncompensated_miss_m``.
    points : ndarray, shape (samples, fields)
        The points drawn [SI].
    residuals, uncompensated : ndarray
        Residual miss and |uncompensated miss| per point [m].
    fields : tuple of str
        The grid's study fields, the columns of ``points``.
    """

    samples: int
    max_residual_m: float
    rms_residual_m: float
    p95_residual_m: float
    max_fraction_of_uncompensated: float
    worst_point: dict
    points: np.ndarray = field(repr=False)
    residuals: np.ndarray = field(repr=False)
    uncompensated: np.ndarray = field(repr=False)
    fields: tuple = ()

    def to_dict(self) -> dict:
        """``samples`` and the residual statistics, for JSON (SI)."""
        return {"samples": self.samples, "max_residual_m": self.max_residual_m,
                "rms_residual_m": self.rms_residual_m, "p95_residual_m": self.p95_residual_m,
                "max_fraction_of_uncompensated": self.max_fraction_of_uncompensated,
                "fraction_floor": f"misses below {MISS_FLOOR_FRACTION:g} of the largest are "
                                  "measured against the largest",
                "worst_point": self.worst_point}


def _draw_points(dataset, fields, samples: int, seed) -> np.ndarray:
    """Uniform points inside the grid's box, none on a grid point."""
    rng = np.random.default_rng(seed)
    lows = np.array([dataset[f].values[0] for f in fields], dtype=float)
    highs = np.array([dataset[f].values[-1] for f in fields], dtype=float)
    points = lows + (highs - lows) * rng.random((samples, len(fields)))
    for j, f in enumerate(fields):
        grid = np.asarray(dataset[f].values, dtype=float)
        # A draw within 1e-9 of the span of a grid value is moved off it (probability ~0).
        near = np.min(np.abs(points[:, j, None] - grid[None, :]), axis=1) < 1e-9 * (
            highs[j] - lows[j])
        points[near, j] += 1e-6 * (highs[j] - lows[j]) * np.where(
            points[near, j] < highs[j] - 1e-5 * (highs[j] - lows[j]), 1, -1)
    return points


def _point_residual(case, settings, correction: dict) -> tuple[float, float]:
    """Residual miss of a corrected misaligned entry and its uncompensated miss [m]."""
    from ..models.integration import call_cvodes
    from ..models.structure import model_structure
    from ..models.trajectory import (
        check_descent,
        impact_function,
        nominal_parameters,
        trajectory_parameters,
    )
    from ..simulation.trajectory import resolve_ground_frame
    from .compensation import corrected_parameters

    earth = resolve_ground_frame(case, settings.earth, settings.reference_integrator,
                                 impact_altitude=settings.impact_altitude,
                                 target=settings.target_geodetic)
    structure = model_structure(case, earth)
    p = trajectory_parameters(case, earth, impact_altitude=settings.impact_altitude)
    corrected = corrected_parameters(p, correction)
    reference = impact_function(structure, settings=settings.reference_integrator)
    what = f"validation of the correction model ({case.name})"
    out = call_cvodes(reference.map(3),
                      (np.column_stack([corrected, p, nominal_parameters(p)]),), what)
    check_descent(out, what)
    impacts = np.asarray(out[0], dtype=float)
    nominal = impacts[:, 2]
    if settings.target is not None:
        target = np.array(settings.target, dtype=float)
    elif settings.target_geodetic is not None:
        target = np.zeros(2)
    else:
        target = nominal
    return (float(np.hypot(*(impacts[:, 0] - target))),
            float(np.hypot(*(impacts[:, 1] - nominal))))


def validate_correction_model(case, model: ca.Function, dataset, samples: int = 200,
                              seed=0, settings=None) -> ModelValidation:
    """Measure a correction model's residual miss at random points of its domain.

    At each of ``samples`` points drawn uniformly in the grid's box (from
    ``seed``, off the grid points) the model's correction is added to the
    entry of the case with those field values; the corrected misaligned
    trajectory, the uncorrected one and the uncorrected one with θ_0 = 0 are
    integrated with the verification integrator (the settings'
    ``reference_integrator``, as :func:`~rvcomp.targeting.compensate`
    measures its residual), and the residual is the corrected impact's
    distance from the target.

    Parameters
    ----------
    case : Case
        The nominal case of the table.
    model : casadi.Function
        :func:`correction_model` of ``dataset``.
    dataset : xarray.Dataset
        The table (its grid's box is the domain).
    samples : int
        Points drawn, at least 1.
    seed : int or None
        Seed of numpy's generator.
    settings : TargetingSettings, optional
        Default: the case's ``[targeting]`` section (as for the table).

    Returns
    -------
    ModelValidation
    """
    from ..case.fields import apply_values
    from ..case.targeting import case_targeting_settings

    if samples < 1:
        raise CaseError("--validate", samples, "must be a number of points >= 1")
    settings = settings or case_targeting_settings(case)
    fields = json.loads(dataset.attrs["grid_fields"])
    points = _draw_points(dataset, fields, samples, seed)
    # One row per output, one column per point.
    outputs = np.vstack([np.asarray(v, dtype=float).ravel()
                         for v in model.map(samples)(*points.T)])
    residuals, uncompensated = np.empty(samples), np.empty(samples)
    for i, row in enumerate(points):
        point = apply_values(case, dict(zip(fields, row, strict=True)))
        correction = dict(zip(settings.variables, outputs[:len(settings.variables), i],
                              strict=True))
        residuals[i], uncompensated[i] = _point_residual(point, settings, correction)
    return _statistics(fields, points, residuals, uncompensated)


def _statistics(fields, points, residuals, uncompensated) -> ModelValidation:
    floor = MISS_FLOOR_FRACTION * float(np.max(uncompensated))
    fractions = residuals / np.maximum(uncompensated, floor if floor > 0 else math.inf)
    worst = int(np.argmax(fractions))
    return ModelValidation(
        samples=len(points), max_residual_m=float(np.max(residuals)),
        rms_residual_m=float(np.sqrt(np.mean(residuals**2))),
        p95_residual_m=float(np.percentile(residuals, 95)),
        max_fraction_of_uncompensated=float(fractions[worst]),
        worst_point={**{f: float(v) for f, v in zip(fields, points[worst], strict=True)},
                     "residual_m": float(residuals[worst]),
                     "uncompensated_miss_m": float(uncompensated[worst])},
        points=points, residuals=residuals, uncompensated=uncompensated, fields=tuple(fields))
