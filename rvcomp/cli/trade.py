"""``rvcomp trade``: the roll rate that minimises misalignment and trim dispersion together."""

from __future__ import annotations

import math

from ..display import format_quantity
from ..errors import CaseError
from ._common import (
    HelpFormatter,
    add_case_argument,
    add_force_argument,
    add_units_argument,
    case_from_args,
    check_outputs,
    emit_json,
    option_quantity,
    report_written,
    save_plot,
    units_from_args,
)

__all__ = ["EXAMPLES", "register", "run"]

EXAMPLES = """\
examples:
  rvcomp trade                                   # the paper's vehicle, its theta0, a 0.05 deg trim
  rvcomp trade --theta0 "5 deg" --trim "0.01 deg" --plot trade.png
  rvcomp trade my_case.toml --bounds "0.25:4 rev/s" --window "15:30 km" --json

The misalignment dispersion (Eq. 23) grows with the roll rate p, the lift
nonaveraging of a body-fixed trim falls as 1/p (below roll resonance): the NLP
finds the p that minimises the RSS of the two simulated dispersion velocities,
beside the analytic optimum sqrt(b/a) of a*p + b/p.
"""


def register(subparsers) -> None:
    """Add the ``trade`` sub-command to the ``rvcomp`` parser.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``ArgumentParser.add_subparsers`` returned.
    """
    parser = subparsers.add_parser(
        "trade", help="roll-rate design trade: misalignment (grows as p) against trim (1/p)",
        description=(
            "Simulate the dispersion velocity of an entry misalignment theta0 (no trim) and of "
            "a body-fixed trim angle (theta0 = 0) over a range of roll rates, and solve the "
            "design NLP (CasADi nlpsol with IPOPT, CVODES inside, exact derivatives) for the "
            "roll rate minimising their root-sum-square; compare it with the analytic optimum "
            "p* = sqrt(b/a) of the model a*p (Eq. 26) and b/p (lift nonaveraging)."),
        epilog=EXAMPLES, formatter_class=HelpFormatter)
    add_case_argument(parser)
    parser.add_argument("--theta0", metavar="ANGLE",
                        help="entry misalignment (default: the case's angle_of_attack)")
    parser.add_argument("--trim", metavar="ANGLE", default="0.05 deg",
                        help="body-fixed trim angle of attack")
    parser.add_argument("--trim-orientation", metavar="ANGLE", default="0 deg",
                        help="roll angle of the trim plane at entry")
    parser.add_argument("--bounds", metavar="LOW:HIGH",
                        help="roll-rate bounds (default: 1/8 to 2 times the case's roll rate)")
    parser.add_argument("--window", metavar="LOW:HIGH", default="15:30 km",
                        help="altitude band over which the dispersion velocities are measured")
    parser.add_argument("--points", type=int, default=9, metavar="N",
                        help="roll rates of the sweep shown beside the optimum")
    parser.add_argument("--plot", metavar="FILE",
                        help="draw both dispersions and their RSS against the roll rate (.png, "
                             ".pdf, .svg, .jpg, ...: the extension's format)")
    parser.add_argument("--json", action="store_true", help="print the results as JSON (SI)")
    parser.add_argument("--out", metavar="FILE.json", help="also write the JSON to a file")
    add_units_argument(parser)
    add_force_argument(parser)
    parser.set_defaults(func=run)


def _theta0(args, case) -> float:
    allowed = "must be in (0, 90) deg: the trade needs a misalignment"
    if args.theta0:
        return option_quantity("--theta0", args.theta0, "angle", allowed,
                               lambda v: 0 < v < math.pi / 2)
    theta0 = case.entry.angle_of_attack
    if not 0 < theta0 < math.pi / 2:
        raise CaseError("--theta0", "(not given)", f"the case's angle_of_attack is "
                        f"{math.degrees(theta0):g} deg; give --theta0 in (0, 90) deg")
    return theta0


def _bounds(args):
    from ..studies.sweep import parse_quantity_range

    if not args.bounds:
        return None
    low, high = parse_quantity_range(args.bounds, "angular_rate", "--bounds")
    if not low > 0:
        raise CaseError("--bounds", args.bounds, "must satisfy 0 < LOW < HIGH, in rev/s "
                        "(e.g. '0.25:4 rev/s')")
    return low, high


def _window(args, case, units):
    from ..studies.sweep import parse_quantity_range
    from ..studies.trade import TradeWindow

    low, high = parse_quantity_range(args.window, "length", "--window")
    top = format_quantity(case.entry.altitude, "altitude", units)
    if not (low >= 0 and high < case.entry.altitude):
        raise CaseError("--window", args.window,
                        f"must satisfy 0 <= LOW < HIGH < the entry altitude ({top})")
    if not case.atmosphere.covers(low):
        raise CaseError("--window", args.window, "its LOW end lies outside the atmosphere model")
    return TradeWindow(low, high)


def run(args) -> int:
    """Run ``rvcomp trade``: the sweep and the design NLP; print the summary or JSON (SI).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.

    Returns
    -------
    int
        Exit status 0 (bad input raises :class:`~rvcomp.errors.CaseError`, exit 2;
        a failed solve :class:`~rvcomp.errors.SolverError`, exit 1).
    """
    check_outputs(args, plot="figure", out="json")
    # Imported here so that building the command line (every command's start) stays light.
    from ..reports.studies import trade_report
    from ..studies.trade import roll_rate_trade

    case = case_from_args(args)
    units = units_from_args(args, case)
    theta0 = _theta0(args, case)
    trim = option_quantity("--trim", args.trim, "angle", "must be in (0, 30) deg: a body-fixed "
                           "trim of a few degrees at most, and the trade needs one",
                           lambda v: 0 < v < math.radians(30))
    orientation = option_quantity("--trim-orientation", args.trim_orientation, "angle", "")
    bounds = _bounds(args)
    window = _window(args, case, units)
    if args.points < 3:
        raise CaseError("--points", args.points, "must be an integer of at least 3")
    result = roll_rate_trade(case, theta0, trim, bounds=bounds, trim_orientation=orientation,
                             window=window, sweep_points=args.points)
    if args.plot:
        from ..plotting import plot_roll_rate_trade
        save_plot(args, plot_roll_rate_trade(result, case=case, units=units))
    if args.out:
        emit_json(result.to_dict(), args.out, command=args.command)
    if args.json:
        emit_json(result.to_dict())
    else:
        print(trade_report(result, units))
        report_written(("JSON", args.out), ("figure", args.plot))
    return 0
