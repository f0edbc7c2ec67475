"""The text report of a simulation (``rvcomp simulate``, ``SimulationResult.summary()``).

Every number goes through :mod:`rvcomp.display` in the chosen unit system:
altitudes in kft or km, dispersion velocities in ft/s or m/s, both signed
components of V = v + i w with their sign, and nothing printed as ``-0`` or
as rounding residue where θ_0 = 0 makes the dispersion vanish.
"""

from __future__ import annotations

import math

from ..display import format_number, format_quantity, format_table
from ..units import FOOT

__all__ = ["PAPER_FIG7_MEAN_V", "k_description", "simulation_report", "trajectory_data",
           "trajectory_lines", "trajectory_report", "is_paper_case"]

#: The paper's reading of Fig. 7: the mean of v over the first three cycles [m/s].
PAPER_FIG7_MEAN_V = -2.60 * FOOT


def is_paper_case(case) -> bool:
    """Whether ``case`` is the paper's worked case (the only one Fig. 7's value belongs to).

    Parameters
    ----------
    case : rvcomp.Case
        The simulated case.
    """
    from ..case import paper_case

    paper = paper_case()
    return (case.vehicle, case.entry, case.atmosphere, case.simulation) == (
        paper.vehicle, paper.entry, paper.atmosphere, paper.simulation)


def k_description(k: float, scale_height: float, band, units) -> str:
    """K named by the scale height it uses: ``K = 1.684 (Eq. 21, H = 20.1 kft fitted ...)``.

    K = 2 H p_r/(u_0 sin γ) (Eq. 21) depends on H; rvcomp fits H to the case
    atmosphere over the deflection band (h_1 to h_0), the paper takes
    H = 20 kft. Every report that prints a K names its H this way.

    Parameters
    ----------
    k : float
        K [-].
    scale_height : float
        H [m] it was computed with.
    band : tuple of float
        (h_1, h_0) [m] H was fitted over.
    units : DisplayUnits
        The unit system.
    """
    return (f"K = {k:.3f} (Eq. 21 with H = {format_quantity(scale_height, 'distance', units)} "
            f"fitted over the deflection band {format_quantity(band[0], 'altitude', units)} to "
            f"{format_quantity(band[1], 'altitude', units)})")


def _velocity(value: float, units, scale: float) -> str:
    return format_quantity(value, "velocity", units, signed=True, scale=scale)


def _paper_fig7(units) -> str:
    """The paper's -2.60 ft/s as printed, or converted to the unit system."""
    if units.unit("velocity") == "ft/s":
        return "-2.60 ft/s"
    return format_quantity(PAPER_FIG7_MEAN_V, "velocity", units, digits=3)


def _entry_line(case, units) -> str:
    e = case.entry
    return (f"  entry      h0 = {format_quantity(e.altitude, 'altitude', units)}, "
            f"u0 = {format_quantity(e.speed, 'speed', units)}, "
            f"gamma = {format_quantity(e.flight_path_angle, 'angle', units)}, "
            f"theta0 = {format_quantity(e.angle_of_attack, 'angle', units)}, "
            f"p = {format_quantity(e.roll_rate, 'angular_rate', units)}, motion = {e.motion}")


def _cycle_table(result, units, scale: float) -> list:
    if not result.cycles:
        return ["  no complete precession cycle between entry and the stop altitude"]
    rows = [[str(i), format_quantity(c.altitude_start, "altitude", units),
             format_quantity(c.altitude_end, "altitude", units),
             _velocity(c.mean_v, units, scale), _velocity(c.mean_w, units, scale)]
            for i, c in enumerate(result.cycles, 1)]
    return format_table(["cycle", "from", "to", "mean v", "mean w"], rows).splitlines()


def _dispersion_lines(result, units, scale: float) -> list:
    d = result.dispersion_velocity
    count = len(result.cycles)
    what = (f"mean over {count} complete cycle{'s' if count > 1 else ''}" if count
            else "final V: no complete cycle to average over")
    lines = [f"  net dispersion velocity ({what}): v = {_velocity(d.real, units, scale)}, "
             f"w = {_velocity(d.imag, units, scale)}"]
    if count >= 3:
        m3 = result.mean_over_cycles(0, 3)
        paper = (f"   (paper, Fig. 7: {_paper_fig7(units)})" if is_paper_case(result.case)
                 else "")
        lines.append(f"  mean over the first three cycles:  v = {_velocity(m3.real, units, scale)},"
                     f" w = {_velocity(m3.imag, units, scale)}{paper}")
    if result.case.entry.roll_rate == 0:
        lines.append("  closed form, Eqs. 23 and 26: not meaningful without roll (outside the "
                     "paper's theory)")
    else:
        eq23, eq26 = (_velocity(value, units, scale) for value in
                      (result.closed_form_velocity, result.closed_form_velocity_eq26))
        lines.append(f"  closed form, Eq. 23: {eq23}; Eq. 26: {eq26}")
    drift = result.eq6_drift
    lines.append(f"  Eq. 6 invariant drift: "
                 f"{'0' if drift == 0 else f'{drift:.2e}'} rad/s")
    return lines


