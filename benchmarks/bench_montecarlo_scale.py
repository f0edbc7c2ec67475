"""Benchmark: the bookkeeping of a Monte Carlo of a million samples, beside its integration.

Integrating 10⁶ samples (four trajectories each) takes hours on two cores, so
the two parts are measured apart:

Bookkeeping
    The whole ``rvcomp montecarlo`` path — drawing and checking the samples,
    building each chunk's parameter matrices, the chord-Newton arithmetic,
    the chunk tables, writing the partitioned Parquet dataset and the
    statistics read back from it — with the integration (the one mapped
    CasADi call per step, :meth:`MonteCarloStudy._impacts`) replaced by a
    stub returning impact points of the same shape. Run at 10⁴, 10⁵ and 10⁶
    samples on 2 worker processes, each size in a fresh process, with its
    peak memory: ``ru_maxrss`` of the main process and of its largest worker.
Integration
    A real Monte Carlo of a few thousand samples on 2 worker processes:
    samples and trajectories per second.

The ratio printed is the bookkeeping wall time at 10⁶ samples over the
integration time of 10⁶ samples at the measured rate (goal: under 5 %).

Run: ``python benchmarks/bench_montecarlo_scale.py [INTEGRATED_SAMPLES]`` (Markdown).
One size alone: ``python benchmarks/bench_montecarlo_scale.py --bookkeeping N``.
"""

from __future__ import annotations

import json
import os
import resource
import subprocess
import sys
import tempfile
import time
import warnings
from dataclasses import fields

import numpy as np

import rvcomp
from rvcomp import studies
from rvcomp.cli.montecarlo import default_uncertainty
from rvcomp.errors import PhysicsWarning
from rvcomp.studies.montecarlo import MonteCarloResult, MonteCarloStudy, warn_like_simulate

TRAJECTORIES_PER_SAMPLE = 4
WORKERS = 2
SIZES = (10**4, 10**5, 10**6)


class StubStudy(MonteCarloStudy):
    """The Monte Carlo study with its integrations replaced by a closed-form stub.

    The impact point is linear in the entry corrections, with the study's own
    aim Jacobian J_f, plus a miss that grows with θ_0 in the plane ψ_0: the
    chord-Newton steps then converge (every sample counts in the compensated
    statistics) and every column of the table is computed, and differs per
    sample, exactly as in the real study; only the CVODES integrations are gone.
    """

    def _impacts(self, params, threads, labels):
        jacobian = np.linalg.inv(np.asarray(self.aim_inverse))
        d_gamma = params[12] - self.case.entry.flight_path_angle - self.fixed_correction[0]
        d_chi = params[13] - self.fixed_correction[1]
        theta, psi = params[15], params[16]
        return np.vstack([
            jacobian[0, 0] * d_gamma + jacobian[0, 1] * d_chi + 30.0 * np.sin(theta) * np.cos(psi),
            jacobian[1, 0] * d_gamma + jacobian[1, 1] * d_chi + 15.0 * np.sin(theta) * np.sin(psi)])


def bookkeeping(samples: int, folder: str) -> dict:
    """Time the stubbed Monte Carlo of ``samples`` samples, phase by phase, with memory."""
    case = rvcomp.paper_case()
    uncertainty = default_uncertainty(case)
    real = studies.monte_carlo_study(case)      # the target, the fixed compensation, J_f
    study = StubStudy(**{f.name: getattr(real, f.name) for f in fields(MonteCarloStudy)})
    out = os.path.join(folder, "mc.parquet")
    t0 = time.perf_counter()
    source = studies.sample_source(case, uncertainty, samples, 2026)
    extremes = source.check()
    warn_like_simulate(case, extremes)
    t1 = time.perf_counter()
    run = studies.run_study(study, source, workers=WORKERS, out=out, progress=False,
                            command="montecarlo")
    t2 = time.perf_counter()
    summary = MonteCarloResult(run, study, 2026).to_dict()
    assert summary["unconverged_samples"] == 0
    t3 = time.perf_counter()
    files = len([p for p in os.listdir(out) if p.startswith("part-")])
    size = sum(os.path.getsize(os.path.join(out, p)) for p in os.listdir(out))
    return {"samples": samples, "sampling_s": t1 - t0, "chunks_s": t2 - t1,
            "statistics_s": t3 - t2, "total_s": t3 - t0, "files": files,
            "dataset_mb": size / 1e6,
            "maxrss_main_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e3,
            "maxrss_worker_mb": resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1e3,
            "cep_uncompensated_m": summary["cep_m"]["uncompensated"]}


def integration(samples: int) -> dict:
    """A real Monte Carlo of ``samples`` samples on the workers: its rate."""
    case = rvcomp.paper_case()
    uncertainty = default_uncertainty(case)
    studies.monte_carlo(case, 8, 1, uncertainty=uncertainty, progress=False)   # build once
    t0 = time.perf_counter()
    studies.monte_carlo(case, samples, 2026, uncertainty=uncertainty, workers=WORKERS,
                        progress=False)
    wall = time.perf_counter() - t0
    return {"samples": samples, "wall_s": wall, "samples_per_s": samples / wall,
            "trajectories_per_s": TRAJECTORIES_PER_SAMPLE * samples / wall}


def _bookkeeping_in_fresh_process(samples: int) -> dict:
    with tempfile.TemporaryDirectory() as folder:
        done = subprocess.run([sys.executable, __file__, "--bookkeeping", str(samples), folder],
                              capture_output=True, text=True, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def main(integrated: int = 2000) -> None:
    load = os.getloadavg()
    rows = [_bookkeeping_in_fresh_process(n) for n in SIZES]
    rate = integration(integrated)
    print(f"Monte Carlo bookkeeping (integration stubbed) on {WORKERS} workers, "
          f"load average before {load[0]:.2f}, after {os.getloadavg()[0]:.2f}\n")
    print("| samples | sampling + check [s] | chunks + dataset [s] | statistics [s] | total [s] "
          "| files | dataset [MB] | maxrss main [MB] | maxrss worker [MB] |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['samples']:,} | {r['sampling_s']:.2f} | {r['chunks_s']:.2f} | "
              f"{r['statistics_s']:.2f} | {r['total_s']:.2f} | {r['files']} | "
              f"{r['dataset_mb']:.1f} | {r['maxrss_main_mb']:.0f} | {r['maxrss_worker_mb']:.0f} |")
    million = rows[-1]
    integration_s = million["samples"] / rate["samples_per_s"]
    print(f"\nintegration: {rate['samples']} samples in {rate['wall_s']:.1f} s on {WORKERS} "
          f"workers: {rate['samples_per_s']:.1f} samples/s, "
          f"{rate['trajectories_per_s']:.0f} trajectories/s")
    print(f"at that rate 10^6 samples integrate in {integration_s:.0f} s; their bookkeeping "
          f"takes {million['total_s']:.1f} s: {100 * million['total_s'] / integration_s:.2f} % "
          "(goal: under 5 %)")


if __name__ == "__main__":
    if len(sys.argv) > 2 and sys.argv[1] == "--bookkeeping":
        folder = sys.argv[3] if len(sys.argv) > 3 else tempfile.mkdtemp()
        os.makedirs(folder, exist_ok=True)
        warnings.simplefilter("ignore", PhysicsWarning)   # extreme samples beyond 60 deg
        print(json.dumps(bookkeeping(int(sys.argv[2]), folder)))
    else:
        main(int(sys.argv[1]) if len(sys.argv) > 1 else 2000)
