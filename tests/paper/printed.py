"""What the paper prints, typed in from the paper (not from rvcomp), and the paper's
equations written out again with scipy, independently of rvcomp.theory.

Units: the paper's own (ft, kft, ft/s) unless a name says SI.
"""

import math

from scipy.integrate import quad
from scipy.optimize import brentq

#: Table 1 as printed: K, h_1 [kft], CR/θ_0 [ft/rad].
TABLE1 = ((0.5, 264.0, 56.9), (1.0, 255.0, 110.0), (2.0, 245.0, 212.0), (4.0, 234.0, 403.0),
          (8.0, 221.0, 763.0))
#: The scale height the paper uses [kft].
SCALE_HEIGHT_KFT = 20.0


def quarter_cycle_x(k: float) -> float:
    """x_1 of Eq. 29: ln[(x_1 + 1)/2] − x_1 = −π/(2K) − 1, for x_1 > 1."""
    return brentq(lambda x: math.log((x + 1) / 2) - x + math.pi / (2 * k) + 1, 1 + 1e-12, 100.0,
                  xtol=1e-15)


def deflection_density(k: float, case, scale_height: float, factor: float = 2.0) -> float:
    """ρ_1 [kg/m³] of Eq. 28 with p_r = K u sin γ/(2H) (Eq. 21); ``factor`` 2 is q = ρu²/2,
    1 the equation as printed. SI in and out."""
    v, e = case.vehicle, case.entry
    x1 = quarter_cycle_x(k)
    return (factor * k ** 2 * (x1 ** 2 - 1) * v.transverse_inertia
            * math.sin(e.flight_path_angle) ** 2
            / (4 * scale_height ** 2 * v.normal_force_slope * v.reference_area * v.static_margin))


def first_inflection_value(k: float) -> tuple:
    """(y_1, v(y_1)) at the first zero of v″ of Eq. A3, v = K ∫ sqrt(1 + y) sin ψ dy with
    ψ = K[ln(1 + y/2) − y] (Appendix A)."""
    def psi(y):
        return k * (math.log(1 + y / 2) - y)

    def v_second(y):    # d/dy [sqrt(1 + y) sin ψ], up to the factor K
        return (math.sin(psi(y)) / (2 * math.sqrt(1 + y))
                - math.sqrt(1 + y) * k * (1 + y) / (2 + y) * math.cos(psi(y)))

    step = 1e-3
    y = step
    while v_second(y) * v_second(y + step) > 0:
        y += step
    y1 = brentq(v_second, y, y + step, xtol=1e-14)
    value = k * quad(lambda s: math.sqrt(1 + s) * math.sin(psi(s)), 0.0, y1, epsabs=1e-13,
                     epsrel=1e-13)[0]
    return y1, value


def theta_exact_negative(xi: float, theta0: float) -> float:
    """θ [rad] of Eq. 9, negative precession: 2 cos θ cos θ_0 = 1 + cos²θ − sqrt(1 + ξ cos θ)
    sin²θ, the root in (0, θ_0]."""
    if xi == 0:
        return theta0

    def residual(theta):
        return (2 * math.cos(theta) * math.cos(theta0) - 1 - math.cos(theta) ** 2
                + math.sqrt(1 + xi * math.cos(theta)) * math.sin(theta) ** 2)

    return brentq(residual, 1e-9, theta0 * (1 - 1e-15), xtol=1e-15)
