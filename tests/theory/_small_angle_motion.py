"""An independent numerical solution of the small-angle motion, to test the closed forms against.

The small-angle Eqs. 2-3 with the static moment of Eq. 5 and the damping of
Eq. B1, in the complex angle ζ = θ e^{iψ}, are the linear equation

    ζ̈ + (ν − iμp) ζ̇ + ω² ζ = 0,

with ω² = ξ p_r² and ν ∝ ρ ∝ ξ growing as ξ = ξ_0 exp(t/T), T = H/(u sin γ)
(Eqs. 12-13). The lift of Eq. 14 changes V by dV/dt = −i ξ p_r² l ζ
(Eq. 1), so G = V/(l p_r θ_0) (Eq. 17) obeys dG/dt = −i ξ p_r ζ/θ_0. Units:
p_r = 1 and θ_0 = 1, so that K = 2T (Eq. 21) and, with b = (ν/ξ) T/2
(Eq. B4 from Eqs. B2 and 13), ν = 2 b ξ / T.

Nothing here calls rvcomp: scipy's DOP853 integrates the equation from rest
on one quasi-steady mode (ζ̇ = i ψ̇± ζ with Eq. 11's rate) at a small ξ_0.
"""

import math

import numpy as np
from scipy.integrate import solve_ivp


def integrate(mode, k, x_values, damping_b=0.0, xi0=1e-6):
    """ζ, ζ̇ and G at the given x = sqrt(1 + ξ), for one mode, K and b.

    Returns a dict with ``x`` (as given), ``zeta``, ``zeta_dot`` and ``g``
    (complex arrays), and ``epsilon`` = sqrt(1 + ξ_0) − 1, the x − 1 at the
    start (the ε of Eq. 20 that makes Δψ+ start from zero there).
    """
    reduced_roll_rate = 1.0
    decay_time = k / (2.0 * reduced_roll_rate)
    nu_per_xi = 2.0 * damping_b / decay_time

    def rhs(t, y):
        xi = xi0 * math.exp(t / decay_time)
        zeta, zeta_dot = complex(y[0], y[1]), complex(y[2], y[3])
        zeta_ddot = (-(nu_per_xi * xi - 2j * reduced_roll_rate) * zeta_dot
                     - xi * reduced_roll_rate**2 * zeta)
        g_dot = -1j * xi * reduced_roll_rate * zeta
        return [zeta_dot.real, zeta_dot.imag, zeta_ddot.real, zeta_ddot.imag,
                g_dot.real, g_dot.imag]

    sign = 1.0 if mode == "positive" else -1.0
    start_rate = reduced_roll_rate * (1.0 + sign * math.sqrt(1.0 + xi0))
    x_values = np.asarray(x_values, dtype=float)
    times = decay_time * np.log((x_values**2 - 1.0) / xi0)
    solution = solve_ivp(rhs, (0.0, float(times[-1])), [1.0, 0.0, 0.0, start_rate, 0.0, 0.0],
                         t_eval=times, rtol=1e-11, atol=1e-13, method="DOP853")
    assert solution.success, solution.message
    y = solution.y
    return {"x": x_values, "zeta": y[0] + 1j * y[1], "zeta_dot": y[2] + 1j * y[3],
            "g": y[4] + 1j * y[5], "epsilon": math.sqrt(1.0 + xi0) - 1.0}
