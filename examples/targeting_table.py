"""A targeting-correction table: the entry correction that cancels a known misalignment.

A targeting model that knows a vehicle's entry misalignment θ_0 and the plane
ψ_0 it lies in can cancel the miss it causes by aiming differently. For each
θ_0 and plane this script:

* integrates the misaligned vehicle from entry to impact in 3-D
  (:func:`rvcomp.models.trajectory.miss`, CVODES) and puts the paper's closed form
  beside it (Eq. 27 with h_1 of Eq. 30, the deflection 90 deg ahead of the
  plane, the in-plane part stretched by 1/sin γ on the ground);
* solves the compensation NLP (:func:`rvcomp.targeting.compensate`, IPOPT with
  the integrator inside) for the smallest change of entry flight-path angle
  and heading whose misaligned trajectory hits the target;
* reports the aim-point offset a targeting model would store, and the residual
  miss measured by an independent re-simulation.

Then, per θ_0, it splits the miss over the planes into the part that does not
depend on the plane (the misaligned vehicle's extra drag shortens the range)
and the first harmonic in ψ_0 (the deflection of Eq. 27), and gives the
linear correction coefficients of the miss at the case
(:func:`rvcomp.models.trajectory.miss_sensitivities`, exact derivatives through CVODES).

Run::

    python examples/targeting_table.py                    # 7 angles x 8 planes, about 30 s
    python examples/targeting_table.py --fast             # 2 angles x 4 planes (the test suite)
    python examples/targeting_table.py my_case.toml --theta0 2 5 10 --planes 12 --out table.csv
"""

from __future__ import annotations

import argparse
import csv
import math
import sys

import numpy as np

import rvcomp
from rvcomp import targeting
from rvcomp.io import atomic_write
from rvcomp.simulation.trajectory import miss_sensitivities
from rvcomp.targeting.orientation import miss_lead_angle

THETA0_DEG = (1.0, 2.0, 5.0, 10.0, 20.0, 30.0, 45.0)
THETA0_DEG_FAST = (5.0, 20.0)

COLUMNS = ("theta0_deg", "plane_deg", "miss_downrange_m", "miss_crossrange_m",
           "closed_form_downrange_m", "closed_form_crossrange_m",
           "flight_path_angle_correction_urad", "heading_correction_urad",
           "aim_offset_downrange_m", "aim_offset_crossrange_m", "residual_miss_m",
           "ipopt_iterations")


def correction_row(case, theta0: float, plane: float) -> dict:
    """Miss, closed form and compensation of one misalignment (θ_0, ψ_0) [rad]."""
    misaligned = case.with_entry(angle_of_attack=theta0, misalignment_orientation=plane)
    result = targeting.compensate(misaligned)
    closed = result.closed_form
    return {
        "theta0_deg": math.degrees(theta0), "plane_deg": math.degrees(plane),
        "miss_downrange_m": result.miss.downrange, "miss_crossrange_m": result.miss.crossrange,
        "closed_form_downrange_m": closed.downrange if closed else math.nan,
        "closed_form_crossrange_m": closed.crossrange if closed else math.nan,
        "flight_path_angle_correction_urad": 1e6 * result.correction["flight_path_angle"],
        "heading_correction_urad": 1e6 * result.correction["heading"],
        "aim_offset_downrange_m": result.aim_offset[0],
        "aim_offset_crossrange_m": result.aim_offset[1],
        "residual_miss_m": result.residual_miss,
        "ipopt_iterations": result.solver.iterations,
    }


def print_table(rows) -> None:
    print("  theta0  plane |  miss down  cross [m] | closed form down cross [m] |"
          "  d(gamma)  d(chi) [urad] | aim offset down cross [m] | residual [m]  IPOPT it.")
    for r in rows:
        print(f"  {r['theta0_deg']:6.1f} {r['plane_deg']:6.1f} | {r['miss_downrange_m']:9.3f} "
              f"{r['miss_crossrange_m']:9.3f} | {r['closed_form_downrange_m']:12.3f} "
              f"{r['closed_form_crossrange_m']:12.3f} | "
              f"{r['flight_path_angle_correction_urad']:9.3f}"
              f" {r['heading_correction_urad']:9.3f}     | {r['aim_offset_downrange_m']:11.3f}"
              f" {r['aim_offset_crossrange_m']:11.3f}  | {r['residual_miss_m']:10.2e}"
              f"  {r['ipopt_iterations']:5d}")


