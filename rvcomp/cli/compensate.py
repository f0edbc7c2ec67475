"""``rvcomp compensate``: the entry correction and aim-point offset that cancel the miss."""

from __future__ import annotations

import math

from ..errors import CaseError
from ..units import FOOT, KILOFOOT
from ._common import (
    HelpFormatter,
    add_case_argument,
    add_force_argument,
    case_from_args,
    check_outputs,
    emit_json,
    save_plot,
)

EXAMPLES = """\
examples:
  rvcomp compensate                        # the paper's case, flat Earth
  rvcomp compensate my_case.toml --json    # SI, the [targeting] section of the case
  rvcomp compensate --robust 16            # also robust compensation over 16 scenarios
  rvcomp compensate --plot sweep.png       # the miss as the misalignment plane turns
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

Lengths in the summary are in the unit of the case file's entry altitude (ft or m);
--json is always in SI.
"""

_LABELS = {"flight_path_angle": "flight-path angle", "heading": "heading", "speed": "speed"}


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
    add_force_argument(parser)
    parser.set_defaults(func=run)


def _earth_label(earth) -> str:
    if earth.model != "wgs84":
        return earth.model
    rotation = "rotating" if earth.rotation else "not rotating"
    return f"wgs84 ({'J2' if earth.gravity == 'j2' else 'point-mass'} gravity, {rotation})"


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


def _length_unit(case) -> str:
    """Lengths are shown in feet for a case written in feet, else in metres."""
    return "ft" if "ft" in case.units.get("entry.altitude", "") else "m"


def _length_scale(unit: str) -> float:
    """Metres in one ``unit`` (``"ft"`` or ``"m"``)."""
    return FOOT if unit == "ft" else 1.0


def _m(value: float, unit: str = "m") -> str:
    return f"{value / _length_scale(unit):+.4g} {unit}"


def _pair(vector, unit: str = "m") -> str:
    return f"downrange {_m(vector[0], unit)}, crossrange {_m(vector[1], unit)}"


def _correction_text(correction: dict) -> str:
    parts = []
    for name, value in correction.items():
        if name == "speed":
            parts.append(f"{_LABELS[name]} {value:+.4g} m/s")
        else:
            parts.append(f"{_LABELS[name]} {value * 1e6:+.4g} µrad ({math.degrees(value):+.3g} "
                         "deg)")
    return ", ".join(parts)


#: The unit each sensitivity is shown per, for the summary's length unit:
#: SI unit of the parameter -> (shown unit, its value in SI).
_SENSITIVITY_DENOMINATORS = {
    "m": {"rad": ("deg", math.pi / 180), "rad/s": ("rev/s", 2 * math.pi), "m": ("cm", 0.01),
          "m/s": ("m/s", 1.0)},
    "ft": {"rad": ("deg", math.pi / 180), "rad/s": ("rev/s", 2 * math.pi), "m": ("in", 0.0254),
           "m/s": ("ft/s", FOOT)},
}


def _sensitivity_unit(si_unit: str, length_unit: str) -> tuple[str, float]:
    """The shown unit of d(miss)/d(parameter) and the factor from its SI value."""
    per, value = _SENSITIVITY_DENOMINATORS[length_unit].get(si_unit, (si_unit, 1.0))
    shown = f"{length_unit}/({per})" if "/" in per or " " in per else f"{length_unit}/{per}"
    return shown, value / _length_scale(length_unit)


def _degrees(point) -> str:
    return (f"latitude {math.degrees(float(point[0])):+.6f} deg, "
            f"longitude {math.degrees(float(point[1])):+.6f} deg")


def _geodetic_lines(result) -> list:
    """The wgs84 impacts in degrees, the Mach numbers and the wind shift, where they apply."""
    lines = []
    if result.earth is not None:
        frame = result.earth.frame
        lines += [
            f"  target                {_degrees(result.target_geodetic)}",
            f"  nominal impact        {_degrees(result.miss.nominal_impact_geodetic)}",
            f"  uncompensated impact  {_degrees(result.miss.impact_geodetic)}",
            f"  corrected impact      {_degrees(result.corrected_impact_geodetic)}",
            f"  miss frame            east-north at the target, downrange along the nominal "
            f"ground track at impact (azimuth {math.degrees(frame.azimuth):.4f} deg)",
        ]
    if result.mach is not None:
        lines.append(f"  Mach number           {result.mach['entry']:.3f} at entry, "
                     f"{result.mach['impact']:.3f} at impact (corrected trajectory)")
    return lines


def _lead_angle(result) -> float:
    """The closed form's lead angle λ of the deflection over the misalignment plane [deg].

    Defined in docs/frames.md: from the plane ψ_0 to the deflection, positive
    in the sense of increasing ψ.
    """
    from ..targeting.orientation import deflection_lead_angle

    direction = result.closed_form.deflection_direction
    return math.degrees(deflection_lead_angle(complex(math.cos(direction), math.sin(direction)),
                                              result.case.entry.misalignment_orientation))


