"""The ``rvcomp`` entry point: how warnings reach the user."""

import warnings

import rvcomp
from rvcomp.cli import WarningPrinter, main


def test_each_distinct_warning_is_printed_once(capsys):
    printer = WarningPrinter()
    for _ in range(3):     # as every grid point of a table meets the same roll rate
        printer("entry.roll_rate = 0: outside the theory", rvcomp.PhysicsWarning, "x.py", 1)
    printer("another", rvcomp.PhysicsWarning, "x.py", 2)
    printer("a library's", DeprecationWarning, "y.py", 3)
    assert capsys.readouterr().err.splitlines() == [
        "rvcomp: warning: entry.roll_rate = 0: outside the theory",
        "rvcomp: warning: another", "warning: a library's"]


def test_the_callers_warning_hook_is_restored(capsys):
    before = warnings.showwarning
    assert main(["simulate", "--json"]) == 0
    assert warnings.showwarning is before
