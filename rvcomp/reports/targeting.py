"""The text reports of targeting (``rvcomp compensate``, and the results' ``summary()``).

Every number goes through :mod:`rvcomp.display` in the chosen unit system.
Ground vectors are printed as signed components (downrange along the nominal
ground track, crossrange to its right, docs/frames.md); a magnitude is
labelled ``|...|``. What lies below the resolution of the impact points, the
reference integrator's relative tolerance times the range (at θ_0 = 0 the
compensation's corrections, aim offset and sensitivities are rounding
residue), is printed as 0.
"""

from __future__ import annotations

import math

from ..display import format_number, format_quantity, format_table

__all__ = ["compensation_report", "robust_report", "sensitivities_report",
           "closed_form_report", "miss_report", "orientation_sweep_report", "entry_correction_text",
           "ground_vector_text"]

_LABELS = {"flight_path_angle": "flight-path angle", "heading": "heading", "speed": "speed"}

#: The step each sensitivity is shown per: SI unit of the parameter -> system ->
#: (shown unit, its value in SI).
_SENSITIVITY_STEPS = {
    "rad": {"si": ("deg", math.pi / 180), "english": ("deg", math.pi / 180)},
    "rad/s": {"si": ("rev/s", 2 * math.pi), "english": ("rev/s", 2 * math.pi)},
    "m": {"si": ("cm", 0.01), "english": ("in", 0.0254)},
    "m/s": {"si": ("m/s", 1.0), "english": ("ft/s", 0.3048)},
}


def _resolved(value: float, floor: float) -> float:
    """``value``, or 0 where it lies below the resolution ``floor`` (same unit)."""
    return 0.0 if math.isfinite(value) and abs(value) < floor else float(value)


def _length(value: float, units, floor: float = 0.0, signed: bool = True) -> str:
    return format_quantity(_resolved(value, floor), "length", units, signed=signed)


def ground_vector_text(vector, units, floor: float = 0.0) -> str:
    """``downrange +7.213 ft, crossrange +57.03 ft``: both signed components.

    Parameters
    ----------
    vector : GroundOffset or array_like
        (downrange, crossrange) [m].
    units : DisplayUnits
        The unit system.
    floor : float
        Components below it [m] are printed as 0 (rounding residue).
    """
    down, cross = (float(v) for v in vector)
    return f"downrange {_length(down, units, floor)}, crossrange {_length(cross, units, floor)}"


def _impact_floor(result) -> float:
    """The resolution of an impact point [m]: the reference rtol times the range."""
    nominal = float(math.hypot(*result.miss.nominal_impact))
    return result.settings.reference_integrator.rtol * max(nominal, 1.0)


def entry_correction_text(correction, units, floor: float = 0.0, speed: float = 0.0) -> str:
    """``flight-path angle -6.582 µrad (-0.000377 deg), heading +113.8 µrad (+0.00652 deg)``.

    Parameters
    ----------
    correction : EntryCorrection
        The correction [rad, m/s].
    units : DisplayUnits
        The unit system.
    floor : float
        Angles below it [rad] (and speeds below ``floor * speed`` [m/s]) are 0.
    speed : float
        The entry speed u_0 [m/s], scaling the floor of a speed correction.
    """
    parts = []
    for name, value in correction.items():
        if name == "speed":
            shown = _resolved(value, floor * speed)
            parts.append(f"{_LABELS[name]} "
                         f"{format_quantity(shown, 'velocity', units, signed=True)}")
        else:
            shown = _resolved(value, floor)
            parts.append(f"{_LABELS[name]} "
                         f"{format_quantity(shown, 'small_angle', units, signed=True)} "
                         f"({format_quantity(shown, 'angle', units, digits=3, signed=True)})")
    return ", ".join(parts)


def _earth_label(earth) -> str:
    if earth.model != "wgs84":
        return earth.model
    rotation = "rotating" if earth.rotation else "not rotating"
    return f"wgs84 ({'J2' if earth.gravity == 'j2' else 'point-mass'} gravity, {rotation})"


def _degrees(point) -> str:
    return (f"latitude {math.degrees(float(point[0])):+.6f} deg, "
            f"longitude {math.degrees(float(point[1])):+.6f} deg")


