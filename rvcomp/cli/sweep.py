"""``rvcomp sweep``: V̄, miss and deflection altitude against one or two parameters."""

from __future__ import annotations

from ._common import (
    HelpFormatter,
    add_case_argument,
    add_force_argument,
    add_units_argument,
    case_from_args,
    check_outputs,
    emit_json,
    notice,
    report_written,
    save_plot,
    units_from_args,
)

__all__ = ["EXAMPLES", "register", "run"]

EXAMPLES = """\
examples:
  rvcomp sweep --param "roll_rate=0.5:4 rev/s:8"                  # one parameter
  rvcomp sweep --param "roll_rate=1:4 rev/s:4" --param "angle_of_attack=5:20 deg:4"
  rvcomp sweep my_case.toml --param "static_margin=0.1:0.4 ft:7" --plot sweep.png --out sweep.csv
  rvcomp sweep --param "misalignment_orientation=0:315 deg:8" --json

NAME is a case field (roll_rate or entry.roll_rate, static_margin, density_scale, ...);
START and STOP carry units (the unit may be written once, on STOP).
"""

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
    add_units_argument(parser)
    add_force_argument(parser)
    parser.add_argument("--json", action="store_true", help="print the table as JSON (SI)")
    parser.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    parser.set_defaults(func=run)


def _explain_rejected_value(exc, args, parameters, case, units):
    """A CaseError for a swept value the case rejects, naming --param as typed."""
    from ..case.fields import resolve_field
    from ..errors import CaseError
    from ..reports.studies import format_field_value

    field = exc.field.removeprefix("--param.")
    texts = [t for t in args.param if resolve_field(t.partition("=")[0].strip(), "--param")
             == field]
    if field not in parameters or not texts:
        return exc
    # The case names a value in the unit it was written in, else in SI.
    shown = (exc.value if isinstance(exc.value, str)
             else format_field_value(field, float(exc.value), units))
    return CaseError("--param", texts[0], f"its value {field} = {shown} is not allowed: "
                     f"{exc.allowed.split('(', 1)[-1].rsplit(')', 1)[0]}")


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
    from ..errors import CaseError
    from ..reports.studies import sweep_report
    from ..studies.sweep import SweepResult

    check_outputs(args, out="table", plot="figure")
    case = case_from_args(args)
    units = units_from_args(args, case)
    parameters = dict(studies.parse_sweep_parameter(text) for text in args.param)
    if len(parameters) != len(args.param):
        raise CaseError("--param", " ".join(args.param), "names the same field twice")
    try:
        table = studies.sweep(case, parameters, miss=not args.no_miss, out=args.out,
                              workers=args.workers, progress=not args.quiet, force=args.force,
                              notify=lambda message: notice(args, message))
    except CaseError as exc:
        if not exc.field.startswith("--param."):
            raise
        raise _explain_rejected_value(exc, args, parameters, case, units) from None
    result = SweepResult(case, list(parameters), table)
    if args.plot:
        from ..plotting import plot_sweep
        save_plot(args, plot_sweep(table, result.parameters, units=units))
    if args.json:
        emit_json(result.to_dict())
    else:
        print(sweep_report(result, units))
        report_written(("table", args.out), ("figure", args.plot))
    return 0
