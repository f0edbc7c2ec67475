"""A Monte Carlo of the impact points, with and without misalignment compensation.

A population of vehicles enters with misalignments θ_0 (Rayleigh-distributed,
from two independent normal components) in random planes. For each sampled
vehicle, :func:`rvcomp.studies.monte_carlo` integrates the 3-D trajectory to
impact (CVODES, batched with CasADi ``Function.map``) three times:

* **uncompensated**: aimed as if there were no misalignment;
* **compensated**: the targeting model knows this vehicle's θ_0 and plane and
  corrects its entry flight-path angle and heading (the aim equations of the
  compensation NLP of :mod:`rvcomp.targeting`, solved for the whole batch);
* **fixed**: one correction for the nominal θ_0 and plane, applied to all.

Two populations are run: (a) only θ_0 and its plane vary, so the known-
misalignment compensation should leave nothing but integrator noise; (b) the
roll rate and the static margin also vary (5 % each), unknown to the
targeting model, so what remains after compensation is their share of the
misalignment's miss (V̄ of Eq. 23 is proportional to p/x_st). The
uncompensated CEP of (a) is checked against the paper's closed form (Eq. 27
with h_1 of Eq. 30), applied to the same samples.

Run::

    python examples/monte_carlo_compensation.py                 # 1000 samples each, 2 workers
    python examples/monte_carlo_compensation.py --fast          # 48 samples (the test suite)
    python examples/monte_carlo_compensation.py --dask          # (a) again on a local Dask cluster
    python examples/monte_carlo_compensation.py --plot mc.png   # scatter, ellipses, CEP circles
"""

from __future__ import annotations

import argparse
import math
import sys

import numpy as np

import rvcomp
from rvcomp import studies
from rvcomp.theory.ground_miss import closed_form_miss

MISALIGNMENT = """
[uncertainty]
seed = 7
angle_of_attack = {dist = "rayleigh", scale = "3 deg"}
misalignment_orientation = {dist = "uniform", low = "0 deg", high = "360 deg"}
"""

UNKNOWN = """
roll_rate = {dist = "normal", std = "0.1 rev/s"}
"vehicle.static_margin" = {dist = "normal", std = "0.01 ft"}
"""

#: The mean of the Rayleigh distribution above, sigma sqrt(pi/2): the nominal theta0
#: for which the fixed compensation is computed.
NOMINAL_THETA0 = math.radians(3.0) * math.sqrt(math.pi / 2)


def paper_case_with(uncertainty: str, name: str):
    """The paper's case file with an [uncertainty] section appended."""
    from importlib.resources import files

    text = files("rvcomp").joinpath("data/paper_case.toml").read_text(encoding="utf-8")
    case = rvcomp.loads_case(text + uncertainty, source=name, name=name)
    return case.with_entry(angle_of_attack=NOMINAL_THETA0)


def closed_form_cep(case, table) -> float:
    """CEP [m] of the closed-form miss (Eqs. 23, 27, 30) of each sample's θ_0 and plane.

    The closed form is linear in θ_0 (Eq. 23) and h_1 does not depend on it (Eq. 30), so one
    unit-angle evaluation per plane scales to every sample.
    """
    unit = case.with_entry(angle_of_attack=math.radians(1.0))
    misses = np.array([closed_form_miss(unit, psi).vector
                       for psi in table["entry.misalignment_orientation"]])
    misses *= (table["entry.angle_of_attack"].to_numpy() / math.radians(1.0))[:, None]
    return float(np.median(np.hypot(misses[:, 0], misses[:, 1])))


def report(title: str, result) -> dict:
    print(f"\n{title}: {len(result.table)} samples (seed {result.seed}) in "
          f"{result.wall_time:.1f} s")
    print("                                   CEP [m]   mean miss down, cross [m]   "
          "50% ellipse major, minor [m]")
    out = {}
    for which, label in (("uncompensated", "no compensation"),
                         ("compensated", "compensated (known theta0, plane)"),
                         ("fixed", "fixed (nominal theta0, plane)")):
        s = result.statistics(which)
        axes = s["ellipse"]["semi_axes_m"]
        print(f"  {label:33s} {s['cep_m']:9.4g}   {s['mean_miss_m']['downrange']:10.4g} "
              f"{s['mean_miss_m']['crossrange']:10.4g}     {axes[0]:10.4g} {axes[1]:10.4g}")
        out[which] = s["cep_m"]
    print(f"  largest aim residual of the compensation: "
          f"{result.table['aim_residual_m'].max():.2e} m")
    return out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--samples", type=int, default=1000, help="samples per population")
    parser.add_argument("--workers", type=int, default=2, help="local worker processes")
    parser.add_argument("--dask", action="store_true",
                        help="run population (a) again on a local Dask cluster and compare")
    parser.add_argument("--plot", metavar="FILE.png", help="draw population (b)")
    parser.add_argument("--fast", action="store_true", help="48 samples (the test suite)")
    args = parser.parse_args(argv)
    samples = 48 if args.fast else args.samples
    workers = 1 if args.fast else args.workers

    known = paper_case_with(MISALIGNMENT, "misalignment only")
    a = studies.monte_carlo(known, samples, workers=workers, progress=False)
    cep_a = report("(a) misalignment only (theta0 Rayleigh 3 deg, plane uniform)", a)
    predicted = closed_form_cep(known, a.table)
    print(f"  closed form (Eq. 27, h_1 of Eq. 30) on the same samples: CEP {predicted:.4g} m "
          f"({cep_a['uncompensated'] / predicted - 1:+.1%} for the simulation)")

    unknown = paper_case_with(MISALIGNMENT + UNKNOWN, "with unknown errors")
    b = studies.monte_carlo(unknown, samples, workers=workers, progress=False)
    cep_b = report("(b) plus unknown roll rate (0.1 rev/s) and static margin (0.01 ft)", b)
    print(f"  the compensation removes {1 - cep_b['compensated'] / cep_b['uncompensated']:.1%} "
          f"of the CEP; what is left comes from the roll rate and static margin the targeting "
          f"model does not know")
    shared = ["entry.angle_of_attack", "entry.misalignment_orientation"]
    same = a.table[shared].equals(b.table[shared])
    print(f"  (a) and (b) share their theta0 and plane samples (seeded per field): {same}")

    if args.dask:
        from distributed import Client, LocalCluster

        with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                          dashboard_address=None) as cluster, Client(cluster) as client:
            d = studies.monte_carlo(known, samples, client=client, progress=False)
        identical = d.table.equals(a.table)
        print(f"\n(a) on a local Dask cluster (2 workers) in {d.wall_time:.1f} s: "
              f"table identical to the local run: {identical}")
        if not identical:
            return 1

    if args.plot:
        from rvcomp.io import save_figure
        from rvcomp.plotting import plot_monte_carlo

        save_figure(plot_monte_carlo(b), args.plot)
        print(f"\nfigure written to {args.plot}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
