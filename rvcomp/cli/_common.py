"""Helpers shared by the sub-commands: the case argument and output options."""

from __future__ import annotations

import argparse
import sys
import textwrap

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
    """Print ``obj`` as JSON, or write it atomically to ``out``.

    Parameters
    ----------
    obj : object
        What :func:`rvcomp.io.to_jsonable` converts; quantities in SI.
    out : str, optional
        File to write; None or empty prints to standard output.
    """
    if out:
        write_json(obj, out)
    else:
        sys.stdout.write(dumps_json(obj) + "\n")


def report_written(*outputs) -> None:
    """Tell the user which files a command wrote: pairs of (label, path or None)."""
    for label, path in outputs:
        if path:
            print(f"  {label} written to {path}")


class HelpFormatter(argparse.HelpFormatter):
    """Wraps prose paragraphs, keeps indented lines (examples) as written, shows real defaults."""

    def _fill_text(self, text, width, indent):
        paragraphs = []
        for block in text.split("\n\n"):
            lines = block.splitlines()
            if any(line.startswith("  ") for line in lines) or block.rstrip().endswith(":"):
                paragraphs.append("\n".join(indent + line for line in lines))
            else:
                paragraphs.append(textwrap.fill(" ".join(lines), width, initial_indent=indent,
                                                subsequent_indent=indent))
        return "\n\n".join(paragraphs)

    def _get_help_string(self, action):
        text = action.help or ""
        if "%(default)" not in text and action.default not in (None, False, argparse.SUPPRESS) \
                and action.option_strings:
            text += " (default: %(default)s)"
        return text
