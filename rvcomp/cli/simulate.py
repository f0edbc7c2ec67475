"""``rvcomp simulate``: the exact solution of a case and its dispersion velocity."""

from __future__ import annotations

import math
from dataclasses import replace

from ..units import convert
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

__all__ = ["EXAMPLES", "register", "trajectory_summary", "summary_text", "run"]

EXAMPLES = """\
examples:
  rvcomp simulate                       # the paper's case (Fig. 7)
  rvcomp simulate my_case.toml --json   # SI, unit-suffixed keys
  rvcomp simulate --plot fig7.png       # v and w against altitude (Figs. 7 and 8)
  rvcomp simulate --history path.csv    # the 3-D trajectory's time history (or .parquet)

A case with Mach tables ([aerodynamics]), a wind or the wgs84 Earth also flies the
3-D trajectory to impact and reports where it lands and its Mach numbers; the
straight-path model (Eqs. 1-5) keeps constant coefficients, those of the tables at
the deflection altitude.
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
    parser.add_argument("--plot", metavar="FILE",
                        help="draw v and w against altitude (.png, .pdf, .svg, .jpg, ...: the "
                             "extension's format)")
    parser.add_argument("--out", metavar="FILE.json", help="write the JSON results to a file")
    parser.add_argument("--history", metavar="FILE",
                        help="write the time history of the 3-D trajectory to impact (.csv or "
                             ".parquet; SI, the unit in each column name; a row every ~0.01 s "
                             "and at most 100 m of altitude apart)")
    add_force_argument(parser)
    parser.set_defaults(func=run)


def _unit(case, field: str, default: str) -> str:
    return case.units.get(field, default)


def _fmt(value_si: float, si_unit: str, unit: str, digits: int = 4) -> str:
    return f"{convert(value_si, si_unit, unit):.{digits}g} {unit}"


def _has_new_features(case) -> bool:
    """Whether the case's 3-D model has Mach tables, a wind or the wgs84 Earth."""
    from ..case.targeting import case_targeting_settings
    from ..models.structure import model_structure

    return not model_structure(case, case_targeting_settings(case).earth).is_plain


def trajectory_summary(trajectory) -> dict:
    """Where the 3-D trajectory lands and its Mach numbers, SI, for the JSON and the text.

    Parameters
    ----------
    trajectory : Trajectory
        From :func:`~rvcomp.simulation.trajectory.simulate_trajectory`.

    Returns
    -------
    dict
        ``earth``, ``time_of_flight_s``, ``impact_speed_m_s``, ``mach_entry`` and
        ``mach_impact`` (None without a temperature), the impact as
        ``impact`` {latitude_deg, longitude_deg} (wgs84) or ``impact_m``
        {downrange, crossrange}; :func:`run` adds ``wind_shift_m`` for a case
        with a wind.
    """
    t = trajectory
    mach = [None if not math.isfinite(m) else float(m) for m in (t.mach[0], t.mach[-1])]
    data = {"earth": t.earth.model, "time_of_flight_s": float(t.time[-1]),
            "impact_speed_m_s": float(t.speed[-1]), "mach_entry": mach[0],
            "mach_impact": mach[1]}
    if t.latitude is not None:
        data["impact"] = {"latitude_deg": math.degrees(t.latitude[-1]),
                          "longitude_deg": math.degrees(t.longitude[-1])}
    else:
        data["impact_m"] = {"downrange": float(t.downrange[-1]),
                            "crossrange": float(t.crossrange[-1])}
    return data


def _wind_shift(case, earth, settings) -> dict:
    """The nominal (θ_0 = 0) impact with the case's wind minus without it [m]."""
    from ..simulation.trajectory import impact_point

    nominal = case.with_entry(angle_of_attack=0.0)
    calm = replace(nominal, sections={k: v for k, v in case.sections.items() if k != "wind"})
    windy, still = (impact_point(c, earth, settings.integrator,
                                 impact_altitude=settings.impact_altitude)
                    for c in (nominal, calm))
    return {"downrange": windy.downrange - still.downrange,
            "crossrange": windy.crossrange - still.crossrange}


