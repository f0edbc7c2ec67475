"""Sweeps: V̄, the deflection altitude and the ground miss against one or two case fields.

Each grid point is integrated exactly (the straight-path model of
:mod:`rvcomp.models.straight_path`, all points of a chunk in one batched
CVODES call, :mod:`rvcomp.studies.batch`), optionally with the 3-D
trajectory to impact, and set beside the paper's closed forms.
"""

from __future__ import annotations

import cmath
import math
import re
import warnings
from dataclasses import dataclass, field

import numpy as np

from .. import simulation, theory
from ..case import Case
from ..case.fields import STUDY_FIELDS, apply_values, resolve_field
from ..errors import CaseError
from ..models import straight_path
from ..models.parameters import atmosphere_kind, case_parameters
from ..results import ResultMixin
from ..simulation import cycles
from ..theory.ground_miss import idealised_case
from ..units import parse_quantity
from .batch import ground_misses, integrate_batch
from .runner import run_chunks
from .sampling import check_rows

__all__ = ["parse_sweep_parameter", "parse_quantity_range", "sweep_grid",
           "summarise_straight_path", "closed_form_summary", "CLOSED_FORM_COLUMNS",
           "StraightPathStudy", "warn_outside_theory", "sweep", "SweepResult"]

#: The closed-form columns of a sweep: NaN at a grid point without roll, where the
#: paper's theory (Eqs. 8-31, of a spinning vehicle) says nothing.
CLOSED_FORM_COLUMNS = ("eq23_m_s", "eq26_m_s", "K", "eq30_deflection_altitude_m",
                       "eq27_downrange_m", "eq27_crossrange_m", "closed_form_miss_downrange_m",
                       "closed_form_miss_crossrange_m", "closed_form_miss_magnitude_m")

#: Columns renamed from :func:`rvcomp.studies.batch.ground_misses`: the magnitudes say so.
_MAGNITUDE_COLUMNS = {"miss_m": "miss_magnitude_m",
                      "closed_form_miss_m": "closed_form_miss_magnitude_m"}


# --- sweep specifications ----------------------------------------------------------------


def _unit_from(low: str, high: str, kind: str) -> str:
    """``low`` with the unit written on ``high`` when ``low`` is a bare number."""
    try:
        float(low)
    except ValueError:
        return low
    unit = high.lstrip("+-0123456789.eE ")
    return f"{low} {unit}" if unit and kind != "dimensionless" else low


def _parse_part(whole: str, source: str, part: str, written: str, kind: str) -> float:
    """One end of a range [SI]; an error echoes the whole option as typed and names the end."""
    try:
        return parse_quantity(written, kind, source)
    except CaseError as exc:
        raise CaseError(source, whole, f"{part} {str(exc.value)!r}: {exc.allowed}") from None


def parse_sweep_parameter(text: str, source: str = "--param") -> tuple[str, np.ndarray]:
    """Parse ``NAME=START:STOP:N``, e.g. ``roll_rate=0.5 rev/s:4 rev/s:8``.

    The unit may be written once, on STOP (``roll_rate=0.5:4 rev/s:8``).

    Parameters
    ----------
    text : str
        The specification.
    source : str
        The option named in errors.

    Returns
    -------
    (str, ndarray)
        The dotted field and its N values [SI], evenly spaced.

    Raises
    ------
    CaseError
        Naming ``--param``, echoing ``text`` as typed and the bad part.
    """
    form = "must be NAME=START:STOP:N, e.g. roll_rate=1 rev/s:4 rev/s:7"
    if "=" not in text:
        raise CaseError(source, text, form)
    name, _, spec = text.partition("=")
    name = resolve_field(name.strip(), source)
    parts = spec.split(":")
    if len(parts) != 3:
        raise CaseError(source, text, form)
    start, stop, count = (p.strip() for p in parts)
    try:
        n = int(count)
    except ValueError:
        n = 0
    if n < 1:
        raise CaseError(source, text, "N must be a positive integer")
    kind = STUDY_FIELDS[name]
    lo = _parse_part(text, source, "START", _unit_from(start, stop, kind), kind)
    hi = _parse_part(text, source, "STOP", stop, kind)
    if n == 1 and lo != hi:
        raise CaseError(source, text, "with N = 1, START and STOP must be equal")
    return name, np.linspace(lo, hi, n)


