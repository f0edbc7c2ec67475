"""Integrator settings, the integrators they build, and the translation of failures.

:class:`IntegratorSettings` is the part of an integrator's cache key that says
how a model is integrated (method, tolerances, step budget, compiled code);
:func:`build_integrator` builds the integrator of a model for them:

- ``"adams"`` and ``"bdf"``: CasADi's CVODES interface (Adams-Moulton with
  functional iteration, or BDF with Newton iteration), with exact forward
  sensitivities (what the targeting NLP and every Jacobian use). With
  ``jit`` (the default), the functions CVODES calls (the right-hand side,
  its Jacobian and its forward derivatives) are compiled once per user and
  kept on disk (:mod:`rvcomp.models.jit`), and the integrator calls the
  compiled library instead of CasADi's virtual machine.
- ``"dop853"``: the explicit DOP853 method compiled with the right-hand side
  (:mod:`rvcomp.models.dop853`), several times cheaper than CVODES for a
  trajectory to impact (CVODES spends about 2 µs per step on itself), but
  without sensitivities. Where nothing can be compiled it falls back, after
  one warning, to CVODES Adams at tolerances that give the same accuracy.

:func:`call_cvodes` calls any CasADi Function that wraps an integrator and
turns a failure into a :class:`~rvcomp.errors.SolverError` that names the
CVODES flag (or the DOP853 failure), what it means, where the integration
stopped and what to do about it (:func:`cvodes_error`).
"""

from __future__ import annotations

import math
import re
from dataclasses import replace

import casadi as ca

from ..errors import SolverError

__all__ = ["METHODS", "IntegratorSettings", "DEFAULT_INTEGRATOR", "REFERENCE_INTEGRATOR",
           "IMPACT_INTEGRATOR", "VERIFICATION_INTEGRATOR", "FALLBACK_TOLERANCE_FACTOR",
           "JIT_OPTIONS", "cvodes_options", "build_integrator", "CVODES_FLAGS", "DOP853_FAILURE",
           "DOP853_HINT", "cvodes_flag", "cvodes_error", "call_cvodes"]

from ..case.integrator import (  # noqa: F401
    DEFAULT_INTEGRATOR,
    FALLBACK_TOLERANCE_FACTOR,
    IMPACT_INTEGRATOR,
    METHODS,
    REFERENCE_INTEGRATOR,
    VERIFICATION_INTEGRATOR,
    IntegratorSettings,
)


