"""Solver diagnostics: CVODES failures as :class:`~rvcomp.errors.SolverError`.

CasADi reports a failed SUNDIALS call as a ``RuntimeError`` whose text holds
the CVODES return flag. :func:`cvodes_error` extracts it, explains it, and
says where the integration stopped (CasADi keeps the integrator's last time in
``stats()["tcur"]``).
"""

from __future__ import annotations

import math
import re

from ..errors import SolverError

#: What the CVODES return flags mean, and what a user can do about them.
CVODES_FLAGS = {
    "CV_TOO_MUCH_WORK": ("the step budget (max_steps) was exhausted between two output points",
                         "raise simulation.max_steps or loosen simulation.rtol/atol"),
    "CV_TOO_MUCH_ACC": ("the tolerances asked for more accuracy than the arithmetic allows",
                        "loosen simulation.rtol/atol"),
    "CV_ERR_FAILURE": ("the local error test failed repeatedly (a near-singular or stiff state)",
                       "check the case for extreme values"),
    "CV_CONV_FAILURE": ("the corrector failed to converge repeatedly",
                        "check the case for extreme values"),
    "CV_RHSFUNC_FAIL": ("the right-hand side could not be evaluated (a NaN or an atmosphere "
                        "query out of range)", "check that the atmosphere covers the trajectory"),
}

_FLAG = re.compile(r'"(CV_[A-Z_]+)"')


def cvodes_flag(exc: BaseException) -> str | None:
    """The CVODES return flag named in a CasADi error, if any."""
    match = _FLAG.search(str(exc))
    return match.group(1) if match else None


def cvodes_error(integrator, exc: BaseException, where: str, position=None) -> SolverError:
    """A :class:`SolverError` for a failed CasADi CVODES integrator call.

    Parameters
    ----------
    integrator : casadi.Function
        The integrator that failed.
    exc : BaseException
        The error CasADi raised.
    where : str
        What rvcomp was doing.
    position : callable, optional
        Maps the integrator's last time (its independent variable) to a
        readable position, e.g. an altitude string.
    """
    flag = cvodes_flag(exc)
    meaning, hint = CVODES_FLAGS.get(flag, ("", ""))
    status = flag or (str(exc).strip().splitlines() or [repr(exc)])[-1]
    if meaning:
        status = f"{status}: {meaning}"
    try:
        tcur = float(integrator.stats().get("tcur", math.nan))
    except Exception:  # stats are unavailable when the call failed before stepping
        tcur = math.nan
    if position is not None and math.isfinite(tcur) and tcur > 0:
        where = f"{where}, stopped at {position(tcur)}"
    return SolverError("cvodes", where, status, hint)