def parse_quantity_range(text: str, kind: str, field: str) -> tuple[float, float]:
    """Parse ``LOW:HIGH`` with units, the unit possibly only on HIGH (``0.25:4 rev/s``).

    Parameters
    ----------
    text : str
        The range.
    kind : str
        Unit kind of both ends (:data:`rvcomp.units.KINDS`).
    field : str
        The option named in errors.

    Returns
    -------
    (float, float)
        [SI], low < high.

    Raises
    ------
    CaseError
        Naming ``field``.
    """
    parts = [part.strip() for part in str(text).split(":")]
    if len(parts) != 2 or not all(parts):
        raise CaseError(field, text, "must be LOW:HIGH, e.g. '0.25:4 rev/s'")
    low, high = parts
    lo = _parse_part(text, field, "LOW", _unit_from(low, high, kind), kind)
    hi = _parse_part(text, field, "HIGH", high, kind)
    if not lo < hi:
        raise CaseError(field, text, "LOW must be below HIGH")
    return lo, hi


def sweep_grid(parameters: dict):
    """The full grid of one or two swept fields, as a table (index ``point``).

    Parameters
    ----------
    parameters : dict
        ``{dotted field: values}`` [SI], one or two fields.

    Returns
    -------
    pandas.DataFrame
        One row per grid point, the first field varying slowest.

    Raises
    ------
    CaseError
        For no field or more than two.
    """
    import pandas as pd

    if not 1 <= len(parameters) <= 2:
        raise CaseError("--param", len(parameters), "sweep one or two parameters")
    names = list(parameters)
    mesh = np.meshgrid(*[np.asarray(parameters[n], dtype=float) for n in names], indexing="ij")
    return pd.DataFrame({n: m.ravel() for n, m in zip(names, mesh, strict=True)},
                        index=pd.RangeIndex(mesh[0].size, name="point"))


# --- the exact solution and the closed forms of one grid point ----------------------------


def summarise_straight_path(case: Case, states: np.ndarray) -> dict:
    """The dispersion summary of one straight-path solution (SI).

    Parameters
    ----------
    case : Case
        The grid point's case.
    states : ndarray
        Physical states of :mod:`rvcomp.models.straight_path` on the case's output grid,
        one column per output point.

    Returns
    -------
    dict
        ``v_bar_m_s``, ``w_bar_m_s`` (the net dispersion velocity, mean of V
        over all complete cycles, as :func:`rvcomp.simulate` defines it),
        ``cycles``, ``deflection_altitude_m`` (exact quarter-cycle altitude).
    """
    altitude = cycles.output_altitudes(case)
    time_, v, w = (states[straight_path.state_index(case.simulation.formulation, name)]
                   for name in ("time", "v", "w"))
    psi = cycles.precession_angle(states, case.simulation.formulation,
                                  case.entry.misalignment_orientation)
    complete = cycles.precession_cycles(time_, altitude, psi, v, w)
    dispersion = cycles.net_dispersion_velocity(complete, v, w)
    return {"v_bar_m_s": dispersion.real, "w_bar_m_s": dispersion.imag,
            "cycles": len(complete),
            "deflection_altitude_m": cycles.turn_altitude(altitude, psi)}


