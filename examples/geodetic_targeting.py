"""Target a real vehicle on the real Earth: Mach tables, a rotating WGS-84 Earth, a wind.

The paper's vehicle gets Mach-dependent aerodynamics (the issue's tables:
the static margin shrinks from 0.2 ft above Mach 20 to 0.14 ft at Mach 2, the
axial force grows), enters at 28.5 deg N, 80.6 deg W heading east over the
rotating Earth with J2 gravity, through a jet-stream wind, and is aimed at a
geodetic target 1.6 km from where it would land. The script

1. compensates the misalignment: the entry flight-path angle and azimuth that
   put the misaligned vehicle on the target, checked by an independent
   re-simulation (residual under 1 cm);
2. runs a Monte Carlo of the impacts (θ_0 Rayleigh, plane uniform, the static
   margin table and the density scaled, the wind scaled) and reports the CEP
   about the target in metres on the ground, aimed without compensation and
   with the fixed compensation of the nominal misalignment
   (:func:`rvcomp.studies.monte_carlo` when it takes a wgs84 case; until then
   the same population through :func:`rvcomp.simulation.trajectory.impact_points`);
3. measures the Earth's rotation's effect on the miss over latitude and
   azimuth (the table of ``docs/howto/rotating-earth.md``);
4. draws the time history of the compensated trajectory (altitude, Mach
   number and angle of attack against time) with matplotlib's
   object-oriented API.

Run::

    python examples/geodetic_targeting.py            # 400 samples, the full rotation table
    python examples/geodetic_targeting.py --fast     # 48 samples, two latitudes (the tests)
    python examples/geodetic_targeting.py --plot history.png --history history.csv
"""

from __future__ import annotations

import argparse
import math
import sys

import numpy as np

import rvcomp
from rvcomp import studies
from rvcomp.case.fields import apply_values
from rvcomp.errors import CaseError, SolverError
from rvcomp.models.integration import DEFAULT_INTEGRATOR
from rvcomp.models.structure import model_structure, trajectory_parameters
from rvcomp.simulation.history import write_history
from rvcomp.simulation.trajectory import (
    impact_points,
    miss,
    resolve_ground_frame,
    simulate_trajectory,
)
from rvcomp.targeting import compensate

VEHICLE_AND_ENTRY = """
[vehicle]
mass = "8.703 slug"
roll_inertia = "1.15 slug*ft**2"
transverse_inertia = "15 slug*ft**2"
static_margin = "0.2 ft"
reference_area = "1.767 ft**2"
reference_diameter = "1.5 ft"
axial_force_coefficient = 0.1
normal_force_slope = "1.9 / rad"

[entry]
altitude = "300 kft"
speed = "23 kft/s"
flight_path_angle = "30 deg"
roll_rate = "2 rev/s"
angle_of_attack = "{theta0} deg"
misalignment_orientation = "0 deg"
latitude = "{latitude} deg"
longitude = "-80.6 deg"
azimuth = "{azimuth} deg"
"""

REAL_EARTH = """
[targeting]
earth = "wgs84"
gravity = "j2"
earth_rotation = {rotation}
target_latitude = "28.5 deg"
target_longitude = "-78.99 deg"

[aerodynamics]
mach = [2, 3, 5, 8, 12, 16, 20, 25, 30]
axial_force_coefficient = [0.16, 0.145, 0.13, 0.118, 0.11, 0.105, 0.102, 0.1, 0.1]
normal_force_slope = [1.62, 1.68, 1.75, 1.81, 1.86, 1.88, 1.9, 1.9, 1.9]
static_margin = ["0.14 ft", "0.15 ft", "0.165 ft", "0.18 ft", "0.19 ft", "0.195 ft",
                 "0.2 ft", "0.2 ft", "0.2 ft"]

[wind]
altitude = ["0 km", "5 km", "10 km", "15 km", "20 km", "30 km"]
east = ["5 m/s", "15 m/s", "30 m/s", "40 m/s", "20 m/s", "5 m/s"]
north = ["0 m/s", "-3 m/s", "-5 m/s", "-8 m/s", "-2 m/s", "0 m/s"]

[uncertainty]
seed = 11
angle_of_attack = {{dist = "rayleigh", scale = "6 deg"}}
misalignment_orientation = {{dist = "uniform", low = "0 deg", high = "360 deg"}}
"aerodynamics.static_margin_scale" = {{dist = "normal", std = 0.03}}
"atmosphere.density_scale" = {{dist = "lognormal", sigma = 0.02}}
"wind.scale" = {{dist = "normal", std = 0.05}}
"""

