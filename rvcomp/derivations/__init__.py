"""Symbolic verification of the paper's derivations, step by step, with sympy.

Each ``derive_*`` function re-derives one step of D. H. Platus's analysis
from the equations it starts from -- it does not restate the printed answer
and simplify it against itself -- and checks the result twice:

* **symbolically**: the derived form is compared with the printed one (after
  a targeted ``expand``/``cancel``/``trigsimp``, never a blind ``simplify`` of
  a large expression), and where a result can be differentiated back to its
  starting point, it is;
* **numerically**: the derived expression is lambdified and compared at
  sample points with an independent computation -- the CasADi model of
  :mod:`rvcomp.models.straight_path` (its Euler-angle accelerations, its linearised
  modes, a slow-ramp CVODES integration of Eqs. 2-3), an mpmath quadrature
  of the dispersion integral, the exact :func:`rvcomp.simulate` solution of
  the paper's case, or the numbers the paper states.

Where the printed paper differs from the derivation (READING.md flags Eq. 18,
Eq. 28, A10 and B3; the derivations here also find A11 and the damping
factor of B3), the result carries a :class:`Discrepancy` with both forms and
which is right, and why.

Every derivation returns a :class:`DerivationResult`; :func:`verify_all` runs
them all (``rvcomp verify`` is a thin layer over it), :func:`latex_document`
writes their steps as a LaTeX document.

Conventions: the upper sign of ± is the positive precession mode. Symbols
follow READING.md: p_r = μp/2, ξ = ω²/p_r², x = sqrt(1 + ξ),
K = 2Hp_r/(u sin γ), l = I/(m x_st). The numerical checks work in SI, or in
units where p_r = 1 when only ratios matter.

The package, by concern:

* :mod:`~rvcomp.derivations.records`: :class:`Step`, :class:`Check`,
  :class:`Discrepancy`, :class:`DerivationResult` and the
  :class:`DerivationRecord` a derivation writes into;
* :mod:`~rvcomp.derivations.registry`: :data:`DERIVATIONS` in the paper's
  order, :func:`run_derivation`, :func:`verify_all`;
* :mod:`~rvcomp.derivations.motion` (Eqs. 6-14),
  :mod:`~rvcomp.derivations.dispersion` (Eqs. 15-26),
  :mod:`~rvcomp.derivations.appendix_a`, :mod:`~rvcomp.derivations.appendix_b`,
  :mod:`~rvcomp.derivations.cross_range` (Eqs. 27-31, Table 1): the derivations;
* :mod:`~rvcomp.derivations.symbols`: the paper's symbols (re-exported here);
  :mod:`~rvcomp.derivations.rewriting`: two sympy rewritings the derivations share;
* :mod:`~rvcomp.derivations.numerics`, :mod:`~rvcomp.derivations.quadrature`:
  the independent computations the checks compare with;
* :mod:`~rvcomp.derivations.latex`: the LaTeX document.
"""

from __future__ import annotations

from . import symbols
from .appendix_a import (
    derive_appendix_a_first_average,
    derive_appendix_a_inflection_points,
    derive_appendix_a_large_k,
    derive_appendix_a_real_part,
)
from .appendix_b import derive_appendix_b_change_of_variable, derive_appendix_b_damping
from .cross_range import derive_eq27_31_cross_range
from .dispersion import (
    derive_eq15_17_transverse_velocity,
    derive_eq18_precession_slope,
    derive_eq19_20_precession_angle,
    derive_eq23_dispersion_velocity,
    derive_eq24_26_lift_curve,
)
from .latex import latex_document, latex_text
from .motion import (
    derive_eq6_first_integral,
    derive_eq8_quasi_steady_precession,
    derive_eq9_angle_of_attack,
    derive_eq10_11_small_angle,
    derive_eq13_xi_rate,
    derive_eq14_lift,
)
from .records import Check, DerivationRecord, DerivationResult, Discrepancy, Step
from .registry import DERIVATIONS, derivation_names, run_derivation, verify_all
from .symbols import *  # noqa: F403  (the paper's symbols, which the results are written in)

__all__ = [
    "Step", "Check", "Discrepancy", "DerivationResult", "DerivationRecord", "DERIVATIONS",
    "derivation_names", "run_derivation", "verify_all", "latex_document", "latex_text",
    "derive_eq6_first_integral", "derive_eq8_quasi_steady_precession",
    "derive_eq9_angle_of_attack", "derive_eq10_11_small_angle", "derive_eq13_xi_rate",
    "derive_eq14_lift", "derive_eq15_17_transverse_velocity", "derive_eq18_precession_slope",
    "derive_eq19_20_precession_angle", "derive_eq23_dispersion_velocity",
    "derive_eq24_26_lift_curve", "derive_appendix_a_real_part",
    "derive_appendix_a_inflection_points", "derive_appendix_a_first_average",
    "derive_appendix_a_large_k", "derive_appendix_b_change_of_variable",
    "derive_appendix_b_damping", "derive_eq27_31_cross_range", *symbols.__all__,
]