def closed_form_summary(case: Case) -> dict:
    """The closed forms beside the exact solution: Eqs. 23, 26, 21, 30 and 27.

    Parameters
    ----------
    case : Case
        The grid point's case.

    Returns
    -------
    dict
        ``eq23_m_s`` (V̄− of Eq. 23, signed [m/s]), ``eq26_m_s`` [m/s], ``K``
        (Eq. 21 with the scale height H fitted over the deflection band,
        :func:`rvcomp.theory.case_deflection_band`),
        ``eq30_deflection_altitude_m`` (h_1 of Eq. 30 with that H and ρ_0 at
        the entry altitude [m]), and the ground miss of Eq. 27 in the
        ground frame of ``docs/frames.md``, ``eq27_downrange_m`` and
        ``eq27_crossrange_m`` [m]: the physical deflection i V̄− e^{iψ_0}
        (turned into the misalignment plane ψ_0) through
        :func:`rvcomp.theory.cross_range`, its horizontal part as the
        crossrange (positive to the right), its vertical part 1/sin γ times
        longer as the downrange (positive long): −18.43 m crossrange for the
        paper's case, as ``rvcomp compensate`` prints it. Every value is NaN
        without roll, which is outside the paper's theory (and has no quarter
        cycle).
    """
    e = case.entry
    if e.roll_rate == 0:
        return {name: math.nan for name in CLOSED_FORM_COLUMNS[:6]}
    band = theory.case_deflection_band(case)
    eq23 = theory.case_dispersion_velocity_eq23(case)
    h1 = theory.case_deflection_altitude(case, scale_height=band["scale_height_m"])
    # Eq. 1's V is the physical transverse velocity turned by -90 deg: i V is the physical one.
    deflection = complex(theory.cross_range(1j * eq23 * cmath.exp(1j * e.misalignment_orientation),
                                            h1, e.speed, e.flight_path_angle))
    return {
        "eq23_m_s": eq23,
        "eq26_m_s": theory.case_dispersion_velocity_eq26(case),
        "K": band["K"],
        "eq30_deflection_altitude_m": h1,
        "eq27_downrange_m": deflection.real / math.sin(e.flight_path_angle),
        "eq27_crossrange_m": deflection.imag,
    }


# --- the range of the paper's theory -------------------------------------------------------

#: Grid points checked one by one for :func:`warn_outside_theory`; a larger grid is
#: checked at its extremes and corners only (the check costs about 2 ms a point).
_WARNED_POINTS = 2000


def _kind_of_warning(message: str) -> str:
    """A warning's text without its numbers: one kind of approximation left."""
    return re.sub(r"[-+]?\d[\d.]*(e[-+]?\d+)?", "#", message)


def warn_outside_theory(points, study: str, stacklevel: int = 3) -> None:
    """The physics warnings of :func:`rvcomp.simulate` for the points of a study, once each.

    :func:`rvcomp.simulation.warn_on_approximations` is evaluated for every
    point; each distinct warning (the same assumption left, whatever the
    numbers) is issued once, naming the study, the first points that leave the
    assumption (by their swept values) and how many do.

    Parameters
    ----------
    points : iterable of (str, Case)
        A description of each point (its swept values, in the case's units)
        and its case.
    study : str
        The study's name in the warnings, e.g. ``"sweep"``.
    stacklevel : int
        As :func:`warnings.warn`'s, counted from this function's caller's caller:
        the default names the line that called the study.

    Warns
    -----
    PhysicsWarning
        One per kind of approximation left.
    """
    found: dict = {}
    total = 0
    for label, point in points:
        total += 1
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            simulation.warn_on_approximations(point)
        for w in caught:
            entry = found.setdefault(_kind_of_warning(str(w.message)), [w, []])
            entry[1].append(label)
    for w, labels in found.values():
        shown = "; ".join(labels[:3]) + ("; ..." if len(labels) > 3 else "")
        count = f", {len(labels)} of {total} points" if total > 1 else ""
        warnings.warn(f"{study} at {shown}{count}: {w.message}", w.category,
                      stacklevel=stacklevel)


def _grid_points(case: Case, grid, names):
    """(label, case) of the grid's points; a large grid's extremes and corners only."""
    from ..display import display_units
    from ..reports.studies import format_field_value

    units = display_units(case, "case")
    rows = grid
    if len(grid) > _WARNED_POINTS:
        positions = {0, len(grid) - 1}
        for name in names:
            positions |= {int(grid[name].to_numpy().argmin()), int(grid[name].to_numpy().argmax())}
        rows = grid.iloc[sorted(positions)]
    for row in rows.to_dict("records"):
        label = ", ".join(f"{n} = {format_field_value(n, row[n], units)}" for n in names)
        yield label, apply_values(case, row)


# --- the study of a chunk of grid points --------------------------------------------------