def _geodetic_lines(result) -> list:
    """The wgs84 impacts in degrees, the Mach numbers, where they apply."""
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


def _lead_angle_text(result, floor: float) -> str:
    """The closed form's lead angle λ (docs/frames.md), or why it has none."""
    from ..theory.cross_range import deflection_lead_angle

    cf = result.closed_form
    if cf.magnitude < floor:
        return "no deflection, so no lead angle"
    direction = cf.deflection_direction
    lead = deflection_lead_angle(complex(math.cos(direction), math.sin(direction)),
                                 result.case.entry.misalignment_orientation)
    return f"lead angle λ = {math.degrees(lead):+.1f} deg"


def _closed_form_line(result, units, floor: float) -> str:
    cf = result.closed_form
    if cf is None:
        return "  closed form           (only for zero-coning entries)"
    if result.case.entry.roll_rate == 0:
        return ("  closed form           not meaningful without roll (outside the paper's "
                "theory)")
    return (f"  closed form           {ground_vector_text(cf.vector, units, floor)}   (Eq. 27 "
            f"with h1 = {format_quantity(cf.deflection_altitude, 'altitude', units)} of Eq. 30; "
            f"{_lead_angle_text(result, floor)})")


def compensation_report(result, units, robust=None, sensitivities=None) -> str:
    """The text ``rvcomp compensate`` prints, in ``units``.

    Parameters
    ----------
    result : CompensationResult
        The deterministic compensation (:func:`rvcomp.targeting.compensate`).
    units : DisplayUnits
        The unit system (:func:`rvcomp.display.display_units`).
    robust : RobustCompensationResult, optional
        The robust compensation, for its section (:func:`robust_report`).
    sensitivities : MissSensitivities, optional
        The Jacobian of the miss, for its table (:func:`sensitivities_report`).

    Returns
    -------
    str
    """
    s = result.settings
    floor = _impact_floor(result)
    reference = s.reference_integrator
    lines = [
        f"rvcomp compensate: {result.case.name} ({_earth_label(s.earth)} Earth; may change "
        f"{', '.join(_LABELS[v] for v in s.variables)})",
        *_geodetic_lines(result),
        # On wgs84 the target is given in degrees above (the frame's origin).
        *([] if result.earth is not None else
          [f"  target                {ground_vector_text(result.target, units)}"]),
        f"  uncompensated miss    {ground_vector_text(result.miss.vector, units, floor)}   "
        f"(|miss| {_length(result.miss.magnitude, units, floor, signed=False)})",
    ]
    if result.wind_shift is not None:
        shift = ground_vector_text(result.wind_shift, units, floor)
        lines.append(f"  wind shift            {shift}   (of the nominal impact)")
    residual = format_quantity(result.residual_miss, "length", units, digits=3)
    lines += [
        _closed_form_line(result, units, floor),
        # An angle resolves the impact to rtol x range when it is above rtol [rad].
        "  entry correction      "
        + entry_correction_text(result.correction, units, reference.rtol, result.case.entry.speed),
        f"  aim-point offset      {ground_vector_text(result.aim_offset, units, floor)}",
        f"  residual miss         {residual}   (|corrected impact - target|, independent "
        f"re-simulation, {reference.method.upper()} rtol {reference.rtol:g})",
        f"  IPOPT                 {result.solver._report(units)}",
    ]
    if robust is not None:
        lines += ["", robust_report(robust, units)]
    if sensitivities is not None:
        lines += ["", sensitivities_report(sensitivities, units, floor)]
    return "\n".join(lines)


def robust_report(robust, units) -> str:
    """The robust compensation's section: its uncertainty, correction and out-of-sample misses.

    Parameters
    ----------
    robust : RobustCompensationResult
        The robust compensation.
    units : DisplayUnits
        The unit system.

    Returns
    -------
    str
    """
    deterministic = robust.deterministic
    r = deterministic.settings.robust
    angle_floor = deterministic.settings.reference_integrator.rtol
    rows = [[name, *(_length(value, units, signed=False)
                     for value in (stats.rms_miss, stats.mean_miss, stats.max_miss))]
            for name, stats in robust.statistics.items()]
    table = format_table(["strategy", "RMS |miss|", "mean |miss|", "max |miss|"], rows,
                         indent="    ", align="lrrr")
    return "\n".join([
        f"  robust compensation over {robust.samples} scenarios ({r.distribution}: plane "
        f"+-{format_quantity(r.orientation_spread, 'angle', units, digits=3)}, theta0 "
        f"+-{format_quantity(r.angle_of_attack_spread, 'angle', units, digits=3)}, p "
        f"+-{format_quantity(r.roll_rate_spread, 'angular_rate', units, digits=3)})",
        "    entry correction    " + entry_correction_text(
            robust.correction, units, angle_floor, deterministic.case.entry.speed),
        f"    IPOPT               {robust.solver._report(units)}",
        f"    out of sample ({robust.validation_samples} independent scenarios):",
        table,
    ])


