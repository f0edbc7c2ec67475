"""``rvcomp simulate``: the exact solution of a case and its dispersion velocity."""

from __future__ import annotations

import math

from ..io import save_figure
from ..simulation import simulate
from ..units import convert
from ._common import HelpFormatter, add_case_argument, case_from_args, emit_json, report_written

EXAMPLES = """\
examples:
  rvcomp simulate                       # the paper's case (Fig. 7)
  rvcomp simulate my_case.toml --json   # SI, unit-suffixed keys
  rvcomp simulate --plot fig7.png       # v and w against altitude (Figs. 7 and 8)
"""


def register(subparsers) -> None:
    """Add the ``simulate`` sub-command to the ``rvcomp`` parser.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``ArgumentParser.add_subparsers`` returned.
    """
    parser = subparsers.add_parser(
        "simulate", help="integrate Eqs. 1-5 with CVODES and report the dispersion velocity",
        description=("Integrate the paper's equations of motion (Eqs. 1-5) for a case with "
                     "CasADi/CVODES and report the per-cycle means of the transverse velocity, "
                     "the net dispersion velocity and the closed form of Eq. 23."),
        epilog=EXAMPLES, formatter_class=HelpFormatter)
    add_case_argument(parser)
    parser.add_argument("--json", action="store_true", help="print the results as JSON (SI)")
    parser.add_argument("--plot", metavar="FILE.png", help="draw v and w against altitude")
    parser.add_argument("--out", metavar="FILE.json", help="write the JSON results to a file")
    parser.set_defaults(func=run)


def _unit(case, field: str, default: str) -> str:
    return case.units.get(field, default)


def _fmt(value_si: float, si_unit: str, unit: str, digits: int = 4) -> str:
    return f"{convert(value_si, si_unit, unit):.{digits}g} {unit}"


def summary_text(result) -> str:
    """The readable summary, in the units of the case file."""
    case = result.case
    h_unit = _unit(case, "entry.altitude", "km")
    speed_unit = _unit(case, "entry.speed", "m/s")
    # A dispersion velocity reads best in the length unit of the entry speed per second.
    v_unit = {"kft/s": "ft/s", "km/s": "m/s", "kft / s": "ft/s", "km / s": "m/s"}.get(
        speed_unit, speed_unit)
    e = case.entry
    lines = [
        f"rvcomp simulate: {case.name}",
        f"  entry      h0 = {_fmt(e.altitude, 'm', h_unit)}, u0 = {_fmt(e.speed, 'm/s', speed_unit)}, "
        f"gamma = {math.degrees(e.flight_path_angle):.4g} deg, "
        f"theta0 = {math.degrees(e.angle_of_attack):.4g} deg, "
        f"p = {_fmt(e.roll_rate, 'rad/s', 'rev/s')}, motion = {e.motion}",
        f"  integrated to {_fmt(result.altitude[-1], 'm', h_unit)} with CVODES "
        f"({case.simulation.formulation} formulation) in {result.wall_time * 1e3:.1f} ms",
        f"  precession mode: {result.precession_mode}; K = {result.K:.3f} "
        f"(Eq. 21, H = {_fmt(result.scale_height, 'm', h_unit)} fitted over "
        f"{_fmt(result.deflection_band[0], 'm', h_unit)} to "
        f"{_fmt(result.deflection_band[1], 'm', h_unit)})",
        "",
        f"  {'cycle':>5}  {'from':>12}  {'to':>12}  {'mean v':>12}  {'mean w':>12}",
    ]
    for i, c in enumerate(result.cycles, 1):
        lines.append(f"  {i:>5}  {_fmt(c.altitude_start, 'm', h_unit):>12}  "
                     f"{_fmt(c.altitude_end, 'm', h_unit):>12}  "
                     f"{_fmt(c.mean_v, 'm/s', v_unit):>12}  {_fmt(c.mean_w, 'm/s', v_unit):>12}")
    d = result.dispersion_velocity
    lines += [
        "",
        f"  net dispersion velocity (mean over {len(result.cycles)} complete cycles): "
        f"v = {_fmt(d.real, 'm/s', v_unit)}, w = {_fmt(d.imag, 'm/s', v_unit)}",
    ]
    if len(result.cycles) >= 3:
        m3 = result.mean_over_cycles(0, 3)
        lines.append(f"  mean over the first three cycles:  v = {_fmt(m3.real, 'm/s', v_unit)}, "
                     f"w = {_fmt(m3.imag, 'm/s', v_unit)}   (paper, Fig. 7: -2.60 ft/s)")
    lines += [
        f"  closed form, Eq. 23: {_fmt(result.closed_form_velocity, 'm/s', v_unit)}; "
        f"Eq. 26: {_fmt(result.closed_form_velocity_eq26, 'm/s', v_unit)}",
        f"  Eq. 6 invariant drift: {abs(result.to_dict()['eq6_drift_rad_s']):.2e} rad/s",
    ]
    return "\n".join(lines)


def run(args) -> int:
    """Run ``rvcomp simulate``: integrate the case; print the summary or JSON (SI).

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
    case = case_from_args(args)
    result = simulate(case)
    if args.plot:
        from ..plotting import plot_transverse_velocity
        save_figure(plot_transverse_velocity(result), args.plot)
    if args.out:
        emit_json(result.to_dict(), args.out)
    if args.json:
        emit_json(result.to_dict())
    else:
        print(summary_text(result))
        report_written(("figure", args.plot), ("JSON", args.out))
    return 0