@dataclass(frozen=True)
class StraightPathStudy:
    """Evaluates rows of study fields with the straight-path model, one batched call a chunk.

    Calling it with a table of study fields (one row per variation) integrates
    every row with one ``Function.map`` call of the cached CVODES integrator
    of :mod:`rvcomp.models.straight_path` and returns, per row, the exact net
    dispersion velocity and deflection altitude beside their closed forms
    (:func:`closed_form_summary`).
    Instances are plain data, so they can be sent to worker processes and
    Dask workers, which build (and cache) the integrator themselves.

    Parameters
    ----------
    case : Case
        The nominal case; rows override its fields.
    miss : bool
        Also the ground miss of each row with the 3-D trajectory of
        :mod:`rvcomp.models.trajectory` (misaligned impact minus θ_0 = 0 impact, one
        mapped call of its miss function), beside the closed form of Eq. 27
        with the h_1 of Eq. 30 (:func:`rvcomp.theory.ground_miss.closed_form_miss`).
    """

    case: Case
    miss: bool = False

    @property
    def label(self) -> str:
        """Short name of the study kind, ``"straight-path"``."""
        return "straight-path"

    def fingerprint(self) -> str:
        """Text that identifies what the study computes (the case and ``miss``).

        Part of :func:`rvcomp.studies.runner.study_fingerprint`, so that
        resumed chunks come from the same study.
        """
        # "v2": the signed Eq. 27 components and the *_magnitude_m columns.
        return f"straight-path:v2:{self.case!r}:miss={self.miss}"

    def __call__(self, inputs, threads: int = 1):
        """The table of a chunk: ``inputs`` with the exact and closed-form columns beside them.

        Parameters
        ----------
        inputs : pandas.DataFrame
            One row per variation, columns the study fields [SI].
        threads : int
            CasADi threads of the mapped calls.

        Returns
        -------
        pandas.DataFrame
            ``inputs`` then the columns of :func:`sweep`, same index.

        Raises
        ------
        SolverError
            Naming the first row whose integration fails.
        """
        import pandas as pd

        full = [apply_values(self.case, row) for row in inputs.to_dict("records")]
        # The straight path and the closed form take constant coefficients: a case's Mach
        # tables at its deflection altitude; the 3-D misses fly the tables and wind themselves.
        cases = [idealised_case(c) for c in full]
        for c in cases:
            simulation.check_tractable(c)
        states = self._states(cases, threads, inputs.index)
        rows = []
        for c, X in zip(cases, np.moveaxis(states, 1, 0), strict=True):
            summary = summarise_straight_path(c, X)
            summary["dispersion_speed_m_s"] = math.hypot(summary["v_bar_m_s"],
                                                         summary["w_bar_m_s"])
            # Eq. 23 is V-bar of the plane psi0 = 0 and turns with the plane: compare it with
            # the exact V-bar turned back by psi0.
            summary["v_bar_in_plane_m_s"] = (complex(summary["v_bar_m_s"], summary["w_bar_m_s"])
                                             * cmath.exp(-1j * c.entry.misalignment_orientation)
                                             ).real
            summary.update(closed_form_summary(c))
            rows.append(summary)
        table = pd.DataFrame(rows, index=inputs.index)
        if self.miss:
            misses = ground_misses(full, threads, inputs.index).rename(columns=_MAGNITUDE_COLUMNS)
            no_roll = np.array([c.entry.roll_rate == 0 for c in full])
            closed = [c for c in misses.columns if c.startswith("closed_form_")]
            misses.loc[no_roll, closed] = math.nan
            table = pd.concat([table, misses], axis=1)
        return pd.concat([inputs, table], axis=1)

    def _states(self, cases, threads: int, labels) -> np.ndarray:
        """Physical states of every case, shape (n_states, n_cases, n_outputs)."""
        opts = self.case.simulation
        kind = atmosphere_kind(self.case.atmosphere)
        integrator = straight_path.straight_path_integrator(
            opts.formulation, kind, opts.output_points, opts.rtol, opts.atol, opts.max_steps)
        scale = straight_path.straight_path_model(opts.formulation, kind).state_scale
        x0 = np.column_stack([simulation.initial_state(c, opts.formulation) / scale
                              for c in cases])
        params = np.column_stack([case_parameters(c) for c in cases])
        states = integrate_batch(integrator, x0, params, threads, labels,
                                 "straight-path study")
        return states * scale[:, None, None]


