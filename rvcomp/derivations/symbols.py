"""The paper's symbols, as sympy symbols; ψ(y) of A2; the two precession modes.

Symbols follow READING.md: p_r = μp/2, ξ = ω²/p_r², x = sqrt(1 + ξ),
y = x − 1, K = 2Hp_r/(u sin γ), l = I/(m x_st). The results of
:mod:`rvcomp.derivations` are sympy expressions in these symbols, so a caller
compares them with, e.g., ``derivations.K * derivations.x / (derivations.x - 1)``.
The upper sign of ± is the positive precession mode (:data:`SIGN`).
"""

from __future__ import annotations

import sympy as sp

__all__ = [
    "t", "theta", "theta0", "psidot", "psiddot", "thetadot", "mu", "p", "pr", "xi", "omega",
    "nu", "c", "x", "X", "y", "K", "eps", "H", "u", "gamma", "rho0", "rho1", "m", "I", "Ix",
    "x_st", "S", "d", "l", "kx", "C_Na", "C_A", "q", "C_md", "b", "h0", "h1", "x1", "G",
    "theta_t", "psi_t", "psi_of_y", "MODES", "SIGN",
]

t = sp.Symbol("t", real=True)
theta, theta0 = sp.symbols("theta theta_0", positive=True)
psidot, psiddot, thetadot = sp.symbols("psidot psiddot thetadot", real=True)
mu, p, pr, xi, omega, nu = sp.symbols("mu p p_r xi omega nu", positive=True)
c = sp.Symbol("c", positive=True)           # cos θ, 0 < c ≤ 1
x, X, y, K, eps = sp.symbols("x X y K epsilon", positive=True)
H, u, gamma, rho0, rho1 = sp.symbols("H u gamma rho_0 rho_1", positive=True)
# The paper writes I and l.
m, I, Ix, x_st, S, d, l, kx = sp.symbols("m I I_x x_st S d l k_x", positive=True)  # noqa: E741
C_Na, C_A, q = sp.symbols("C_N_alpha C_A q", positive=True)
C_md = sp.Symbol("C_md", real=True)         # C_mq + C_mα̇, the pitch-damping sum
b = sp.Symbol("b", positive=True)
h0, h1, x1 = sp.symbols("h_0 h_1 x_1", positive=True)
G = sp.Symbol("G")

#: θ(t) and ψ(t): the Euler angles of Eqs. 2-3 as functions of time.
theta_t, psi_t = sp.Function("theta")(t), sp.Function("psi")(t)

#: ψ(y) = K[ln(1 + y/2) − y]: Δψ− of Eq. 19 in y = x − 1 (A2), the phase of Appendix A.
psi_of_y = K * (sp.log(1 + y / 2) - y)

#: The two precession modes, and the sign each takes in ± (Eqs. 7-11).
MODES = ("positive", "negative")
SIGN = {"positive": 1, "negative": -1}
