"""The report of ``rvcomp table``: a correction table, its model and the model's validation."""

from __future__ import annotations

from ..display import SI_UNITS, format_quantity
from .studies import format_field_value

__all__ = ["correction_table_report"]


def correction_table_report(data: dict, units=None) -> str:
    """What ``rvcomp table`` prints: the grid, the solves, the model and its validation.

    Parameters
    ----------
    data : dict
        What ``rvcomp table --json`` prints (SI).
    units : rvcomp.display.DisplayUnits, optional
        The unit system of the numbers shown; default SI.

    Returns
    -------
    str
    """
    units = units or SI_UNITS
    lines = [f"rvcomp table: {data['case']} ({data['earth']} Earth), {data['points']} grid "
             f"points: {data['solved']} solved, {len(data['failed'])} failed, "
             f"{data['table_wall_s']:.1f} s of solves"]
    for spec in data["grid"]:
        lines.append(f"  grid                  {spec}")
    for failure in data["failed"]:
        point = ", ".join(f"{k} = {format_field_value(k, v, units)}"
                          for k, v in failure["point"].items())
        lines.append(f"  failed at {point}: {failure['message']}")
    model = data["model"]
    lines.append(f"  model                 {model['method']}"
                 + (f" (degree {model['degree']})" if model.get("degree") else "")
                 + f", outputs {', '.join(model['outputs'])}")
    v = data["validation"]
    if v is not None:
        worst = ", ".join(f"{k} = {format_field_value(k, val, units)}"
                          for k, val in v["worst_point"].items()
                          if k not in ("residual_m", "uncompensated_miss_m"))

        def length(value):
            return format_quantity(value, "length", units, digits=3, autoscale=False)

        lines += [
            f"  validation            {v['samples']} random points, residual miss by "
            "re-simulation:",
            f"    max {length(v['max_residual_m'])}, RMS {length(v['rms_residual_m'])}, 95th "
            f"percentile {length(v['p95_residual_m'])}",
            f"    at most {100 * v['max_fraction_of_uncompensated']:.3g} % of the uncompensated "
            f"miss (worst at {worst})",
        ]
    lines.append(f"  wall time             {data['wall_s']:.1f} s")
    return "\n".join(lines)
