"""The two sympy rewritings the derivations rely on."""

import sympy as sp

from rvcomp.derivations.rewriting import dot_notation, split_logs
from rvcomp.derivations.symbols import psiddot, psidot, t, theta, thetadot, y


def test_split_logs_separates_a_constant_factor():
    assert split_logs(sp.log(1 + y / 2)) == sp.log(y + 2) - sp.log(2)
    # Without it, expand_log leaves ln(1 + y/2) whole and the difference does not reduce.
    assert sp.expand(sp.expand_log(sp.log(1 + y / 2) - sp.log(y + 2), force=True)) != -sp.log(2)


def test_dot_notation():
    th, ps = sp.Function("theta")(t), sp.Function("psi")(t)
    expr = th.diff(t, 2) + ps.diff(t, 2) * sp.sin(th) + th.diff(t) * ps.diff(t)
    assert dot_notation(expr) == (sp.Symbol("thetaddot") + psiddot * sp.sin(theta)
                                  + thetadot * psidot)
