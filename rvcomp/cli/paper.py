"""``rvcomp paper``: regenerate every figure, table and number of Platus's paper."""

from __future__ import annotations

from ..errors import CaseError
from ._common import (
    HelpFormatter,
    add_force_argument,
    add_units_argument,
    emit_json,
    units_from_args,
)

__all__ = ["EXAMPLES", "register", "run"]

EXAMPLES = """\
examples:
  rvcomp paper                      # report; figures, report.md, paper.json in ./rvcomp-paper
  rvcomp paper --out build/paper    # another folder
  rvcomp paper --json > paper.json  # the same numbers in SI, unit-suffixed keys
  rvcomp paper --units si           # the report and Figs. 7-8 in km, m, m/s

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

By default (--units case) the report and Figs. 7-8 are in the paper's own
English units (kft, ft, ft/s), its values as printed. With --units si they are
in km, m and m/s, and the paper's values are shown converted, with no more
significant digits than it printed them with (its -2.60 ft/s is -0.792 m/s).
The other figures are dimensionless. --json and paper.json are always SI.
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
    add_units_argument(parser)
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
    from ..case import paper_case
    from ..paper import reproduce_paper, write_paper
    from ..paper.write import check_paper_folder
    from ..reports.paper import paper_report

    # Before the work: the folder's parent exists, and nothing of the user's is replaced.
    out = check_paper_folder(args.out, args.force)
    case = paper_case()
    units = units_from_args(args, case)
    try:
        rep = write_paper(out, reproduce_paper(case), force=args.force, units=units)
    except OSError as exc:
        raise CaseError("--out", args.out, f"cannot be written: {exc.strerror or exc}",
                        "command line") from None
    if args.json:
        emit_json(rep.to_dict())
    else:
        print(paper_report(rep, units))
        print(f"written to {out}/: " + ", ".join(f.name for f in rep.files))
    return 0
