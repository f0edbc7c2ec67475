"""Exceptions and warnings raised by rvcomp.

Every error a user can cause by their input is a :class:`CaseError` (or a
subclass of :class:`RvcompError`); the command-line interface prints these
without a traceback and exits with status 2. Failures of a numerical solver
are :class:`SolverError`, which names the solver, where it failed and its own
status.
"""

from __future__ import annotations

import json


class RvcompError(Exception):
    """Base class of every error rvcomp raises on purpose."""


class CaseError(RvcompError, ValueError):
    """An input value that rvcomp cannot accept.

    Parameters
    ----------
    field : str
        Dotted name of the offending field, e.g. ``"entry.speed"``.
    value : object
        The value as given by the user; text is shown between double quotes.
    allowed : str
        What would have been accepted.
    source : str, optional
        Where the value came from (a file name, ``"--param"``...).
    """

    def __init__(self, field: str, value, allowed: str, source: str | None = None):
        self.field = field
        self.value = value
        self.allowed = allowed
        self.source = source
        where = f"{source}: " if source else ""
        super().__init__(f"{where}{field} = {_shown(value)}: {allowed}")


def _shown(value) -> str:
    # Text is echoed between double quotes, as TOML and the shell spell it.
    return json.dumps(str(value), ensure_ascii=False) if isinstance(value, str) else repr(value)


class SolverError(RvcompError, RuntimeError):
    """A numerical solver (CVODES, IPOPT) did not deliver a valid result.

    Parameters
    ----------
    solver : str
        The solver's name, e.g. ``"cvodes"`` or ``"ipopt"``.
    where : str
        What rvcomp was doing, e.g. ``"simulate: paper case to 30 km"``.
    status : str
        The solver's own return status or message.
    hint : str, optional
        What the user can change to make it work.
    """

    def __init__(self, solver: str, where: str, status: str, hint: str = ""):
        self.solver = solver
        self.where = where
        self.status = status
        self.hint = hint
        msg = f"{solver} failed in {where}: {status}"
        if hint:
            msg += f" ({hint})"
        super().__init__(msg)


class PhysicsWarning(UserWarning):
    """Valid input for which an approximation of the paper no longer holds."""
