"""Helpers shared by the sub-commands: the case argument and output options."""

from __future__ import annotations

import argparse
import sys

from ..case import Case, load_case, paper_case
from ..io import dumps_json, write_json


def add_case_argument(parser: argparse.ArgumentParser) -> None:
    """The optional positional CASE.toml (the paper's case when omitted)."""
    parser.add_argument("case", nargs="?", metavar="CASE.toml",
                        help="case file (TOML with units); default: the paper's case")


def case_from_args(args) -> Case:
    """Load the case named on the command line, or the paper's case."""
    return load_case(args.case) if args.case else paper_case()


def emit_json(obj, out: str | None = None) -> None:
    """Print ``obj`` as JSON, or write it atomically to ``out``."""
    if out:
        write_json(obj, out)
    else:
        sys.stdout.write(dumps_json(obj) + "\n")


class HelpFormatter(argparse.RawDescriptionHelpFormatter, argparse.ArgumentDefaultsHelpFormatter):
    """Keeps the examples in epilogs as written and shows defaults."""
