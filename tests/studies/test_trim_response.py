"""The closed forms of the trim response against independent computations."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from rvcomp.studies.trim_response import (
    lift_nonaveraging_velocity,
    roll_resonance_density,
    trim_amplification,
)
from rvcomp.units import FOOT

SLUG = 14.593902937  # kg
REV = 2 * math.pi


def test_roll_resonance_density_from_the_paper_numbers_in_slug_and_feet():
    # ω² = C_Nα (ρ u²/2) S x_st / I = (1 − μ) p² solved for ρ in slug/ft³, by hand.
    p, u = 2 * REV, 20e3
    mu = 1.15 / 15
    rho_slug_ft3 = 2 * (1 - mu) * p**2 * 15 / (1.9 * u**2 * 1.767 * 0.2)
    rho = roll_resonance_density(p, mu, u * FOOT, 1.9, 1.767 * FOOT**2, 0.2 * FOOT,
                                 15 * SLUG * FOOT**2)
    assert rho == pytest.approx(rho_slug_ft3 * SLUG / FOOT**3, rel=1e-12)


def test_trim_amplification_is_the_steady_response_of_the_forced_linear_motion():
    # ζ̈ − iμp ζ̇ + ω² ζ = ω² θ_T e^{ipt} (Eq. 2 linearised, trim turning with the body),
    # integrated from rest with light damping until the free motion has died out.
    omega2, p, mu, nu = 40.0, 3.0, 0.08, 0.4

    def rhs(t, y):
        zeta, rate = y[0] + 1j * y[1], y[2] + 1j * y[3]
        accel = omega2 * (np.exp(1j * p * t) - zeta) + (1j * mu * p - nu) * rate
        return [rate.real, rate.imag, accel.real, accel.imag]

    sol = solve_ivp(rhs, (0, 80.0), [0, 0, 0, 0], rtol=1e-10, atol=1e-12, dense_output=True)
    tail = np.linspace(70.0, 80.0, 200)
    zeta = sol.sol(tail)[0] + 1j * sol.sol(tail)[1]
    amplitude = np.abs(zeta)
    # The damping ν lowers the steady amplitude by the factor
    # |1 + iνp/(ω² − (1 − μ)p²)|⁻¹: measured 7.1e-4 below the undamped closed form (the
    # free motion left is 2e-7); bound twice that.
    assert np.mean(amplitude) == pytest.approx(trim_amplification(omega2, p, mu), rel=1.5e-3)
    # Above resonance the response is out of phase: negative.
    assert trim_amplification(1.0, p, mu) < 0


def test_lift_nonaveraging_velocity_is_the_radius_of_the_velocity_circle():
    # A lift of constant magnitude turning at p: V(t) = ∫ A e^{ipt} dt, by quadrature.
    trim, q, p, m, s, cn, ca = math.radians(0.5), 2e4, 7.0, 127.0, 0.164, 1.9, 0.1
    lift = (cn * math.sin(trim) * math.cos(trim) - ca * math.sin(trim)) * q * s / m
    t = np.linspace(0.0, 2 * math.pi / p, 20001)
    velocity = np.concatenate([[0], np.cumsum(np.diff(t) * lift
                                              * np.exp(1j * p * (t[1:] + t[:-1]) / 2))])
    radius = np.mean(np.abs(velocity - np.mean(velocity[:-1])))
    # The midpoint rule over 20000 steps: measured 4e-9 relative.
    assert lift_nonaveraging_velocity(trim, q, p, m, s, cn, ca) == pytest.approx(radius,
                                                                                rel=1e-8)
    assert lift_nonaveraging_velocity(trim, q, -p, m, s, cn, ca) == pytest.approx(radius,
                                                                                 rel=1e-8)