def trajectory_data(trajectory) -> dict:
    """Where a 3-D trajectory lands and its Mach numbers, SI (the ``trajectory`` of the JSON).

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
        {downrange, crossrange}.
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


def trajectory_report(trajectory, units) -> str:
    """A 3-D trajectory's report: where it lands, time of flight, impact speed, Mach.

    Parameters
    ----------
    trajectory : Trajectory
        The trajectory to impact.
    units : DisplayUnits
        The unit system.
    """
    return "\n".join(trajectory_lines(trajectory_data(trajectory), units)[1:])


def trajectory_lines(data: dict, units) -> list:
    """The 3-D trajectory's lines: where it lands, its time of flight, Mach, the wind shift.

    Parameters
    ----------
    data : dict
        :func:`trajectory_data` (SI), with
        ``wind_shift_m`` and ``coefficients_at_mach`` where they apply.
    units : DisplayUnits
        The unit system.

    Returns
    -------
    list of str
    """
    lines = []
    if "coefficients_at_mach" in data:
        lines.append(f"  (straight path and closed form with the Mach tables at the "
                     f"deflection altitude, Mach {data['coefficients_at_mach']:.3f})")
    if "impact" in data:
        where = (f"latitude {data['impact']['latitude_deg']:+.6f} deg, longitude "
                 f"{data['impact']['longitude_deg']:+.6f} deg")
    else:
        impact = data["impact_m"]
        where = (f"downrange {format_quantity(impact['downrange'], 'length', units, signed=True)}"
                 f", crossrange "
                 f"{format_quantity(impact['crossrange'], 'length', units, signed=True)}")
    mach = ("" if data["mach_entry"] is None else
            f"; Mach {data['mach_entry']:.3f} at entry, {data['mach_impact']:.3f} at impact")
    lines += ["", f"  3-D trajectory to impact ({data['earth']} Earth): {where}",
              f"    time of flight {format_number(data['time_of_flight_s'], 6)} s, impact speed "
              f"{format_quantity(data['impact_speed_m_s'], 'velocity', units)}{mach}"]
    if "wind_shift_m" in data:
        shift = data["wind_shift_m"]
        down, cross = (format_quantity(shift[key], "length", units, signed=True)
                       for key in ("downrange", "crossrange"))
        lines.append(f"    wind shift of the nominal impact: downrange {down}, crossrange {cross}")
    return lines


def simulation_report(result, units, trajectory: dict | None = None) -> str:
    """The text ``rvcomp simulate`` prints, in ``units``.

    Parameters
    ----------
    result : SimulationResult
        The straight-path simulation.
    units : DisplayUnits
        The unit system (:func:`rvcomp.display.display_units`).
    trajectory : dict, optional
        The 3-D trajectory's summary (:func:`trajectory_lines`), shown after it.

    Returns
    -------
    str
    """
    case = result.case
    # The velocities' rounding floor: a billionth of the entry speed's dispersion scale
    # u_0 θ_0 (zero at θ_0 = 0, where only the role's absolute floor remains).
    scale = 1e3 * case.entry.speed * math.sin(abs(case.entry.angle_of_attack))
    lines = [
        f"rvcomp simulate: {case.name}",
        _entry_line(case, units),
        f"  integrated to {format_quantity(result.altitude[-1], 'altitude', units)} with "
        f"CVODES ({case.simulation.formulation} formulation) in {result.wall_time * 1e3:.1f} ms",
        f"  precession mode: {result.precession_mode}; "
        + ("K undefined without roll (Eq. 21)" if case.entry.roll_rate == 0 else
           k_description(result.K, result.scale_height, result.deflection_band, units)),
        "",
        *_cycle_table(result, units, scale),
        "",
        *_dispersion_lines(result, units, scale),
    ]
    if trajectory is not None:
        lines += trajectory_lines(trajectory, units)
    return "\n".join(lines)