def sensitivities_report(sensitivities, units, floor: float = 0.0) -> str:
    """The Jacobian of the miss, per degree, rev/s, cm (in) and m/s (ft/s) of each parameter.

    Parameters
    ----------
    sensitivities : MissSensitivities
        ∂(downrange, crossrange)/∂parameter [m per SI unit].
    units : DisplayUnits
        The unit system.
    floor : float
        The resolution of the miss [m]: an entry whose change over one step
        of its parameter is below it is printed as 0.

    Returns
    -------
    str
    """
    length = units.unit("length")
    rows = []
    for j, (name, si_unit) in enumerate(zip(sensitivities.parameters, sensitivities.units,
                                             strict=True)):
        per, step = _SENSITIVITY_STEPS.get(si_unit, {}).get(units.system, (si_unit, 1.0))
        shown = f"{length}/({per})" if "/" in per or " " in per else f"{length}/{per}"
        cells = [format_number(units.convert(_resolved(float(value) * step, floor), "length"),
                               signed=True)
                 for value in sensitivities.jacobian[:, j]]
        rows.append([name, *cells, shown])
    table = format_table(["parameter", "downrange", "crossrange", "unit"], rows, indent="    ",
                         align="lrrl")
    return "\n".join(["  sensitivities of the miss (forward sensitivities through CVODES):",
                      table])


def closed_form_report(closed_form, units) -> str:
    """The closed-form miss: its components, |Eq. 27|, V̄− of Eq. 23 and h_1 of Eq. 30.

    Parameters
    ----------
    closed_form : ClosedFormMiss
        The paper's prediction.
    units : DisplayUnits
        The unit system.
    """
    cf = closed_form
    return (f"closed-form miss: {ground_vector_text(cf.vector, units)} (|Eq. 27| "
            f"{_length(cf.magnitude, units, signed=False)}); V̄− of Eq. 23 "
            f"{format_quantity(cf.dispersion_velocity, 'velocity', units, signed=True)}, h1 of "
            f"Eq. 30 {format_quantity(cf.deflection_altitude, 'altitude', units)}, deflection "
            f"toward {format_quantity(cf.deflection_direction, 'angle', units, signed=True)} "
            "from up")


def miss_report(miss, units) -> str:
    """One line: the miss's signed components and its magnitude.

    Parameters
    ----------
    miss : Miss
        The miss of a misaligned entry.
    units : DisplayUnits
        The unit system.
    """
    return (f"miss: {ground_vector_text(miss.vector, units)} "
            f"(|miss| {_length(miss.magnitude, units, signed=False)})")


def orientation_sweep_report(sweep, units) -> str:
    """The sweep in a few lines: the planes, the largest |miss|, the lead angle, the mean part.

    Parameters
    ----------
    sweep : OrientationSweep
        The misses of every plane.
    units : DisplayUnits
        The unit system.
    """
    import numpy as np

    magnitudes = np.hypot(sweep.miss[:, 0], sweep.miss[:, 1])
    lines = [
        f"orientation sweep of {sweep.case.name}: {len(sweep.orientations)} planes psi0; "
        f"|miss| from {_length(magnitudes.min(), units, signed=False)} to "
        f"{_length(magnitudes.max(), units, signed=False)}",
        f"  lead angle of the deflection λ = {math.degrees(sweep.deflection_lead()):+.1f} deg "
        "(docs/frames.md)",
        "  mean over the planes (extra drag): "
        + ground_vector_text(sweep.plane_independent_part, units),
    ]
    return "\n".join(lines)
