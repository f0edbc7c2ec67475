"""``rvcomp simulate``: the exact solution of a case and its dispersion velocity."""

from __future__ import annotations

from dataclasses import replace

from ._common import (
    HelpFormatter,
    add_case_argument,
    add_force_argument,
    add_units_argument,
    case_from_args,
    check_outputs,
    emit_json,
    report_written,
    save_plot,
    units_from_args,
)

__all__ = ["EXAMPLES", "register", "trajectory_summary", "run"]

EXAMPLES = """\
examples:
  rvcomp simulate                       # the paper's case (Fig. 7)
  rvcomp simulate my_case.toml --json   # SI, unit-suffixed keys
  rvcomp simulate --plot fig7.png       # v and w against altitude (Figs. 7 and 8)
  rvcomp simulate --units si            # km, km/s, m/s (default: the case file's units)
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
    add_units_argument(parser)
    add_force_argument(parser)
    parser.set_defaults(func=run)


def _has_new_features(case) -> bool:
    """Whether the case's 3-D model has Mach tables, a wind or the wgs84 Earth."""
    from ..case.targeting import case_targeting_settings
    from ..models.structure import model_structure

    return not model_structure(case, case_targeting_settings(case).earth).is_plain


def trajectory_summary(trajectory) -> dict:
    """Where the 3-D trajectory lands (:func:`rvcomp.reports.simulation.trajectory_data`).

    :func:`run` adds ``wind_shift_m`` for a case with a wind.
    """
    from ..reports.simulation import trajectory_data

    return trajectory_data(trajectory)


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
    # Imported here, not at module level: building the command line imports every command;
    # the 3-D model and its time history only when this run needs them.
    if args.history:
        from ..simulation.history import check_history_path

        check_history_path(args.history, force=args.force, command=args.command)
    from ..reports.simulation import simulation_report
    from ..simulation import simulate
    from ..theory.ground_miss import idealised_deflection

    case = case_from_args(args)
    units = units_from_args(args, case)
    ideal, _, deflection_mach = idealised_deflection(case)
    result = simulate(ideal)
    data = result.to_dict()
    trajectory = None
    if args.history or _has_new_features(case):
        from ..case.targeting import case_targeting_settings
        from ..simulation.history import write_history
        from ..simulation.trajectory import simulate_trajectory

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
        save_plot(args, plot_transverse_velocity(result, units=units))
    if args.out:
        emit_json(data, args.out, command=args.command)
    if args.json:
        emit_json(data)
    else:
        print(simulation_report(result, units, trajectory))
        report_written(("figure", args.plot), ("JSON", args.out), ("time history", args.history))
    return 0
