"""``rvcomp compensate``: the entry correction and aim-point offset that cancel the miss."""

from __future__ import annotations

from ..errors import CaseError
from ._common import (
    HelpFormatter,
    add_case_argument,
    add_force_argument,
    add_units_argument,
    case_from_args,
    check_outputs,
    emit_json,
    save_plot,
    units_from_args,
)

__all__ = ["EXAMPLES", "register", "run"]

EXAMPLES = """\
examples:
  rvcomp compensate                        # the paper's case, flat Earth
  rvcomp compensate my_case.toml --json    # SI, the [targeting] section of the case
  rvcomp compensate --robust 16            # also robust compensation over 16 scenarios
  rvcomp compensate --plot sweep.png       # the miss as the misalignment plane turns
  rvcomp compensate --units si             # metres, m/s (default: the case file's units)
  rvcomp compensate --sensitivities        # d(miss)/d(theta0, plane, p, x_st, u0, gamma)
  rvcomp compensate geodetic.toml --history corrected.csv   # wgs84: the corrected path

the case file's [targeting] section (every key optional; quantities with units):
  [targeting]
  earth = "flat"                     # or "spherical" (both non-rotating), or "wgs84"
  earth_radius = "6371.0088 km"      # flat and spherical only
  surface_gravity = "9.80665 m/s**2" # flat and spherical only
  target_downrange = "150 km"        # flat, spherical: both or neither; default: where
  target_crossrange = "0 km"         #   the uncorrected entry lands with theta0 = 0
  gravity = "j2"                     # wgs84 only: or "point"
  earth_rotation = true              # wgs84 only: the Earth and its air rotate
  target_latitude = "28.49 deg"      # wgs84 only: geodetic, both or neither;
  target_longitude = "-79.0 deg"     #   default: the theta0 = 0 impact
  impact_altitude = "0 m"            # ground altitude at the target
  vary = ["flight_path_angle", "heading"]          # and/or "speed"
  flight_path_angle_bounds = ["-5 deg", "5 deg"]   # default +-5 deg
  heading_bounds = ["-5 deg", "5 deg"]             # default +-5 deg
  speed_bounds = ["-100 m/s", "100 m/s"]           # default +-5 % of u0
  residual_tolerance = "1 cm"        # largest re-simulated residual accepted

  [targeting.robust]                 # for --robust
  distribution = "uniform"           # or "normal"
  orientation_spread = "30 deg"      # half-width (uniform) or sigma (normal)
  angle_of_attack_spread = "0 deg"
  roll_rate_spread = "0 rev/s"
  samples = 16                       # NLP scenarios (--robust N sets it)
  validation_samples = 64            # independent scenarios for the comparison
  seed = 1

On wgs84 the entry also needs entry.latitude, entry.longitude and entry.azimuth;
the miss is measured in the east-north plane at the target, downrange along the
nominal ground track at impact, and the impacts are also given in degrees.

The summary and the plot are in the unit system of --units: the case file's own
(ft for a case whose entry altitude is in feet, else m), si or english; --json is
always in SI.
"""


def register(subparsers) -> None:
    """Add the ``compensate`` sub-command to the ``rvcomp`` parser.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``ArgumentParser.add_subparsers`` returned.
    """
    parser = subparsers.add_parser(
        "compensate",
        help="predict the ground miss of a misalignment and find the entry correction that "
             "cancels it",
        description=(
            "Integrate the misaligned vehicle from entry to impact in 3-D (CVODES), compare its "
            "miss with the closed form (Eq. 27 with h_1 of Eq. 30), and solve the targeting "
            "NLP (IPOPT) for the smallest correction of the entry flight-path angle and heading "
            "(and speed, if the [targeting] section allows it) whose misaligned trajectory hits "
            "the target. The aim-point offset is where the corrected entry would land without "
            "misalignment, minus the target; the residual miss is measured by an independent "
            "re-simulation."),
        epilog=EXAMPLES, formatter_class=HelpFormatter)
    add_case_argument(parser)
    parser.add_argument("--json", action="store_true", help="print the results as JSON (SI)")
    parser.add_argument("--robust", metavar="N", type=int,
                        help="also minimise the expected squared miss over N scenarios of the "
                             "uncertain plane, magnitude and roll rate ([targeting.robust]; "
                             "default: plane uniform within +-30 deg) and compare out of sample")
    parser.add_argument("--plot", metavar="FILE",
                        help="draw the miss on the ground as the misalignment plane turns "
                             "through 360 deg, beside the closed form (.png, .pdf, .svg, "
                             ".jpg, ...: the extension's format)")
    parser.add_argument("--sensitivities", action="store_true",
                        help="also the linear correction coefficients: the Jacobian of the miss "
                             "with respect to theta0, its plane, the roll rate, the static "
                             "margin, the entry speed and flight-path angle (CVODES forward "
                             "sensitivities)")
    parser.add_argument("--sweep-points", metavar="N", type=int, default=36,
                        help="misalignment planes in the --plot sweep")
    parser.add_argument("--out", metavar="FILE.json", help="write the JSON results to a file")
    parser.add_argument("--history", metavar="FILE",
                        help="write the time history of the corrected, misaligned trajectory "
                             "(.csv or .parquet; SI, the unit in each column name; a row every "
                             "~0.01 s and at most 100 m of altitude apart)")
    add_units_argument(parser)
    add_force_argument(parser)
    parser.set_defaults(func=run)


