"""Benchmark: the 3-D trajectory on the real Earth against the flat Earth, in one run.

One trajectory to impact on the rotating WGS-84 Earth with Mach tables and a
wind, against today's flat-Earth cost.

Both are the paper's vehicle and entry integrated to impact by the cached
``impact_function`` (CVODES Adams, rtol = atol = 1e-10, the integrator of the
compensation NLP): the flat-Earth paper case, and the same vehicle entering at
28.5 deg N, 80.6 deg W heading east over a rotating J2 Earth with the issue's
Mach tables and a wind profile. The two are timed alternately (interleaved,
so that a change in the machine's load hits both), ``REPEATS`` times each,
after one untimed call that builds and warms the Functions; the ratio of the
medians is the cost of the real Earth. CPU time of the calling thread is
reported beside the wall time (the machine is shared; CPU time is what the
integration costs).

Run: ``python benchmarks/bench_wgs84.py`` (prints Markdown; ``--repeats N``).
"""

from __future__ import annotations

import argparse
import statistics
import time

import tomllib

from rvcomp.case import case_from_dict, paper_case, paper_case_path
from rvcomp.models.integration import DEFAULT_INTEGRATOR
from rvcomp.models.structure import model_structure, trajectory_parameters
from rvcomp.models.trajectory import (
    impact_function,
    integration_statistics,
    trajectory_model,
)
from rvcomp.simulation.trajectory import resolve_ground_frame

REPEATS = 21

REAL_EARTH = {
    "targeting": {"earth": "wgs84"},
    "aerodynamics": {
        "mach": [2, 3, 5, 8, 12, 16, 20, 25, 30],
        "axial_force_coefficient": [0.16, 0.145, 0.13, 0.118, 0.11, 0.105, 0.102, 0.1, 0.1],
        "normal_force_slope": [1.62, 1.68, 1.75, 1.81, 1.86, 1.88, 1.9, 1.9, 1.9],
        "static_margin": ["0.14 ft", "0.15 ft", "0.165 ft", "0.18 ft", "0.19 ft", "0.195 ft",
                          "0.2 ft", "0.2 ft", "0.2 ft"]},
    "wind": {"altitude": ["0 km", "5 km", "10 km", "15 km", "20 km", "30 km"],
             "east": ["5 m/s", "15 m/s", "30 m/s", "40 m/s", "20 m/s", "5 m/s"],
             "north": ["0 m/s", "-3 m/s", "-5 m/s", "-8 m/s", "-2 m/s", "0 m/s"]},
}


def real_earth_case():
    """The paper's vehicle and entry on the rotating WGS-84 Earth, with tables and a wind."""
    data = tomllib.loads(paper_case_path().read_text())
    data["entry"].update(latitude="28.5 deg", longitude="-80.6 deg", azimuth="90 deg")
    data.update(REAL_EARTH)
    return case_from_dict(data)


def _problems():
    flat = paper_case()
    real = real_earth_case()
    earth = resolve_ground_frame(real, real.sections["targeting"].earth)
    return {"flat Earth, constant coefficients (today)":
            (impact_function("flat", "us76", DEFAULT_INTEGRATOR), trajectory_parameters(flat),
             trajectory_model("flat", "us76"), "flat", "us76"),
            "wgs84, J2, rotating, Mach tables, wind":
            (impact_function(model_structure(real, earth), settings=DEFAULT_INTEGRATOR),
             trajectory_parameters(real, earth), None, model_structure(real, earth), None)}


def _steps(structure, atmosphere, p):
    stats = integration_statistics(structure, atmosphere, DEFAULT_INTEGRATOR, p)
    return (stats["steps"], stats["rhs_evaluations"], stats["segments"],
            trajectory_model(structure, atmosphere).rhs.n_instructions())


def measure(repeats: int = REPEATS) -> dict:
    """Interleaved timings: name -> {"wall": [...], "cpu": [...], "steps", "rhs_instructions"}."""
    problems = _problems()
    results = {name: {"wall": [], "cpu": []} for name in problems}
    for function, p, *_ in problems.values():
        function(p=p)  # build and warm up
    for _ in range(repeats):
        for name, (function, p, *_) in problems.items():
            wall, cpu = time.perf_counter(), time.thread_time()
            function(p=p)
            results[name]["cpu"].append(time.thread_time() - cpu)
            results[name]["wall"].append(time.perf_counter() - wall)
    for name, (_, p, _, structure, atmosphere) in problems.items():
        steps, evaluations, segments, instructions = _steps(structure, atmosphere, p)
        results[name].update(steps=steps, evaluations=evaluations, segments=segments,
                             rhs_instructions=instructions)
    return results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=REPEATS)
    args = parser.parse_args()
    results = measure(args.repeats)
    print(f"Medians of {args.repeats} interleaved runs of one trajectory to impact "
          "(CVODES Adams, 1e-10):\n")
    print("| model | wall [ms] | CPU [ms] | steps | rhs evaluations | integrations | "
          "rhs instructions |")
    print("|---|---|---|---|---|---|---|")
    medians = {}
    for name, r in results.items():
        medians[name] = (statistics.median(r["wall"]), statistics.median(r["cpu"]))
        print(f"| {name} | {medians[name][0] * 1e3:.1f} | {medians[name][1] * 1e3:.1f} | "
              f"{r['steps']} | {r['evaluations']} | {r['segments']} | "
              f"{r['rhs_instructions']} |")
    (flat_wall, flat_cpu), (real_wall, real_cpu) = medians.values()
    print(f"\nCost of the real Earth: {real_wall / flat_wall:.2f}x the flat-Earth wall time, "
          f"{real_cpu / flat_cpu:.2f}x its CPU time (goal: at most 1.5x).")


if __name__ == "__main__":
    main()
