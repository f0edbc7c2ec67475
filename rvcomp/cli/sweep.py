"""``rvcomp sweep``: V̄, miss and deflection altitude against one or two parameters."""

from __future__ import annotations

import math

from ..units import FOOT, KILOFOOT, KINDS, convert
from ._common import (
    HelpFormatter,
    add_case_argument,
    add_force_argument,
    case_from_args,
    check_outputs,
    emit_json,
    notice,
    report_written,
    save_plot,
)

__all__ = ["EXAMPLES", "DISPLAY_UNITS", "register", "summary_text", "run"]

EXAMPLES = """\
examples:
  rvcomp sweep --param "roll_rate=0.5:4 rev/s:8"                  # one parameter
  rvcomp sweep --param "roll_rate=1:4 rev/s:4" --param "angle_of_attack=5:20 deg:4"
  rvcomp sweep my_case.toml --param "static_margin=0.1:0.4 ft:7" --plot sweep.png --out sweep.csv
  rvcomp sweep --param "misalignment_orientation=0:315 deg:8" --json

NAME is a case field (roll_rate or entry.roll_rate, static_margin, density_scale, ...);
START and STOP carry units (the unit may be written once, on STOP).
"""

#: Display units of the swept fields by kind.
DISPLAY_UNITS = {"angle": "deg", "angular_rate": "rev/s", "length": "ft", "speed": "ft/s",
                 "mass": "slug", "inertia": "slug*ft**2", "area": "ft**2"}


def register(subparsers) -> None:
    """Add the ``sweep`` sub-command to the ``rvcomp`` parser.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``ArgumentParser.add_subparsers`` returned.
    """
    parser = subparsers.add_parser(
        "sweep", help="V-bar, ground miss and deflection altitude against one or two parameters",
        description=(
            "Sweep one or two case fields over a grid and report, for each point, the exact "
            "net dispersion velocity (the straight-path model integrated by CVODES, all points "
            "batched with CasADi Function.map), the ground miss (3-D trajectory to impact) and "
            "the altitude of trajectory deflection, each beside its closed form (Eqs. 23 and "
            "26, Eq. 27 with Eq. 30, Eq. 30)."),
        epilog=EXAMPLES, formatter_class=HelpFormatter)
    add_case_argument(parser)
    parser.add_argument("--param", action="append", required=True, metavar="NAME=START:STOP:N",
                        help="a swept field; give it twice for a two-parameter grid")
    parser.add_argument("--no-miss", action="store_true",
                        help="skip the ground miss (the 3-D trajectories to impact)")
    parser.add_argument("--workers", type=int, default=1, metavar="W",
                        help="local worker processes")
    parser.add_argument("--out", metavar="FILE",
                        help="write the table (.csv, or .parquet: a dataset folder; needs "
                             "pyarrow); a rerun of the same sweep finds it complete")
    parser.add_argument("--plot", metavar="FILE",
                        help="draw the results against the first parameter (.png, .pdf, .svg, "
                             ".jpg, ...: the extension's format)")
    add_force_argument(parser)
    parser.add_argument("--json", action="store_true", help="print the table as JSON (SI)")
    parser.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    parser.set_defaults(func=run)


def _display(name: str, value: float) -> str:
    from ..case.fields import STUDY_FIELDS

    kind = STUDY_FIELDS[name]
    unit = DISPLAY_UNITS.get(kind)
    if unit is None:
        return f"{value:.5g}"
    return f"{convert(value, KINDS[kind][0], unit):.5g} {unit}"


def summary_text(case, table, names) -> str:
    """The readable table: the swept fields in readable units, V-bar in ft/s, h1 in kft, miss in m.

    Parameters
    ----------
    case : Case
        The nominal case.
    table : pandas.DataFrame
        :func:`rvcomp.studies.sweep`'s table (SI).
    names : list of str
        The swept study fields, in order.

    Returns
    -------
    str
        The lines printed by ``rvcomp sweep``.
    """
    has_miss = "miss_m" in table.columns
    header = "".join(f"{n.split('.', 1)[1]:>22}" for n in names) + (
        f"{'V-bar [ft/s]':>14}{'Eq. 23':>9}{'Eq. 26':>9}{'h1 [kft]':>10}{'Eq. 30':>9}")
    if has_miss:
        header += f"{'miss [m]':>10}{'Eq. 27':>9}"
    lines = [f"rvcomp sweep: {case.name}, {len(table)} points", "", header]
    for _, row in table.iterrows():
        line = "".join(f"{_display(n, row[n]):>22}" for n in names)
        h1 = row["deflection_altitude_m"]
        line += (f"{row['v_bar_m_s'] / FOOT:>14.4g}{row['eq23_m_s'] / FOOT:>9.4g}"
                 f"{row['eq26_m_s'] / FOOT:>9.4g}"
                 f"{(h1 / KILOFOOT if math.isfinite(h1) else float('nan')):>10.4g}"
                 f"{row['eq30_deflection_altitude_m'] / KILOFOOT:>9.4g}")
        if has_miss:
            closed = row.get("closed_form_miss_m", float("nan"))
            line += f"{row['miss_m']:>10.4g}{closed:>9.4g}"
        lines.append(line)
    lines += ["", "  V-bar: exact mean of v over complete precession cycles; h1: exact altitude "
                  "of the first quarter cycle; miss: 3-D trajectory to impact"]
    return "\n".join(lines)


def run(args) -> int:
    """Run ``rvcomp sweep``: evaluate the grid; print the table or JSON (SI).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.

    Returns
    -------
    int
        Exit status 0 (bad input raises :class:`~rvcomp.errors.CaseError`, exit 2;
        a failed integration :class:`~rvcomp.errors.SolverError`, exit 1).
    """
    from .. import studies
    from ..case.fields import STUDY_FIELDS
    from ..errors import CaseError

    check_outputs(args, out="table", plot="figure")
    case = case_from_args(args)
    parameters = dict(studies.parse_sweep_parameter(text) for text in args.param)
    if len(parameters) != len(args.param):
        raise CaseError("--param", args.param, "names the same field twice")
    table = studies.sweep(case, parameters, miss=not args.no_miss, out=args.out,
                          workers=args.workers, progress=not args.quiet, force=args.force,
                          notify=lambda message: notice(args, message))
    names = list(parameters)
    if args.plot:
        from ..plotting import plot_sweep
        units = {n: DISPLAY_UNITS.get(STUDY_FIELDS[n]) for n in names}
        save_plot(args, plot_sweep(table, names, {k: v for k, v in units.items() if v}))
    if args.json:
        emit_json({"case": case.name, "parameters": names,
                   "rows": table.reset_index().to_dict("records")})
    else:
        print(summary_text(case, table, names))
        report_written(("table", args.out), ("figure", args.plot))
    return 0
