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
    case_from_args,
    check_outputs,
    emit_json,
    notice,
    report_written,
    save_plot,
)

__all__ = ["EXAMPLES", "register", "default_uncertainty", "connect", "display_unit_of",
           "summary_text", "unconverged_warning", "run"]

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


def connect(address: str):
    """A Dask client on ``address``, or a CaseError saying why not."""
    try:
        from distributed import Client
    except ImportError:
        raise CaseError("--scheduler", address, "Dask is not installed: pip install "
                        "'rvcomp[dask]'") from None
    try:
        return Client(address, timeout="10s")
    except (OSError, TimeoutError, ValueError) as exc:
        raise CaseError("--scheduler", address, f"cannot connect: {exc}") from None


#: Units the distributions of angles and angular rates are shown in.
_READABLE_UNITS = {"angle": "deg", "angular_rate": "rev/s"}


def display_unit_of(field: str, case=None) -> str:
    """The unit a distribution of study field ``field`` is shown in.

    Angles in deg and angular rates in rev/s; another quantity in the unit the
    case file wrote it in (``case.units``), else its SI unit; ``""`` for a
    dimensionless field.

    Parameters
    ----------
    field : str
        A key of :data:`rvcomp.case.fields.STUDY_FIELDS`.
    case : Case, optional
        The case whose file's units are preferred.

    Returns
    -------
    str
        A unit pint understands, or ``""``.
    """
    from ..case.fields import STUDY_FIELDS
    from ..units import KINDS

    kind = STUDY_FIELDS[field]
    if kind in _READABLE_UNITS:
        return _READABLE_UNITS[kind]
    units = getattr(case, "units", None) or {}
    return units.get(field, KINDS[kind][0])


def _describe(distribution, case=None) -> str:
    from ..case.fields import STUDY_FIELDS
    from ..units import KINDS, convert

    si_unit = KINDS[STUDY_FIELDS[distribution.field]][0]
    unit = display_unit_of(distribution.field, case)

    def shown(name, value):
        if name == "sigma" or not unit:   # the log-normal sigma is dimensionless
            return f"{name} = {value:.4g}"
        return f"{name} = {convert(value, si_unit, unit):.4g} {unit}"

    params = ", ".join(shown(k, v) for k, v in distribution.parameters.items())
    return f"{distribution.field}: {distribution.kind}({params})"


def summary_text(result, uncertainty, wall: float) -> str:
    """The readable summary: the distributions, then CEP, mean miss and ellipse per strategy.

    Parameters
    ----------
    result : MonteCarloResult
        The study (:func:`rvcomp.studies.monte_carlo`).
    uncertainty : Uncertainty
        The distributions sampled, shown in deg, rev/s or the case file's units.
    wall : float
        Wall time of the run [s].

    Returns
    -------
    str
        The lines printed by ``rvcomp montecarlo``; the miss statistics in m.
    """
    d = result.to_dict()
    how = ("read from the complete table" if result.run.was_complete
           else f"to impact in {wall:.2f} s")
    lines = [f"rvcomp montecarlo: {result.study.case.name}, {d['samples']} samples "
             f"(seed {d['seed']}) {how}",
             *[f"  {_describe(u, result.study.case)}" for u in uncertainty.distributions],
             f"  target: downrange {d['target_m']['downrange']:.1f} m, crossrange "
             f"{d['target_m']['crossrange']:.3f} m ({result.study.earth.model} Earth)",
             "",
             f"  {'':34}{'CEP [m]':>12}{'mean miss down, cross [m]':>30}"
             f"{'50% ellipse major, minor [m], angle [deg]':>46}"]
    names = {"uncompensated": "no compensation",
             "compensated": "compensated (known theta0, plane)",
             "fixed": "fixed (nominal theta0, plane)"}
    for key, name in names.items():
        s = result.statistics(key)
        e = s["ellipse"]
        lines.append(f"  {name:34}{s['cep_m']:>12.4g}"
                     f"{s['mean_miss_m']['downrange']:>15.4g}"
                     f"{s['mean_miss_m']['crossrange']:>15.4g}"
                     f"{e['semi_axes_m'][0]:>16.4g}{e['semi_axes_m'][1]:>15.4g}"
                     f"{math.degrees(e['angle_rad']):>15.4g}")
    lines.append(f"  largest aim residual of the deterministic compensation: "
                 f"{d['max_aim_residual_m']:.3g} m")
    if d["unconverged_samples"]:
        lines.append(f"  compensation not converged (aim residual above "
                     f"{d['max_residual_m']:.3g} m) for {d['unconverged_samples']} of "
                     f"{d['samples']} samples: left out of the compensated statistics "
                     f"({d['statistics']['compensated']['samples']} samples)")
    return "\n".join(lines)


def unconverged_warning(result) -> str | None:
    """The warning printed when some samples' compensation did not converge, else None.

    Parameters
    ----------
    result : MonteCarloResult
        The study.

    Returns
    -------
    str or None
    """
    c = result.convergence()
    if not c["unconverged"]:
        return None
    return (f"the compensation did not converge for {c['unconverged']} of {result.samples} "
            f"samples (aim residual above --max-residual {c['max_residual_m']:.3g} m; largest "
            f"{c['largest_residual_m']:.3g} m): their compensated impacts are left out of the "
            "compensated statistics")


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
    from ..units import parse_quantity

    started = time.perf_counter()
    check_outputs(args, out="table", plot="figure")
    max_residual = parse_quantity(args.max_residual, "length", "--max-residual")
    case = case_from_args(args)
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
    if not max_residual > 0:
        raise CaseError("--max-residual", args.max_residual, "must be a positive length")
    client = connect(args.scheduler) if args.scheduler else None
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
    warning = unconverged_warning(result)
    if warning:
        print(f"rvcomp: warning: {warning}", file=sys.stderr)
    if args.plot:
        from ..plotting import plot_monte_carlo
        save_plot(args, plot_monte_carlo(result))
    if args.json:
        emit_json(result.to_dict())
    else:
        print(summary_text(result, uncertainty, wall))
        report_written(("table", args.out), ("figure", args.plot))
    return 0
