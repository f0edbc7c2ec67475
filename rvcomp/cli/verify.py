"""``rvcomp verify``: re-derive the paper step by step with sympy and check every step."""

from __future__ import annotations

import time

from .. import io
from ..errors import CaseError
from ._common import HelpFormatter, add_force_argument, check_outputs, emit_json

__all__ = ["EXAMPLES", "register", "run"]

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
    from ..reports.paper import verification_report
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
        print(verification_report(results, wall, args.verbose))
        if args.latex:
            print(f"  LaTeX written to {args.latex}")
    return 0 if all(r.verified for r in results) else 1
