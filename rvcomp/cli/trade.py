"""``rvcomp trade``: the roll rate that minimises misalignment and trim dispersion together."""

from __future__ import annotations

import math

from ..errors import CaseError
from ..units import FOOT, parse_quantity
from ._common import (
    HelpFormatter,
    add_case_argument,
    add_force_argument,
    case_from_args,
    check_outputs,
    emit_json,
    report_written,
    save_plot,
)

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
    add_force_argument(parser)
    parser.set_defaults(func=run)


def summary_text(case, r) -> str:
    """The readable summary: the sweep table and both optima, speeds in ft/s, p in rev/s.

    Parameters
    ----------
    case : Case
        The case traded.
    r : TradeResult
        :func:`rvcomp.studies.trade.roll_rate_trade`'s result (SI).

    Returns
    -------
    str
        The lines printed by ``rvcomp trade``.
    """
    ft, rev = FOOT, 2 * math.pi
    lines = [
        f"rvcomp trade: {case.name}, theta0 = {math.degrees(r.theta0):.4g} deg, trim = "
        f"{math.degrees(r.trim_angle):.4g} deg, dispersion velocities over "
        f"{r.window.low / 1e3:.4g}-{r.window.high / 1e3:.4g} km",
        "",
        f"  {'p [rev/s]':>10}{'misalignment':>14}{'Eq. 26':>10}{'trim':>10}{'b/p':>10}"
        f"{'RSS':>10}   [ft/s]",
    ]
    for p, row in r.sweep.iterrows():
        lines.append(f"  {p / rev:>10.4g}{row['misalignment_m_s'] / ft:>14.4g}"
                     f"{row['eq26_m_s'] / ft:>10.4g}{row['trim_m_s'] / ft:>10.4g}"
                     f"{r.b / p / ft:>10.4g}{row['rss_m_s'] / ft:>10.4g}")
    lines += [
        "",
        f"  NLP optimum (IPOPT, {r.solver['status']}, {r.solver['iterations']} iterations, "
        f"{r.solver['wall_s']:.2f} s): p* = {r.roll_rate / rev:.4g} rev/s, RSS "
        f"{r.rss / ft:.4g} ft/s",
        f"  analytic a p + b/p (a = {r.a:.4g} m from Eq. 26, b = {r.b:.4g} m/s^2): p* = "
        f"sqrt(b/a) = {r.analytic_roll_rate / rev:.4g} rev/s, RSS sqrt(2ab) = "
        f"{r.analytic_rss / ft:.4g} ft/s (simulated there: "
        f"{r.rss_at_analytic / ft:.4g} ft/s)",
        f"  a, b fitted to the simulated sweep: p* = {r.fitted_roll_rate / rev:.4g} rev/s",
    ]
    return "\n".join(lines)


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
    from ..studies import parse_quantity_range
    from ..studies.trade import TradeWindow, roll_rate_trade

    case = case_from_args(args)
    theta0 = (parse_quantity(args.theta0, "angle", "--theta0") if args.theta0
              else case.entry.angle_of_attack)
    trim = parse_quantity(args.trim, "angle", "--trim")
    orientation = parse_quantity(args.trim_orientation, "angle", "--trim-orientation")
    bounds = (parse_quantity_range(args.bounds, "angular_rate", "--bounds")
              if args.bounds else None)
    low, high = parse_quantity_range(args.window, "length", "--window")
    if args.points < 3:
        raise CaseError("--points", args.points, "must be at least 3")
    result = roll_rate_trade(case, theta0, trim, bounds=bounds, trim_orientation=orientation,
                             window=TradeWindow(low, high), sweep_points=args.points)
    if args.plot:
        from ..plotting import plot_roll_rate_trade
        save_plot(args, plot_roll_rate_trade(result, case=case))
    if args.out:
        emit_json(result.to_dict(), args.out, command=args.command)
    if args.json:
        emit_json(result.to_dict())
    else:
        print(summary_text(case, result))
        report_written(("JSON", args.out), ("figure", args.plot))
    return 0