def sweep(case: Case, parameters: dict, *, miss: bool = True, out=None, workers: int = 1,
          threads: int = 1, client=None, chunk_size: int | None = None, progress: bool = True,
          mp_context=None, force: bool = False, notify=None):
    """V̄ and the deflection altitude against one or two fields, exact beside closed form.

    Parameters
    ----------
    case : Case
        The nominal case.
    parameters : dict
        ``{field: values}`` [SI] for one or two study fields (see
        :data:`rvcomp.case.fields.STUDY_FIELDS`; the section may be omitted),
        e.g. ``{"roll_rate": np.linspace(2, 25, 6)}``. Two fields give their grid.
    miss : bool
        Also the ground miss of the 3-D trajectory to impact.
    out, workers, threads, client, chunk_size, progress, mp_context, force, notify
        See :func:`rvcomp.studies.runner.run_study`; a rerun of the same sweep
        with ``out`` finds it complete and reads it back.

    Returns
    -------
    pandas.DataFrame
        Index ``point``; the swept fields, then ``v_bar_m_s``, ``w_bar_m_s``,
        ``dispersion_speed_m_s`` (exact net dispersion velocity, the mean of V
        over all complete precession cycles, and its magnitude),
        ``v_bar_in_plane_m_s`` (Re V̄ e^{−iψ_0}: V̄ turned back by the
        misalignment plane, what Eqs. 23 and 26 give for any ψ_0), ``cycles``,
        ``deflection_altitude_m`` (exact: the lift vector's first quarter
        cycle), and the closed forms of :func:`closed_form_summary`
        (``eq23_m_s``, ``eq26_m_s``, ``K``, ``eq30_deflection_altitude_m``,
        ``eq27_downrange_m``, ``eq27_crossrange_m``; NaN without roll); with
        ``miss``, the signed ``miss_downrange_m`` (+ long) and
        ``miss_crossrange_m`` (+ to the right) and their magnitude
        ``miss_magnitude_m`` (3-D trajectory to impact) and, for zero-coning
        entries, the closed form ``closed_form_miss_downrange_m``,
        ``closed_form_miss_crossrange_m`` and ``closed_form_miss_magnitude_m``
        (:func:`rvcomp.studies.batch.ground_misses`; NaN without roll). Every
        signed component follows ``docs/frames.md``, as ``rvcomp compensate``
        prints it; :class:`SweepResult` holds the table with its case for
        ``summary()``.

    Warns
    -----
    PhysicsWarning
        Once per assumption of the paper's theory that grid points leave (no
        roll, not hypersonic, K far outside the paper's range, ...), naming
        the swept values: :func:`warn_outside_theory`.
    """
    resolved = {resolve_field(name, "--param"): values for name, values in parameters.items()}
    grid = sweep_grid(resolved)
    check_rows(case, grid, "--param")
    warn_outside_theory(_grid_points(case, grid, list(resolved)), "sweep")
    return run_chunks(StraightPathStudy(case, miss), grid, chunk_size=chunk_size, workers=workers,
                      threads=threads, client=client, out=out, progress=progress, label="sweep",
                      command="sweep", force=force, mp_context=mp_context, notify=notify)


@dataclass(repr=False)
class SweepResult(ResultMixin):
    """A sweep's table with the case and the swept fields (SI).

    Attributes
    ----------
    case : Case
        The nominal case.
    parameters : list of str
        The swept study fields, in order (the first varies slowest).
    table : pandas.DataFrame
        :func:`sweep`'s table; its columns are documented there.
    """

    case: Case
    parameters: list
    table: object = field(repr=False)

    _repr_fields = ("parameters", "points")

    @property
    def points(self) -> int:
        """Number of grid points."""
        return len(self.table)

    def __repr__(self) -> str:
        return (f"SweepResult(case={self.case.name!r}, parameters={self.parameters!r}, "
                f"points={self.points}, columns={len(self.table.columns)})")

    def _report(self, units) -> str:
        from ..reports.studies import sweep_report

        return sweep_report(self, units)

    def to_dataframe(self):
        """The table (SI, units in the column names), index ``point``."""
        return self.table

    def to_dict(self) -> dict:
        """What ``rvcomp sweep --json`` prints (SI): ``case``, ``parameters``, ``rows``."""
        return {"case": self.case.name, "parameters": list(self.parameters),
                "rows": self.table.reset_index().to_dict("records")}