def _trajectory_lines(data: dict) -> list:
    where = (f"latitude {data['impact']['latitude_deg']:+.6f} deg, longitude "
             f"{data['impact']['longitude_deg']:+.6f} deg" if "impact" in data else
             f"downrange {data['impact_m']['downrange']:.1f} m, crossrange "
             f"{data['impact_m']['crossrange']:.1f} m")
    mach = ("" if data["mach_entry"] is None else
            f"; Mach {data['mach_entry']:.3f} at entry, {data['mach_impact']:.3f} at impact")
    lines = ["", f"  3-D trajectory to impact ({data['earth']} Earth): {where}",
             f"    time of flight {data['time_of_flight_s']:.3f} s, impact speed "
             f"{data['impact_speed_m_s']:.1f} m/s{mach}"]
    if "wind_shift_m" in data:
        shift = data["wind_shift_m"]
        lines.append(f"    wind shift of the nominal impact: downrange "
                     f"{shift['downrange']:+.2f} m, crossrange {shift['crossrange']:+.2f} m")
    return lines


def _is_paper_case(case) -> bool:
    """Whether ``case`` is the paper's worked case (the only one Fig. 7's value belongs to)."""
    from ..case import paper_case

    paper = paper_case()
    return (case.vehicle, case.entry, case.atmosphere, case.simulation) == (
        paper.vehicle, paper.entry, paper.atmosphere, paper.simulation)


def summary_text(result, trajectory: dict | None = None) -> str:
    """The readable summary, in the units of the case file.

    Parameters
    ----------
    result : SimulationResult
        The straight-path simulation.
    trajectory : dict, optional
        :func:`trajectory_summary` of the 3-D trajectory, shown after it.

    Returns
    -------
    str
        The lines printed by ``rvcomp simulate``.
    """
    case = result.case
    h_unit = _unit(case, "entry.altitude", "km")
    speed_unit = _unit(case, "entry.speed", "m/s")
    # A dispersion velocity reads best in the length unit of the entry speed per second.
    v_unit = {"kft/s": "ft/s", "km/s": "m/s", "kft / s": "ft/s", "km / s": "m/s"}.get(
        speed_unit, speed_unit)
    e = case.entry
    lines = [
        f"rvcomp simulate: {case.name}",
        f"  entry      h0 = {_fmt(e.altitude, 'm', h_unit)}, "
        f"u0 = {_fmt(e.speed, 'm/s', speed_unit)}, "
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
                     f"w = {_fmt(m3.imag, 'm/s', v_unit)}"
                     + ("   (paper, Fig. 7: -2.60 ft/s)" if _is_paper_case(case) else ""))
    lines += [
        f"  closed form, Eq. 23: {_fmt(result.closed_form_velocity, 'm/s', v_unit)}; "
        f"Eq. 26: {_fmt(result.closed_form_velocity_eq26, 'm/s', v_unit)}",
        f"  Eq. 6 invariant drift: {abs(result.to_dict()['eq6_drift_rad_s']):.2e} rad/s",
    ]
    if trajectory is not None:
        if "coefficients_at_mach" in trajectory:
            lines.append(f"  (straight path and closed form with the Mach tables at the "
                         f"deflection altitude, Mach {trajectory['coefficients_at_mach']:.3f})")
        lines += _trajectory_lines(trajectory)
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
    check_outputs(args, plot="figure", out="json")
    # Imported here, not at module level: building the command line imports every command.
    from ..simulation.history import check_history_path, write_history

    if args.history:
        check_history_path(args.history, force=args.force, command=args.command)
    from ..case.targeting import case_targeting_settings
    from ..simulation import simulate
    from ..simulation.trajectory import simulate_trajectory
    from ..theory.ground_miss import idealised_deflection

    case = case_from_args(args)
    ideal, _, deflection_mach = idealised_deflection(case)
    result = simulate(ideal)
    data = result.to_dict()
    trajectory = None
    if args.history or _has_new_features(case):
        settings = case_targeting_settings(case)
        path = simulate_trajectory(case, settings.earth, settings.integrator,
                                   impact_altitude=settings.impact_altitude)
        trajectory = trajectory_summary(path)
        if case.wind is not None:
            trajectory["wind_shift_m"] = _wind_shift(case, path.earth, settings)
        if deflection_mach is not None:
            trajectory["coefficients_at_mach"] = deflection_mach
        data["trajectory"] = trajectory
        if args.history:
            write_history(path, args.history, command=args.command)
    if args.plot:
        from ..plotting import plot_transverse_velocity
        save_plot(args, plot_transverse_velocity(result))
    if args.out:
        emit_json(data, args.out, command=args.command)
    if args.json:
        emit_json(data)
    else:
        print(summary_text(result, trajectory))
        report_written(("figure", args.plot), ("JSON", args.out), ("time history", args.history))
    return 0