#: The mean of the Rayleigh distribution (6 deg sqrt(π/2)): the vehicle's nominal θ_0.
NOMINAL_THETA0 = 6.0 * math.sqrt(math.pi / 2)


def build_case(latitude=28.5, azimuth=90.0, rotation=True, theta0=NOMINAL_THETA0,
               plain=False):
    """The case file, as text and as a case: a geodetic entry, Mach tables, a wind.

    ``plain`` keeps the paper's constant coefficients and no wind (only the Earth's
    [targeting] section), for the rotation's effect alone.
    """
    sections = REAL_EARTH.format(rotation="true" if rotation else "false")
    if plain:
        sections = sections.split("[aerodynamics]")[0]
    text = VEHICLE_AND_ENTRY.format(theta0=theta0, latitude=latitude, azimuth=azimuth) + sections
    return text, rvcomp.loads_case(text, source="geodetic_targeting", name="geodetic")


def report_compensation(result) -> None:
    print(result.summary())


def monte_carlo_cep(case, result, samples: int) -> dict:
    """CEP [m] of the impacts about the target: with rvcomp.studies when it takes the case.

    Without it, the same population through the model API (:func:`model_monte_carlo`).
    """
    try:
        mc = studies.monte_carlo(case, samples=samples, progress=False)
        return {which: mc.statistics(which)["cep_m"]
                for which in ("uncompensated", "compensated", "fixed")}
    except (CaseError, SolverError) as exc:
        print(f"  rvcomp.studies.monte_carlo cannot take this case yet ({exc});\n"
              "  the same Monte Carlo through the model API instead "
              "(rvcomp.simulation.trajectory.impact_points):")
    return model_monte_carlo(case, result, samples)


def model_monte_carlo(case, result, samples: int) -> dict:
    """The Monte Carlo of :func:`rvcomp.studies.monte_carlo`, written with the model API.

    Every sample is aimed at the target as if it had no misalignment (the aim
    correction of the θ_0 = 0 vehicle: **uncompensated**), then corrected for its
    own θ_0 and plane, which the targeting model knows (**compensated**: one
    Newton step with the exact Jacobian of the impact in the entry angles, from
    the miss of the nominal vehicle with that misalignment), or for the nominal
    misalignment (**fixed**, ``result``). The static margin, the density and the
    wind of each sample stay unknown to the targeting model.
    """
    import casadi as ca

    from rvcomp.models.trajectory import impact_function

    earth, altitude = result.earth, result.settings.impact_altitude
    structure = model_structure(case, earth)
    names = structure.parameter_names
    rows = [names.index(name) for name in ("flight_path_angle", "heading")]
    aim = compensate(case.with_entry(angle_of_attack=0.0)).correction
    table = studies.draw_samples(case, samples=samples)
    known = ("entry.angle_of_attack", "entry.misalignment_orientation")

    def vectors(records):
        return np.column_stack([trajectory_parameters(apply_values(case, r), earth,
                                                      impact_altitude=altitude)
                                for r in records]).T

    def impacts(columns, correction):
        corrected = columns.copy()
        corrected[:, rows] += correction
        return impact_points(corrected, structure, settings=DEFAULT_INTEGRATOR)["impact"]

    true = vectors(table.to_dict("records"))
    aimed = np.array([aim["flight_path_angle"], aim["heading"]])
    # The exact Jacobian of the impact in (γ, χ) at the aimed nominal entry (CVODES
    # forward sensitivities through the CasADi Function).
    impact = impact_function(structure, settings=DEFAULT_INTEGRATOR)
    p = ca.MX.sym("p", len(names))
    jacobian = ca.Function("j", [p], [ca.jacobian(impact(p=p)["impact"], p)])
    nominal = trajectory_parameters(case.with_entry(angle_of_attack=0.0), earth,
                                    impact_altitude=altitude)
    nominal[rows] += aimed
    inverse = np.linalg.inv(np.asarray(jacobian(nominal))[:, rows])
    misses = impacts(vectors(table[list(known)].to_dict("records")), aimed) - result.target
    own = aimed[None, :] - misses @ inverse.T
    fixed = np.array([result.correction["flight_path_angle"], result.correction["heading"]])
    out = {"uncompensated": impacts(true, aimed), "fixed": impacts(true, fixed)}
    corrected = true.copy()
    corrected[:, rows] += own
    out["compensated"] = impact_points(corrected, structure,
                                       settings=DEFAULT_INTEGRATOR)["impact"]
    return {which: studies.circular_error_probable(*(out[which] - result.target).T)
            for which in ("uncompensated", "compensated", "fixed")}


