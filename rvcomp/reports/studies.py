"""The text reports of the studies: the Monte Carlo, the sweep and the roll-rate trade.

``rvcomp montecarlo``, ``rvcomp sweep`` and ``rvcomp trade`` print these, and
so do the results' ``summary(units)``. Every number is formatted through
:mod:`rvcomp.display` in one unit system (``--units``): a study field by its
role (:func:`field_role`, an entry altitude in kft or km, a static margin in ft
or m), the misses as signed components (downrange + long, crossrange + to the
right, ``docs/frames.md``) beside their magnitudes, labelled ``|miss|``.

Without roll the paper's closed forms (K, h1, Eqs. 23, 26, 27, 30) say
nothing: their cells read ``n/a`` and a line says why (:data:`NO_ROLL`).
"""

from __future__ import annotations

import math

from ..display import ROLES, axis_orientation_deg, format_number, format_quantity, format_table

__all__ = ["NO_ROLL", "field_role", "field_unit", "field_to_display", "format_field_value",
           "monte_carlo_report", "unconverged_warning", "sweep_report", "trade_report"]

#: What a closed form's cell says for a vehicle without roll.
NO_ROLL = "n/a (no roll)"

_NOT_AVAILABLE = "n/a"


# --- study fields -------------------------------------------------------------------------


def field_role(name: str) -> str | None:
    """The display role (:data:`rvcomp.display.ROLES`) of study field ``name``, or None.

    An altitude is an ``altitude`` (kft or km), another length a ``length``
    (ft or m), a speed a ``speed`` (kft/s or km/s); None for a dimensionless
    field (a scale factor, a coefficient).

    Parameters
    ----------
    name : str
        A key of :data:`rvcomp.case.fields.STUDY_FIELDS`.
    """
    from ..case.fields import STUDY_FIELDS

    kind = STUDY_FIELDS[name]
    if kind == "length" and name.endswith("altitude"):
        return "altitude"
    return kind if kind in ROLES else None


def field_unit(name: str, units) -> str:
    """The unit study field ``name`` is shown in, ``""`` when dimensionless.

    Parameters
    ----------
    name : str
        A key of :data:`rvcomp.case.fields.STUDY_FIELDS`.
    units : rvcomp.display.DisplayUnits
        The unit system.
    """
    role = field_role(name)
    return units.unit(role) if role else ""


def field_to_display(name: str, values, units):
    """Values [SI] of study field ``name`` in its display unit (floats or arrays).

    Parameters
    ----------
    name : str
        A key of :data:`rvcomp.case.fields.STUDY_FIELDS`.
    values : float or numpy.ndarray
        [SI].
    units : rvcomp.display.DisplayUnits
        The unit system.
    """
    role = field_role(name)
    return units.convert(values, role) if role else values


def format_field_value(name: str, value: float, units, digits: int = 4) -> str:
    """One value of study field ``name`` with its unit, e.g. ``"2 rev/s"``, ``"0.2 ft"``.

    Parameters
    ----------
    name : str
        A key of :data:`rvcomp.case.fields.STUDY_FIELDS`.
    value : float
        [SI].
    units : rvcomp.display.DisplayUnits
        The unit system.
    digits : int
        Significant digits.
    """
    role = field_role(name)
    if role is None:
        return format_number(float(value), digits)
    return format_quantity(float(value), role, units, digits=digits)


def _short(name: str) -> str:
    return name.split(".", 1)[1]


