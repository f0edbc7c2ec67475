"""Helpers shared by the sub-commands: the case argument and the output options.

Output files follow one policy in every command (:mod:`rvcomp.io`): the
format is the extension's, a missing folder is refused, a file the command
did not write is replaced only with ``--force``, and a folder given as a
file is named. A command adopts it in three calls: :func:`add_force_argument`
when it builds its parser, :func:`check_outputs` first thing in ``run`` (before
any work), and :func:`save_plot` / :func:`emit_json` with the command to
write, which mark the files as the command's own.
"""

from __future__ import annotations

import argparse
import sys
import textwrap

from ..case import Case, load_case, paper_case
from ..errors import CaseError
from ..io import check_output_path, dumps_json, save_figure, write_json
from ..units import parse_quantity

__all__ = ["add_case_argument", "case_from_args", "add_force_argument", "add_units_argument",
           "units_from_args", "option_quantity", "connect_scheduler", "check_outputs",
           "save_plot", "emit_json", "notice", "report_written", "HelpFormatter"]


def add_case_argument(parser: argparse.ArgumentParser) -> None:
    """The optional positional CASE.toml (the paper's case when omitted)."""
    parser.add_argument("case", nargs="?", metavar="CASE.toml",
                        help="case file (TOML with units); default: the paper's case")


def case_from_args(args) -> Case:
    """Load the case named on the command line, or the paper's case."""
    return load_case(args.case) if args.case else paper_case()


def add_force_argument(parser: argparse.ArgumentParser) -> None:
    """``--force``: replace output files the command did not write (or wrote for other inputs)."""
    parser.add_argument("--force", action="store_true",
                        help="replace output files this command did not write, or a finished "
                             "study table of other inputs (never a folder rvcomp did not write)")


def add_units_argument(parser: argparse.ArgumentParser) -> None:
    """``--units {case,si,english}``: the unit system of every printed number and plot axis."""
    parser.add_argument("--units", choices=("case", "si", "english"), default="case",
                        help="units of the printed numbers and the plot axes: the case file's "
                             "own system (English for the paper's case), SI, or English; "
                             "--json is always SI")


def units_from_args(args, case):
    """The :class:`rvcomp.display.DisplayUnits` of ``--units`` for ``case``.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line (its ``units``; ``case`` when absent).
    case : rvcomp.Case
        The case whose file decides ``--units case``.
    """
    from ..display import display_units

    return display_units(case, getattr(args, "units", "case"))


def option_quantity(flag: str, text: str, kind: str, allowed: str, accept=None) -> float:
    """A quantity option [SI], or a CaseError naming the flag and echoing ``text`` as typed.

    Parameters
    ----------
    flag : str
        The option, e.g. ``"--theta0"``.
    text : str
        The value exactly as the user wrote it.
    kind : str
        Unit kind (:data:`rvcomp.units.KINDS`).
    allowed : str
        What is allowed, in the unit the user reads (``"must be in (0, 90) deg"``).
    accept : callable, optional
        ``accept(value_si)`` is true for an allowed value.

    Raises
    ------
    CaseError
        ``<flag> = '<text>': <allowed>`` (exit status 2).
    """
    value = parse_quantity(text, kind, flag)
    if accept is not None and not accept(value):
        raise CaseError(flag, text, allowed)
    return value


def connect_scheduler(address: str):
    """A Dask client on ``--scheduler ADDRESS``, or a CaseError saying why not."""
    try:
        from distributed import Client
    except ImportError:
        raise CaseError("--scheduler", address, "Dask is not installed: pip install "
                        "'rvcomp[dask]'") from None
    try:
        return Client(address, timeout="10s")
    except (OSError, TimeoutError, ValueError) as exc:
        raise CaseError("--scheduler", address, f"cannot connect: {exc}") from None


def check_outputs(args, **kinds) -> dict:
    """Check the output options given, before any work (:func:`rvcomp.io.check_output_path`).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line (its ``command`` and ``force``).
    **kinds
        Attribute of ``args`` -> kind of output, e.g. ``out="table", plot="figure"``;
        the option named in errors is ``--<attribute>``.

    Returns
    -------
    dict
        Attribute -> :class:`rvcomp.io.OutputPath`, for the options given.

    Raises
    ------
    CaseError
        Naming the first option whose path is refused (exit status 2).
    """
    checked = {}
    for name, kind in kinds.items():
        path = getattr(args, name, None)
        if path:
            checked[name] = check_output_path(f"--{name.replace('_', '-')}", path, kind,
                                              force=getattr(args, "force", False),
                                              command=getattr(args, "command", None))
    return checked


def save_plot(args, figure, name: str = "plot") -> None:
    """Write ``figure`` to the path of option ``--<name>``, marked as the command's.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.
    figure : matplotlib.figure.Figure
        The figure; its format is the path's extension's.
    name : str
        The attribute of ``args`` holding the path.
    """
    save_figure(figure, getattr(args, name), option=f"--{name.replace('_', '-')}",
                command=getattr(args, "command", None))


def emit_json(obj, out: str | None = None, command: str | None = None) -> None:
    """Print ``obj`` as JSON, or write it atomically to ``out``.

    Parameters
    ----------
    obj : object
        What :func:`rvcomp.io.to_jsonable` converts; quantities in SI.
    out : str, optional
        File to write; None or empty prints to standard output.
    command : str, optional
        The command writing ``out``, marked as its own (:func:`rvcomp.io.record_output`).
    """
    if out:
        write_json(obj, out, command=command)
    else:
        sys.stdout.write(dumps_json(obj) + "\n")


def notice(args, message: str) -> None:
    """One line on standard error: ``rvcomp <command>: <message>``.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.
    message : str
        What to say.
    """
    print(f"rvcomp {getattr(args, 'command', '')}: {message}", file=sys.stderr)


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
