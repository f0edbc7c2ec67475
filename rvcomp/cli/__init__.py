"""The ``rvcomp`` command line: a thin layer over the public Python API.

Each sub-command lives in its own module ``rvcomp/cli/<name>.py`` with a
``register(subparsers)`` function that adds its parser and sets ``func``.
A user's mistake (a bad case file or option) prints one clear message and
exits with status 2, without a traceback; a solver failure exits with 1.
"""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import os
import shlex
import sys
import warnings

from ..errors import CaseError, PhysicsWarning, RvcompError, SolverError

#: Sub-commands, in the order ``rvcomp --help`` lists them.
COMMANDS = ("simulate", "paper", "verify", "compensate", "montecarlo", "sweep", "trade",
            "table")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every available sub-command."""
    parser = argparse.ArgumentParser(
        prog="rvcomp",
        description=("Re-entry vehicle dispersion from entry angular misalignment "
                     "(D. H. Platus): exact simulation, closed-form theory, verification "
                     "and targeting compensation."),
        epilog="Run 'rvcomp COMMAND --help' for a command's options and examples.",
    )
    from .. import __version__
    parser.add_argument("--version", action="version", version=f"rvcomp {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name in COMMANDS:
        if importlib.util.find_spec(f"rvcomp.cli.{name}") is None:
            continue
        importlib.import_module(f"rvcomp.cli.{name}").register(subparsers)
    return parser


class WarningPrinter:
    """The ``warnings.showwarning`` of a command: each distinct warning once, as one line.

    A study can meet the same warning in many places (every grid point of a
    table, a worker and the main process); the user needs to read it once.
    """

    def __init__(self):
        self.seen = set()

    def __call__(self, message, category, filename, lineno, file=None, line=None):
        """Print ``rvcomp: warning: <message>`` on standard error, unless already printed."""
        prefix = "rvcomp: warning: " if issubclass(category, PhysicsWarning) else "warning: "
        text = f"{prefix}{message}"
        if text not in self.seen:
            self.seen.add(text)
            print(text, file=sys.stderr)


def main(argv=None) -> int:
    """Entry point of the ``rvcomp`` console script; returns the exit status.

    Parameters
    ----------
    argv : list of str, optional
        The arguments; by default the process's.

    Returns
    -------
    int
        0 on success, 2 for a user's mistake, 1 for a solver failure, 130
        when interrupted.
    """
    parser = build_parser()
    argv = sys.argv[1:] if argv is None else list(argv)
    args = parser.parse_args(argv)
    # Warnings print as one line each while the command runs; the caller's hook (a test
    # runner's, a notebook's) is restored afterwards.
    previous = warnings.showwarning
    warnings.showwarning = WarningPrinter()
    try:
        return _run(args, argv)
    finally:
        warnings.showwarning = previous


def interrupted_message(exc: KeyboardInterrupt, argv) -> str:
    """The one line printed on Ctrl-C: for a study, what was saved and how to resume.

    Parameters
    ----------
    exc : KeyboardInterrupt
        The interrupt (a :class:`rvcomp.studies.StudyInterrupted` for a study).
    argv : list of str
        The command's arguments, repeated as the command that resumes.

    Returns
    -------
    str
    """
    done, chunks, out = (getattr(exc, name, None) for name in ("done", "chunks", "out"))
    if chunks is None:
        return "rvcomp: interrupted"
    if out is None:
        return ("rvcomp: interrupted; nothing was saved (give --out FILE to make a study "
                "resumable)")
    return (f"rvcomp: interrupted with {done} of {chunks} chunks saved in {out}; resume with: "
            f"{shlex.join(['rvcomp', *argv])}")


def _run(args, argv) -> int:
    try:
        status = args.func(args)
    except CaseError as exc:
        print(f"rvcomp: error: {exc}", file=sys.stderr)
        return 2
    except SolverError as exc:
        print(f"rvcomp: solver error: {exc}", file=sys.stderr)
        return 1
    except RvcompError as exc:
        print(f"rvcomp: error: {exc}", file=sys.stderr)
        return 1
    except BrokenPipeError:
        # The reader went away (``rvcomp ... | head``): stop quietly, as Unix tools do.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 141
    except OSError as exc:
        # A path the user gave cannot be read or written (a missing folder, no permission).
        where = f" {exc.filename!r}" if getattr(exc, "filename", None) else ""
        print(f"rvcomp: error: cannot access{where}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as exc:
        print(interrupted_message(exc, argv), file=sys.stderr)
        return 130
    return int(status or 0)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