def _cell(value, role: str, units, *, signed: bool = False, digits: int = 4) -> str:
    """A table cell: the number in the role's display unit (named in the header)."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "nan"
    return format_quantity(float(value), role, units, digits=digits, signed=signed,
                           autoscale=False).rsplit(" ", 1)[0]


def _units_row(header: list, roles: list, units) -> list:
    return [f"[{units.unit(role)}]" if role else "" for role in roles][:len(header)]


# --- the Monte Carlo ---------------------------------------------------------------------

#: The impact sets of a Monte Carlo and their names in the report.
_IMPACT_NAMES = {"uncompensated": "no compensation",
                 "compensated": "compensated (known theta0, plane)",
                 "fixed": "fixed (nominal theta0, plane)"}


def _describe_distribution(distribution, units) -> str:
    def shown(name, value):
        if name == "sigma":   # the log-normal sigma is dimensionless
            return f"{name} = {format_number(value)}"
        return f"{name} = {format_field_value(distribution.field, value, units)}"

    params = ", ".join(shown(k, v) for k, v in distribution.parameters.items())
    return f"{distribution.field}: {distribution.kind}({params})"


def _uncertainty_of(result):
    uncertainty = getattr(result, "uncertainty", None)
    if uncertainty is None:
        uncertainty = result.study.case.sections.get("uncertainty")
    return uncertainty


def monte_carlo_report(result, units) -> str:
    """What ``rvcomp montecarlo`` prints: the distributions, then CEP, mean miss and ellipse.

    Parameters
    ----------
    result : rvcomp.studies.MonteCarloResult
        The study; its ``uncertainty`` (else the case's ``[uncertainty]``
        section) gives the distributions listed.
    units : rvcomp.display.DisplayUnits
        The unit system of every number.

    Returns
    -------
    str
        The misses relative to the target, signed (downrange + long,
        crossrange + to the right), the ellipse's major axis from downrange
        toward crossrange in (-90, 90] deg.
    """
    case = result.study.case
    how = ("read from the complete table" if result.run.was_complete
           else f"to impact in {result.wall_time:.2f} s")
    target = result.study.target
    lines = [f"rvcomp montecarlo: {case.name}, {result.samples} samples (seed {result.seed}) "
             f"{how}"]
    uncertainty = _uncertainty_of(result)
    if uncertainty is not None:
        lines += [f"  {_describe_distribution(u, units)}" for u in uncertainty.distributions]
    lines += [f"  target: downrange {format_quantity(target[0], 'length', units)}, crossrange "
              f"{format_quantity(target[1], 'length', units, signed=True)} "
              f"({result.study.earth.model} Earth)", ""]
    header = ["", "CEP", "mean miss down", "mean miss cross", "50% ellipse semi-major",
              "semi-minor",
              "angle"]
    roles = [None, "length", "length", "length", "length", "length", "angle"]
    rows = [_units_row(header, roles, units)]
    for key, name in _IMPACT_NAMES.items():
        s = result.statistics(key)
        e = s["ellipse"]
        angle = e["angle_rad"]
        rows.append([name, _cell(s["cep_m"], "length", units),
                     _cell(s["mean_miss_m"]["downrange"], "length", units, signed=True),
                     _cell(s["mean_miss_m"]["crossrange"], "length", units, signed=True),
                     _cell(e["semi_axes_m"][0], "length", units),
                     _cell(e["semi_axes_m"][1], "length", units),
                     "nan" if not math.isfinite(angle)
                     else format_number(axis_orientation_deg(angle), 4)])
    table = format_table(header, rows).splitlines()
    # The first column (the impact sets' names) reads better left-aligned.
    width = max(len(name) for name in _IMPACT_NAMES.values())
    lines += [_left_align_first(line, width) for line in table]
    lines.append("  miss: impact minus target, downrange + long, crossrange + to the right; "
                 "ellipse angle: its major axis from downrange toward crossrange")
    convergence = result.convergence()
    lines.append("  largest aim residual of the deterministic compensation: "
                 + format_quantity(convergence["largest_residual_m"], "length", units, digits=3))
    if convergence["unconverged"]:
        compensated = result.statistics("compensated")["samples"]
        lines.append(f"  compensation not converged (aim residual above "
                     f"{format_quantity(result.max_residual, 'length', units, digits=3)}) for "
                     f"{convergence['unconverged']} of {result.samples} samples: left out of "
                     f"the compensated statistics ({compensated} samples)")
    return "\n".join(lines)


def _left_align_first(line: str, width: int) -> str:
    """Move a right-aligned first cell of a format_table line to the left of its column."""
    indent, body = line[:2], line[2:]
    first, rest = body[:width], body[width:]
    return indent + first.strip().ljust(width) + rest


def unconverged_warning(result, units) -> str | None:
    """The warning printed when some samples' compensation did not converge, else None.

    Parameters
    ----------
    result : rvcomp.studies.MonteCarloResult
        The study.
    units : rvcomp.display.DisplayUnits
        The unit system of the residuals.

    Returns
    -------
    str or None
    """
    c = result.convergence()
    if not c["unconverged"]:
        return None
    return (f"the compensation did not converge for {c['unconverged']} of {result.samples} "
            f"samples (aim residual above --max-residual "
            f"{format_quantity(c['max_residual_m'], 'length', units, digits=3)}; largest "
            f"{format_quantity(c['largest_residual_m'], 'length', units, digits=3)}): their "
            "compensated impacts are left out of the compensated statistics")


# --- the sweep -----------------------------------------------------------------------------

#: The sweep's columns after the swept fields: (title, table column, role, signed, closed form).
_SWEEP_COLUMNS = (
    ("V-bar", "v_bar_in_plane_m_s", "velocity", True, False),
    ("Eq. 23", "eq23_m_s", "velocity", True, True),
    ("Eq. 26", "eq26_m_s", "velocity", True, True),
    ("h1", "deflection_altitude_m", "altitude", False, False),
    ("Eq. 30", "eq30_deflection_altitude_m", "altitude", False, True),
    ("miss down", "miss_downrange_m", "length", True, False),
    ("miss cross", "miss_crossrange_m", "length", True, False),
    ("|miss|", "miss_magnitude_m", "length", False, False),
    ("Eq. 27 down", "eq27_downrange_m", "length", True, True),
    ("Eq. 27 cross", "eq27_crossrange_m", "length", True, True),
    ("|Eq. 27|", "eq27_magnitude", "length", False, True),
)


def sweep_report(result, units) -> str:
    """What ``rvcomp sweep`` prints: one aligned row per grid point, exact beside closed form.

    Parameters
    ----------
    result : rvcomp.studies.sweep.SweepResult
        The sweep: its case, swept fields and table.
    units : rvcomp.display.DisplayUnits
        The unit system of every number (the swept values too).

    Returns
    -------
    str
        The misses as signed components (downrange + long, crossrange + to
        the right, as ``rvcomp compensate`` prints them) and their magnitudes
        ``|miss|``; ``n/a`` for the closed forms of a point without roll.
    """
    table = result.table.copy()
    names = list(result.parameters)
    if "eq27_crossrange_m" in table:
        table["eq27_magnitude"] = [math.hypot(d, c) for d, c in
                                   zip(table["eq27_downrange_m"], table["eq27_crossrange_m"],
                                       strict=True)]
    columns = [c for c in _SWEEP_COLUMNS if c[1] in table.columns]
    if "miss_magnitude_m" not in table.columns:
        columns = [c for c in columns if c[0] != "|Eq. 27|"]
    header = [_short(n) for n in names] + [c[0] for c in columns]
    rows = [[""] * len(names) + [f"[{units.unit(c[2])}]" for c in columns]]
    no_roll = no_cycle = 0
    for _, row in table.iterrows():
        rolls = _rolls(result.case, names, row)
        cycles = row.get("cycles", 1) > 0
        no_roll += not rolls
        no_cycle += not cycles
        cells = [format_field_value(n, row[n], units) for n in names]
        for title, column, role, signed, closed in columns:
            if ((closed or title == "h1") and not rolls) or (title == "V-bar" and not cycles):
                cells.append(_NOT_AVAILABLE)
            else:
                cells.append(_cell(row[column], role, units, signed=signed))
        rows.append(cells)
    lines = [f"rvcomp sweep: {result.case.name}, {len(table)} points", "",
             format_table(header, rows), "",
             "  V-bar: exact mean of V (Eq. 1) over complete precession cycles, turned back by "
             "the misalignment plane psi0 (Re V-bar e^(-i psi0)) as Eqs. 23 and 26 are; h1: "
             "exact altitude of the first quarter cycle"]
    if "miss_magnitude_m" in table.columns:
        lines.append("  miss: 3-D trajectory to impact, downrange + long, crossrange + to the "
                     "right (docs/frames.md); |miss|: its magnitude")
    else:
        lines.append("  Eq. 27: the closed-form ground miss, downrange + long, crossrange + to "
                     "the right (docs/frames.md)")
    if no_cycle:
        lines.append(f"  V-bar n/a: no complete precession cycle at {no_cycle} of "
                     f"{len(table)} points, so no mean over cycles")
    if no_roll:
        lines.append(f"  {NO_ROLL}: at {no_roll} of {len(table)} points the roll rate is 0, "
                     "outside the paper's theory of a spinning vehicle; K, h1 and Eqs. 23, 26, "
                     "27, 30 are not meaningful there")
    return "\n".join(lines)


def _rolls(case, names, row) -> bool:
    """Whether the grid point ``row`` spins (its roll rate, swept or the case's, is not 0)."""
    if "entry.roll_rate" in names:
        return row["entry.roll_rate"] != 0
    return case.entry.roll_rate != 0


# --- the roll-rate trade -------------------------------------------------------------------


def trade_report(result, units) -> str:
    """What ``rvcomp trade`` prints: the sweep of roll rates, then both optima.

    Parameters
    ----------
    result : rvcomp.studies.trade.TradeResult
        The trade.
    units : rvcomp.display.DisplayUnits
        The unit system: the dispersion velocities in ft/s or m/s, a in ft or
        m, b in ft/s² or m/s², the window in kft or km; roll rates in rev/s.

    Returns
    -------
    str
    """
    name = result.case.name if result.case is not None else "case"
    window = result.window
    lines = [
        f"rvcomp trade: {name}, theta0 = {format_quantity(result.theta0, 'angle', units)}, "
        f"trim = {format_quantity(result.trim_angle, 'angle', units)}, dispersion "
        f"velocities over {format_quantity(window.low, 'altitude', units)} to "
        f"{format_quantity(window.high, 'altitude', units)}",
        ""]
    header = ["p", "misalignment", "Eq. 26", "trim", "b/p", "RSS"]
    roles = ["angular_rate"] + ["velocity"] * 5
    rows = [[f"[{units.unit(role)}]" for role in roles]]
    for p, row in result.sweep.iterrows():
        rows.append([_cell(p, "angular_rate", units),
                     *[_cell(row[c], "velocity", units) for c in
                       ("misalignment_m_s", "eq26_m_s", "trim_m_s")],
                     _cell(result.b / p, "velocity", units),
                     _cell(row["rss_m_s"], "velocity", units)])
    lines.append(format_table(header, rows))
    solver = result.solver

    def rate(value):
        return format_quantity(value, "angular_rate", units)

    def speed(value):
        return format_quantity(value, "velocity", units)

    simulated = (f"simulated there: {speed(result.rss_at_analytic)}"
                 if math.isfinite(result.rss_at_analytic) else "outside the bounds, not simulated")

    lines += [
        "",
        f"  NLP optimum (IPOPT, {solver['status']}, {solver['iterations']} iterations, "
        f"{solver['wall_s']:.2f} s): p* = {rate(result.roll_rate)}, RSS {speed(result.rss)}",
        f"  analytic a p + b/p (a = |Eq. 26|/p = {format_quantity(result.a, 'length', units)}, "
        f"b = {format_quantity(result.b, 'acceleration', units).replace('**2', '²')}): "
        f"p* = sqrt(b/a) = "
        f"{rate(result.analytic_roll_rate)}, RSS sqrt(2ab) = {speed(result.analytic_rss)} "
        f"({simulated})",
        f"  a, b fitted to the simulated sweep: p* = {rate(result.fitted_roll_rate)}",
    ]
    return "\n".join(lines)