def summary_text(result, robust=None, plot: str | None = None, sensitivities=None) -> str:
    """The readable summary: lengths in the case's unit (ft or m), angles in µrad and deg.

    Parameters
    ----------
    result : CompensationResult
        The deterministic compensation (:func:`rvcomp.targeting.compensate`).
    robust : RobustCompensationResult, optional
        The robust compensation, for its section of the summary.
    plot : str, optional
        The orientation-sweep figure written, named at the end.
    sensitivities : MissSensitivities, optional
        The Jacobian of the miss, tabulated per degree, rev/s, cm (in) and
        m/s (ft/s).

    Returns
    -------
    str
        The lines printed by ``rvcomp compensate``.
    """
    s, cf = result.settings, result.closed_form
    unit = _length_unit(result.case)
    scale = _length_scale(unit)
    altitude = (f"{cf.deflection_altitude / KILOFOOT:.4g} kft" if unit == "ft"
                else f"{cf.deflection_altitude / 1e3:.4g} km") if cf is not None else ""
    lines = [
        f"rvcomp compensate: {result.case.name} ({_earth_label(s.earth)} Earth; may change "
        f"{', '.join(_LABELS[v] for v in s.variables)})",
        *_geodetic_lines(result),
        # On wgs84 the target is given in degrees above (the frame's origin).
        *([] if result.earth is not None else
          [f"  target                {_pair(result.target, unit)}"]),
        f"  uncompensated miss    {_pair(result.miss.vector, unit)}   (|miss| "
        f"{_m(result.miss.magnitude, unit).lstrip('+')})",
    ]
    if result.wind_shift is not None:
        lines.append(f"  wind shift            {_pair(result.wind_shift, unit)}   (of the "
                     "nominal impact)")
    if cf is not None:
        lines.append(
            f"  closed form           {_pair(cf.vector, unit)}   (Eq. 27 with h1 = "
            f"{altitude} of Eq. 30; lead angle λ = {_lead_angle(result):+.1f} deg)")
    else:
        lines.append("  closed form           (only for zero-coning entries)")
    lines += [
        f"  entry correction      {_correction_text(result.correction)}",
        f"  aim-point offset      {_pair(result.aim_offset, unit)}",
        f"  residual miss         {result.residual_miss / scale:.3g} {unit}   (independent "
        "re-simulation, "
        f"{s.reference_integrator.method.upper()} rtol {s.reference_integrator.rtol:g})",
        f"  IPOPT                 {result.solver.status} in {result.solver.iterations} "
        f"iterations, {result.solver.wall_time:.3f} s",
    ]
    if robust is not None:
        r = s.robust
        lines += [
            "",
            f"  robust compensation over {robust.samples} scenarios ({r.distribution}: plane "
            f"+-{math.degrees(r.orientation_spread):.3g} deg, theta0 "
            f"+-{math.degrees(r.angle_of_attack_spread):.3g} deg, p "
            f"+-{r.roll_rate_spread / (2 * math.pi):.3g} rev/s)",
            f"    entry correction    {_correction_text(robust.correction)}",
            f"    IPOPT               {robust.solver.status} in {robust.solver.iterations} "
            f"iterations, {robust.solver.wall_time:.3f} s",
            f"    out of sample ({robust.validation_samples} independent scenarios):",
            f"    {'strategy':<16}{'RMS miss':>12}{'mean miss':>12}{'max miss':>12}",
        ]
        width = 11 - len(unit)
        for name, stats in robust.statistics.items():
            lines.append(f"    {name:<16}" + "".join(
                f"{value / scale:>{width}.4g} {unit}"
                for value in (stats.rms_miss, stats.mean_miss, stats.max_miss)))
    if sensitivities is not None:
        lines += ["", "  sensitivities of the miss (forward sensitivities through CVODES):",
                  f"    {'parameter':<26}{'downrange':>12}{'crossrange':>12}  unit"]
        for j, (name, si_unit) in enumerate(zip(sensitivities.parameters,
                                                 sensitivities.units, strict=True)):
            shown, factor = _sensitivity_unit(si_unit, unit)
            d, c = sensitivities.jacobian[:, j] * factor
            lines.append(f"    {name:<26}{d:>12.4g}{c:>12.4g}  {shown}")
    if plot:
        lines += ["", f"  orientation sweep written to {plot}"]
    return "\n".join(lines)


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
        save_plot(args, plot_orientation_sweep(sweep))
        data["orientation_sweep"] = {
            "orientations_rad": sweep.orientations,
            "miss_m": sweep.miss,
            "closed_form_miss_m": sweep.closed_form,
            "deflection_lead_rad": sweep.deflection_lead(),
            "plane_independent_miss_m": sweep.plane_independent_part,
        }
    if args.history:
        _write_history(case, result, args.history, args.command)
    if args.out:
        emit_json(data, args.out, command=args.command)
    if args.json:
        emit_json(data)
    else:
        print(summary_text(result, robust, args.plot, sensitivities))
        if args.out:
            print(f"  JSON written to {args.out}")
        if args.history:
            print(f"  time history written to {args.history}")
    return 0
