"""How a case is integrated: the integrator settings and their named presets.

:class:`IntegratorSettings` is part of a case's ``[targeting]`` section and the
cache key of every integrator :mod:`rvcomp.models.integration` builds; the
presets below are the ones rvcomp chooses for each job, with the accuracy
measured for each.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import CaseError
from .messages import out_of_range

__all__ = ["METHODS", "IntegratorSettings", "DEFAULT_INTEGRATOR", "REFERENCE_INTEGRATOR",
           "IMPACT_INTEGRATOR", "VERIFICATION_INTEGRATOR", "FALLBACK_TOLERANCE_FACTOR"]


#: Integration methods.
METHODS = ("adams", "bdf", "dop853")


@dataclass(frozen=True)
class IntegratorSettings:
    """How a model is integrated (part of the cache key of its integrator).

    Parameters
    ----------
    method : {"adams", "bdf", "dop853"}
        CVODES Adams-Moulton with functional iteration suits the non-stiff
        oscillation of the axis (about half the steps of BDF at equal
        accuracy); CVODES BDF with Newton iteration is the independent
        check. Both give exact forward sensitivities. ``"dop853"`` is the
        compiled explicit Runge-Kutta method of :mod:`rvcomp.models.dop853`:
        the fastest to impact, without sensitivities (a Function built on
        it cannot be differentiated).
    rtol, atol : float
        Tolerances on the scaled states (for DOP853 in Hairer's error norm).
    max_steps : int
        Step budget: per output interval for CVODES, from entry to impact
        for DOP853.
    jit : bool
        Run compiled code (:mod:`rvcomp.models.jit`): the functions CVODES
        calls, or the whole DOP853 integration. Compiled once per user with
        the system C compiler and kept in the cache folder; where no compiler
        exists rvcomp warns once and runs CasADi's virtual machine. False
        always runs the virtual machine (and makes ``"dop853"`` fall back to
        CVODES Adams).
    """

    method: str = "adams"
    rtol: float = 1e-10
    atol: float = 1e-10
    max_steps: int = 2_000_000
    jit: bool = True

    def __post_init__(self):
        if self.method not in METHODS:
            raise CaseError("integrator.method", self.method,
                            f"must be one of {', '.join(map(repr, METHODS))}")
        for name in ("rtol", "atol"):
            out_of_range(f"integrator.{name}", getattr(self, name), "dimensionless", 0.0, 1.0,
                         (False, False))


#: The integrator the targeting NLP and the sensitivities use.
DEFAULT_INTEGRATOR = IntegratorSettings()
#: A second, independent integrator (BDF/Newton, tighter tolerances) for checks.
REFERENCE_INTEGRATOR = IntegratorSettings(method="bdf", rtol=1e-11, atol=1e-11)
#: Impact points: within 0.30 mm of a tight solution (BDF, 1e-12) over the paper case and 191
#: variations (θ_0 0-40 deg, planes 0-270 deg, roll rates 1-4 rev/s, flat and spherical Earth;
#: median 0.023 mm), where 3e-7 reaches 0.99 mm: 1 mm with a margin of 3, about 6,700
#: right-hand sides for the paper case.
IMPACT_INTEGRATOR = IntegratorSettings(method="dop853", rtol=1e-7, atol=1e-7)
#: The independent re-simulation of a compensated entry: another method than the NLP's CVODES
#: Adams, within 6 µm of the tight solution over the same variations (1e-8 would give 32 µm),
#: so a residual miss is measured to 1e-4 m with a margin of 17, for about 1.5 ms.
VERIFICATION_INTEGRATOR = IntegratorSettings(method="dop853", rtol=1e-9, atol=1e-9)
#: A ``"dop853"`` integrator that cannot be compiled runs CVODES Adams at its tolerances times
#: this factor: Adams at 1e-8 stays within 0.41 mm over the same variations (at 1e-7: 2.9 mm).
FALLBACK_TOLERANCE_FACTOR = 0.1
