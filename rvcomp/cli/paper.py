"""``rvcomp paper``: regenerate every figure, table and number of Platus's paper."""

from __future__ import annotations

from ..errors import CaseError
from ._common import HelpFormatter, add_force_argument, emit_json

__all__ = ["EXAMPLES", "register", "run"]

EXAMPLES = """\
examples:
  rvcomp paper                      # report; figures, report.md, paper.json in ./rvcomp-paper
  rvcomp paper --out build/paper    # another folder
  rvcomp paper --json > paper.json  # the same numbers in SI, unit-suffixed keys

what it writes:
  fig4.png       θ/θ0 and ψ̇− against ξ, exact Eqs. 8-9 against small-angle Eqs. 10-11
  fig5.png       Re and Im of G (Eq. 22), positive precession, K = 0.5 ... 8
  fig6.png       the same, negative precession, with Appendix A's inflection points
  fig7_fig8.png  v and w of the exact solution against altitude, Eqs. 23, 26 and the
                 corrected level
  figA1.png      the average value of v(y) (Appendix A)
  report.md      every number the paper states beside rvcomp's, Table 1, the reference
                 density Table 1 implies, the factor of Eq. 28
  paper.json     what --json prints

The report and the figures are in the paper's units (kft, ft, ft/s): every row
compares with a number the paper prints in them, so there is no --units. --json
and paper.json are in SI.
"""


def register(subparsers) -> None:
    """Add the ``paper`` sub-command to the ``rvcomp`` parser.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``ArgumentParser.add_subparsers`` returned.
    """
    parser = subparsers.add_parser(
        "paper", help="regenerate the paper's figures, Table 1 and every number it states",
        description=("Reproduce D. H. Platus's paper for its worked case: Figs. 4-8 and A1 as "
                     "PNG files, Table 1 (with the reference density it implies and with the "
                     "US 1976 density), and a report listing every number the paper states "
                     "with rvcomp's value and the difference."),
        epilog=EXAMPLES, formatter_class=HelpFormatter)
    parser.add_argument("--out", metavar="DIR", default="rvcomp-paper",
                        help="folder for the figures, report.md and paper.json")
    parser.add_argument("--json", action="store_true",
                        help="print the results as JSON (SI, unit-suffixed keys) instead of "
                             "the report")
    add_force_argument(parser)
    parser.set_defaults(func=run)


def run(args) -> int:
    """Run ``rvcomp paper``: write the figures, report.md and paper.json; print the report.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.

    Returns
    -------
    int
        Exit status 0 (an unwritable folder raises :class:`~rvcomp.errors.CaseError`,
        exit 2).
    """
    # Imported here so that building the command line (every command's start) stays light.
    from ..paper import reproduce_paper, write_paper
    from ..paper.write import check_paper_folder
    from ..reports.paper import paper_report

    # Before the work: the folder's parent exists, and nothing of the user's is replaced.
    out = check_paper_folder(args.out, args.force)
    try:
        rep = write_paper(out, reproduce_paper(), force=args.force)
    except OSError as exc:
        raise CaseError("--out", args.out, f"cannot be written: {exc.strerror or exc}",
                        "command line") from None
    if args.json:
        emit_json(rep.to_dict())
    else:
        print(paper_report(rep))
        print(f"written to {out}/: " + ", ".join(f.name for f in rep.files))
    return 0
