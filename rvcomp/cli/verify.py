"""``rvcomp verify``: re-derive the paper step by step with sympy and check every step."""

from __future__ import annotations

import time

from .. import io
from ..errors import CaseError
from ._common import HelpFormatter, add_force_argument, check_outputs, emit_json

EXAMPLES = """\
examples:
  rvcomp verify                          # one line per derivation, then the misprints found
  rvcomp verify -v                       # every check with its residual or error
  rvcomp verify --list                   # the derivations and their equations
  rvcomp verify eq18_precession_slope    # only the derivations named
  rvcomp verify --json                   # [{name, equations, verified, discrepancy, ...}]
  rvcomp verify --latex derivations.tex  # the derivation steps as a LaTeX document

exit status: 0 when every derivation is verified, 1 when any check fails.
"""


def register(subparsers) -> None:
    """Add the ``verify`` sub-command to the ``rvcomp`` parser.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``ArgumentParser.add_subparsers`` returned.
    """
    # sympy is imported only when the command runs, so that every other command starts fast.
    parser = subparsers.add_parser(
        "verify", help="re-derive the paper's equations with sympy and check each step",
        description=(
            "Re-derive the analysis of the paper step by step with sympy (Eqs. 6-31, "
            "Appendices A and B) and check each result symbolically and numerically "
            "against the CasADi model, an independent mpmath quadrature of the dispersion "
            "integral, the exact simulation and the paper's stated numbers. Where the printed "
            "paper differs from the derivation, says so and which form is right. "
            "'rvcomp verify --list' names the derivations."),
        epilog=EXAMPLES, formatter_class=HelpFormatter)
    parser.add_argument("names", nargs="*", metavar="NAME",
                        help="run only these derivations (default: all)")
    parser.add_argument("--json", action="store_true",
                        help="print a JSON list of {name, equations, verified, discrepancy, "
                             "checks, notes}")
    parser.add_argument("--latex", metavar="FILE.tex",
                        help="write the derivation steps, checks and discrepancies as a LaTeX "
                             "document")
    parser.add_argument("--list", action="store_true",
                        help="list the derivations and the equations each covers, and exit")
    parser.add_argument("-v", "--verbose", action="store_true",
                        help="list every check with its residual or error, and the notes")
    add_force_argument(parser)
    parser.set_defaults(func=run)


def _equations(result) -> str:
    return ", ".join(e.replace("Eq. ", "") for e in result.equations)


def summary_text(results, wall: float, verbose: bool = False) -> str:
    """One line per derivation, then the printed-paper discrepancies in full.

    Parameters
    ----------
    results : list of DerivationResult
        What :func:`rvcomp.derivations.verify_all` returned.
    wall : float
        Wall time of the derivations [s].
    verbose : bool
        Also every passed check and the notes.

    Returns
    -------
    str
        The lines printed by ``rvcomp verify``.
    """
    width = max(len(r.name) for r in results)
    lines = ["rvcomp verify: the paper's derivations re-derived with sympy", ""]
    for result in results:
        status = "ok" if result.verified else "FAILED"
        line = f"  {status:<6}  {result.name:<{width}}  Eqs. {_equations(result)}"
        if result.discrepancy:
            line += f"  | printed paper: {result.discrepancy}"
        lines.append(line)
        shown = result.checks if verbose else result.failed_checks
        for check in shown:
            mark = "pass" if check.passed else "FAIL"
            lines.append(f"            {mark} [{check.kind}] {check.text}: {check.detail}")
        if verbose:
            lines += [f"            note: {note}" for note in result.notes]
    discrepancies = [d for r in results for d in r.discrepancies]
    if discrepancies:
        lines += ["", "printed paper against the derivation:"]
        for d in discrepancies:
            lines.append(f"  {d.equation}: {d.summary}")
            lines.append(f"      printed: {d.to_dict()['printed']}")
            lines.append(f"      derived: {d.to_dict()['derived']}")
            lines.append(f"      right:   the {d.correct} form; {d.reason}")
    checks = sum(len(r.checks) for r in results)
    verified = sum(r.verified for r in results)
    lines += ["", f"  {verified} of {len(results)} derivations verified ({checks} checks, "
                  f"{sum(1 for r in results for c in r.checks if c.kind == 'symbolic')} "
                  f"symbolic), {len(discrepancies)} printed-paper discrepancies, "
                  f"{wall:.1f} s"]
    return "\n".join(lines)


def run(args) -> int:
    """Run ``rvcomp verify``: re-derive the paper's equations with sympy and report.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.

    Returns
    -------
    int
        0 if every derivation selected is verified, else 1 (an unknown name raises
        :class:`~rvcomp.errors.CaseError`, exit 2).
    """
    check_outputs(args, latex="latex")
    from ..derivations import DERIVATIONS, derivation_names, latex_document, verify_all
    if args.list:
        width = max(len(name) for name in DERIVATIONS)
        for name, func in DERIVATIONS.items():
            print(f"{name:<{width}}  {', '.join(func.equations)}")
        return 0
    for name in args.names:
        if name not in derivation_names():
            raise CaseError("verify NAME", name,
                            "must be one of " + ", ".join(derivation_names()), "command line")
    start = time.perf_counter()
    results = verify_all(args.names or None)
    wall = time.perf_counter() - start
    if args.latex:
        with io.atomic_write(args.latex) as file:
            file.write(latex_document(results))
        io.record_output(args.latex, args.command)
    if args.json:
        emit_json([r.to_dict() for r in results])
    else:
        print(summary_text(results, wall, args.verbose))
        if args.latex:
            print(f"  LaTeX written to {args.latex}")
    return 0 if all(r.verified for r in results) else 1
