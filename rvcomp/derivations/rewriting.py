"""Two sympy rewritings the derivations share: dot notation for display, and log splitting."""

from __future__ import annotations

import sympy as sp

from .symbols import psi_t, psiddot, psidot, t, theta, theta_t, thetadot

__all__ = ["dot_notation", "split_logs"]


def dot_notation(expr):
    """θ(t), ψ(t) and their time derivatives written as θ, θ̇, θ̈, ψ̇, ψ̈ (for display)."""
    th_f, ps_f = theta_t, psi_t
    return expr.subs({th_f.diff(t, 2): sp.Symbol("thetaddot"), ps_f.diff(t, 2): psiddot}).subs(
        {th_f.diff(t): thetadot, ps_f.diff(t): psidot}).subs({th_f: theta, ps_f: sp.Symbol("psi")})


def split_logs(expr):
    """Expand every logarithm after factoring its argument: ln(1 + y/2) → ln(y + 2) − ln 2."""
    return sp.expand(expr.replace(sp.log, lambda arg: sp.expand_log(sp.log(sp.factor(arg)),
                                                                    force=True)))
