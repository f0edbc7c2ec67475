"""Integrator settings and the one translation of CVODES failures into SolverError.

Every model in rvcomp is integrated by CasADi's CVODES interface.
:class:`IntegratorSettings` is the part of an integrator's cache key that says
how (method, tolerances, step budget, JIT); :func:`call_cvodes` calls any
CasADi Function that wraps a CVODES integrator and turns a failure into a
:class:`~rvcomp.errors.SolverError` that names the CVODES flag, what it means,
where the integration stopped and what to do about it (:func:`cvodes_error`).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from ..errors import SolverError

__all__ = ["IntegratorSettings", "DEFAULT_INTEGRATOR", "REFERENCE_INTEGRATOR", "JIT_OPTIONS",
           "cvodes_options", "CVODES_FLAGS", "cvodes_flag", "cvodes_error", "call_cvodes"]


@dataclass(frozen=True)
class IntegratorSettings:
    """CVODES settings of a trajectory integrator (part of the cache key).

    Parameters
    ----------
    method : {"adams", "bdf"}
        Adams-Moulton with functional iteration suits the non-stiff
        oscillation of the axis (about half the steps of BDF at equal
        accuracy); BDF with Newton iteration is the independent check.
    rtol, atol : float
        Tolerances on the scaled states (:data:`STATES`).
    max_steps : int
        Step budget from entry to impact.
    jit : bool
        Compile the right-hand side and its derivatives to machine code with
        the system C compiler (CasADi's ``jit`` with the ``shell`` compiler,
        ``-O3``) when the integrator is built: about a third of a second once
        per structure and process, then each integration runs up to twice as
        fast. Where no compiler is available rvcomp warns and integrates the
        CasADi graph as usual. CasADi writes the generated C and the compiled
        objects to the working folder and removes them at exit; derivative
        functions (sensitivities) are compiled when first used, which for the
        compensation NLP takes several seconds, so the default is off.
    """

    method: str = "adams"
    rtol: float = 1e-10
    atol: float = 1e-10
    max_steps: int = 2_000_000
    jit: bool = False

    def __post_init__(self):
        if self.method not in ("adams", "bdf"):
            raise ValueError(f"method must be 'adams' or 'bdf', got {self.method!r}")
        if not (0 < self.rtol < 1 and 0 < self.atol < 1):
            raise ValueError("rtol and atol must be in (0, 1)")


#: The integrator the targeting NLP and the sensitivities use.
DEFAULT_INTEGRATOR = IntegratorSettings()
#: A second, independent integrator (BDF/Newton, tighter tolerances) for checks and
#: the re-simulation of corrected entries.
REFERENCE_INTEGRATOR = IntegratorSettings(method="bdf", rtol=1e-11, atol=1e-11)


def cvodes_options(settings: IntegratorSettings) -> dict:
    """The CasADi ``cvodes`` plugin options of ``settings``.

    Parameters
    ----------
    settings : IntegratorSettings
        Method, tolerances, step budget and JIT.

    Returns
    -------
    dict
        Options for ``casadi.integrator(..., "cvodes", ...)``.
    """
    # A failing integration is reported once, as a SolverError; SUNDIALS' and CasADi's own
    # warnings would only repeat it on stderr.
    options = {"reltol": settings.rtol, "abstol": settings.atol,
               "max_num_steps": settings.max_steps, "disable_internal_warnings": True,
               "show_eval_warnings": False}
    if settings.method == "adams":
        options.update(linear_multistep_method="adams", nonlinear_solver_iteration="functional")
    if settings.jit:
        options.update(JIT_OPTIONS)
    return options


#: CasADi options that compile an integrator's functions with the system C compiler.
JIT_OPTIONS = {"jit": True, "compiler": "shell",
               "jit_options": {"flags": ["-O3"], "verbose": False}, "jit_cleanup": True}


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


def cvodes_error(integrator, exc: BaseException, where: str, position=None,
                 hint: str = "") -> SolverError:
    """A :class:`SolverError` for a failed call of a CasADi Function wrapping CVODES.

    Parameters
    ----------
    integrator : casadi.Function
        The Function that failed (its ``stats()["tcur"]`` says where an
        integrator stopped).
    exc : BaseException
        The error CasADi raised.
    where : str
        What rvcomp was doing.
    position : callable, optional
        Maps the integrator's last time (its independent variable) to a
        readable position, e.g. an altitude string.
    hint : str, optional
        What the user can do, when the CVODES flag does not say it.

    Returns
    -------
    SolverError
        Solver ``"cvodes"``, the flag and its meaning (or CasADi's last line
        when no flag is named), where, and a hint.
    """
    flag = cvodes_flag(exc)
    meaning, flag_hint = CVODES_FLAGS.get(flag, ("", ""))
    status = flag or (str(exc).strip().splitlines() or [repr(exc)])[-1].strip()
    if meaning:
        status = f"{status}: {meaning}"
    try:
        tcur = float(integrator.stats().get("tcur", math.nan))
    except Exception:  # stats are unavailable when the call failed before stepping
        tcur = math.nan
    if position is not None and math.isfinite(tcur) and tcur > 0:
        where = f"{where}, stopped at {position(tcur)}"
    return SolverError("cvodes", where, status, flag_hint or hint)


def call_cvodes(function, args, where: str, *, position=None, hint: str = ""):
    """Call a CasADi Function that wraps CVODES; raise its failure as a SolverError.

    Parameters
    ----------
    function : casadi.Function
        An integrator, or a Function built on one (mapped or not).
    args : dict or tuple
        Keyword arguments (a dict) or positional arguments (a tuple).
    where : str
        What rvcomp was doing, for the message.
    position : callable, optional
        See :func:`cvodes_error`.
    hint : str, optional
        See :func:`cvodes_error`.

    Returns
    -------
    dict or list
        What ``function`` returns.

    Raises
    ------
    SolverError
        If CVODES (or CasADi around it) fails.
    """
    try:
        return function(**args) if isinstance(args, dict) else function(*args)
    except RuntimeError as exc:
        raise cvodes_error(function, exc, where, position, hint) from None