def harmonics(case, rows) -> None:
    """Per θ_0: the plane-independent miss and the first harmonic of the miss in ψ_0."""
    gamma = case.entry.flight_path_angle
    print("\n  per theta0, over the planes: miss = plane-independent part + first harmonic in psi0")
    print("  theta0 | plane-independent down cross [m] | harmonic |deflection| [m] "
          "(cross plane)   Eq. 27 [m] | lead angle λ [deg]")
    for theta0 in sorted({r["theta0_deg"] for r in rows}):
        group = [r for r in rows if r["theta0_deg"] == theta0]
        psi = np.radians([r["plane_deg"] for r in group])
        miss = np.array([[r["miss_downrange_m"], r["miss_crossrange_m"]] for r in group])
        closed = np.array([[r["closed_form_downrange_m"], r["closed_form_crossrange_m"]]
                           for r in group])
        mean = miss.mean(axis=0)
        # The ground miss mapped back to the cross plane: downrange x sin(gamma), crossrange.
        cross_plane = miss[:, 0] * math.sin(gamma) + 1j * miss[:, 1]
        harmonic = np.mean(cross_plane * np.exp(-1j * psi))
        eq27 = float(np.max(np.abs(closed[:, 1])))
        # λ from the plane to the deflection, + toward increasing psi (docs/frames.md).
        lead = math.degrees(miss_lead_angle(miss, psi, gamma))
        print(f"  {theta0:6.1f} | {mean[0]:14.3f} {mean[1]:14.3f}   | {abs(harmonic):28.3f}"
              f"   {eq27:10.3f} | {lead:8.1f}")


def sensitivities(case) -> None:
    s = miss_sensitivities(case)
    print(f"\n  linear correction coefficients at the case (theta0 = "
          f"{math.degrees(case.entry.angle_of_attack):g} deg, plane = "
          f"{math.degrees(case.entry.misalignment_orientation):g} deg), AD through CVODES:")
    print("    parameter                 d(downrange)   d(crossrange)   per")
    for j, (name, unit) in enumerate(zip(s.parameters, s.units, strict=True)):
        print(f"    {name:24s} {s.jacobian[0, j]:14.5g}  {s.jacobian[1, j]:14.5g}   {unit}")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("case", nargs="?", metavar="CASE.toml",
                        help="case file (default: the paper's case)")
    parser.add_argument("--theta0", nargs="+", type=float, metavar="DEG",
                        help=f"misalignment angles [deg] (default: {THETA0_DEG})")
    parser.add_argument("--planes", type=int, default=8,
                        help="misalignment planes evenly spread over 360 deg (default: 8)")
    parser.add_argument("--out", metavar="FILE.csv", help="also write the table as CSV")
    parser.add_argument("--fast", action="store_true",
                        help="two angles and four planes (the test suite)")
    args = parser.parse_args(argv)
    case = rvcomp.load_case(args.case) if args.case else rvcomp.paper_case()
    theta0s = args.theta0 or (THETA0_DEG_FAST if args.fast else THETA0_DEG)
    planes = 4 if args.fast else args.planes
    if planes < 3:
        parser.error("--planes must be at least 3 (the first harmonic needs them)")
    print(f"targeting corrections for {case.name}: entry h0 = {case.entry.altitude:.0f} m, "
          f"u0 = {case.entry.speed:.1f} m/s, gamma = "
          f"{math.degrees(case.entry.flight_path_angle):g} deg, "
          f"p = {case.entry.roll_rate / (2 * math.pi):g} rev/s")
    rows = [correction_row(case, math.radians(t), 2 * math.pi * k / planes)
            for t in theta0s for k in range(planes)]
    print_table(rows)
    harmonics(case, rows)
    sensitivities(case)
    if args.out:
        with atomic_write(args.out) as f:
            writer = csv.DictWriter(f, COLUMNS, lineterminator="\n")
            writer.writeheader()
            writer.writerows(rows)
        print(f"\n  table written to {args.out}")
    worst = max(r["residual_miss_m"] for r in rows)
    print(f"\n  largest residual miss after compensation: {worst:.2e} m over {len(rows)} solves")
    return 0 if worst < 0.01 else 1


if __name__ == "__main__":
    sys.exit(main())
