"""``rvcomp montecarlo``: impact points of sampled entries, with and without compensation."""

from __future__ import annotations

import math
import sys
import time

from ..errors import CaseError
from ._common import (
    HelpFormatter,
    add_case_argument,
    add_force_argument,
    add_units_argument,
    case_from_args,
    check_outputs,
    connect_scheduler,
    emit_json,
    notice,
    option_quantity,
    report_written,
    save_plot,
    units_from_args,
)

__all__ = ["EXAMPLES", "register", "default_uncertainty", "run"]

EXAMPLES = """\
examples:
  rvcomp montecarlo --samples 1000 --workers 2   # paper case: theta0 about 20 deg, any plane
  rvcomp montecarlo my_case.toml --seed 3 --json # distributions of its [uncertainty] section
  rvcomp montecarlo --out mc.csv --plot mc.png   # per-sample table (resumable), the scatter
  rvcomp montecarlo --samples 1000000 --workers 2 --out mc.parquet   # a dataset folder
  rvcomp montecarlo --scheduler tcp://host:8786  # on a Dask cluster (pip install 'rvcomp[dask]')

Without an [uncertainty] section the misalignment theta0 is Rayleigh-distributed
with the case's theta0 as its mean, in a plane uniform over 360 deg.
An interrupted run with --out resumes where it stopped when run again; a finished
one is found complete. An existing file is replaced only if this command wrote it
for the same inputs, or with --force; folders are never created.
"""


def register(subparsers) -> None:
    """Add the ``montecarlo`` sub-command to the ``rvcomp`` parser.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``ArgumentParser.add_subparsers`` returned.
    """
    parser = subparsers.add_parser(
        "montecarlo", help="Monte Carlo of the impact points: CEP, covariance ellipse, "
                           "compensated and not",
        description=(
            "Draw samples of the uncertain case fields from a seed, integrate each entry to "
            "impact with the 3-D trajectory (CVODES, batched with CasADi Function.map) and "
            "report the impact points relative to the target without compensation, with the "
            "deterministic compensation of each vehicle's known theta0 and plane, and with the "
            "fixed compensation for the case's nominal theta0 and plane: CEP, mean miss and "
            "the 2-D covariance ellipse of each."),
        epilog=EXAMPLES, formatter_class=HelpFormatter)
    add_case_argument(parser)
    parser.add_argument("--samples", type=int, metavar="N",
                        help="number of samples (default: the [uncertainty] section's, else "
                             "1000)")
    parser.add_argument("--seed", type=int, metavar="S",
                        help="random seed (default: the [uncertainty] section's, else 0)")
    parser.add_argument("--workers", type=int, default=1, metavar="W",
                        help="local worker processes")
    parser.add_argument("--threads", type=int, default=1, metavar="T",
                        help="threads of CasADi's Function.map inside each batch (measured no "
                             "faster than 1 on two cores; use --workers)")
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="submit the batches to this Dask scheduler, e.g. tcp://host:8786")
    parser.add_argument("--chunk-size", type=int, metavar="N",
                        help="samples per chunk, the unit of work, of storage and of resumption "
                             "(default: a few chunks per worker, at most 8192)")
    parser.add_argument("--iterations", type=int, default=2, metavar="N",
                        help="chord-Newton steps of the deterministic compensation")
    parser.add_argument("--max-residual", default="1 cm", metavar="LENGTH",
                        help="aim residual above which a sample's compensation has not "
                             "converged: such samples are counted and left out of the "
                             "compensated statistics")
    parser.add_argument("--out", metavar="FILE",
                        help="write the per-sample table: .parquet (a partitioned dataset "
                             "folder, for large runs; needs pyarrow) or .csv; a rerun resumes "
                             "it, or finds it complete")
    parser.add_argument("--plot", metavar="FILE",
                        help="draw the impact points, 50%% ellipses and CEP circles (.png, "
                             ".pdf, .svg, .jpg, ...: the extension's format)")
    add_units_argument(parser)
    add_force_argument(parser)
    parser.add_argument("--json", action="store_true", help="print the summary as JSON (SI)")
    parser.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    parser.set_defaults(func=run)


def default_uncertainty(case):
    """θ_0 Rayleigh with the case's θ_0 as mean, plane uniform over 360 deg."""
    from ..case.uncertainty import Distribution, Uncertainty

    theta0 = case.entry.angle_of_attack
    if theta0 == 0:
        raise CaseError("[uncertainty]", "(missing)",
                        "the case has theta0 = 0 and no [uncertainty] section: give "
                        "distributions, e.g. angle_of_attack = {dist = \"rayleigh\", "
                        "scale = \"3 deg\"}")
    return Uncertainty((
        Distribution("entry.angle_of_attack", "rayleigh",
                     {"scale": theta0 * math.sqrt(2 / math.pi)}),
        Distribution("entry.misalignment_orientation", "uniform",
                     {"low": 0.0, "high": 2 * math.pi})))


def run(args) -> int:
    """Run ``rvcomp montecarlo``: sample, integrate to impact, print the summary or JSON (SI).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.

    Returns
    -------
    int
        Exit status 0, also when some samples' compensation did not converge
        (they are counted, warned about and left out of the compensated
        statistics; their uncompensated and fixed impacts stand); bad input
        raises :class:`~rvcomp.errors.CaseError`, exit 2.
    """
    from .. import studies
    from ..reports.studies import monte_carlo_report, unconverged_warning

    started = time.perf_counter()
    check_outputs(args, out="table", plot="figure")
    max_residual = option_quantity("--max-residual", args.max_residual, "length",
                                   "must be a positive length, e.g. '1 cm'", lambda v: v > 0)
    case = case_from_args(args)
    units = units_from_args(args, case)
    uncertainty = case.sections.get("uncertainty")
    if uncertainty is None or not uncertainty.distributions:
        uncertainty = default_uncertainty(case)
    samples = args.samples if args.samples is not None else (uncertainty.samples or 1000)
    seed = args.seed if args.seed is not None else (uncertainty.seed or 0)
    if samples < 1:
        raise CaseError("--samples", samples, "must be a positive integer")
    if seed < 0:
        raise CaseError("--seed", seed, "must be a non-negative integer")
    if args.chunk_size is not None and args.chunk_size < 1:
        raise CaseError("--chunk-size", args.chunk_size, "must be a positive integer")
    client = connect_scheduler(args.scheduler) if args.scheduler else None
    try:
        result = studies.monte_carlo(
            case, samples, seed, uncertainty=uncertainty, out=args.out, workers=args.workers,
            threads=args.threads, client=client, chunk_size=args.chunk_size,
            progress=not args.quiet, iterations=args.iterations, max_residual=max_residual,
            force=args.force, notify=lambda message: notice(args, message))
    finally:
        if client is not None:
            client.close()
    wall = time.perf_counter() - started
    result.wall_time = wall
    result.uncertainty = uncertainty
    warning = unconverged_warning(result, units)
    if warning:
        print(f"rvcomp: warning: {warning}", file=sys.stderr)
    if args.plot:
        from ..plotting import plot_monte_carlo
        save_plot(args, plot_monte_carlo(result, units=units))
    if args.json:
        emit_json(result.to_dict())
    else:
        print(monte_carlo_report(result, units))
        report_written(("table", args.out), ("figure", args.plot))
    return 0