def cvodes_options(settings: IntegratorSettings) -> dict:
    """The CasADi ``cvodes`` plugin options of ``settings``.

    Parameters
    ----------
    settings : IntegratorSettings
        Method, tolerances and step budget (``"adams"`` or ``"bdf"``).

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
        # Functional iteration solves no linear system, so the second-order correction of the
        # sensitivities' Newton matrix is never used: without it the sensitivity integrators
        # need no Jacobian-times-vector function (less code to compile).
        options.update(linear_multistep_method="adams", nonlinear_solver_iteration="functional",
                       augmented_options={"second_order_correction": False})
    return options


#: CasADi's own per-process JIT options (compile at every process start; rvcomp's compiled
#: code is cached on disk by :mod:`rvcomp.models.jit` instead).
JIT_OPTIONS = {"jit": True, "compiler": "shell",
               "jit_options": {"flags": ["-O3"], "verbose": False}, "jit_cleanup": True}


def build_integrator(name: str, dae: dict, t_out, settings: IntegratorSettings,
                     cvodes_extra: dict | None = None) -> ca.Function:
    """The integrator of an ODE from t = 0 to the output times, as ``settings`` say.

    Parameters
    ----------
    name : str
        Name of the integrator (a C identifier).
    dae : dict
        ``{"x": x, "p": p, "t": t, "ode": dx/dt}`` in CasADi SX.
    t_out : sequence of float
        Output times, increasing, > 0.
    settings : IntegratorSettings
        Method, tolerances, step budget, compiled code.
    cvodes_extra : dict, optional
        More CVODES options (e.g. ``step0``), used when the integrator is CVODES.

    Returns
    -------
    casadi.Function
        ``(x0, p) -> xf`` (one column of xf per output time); a CVODES
        integrator, or the DOP853 Function (which also outputs ``stats``).
    """
    t_out = [float(t) for t in t_out]
    if settings.method == "dop853":
        integrator = _dop853_integrator(name, dae, t_out, settings) if settings.jit else None
        if integrator is not None:
            return integrator
        factor = FALLBACK_TOLERANCE_FACTOR
        settings = replace(settings, method="adams", rtol=settings.rtol * factor,
                           atol=settings.atol * factor)
    options = dict(cvodes_options(settings), **(cvodes_extra or {}))
    if settings.jit:
        integrator = _compiled_cvodes(name, dae, t_out, settings.method, options)
        if integrator is not None:
            return integrator
    return ca.integrator(name, "cvodes", dae, 0.0, t_out, options)


def _dop853_integrator(name, dae, t_out, settings):
    """``(x0, p) -> (xf, stats)`` by the compiled DOP853, or None."""
    from .dop853 import dop853_function

    rhs = ca.Function(f"{name}_ode", [dae["x"], dae["p"], dae["t"]], [dae["ode"]])
    core = dop853_function(f"{name}_dop853", rhs, t_out)
    if core is None:
        return None
    x0 = ca.MX.sym("x0", rhs.size_in(0))
    p = ca.MX.sym("p", rhs.size_in(1))
    xf, stats = core(x0, p, ca.DM([settings.rtol, settings.atol, settings.max_steps]))
    return ca.Function(name, [x0, p], [xf, stats], ["x0", "p"], ["xf", "stats"])


def _compiled_cvodes(name, dae, t_out, method, options):
    """A CVODES integrator whose functions come from a compiled library, or None.

    CVODES asks its DAE (the "oracle") for the functions it calls by name; an
    oracle loaded with ``casadi.external`` from a library that holds them
    hands over the compiled ones. The library holds what the integrator and
    its forward-sensitivity integrators ask for: the DAE, ``daeF``, ``jacF``
    and the forward derivatives of ``daeF`` in 1 and 2 directions (other
    numbers of directions map the 1-direction one), and for BDF the
    Jacobian-times-vector ``jtimesF`` and its derivatives.
    """
    from .jit import generate_source, load_functions

    reference = ca.integrator(name, "cvodes", dae, 0.0, t_out, options)
    functions = [reference.get_function(f) for f in ("dae", "daeF", "jacF")]
    rhs = functions[1]
    functions += [rhs.forward(1), rhs.forward(2)]
    if method == "bdf":
        sensitivity = reference.forward(1).get_function(f"fsens1_{name}")
        times = sensitivity.get_function("jtimesF")
        functions += [times, times.forward(1), times.forward(2)]
    # Adjoint sensitivities (reverse mode, e.g. the gradient of a scalar objective) integrate
    # the DAE's reverse derivative backwards: the oracle's adj1_dae and what CVODES builds
    # from it.
    adjoint = reference.reverse(1).get_function(f"asens1_{name}")
    functions += [functions[0].reverse(1), adjoint.get_function("daeB"),
                  adjoint.get_function("quadB")]
    library = f"{name}_cvodes"
    loaded = load_functions(generate_source(functions, library), library, ["dae"])
    if loaded is None:
        return None
    return ca.integrator(name, "cvodes", loaded["dae"], 0.0, t_out, options)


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

#: What a failed DOP853 integration reports (CasADi passes on only that it failed).
DOP853_FAILURE = ("the integration failed: the step budget (max_steps) was exhausted, the step "
                  "size underflowed, or a state became non-finite")
DOP853_HINT = "raise max_steps, or check the case for extreme values"


def _uses_dop853(function) -> bool:
    """Whether a Function is, or calls, a compiled DOP853 integration."""
    try:
        names = [function.name()] + [f.name() for f in function.find_functions()]
    except Exception:  # not a Function, or one that cannot list what it calls
        return False
    return any(name.endswith("_dop853") for name in names)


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
        when no flag is named), where, and a hint; solver ``"dop853"`` and
        :data:`DOP853_FAILURE` when a compiled DOP853 integration failed.
    """
    flag = cvodes_flag(exc)
    if flag is None and _uses_dop853(integrator):
        return SolverError("dop853", where, DOP853_FAILURE, hint or DOP853_HINT)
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
