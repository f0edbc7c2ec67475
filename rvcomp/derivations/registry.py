"""The registry of derivations, in the paper's order, and running them.

A derivation that raises becomes a failed check of its result, so that
``rvcomp verify`` reports it with the others instead of stopping.
"""

from __future__ import annotations

import time
import traceback
from typing import Callable

from . import appendix_a, appendix_b, cross_range, dispersion, motion
from .records import Check, DerivationResult

__all__ = ["DERIVATIONS", "derivation_names", "run_derivation", "verify_all"]

#: Registry: name -> derivation function, in the paper's order.
DERIVATIONS: dict[str, Callable[[], DerivationResult]] = {
    run.derivation_name: run for run in (
        motion.derive_eq6_first_integral,
        motion.derive_eq8_quasi_steady_precession,
        motion.derive_eq9_angle_of_attack,
        motion.derive_eq10_11_small_angle,
        motion.derive_eq13_xi_rate,
        motion.derive_eq14_lift,
        dispersion.derive_eq15_17_transverse_velocity,
        dispersion.derive_eq18_precession_slope,
        dispersion.derive_eq19_20_precession_angle,
        dispersion.derive_eq23_dispersion_velocity,
        dispersion.derive_eq24_26_lift_curve,
        appendix_a.derive_appendix_a_real_part,
        appendix_a.derive_appendix_a_inflection_points,
        appendix_a.derive_appendix_a_first_average,
        appendix_a.derive_appendix_a_large_k,
        appendix_b.derive_appendix_b_change_of_variable,
        appendix_b.derive_appendix_b_damping,
        cross_range.derive_eq27_31_cross_range,
    )
}


def derivation_names() -> tuple:
    """The registered derivation names, in the paper's order."""
    return tuple(DERIVATIONS)


def run_derivation(name: str) -> DerivationResult:
    """Run one derivation by name; an exception becomes a failed check, not a crash."""
    if name not in DERIVATIONS:
        raise KeyError(f"unknown derivation {name!r}; known: {', '.join(DERIVATIONS)}")
    func = DERIVATIONS[name]
    start = time.perf_counter()
    try:
        return func()
    except Exception as exc:  # a failing step is a result to report, not a crash
        where = traceback.extract_tb(exc.__traceback__)[-1]
        check = Check("the derivation ran to the end", False, "symbolic",
                      f"{type(exc).__name__}: {exc} (line {where.lineno})")
        return DerivationResult(name, func.__doc__.strip().splitlines()[0] if func.__doc__
                                else name, func.equations, (), (check,),
                                elapsed=time.perf_counter() - start)


def verify_all(names=None) -> list[DerivationResult]:
    """Run the derivations (all, or those named) and return their results in order."""
    chosen = derivation_names() if names is None else tuple(names)
    return [run_derivation(name) for name in chosen]