def _write_history(case, result, path: str, command: str | None = None) -> None:
    """The corrected, misaligned trajectory's time history."""
    from ..simulation.history import write_history
    from ..simulation.trajectory import simulate_trajectory

    s = result.settings
    correction = result.correction
    entry = {"flight_path_angle": case.entry.flight_path_angle
             + correction.get("flight_path_angle", 0.0),
             "speed": case.entry.speed + correction.get("speed", 0.0)}
    trajectory = simulate_trajectory(case.with_entry(**entry), result.earth or s.earth,
                                     s.integrator, heading=correction.get("heading", 0.0),
                                     impact_altitude=s.impact_altitude)
    write_history(trajectory, path, command=command)


def run(args) -> int:
    """Run ``rvcomp compensate``: solve, print the summary or JSON (SI), write the files.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.

    Returns
    -------
    int
        Exit status 0 (errors raise :class:`~rvcomp.errors.CaseError`, exit 2,
        or :class:`~rvcomp.errors.SolverError`, exit 1).
    """
    check_outputs(args, plot="figure", out="json")
    if args.robust is not None and not 2 <= args.robust <= 4096:
        raise CaseError("--robust", args.robust, "must be a number of scenarios from 2 to 4096")
    if not 4 <= args.sweep_points <= 3600:
        raise CaseError("--sweep-points", args.sweep_points, "must be from 4 to 3600")
    # Imported here, not at module level: building the command line imports every command.
    from ..reports.targeting import compensation_report
    from ..simulation.history import check_history_path
    from ..simulation.trajectory import miss_sensitivities
    from ..targeting import (
        case_targeting_settings,
        compensate,
        orientation_sweep,
        robust_compensate,
    )

    if args.history:
        check_history_path(args.history, force=args.force, command=args.command)
    case = case_from_args(args)
    units = units_from_args(args, case)
    settings = case_targeting_settings(case)
    result = compensate(case, settings)
    robust = None
    if args.robust is not None:
        robust = robust_compensate(case, settings, samples=args.robust, deterministic=result)
    data = result.to_dict()
    sensitivities = None
    if args.sensitivities:
        sensitivities = miss_sensitivities(case, result.earth or settings.earth,
                                           settings.integrator,
                                           impact_altitude=settings.impact_altitude)
        data["miss_sensitivities"] = sensitivities.to_dict()
    if robust is not None:
        data["robust"] = robust.to_dict()
    if args.plot:
        from ..plotting import plot_orientation_sweep
        sweep = orientation_sweep(case, settings, points=args.sweep_points)
        save_plot(args, plot_orientation_sweep(sweep, units=units))
        data["orientation_sweep"] = sweep.to_dict()
    if args.history:
        _write_history(case, result, args.history, args.command)
    if args.out:
        emit_json(data, args.out, command=args.command)
    if args.json:
        emit_json(data)
    else:
        print(compensation_report(result, units, robust, sensitivities))
        if args.plot:
            print(f"\n  orientation sweep written to {args.plot}")
        if args.out:
            print(f"  JSON written to {args.out}")
        if args.history:
            print(f"  time history written to {args.history}")
    return 0