def rotation_effect(latitudes, azimuths, planes) -> list:
    """The miss without and with the Earth's rotation, per latitude, azimuth and plane.

    The paper's vehicle and entry (θ_0 = 20 deg, constant coefficients, no wind), its miss
    measured at its own nominal impact (the ground frame without a target).
    """
    rows = []
    for latitude in latitudes:
        for azimuth in azimuths:
            for plane in planes:
                misses = []
                for rotation in (False, True):
                    _, case = build_case(latitude, azimuth, rotation, theta0=20.0, plain=True)
                    case = case.with_entry(misalignment_orientation=math.radians(plane))
                    earth = resolve_ground_frame(case, case.sections["targeting"].earth)
                    misses.append(miss(case, earth).vector)
                rows.append((latitude, azimuth, plane, *misses))
    return rows


def print_rotation_table(rows) -> None:
    print("  the Earth's rotation and the miss (the paper's vehicle and entry, theta0 = 20 deg, "
          "longitude -80.6 deg):")
    print(f"  {'lat':>4} {'az':>4} {'plane':>5} | {'without rotation [m]':>21} | "
          f"{'with rotation [m]':>19} | {'change [m]':>17}")
    for latitude, azimuth, plane, fixed, rotating in rows:
        change = rotating - fixed
        print(f"  {latitude:4.0f} {azimuth:4.0f} {plane:5.0f} | {fixed[0]:+9.3f} {fixed[1]:+9.3f}"
              f"   | {rotating[0]:+8.3f} {rotating[1]:+8.3f}  | {change[0]:+7.3f} "
              f"{change[1]:+7.3f}")


def plot_history(trajectory, path: str) -> None:
    """Altitude, Mach number and angle of attack against time (matplotlib's OO API)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    figure = Figure(figsize=(7.0, 7.5), layout="constrained")
    FigureCanvasAgg(figure)
    axes = figure.subplots(3, 1, sharex=True)
    t = trajectory.time
    axes[0].plot(t, trajectory.altitude / 1e3, color="tab:blue")
    axes[0].set_ylabel("altitude [km]")
    axes[1].plot(t, trajectory.mach, color="tab:orange")
    axes[1].set_ylabel("Mach number")
    axes[2].plot(t, np.degrees(trajectory.angle_of_attack), color="tab:green", linewidth=0.6)
    axes[2].set_ylabel("angle of attack θ [deg]")
    axes[2].set_xlabel("time since entry [s]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    figure.suptitle("Compensated trajectory: WGS-84 rotating Earth, Mach tables, wind")
    figure.savefig(path, dpi=120)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fast", action="store_true", help="48 samples, a short rotation table")
    parser.add_argument("--samples", type=int, help="Monte Carlo samples (default 400, 48 fast)")
    parser.add_argument("--plot", default="geodetic_history.png", metavar="FILE.png",
                        help="the time-history figure")
    parser.add_argument("--history", metavar="FILE", help="also write the history (.csv/.parquet)")
    args = parser.parse_args(argv)
    samples = args.samples or (48 if args.fast else 400)

    _, case = build_case()
    print("1. compensation toward a geodetic target")
    result = compensate(case)
    report_compensation(result)

    print(f"\n2. Monte Carlo, {samples} samples (theta0 Rayleigh 6 deg, plane uniform, static "
          "margin table +-3 %, density +-2 %, wind +-5 %)")
    cep = monte_carlo_cep(case, result, samples)
    for which, value in cep.items():
        print(f"  CEP {which:<14} {value:8.2f} m")

    latitudes = (0.0, 60.0) if args.fast else (0.0, 30.0, 60.0)
    azimuths = (0.0, 90.0) if args.fast else (0.0, 90.0, 180.0, 270.0)
    print("\n3. rotation effect")
    print_rotation_table(rotation_effect(latitudes, azimuths, (0.0, 90.0)))

    print("\n4. time history of the compensated trajectory")
    e = case.entry
    corrected = case.with_entry(
        flight_path_angle=e.flight_path_angle + result.correction["flight_path_angle"])
    trajectory = simulate_trajectory(corrected, result.earth,
                                     heading=result.correction["heading"])
    plot_history(trajectory, args.plot)
    print(f"  {trajectory.time.size} points, {trajectory.time[-1]:.2f} s, Mach "
          f"{trajectory.mach[0]:.2f} -> {trajectory.mach[-1]:.2f}; impact latitude "
          f"{math.degrees(trajectory.latitude[-1]):+.6f} deg, longitude "
          f"{math.degrees(trajectory.longitude[-1]):+.6f} deg")
    print(f"  figure written to {args.plot}")
    if args.history:
        write_history(trajectory, args.history)
        print(f"  history written to {args.history}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
