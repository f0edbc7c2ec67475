"""The CasADi-model references of the derivations against Eqs. 2-3 written out by hand."""

import math

import numpy as np
import pytest

from rvcomp.derivations import numerics
from rvcomp.units import FOOT, KILOFOOT


def test_model_accelerations_are_eqs_2_and_3():
    rng = np.random.default_rng(1)
    theta, theta_dot, psi_dot, omega2, nu, mu_p = (
        rng.uniform(lo, hi, 20) for lo, hi in ((0.05, 1.4), (-2, 2), (-3, 3), (0.1, 20),
                                               (0, 0.5), (0.2, 3)))
    theta_ddot, psi_ddot = numerics.model_accelerations(theta, theta_dot, psi_dot, omega2, nu,
                                                        mu_p)
    s, c = np.sin(theta), np.cos(theta)
    # Eq. 2: θ̈ − ψ̇² sin θ cos θ + μp ψ̇ sin θ + ω² sin θ + ν θ̇ = 0; Eq. 3:
    # ψ̈ sin θ + 2 θ̇ ψ̇ cos θ − μp θ̇ + ν ψ̇ sin θ = 0. Measured gap 1.5e-16 (relative).
    np.testing.assert_allclose(theta_ddot, psi_dot**2 * s * c - mu_p * psi_dot * s - omega2 * s
                               - nu * theta_dot, rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(psi_ddot, (mu_p * theta_dot - 2 * theta_dot * psi_dot * c
                                          - nu * psi_dot * s) / s, rtol=1e-13, atol=1e-13)


@pytest.mark.parametrize("xi, nu", [(0.3, 0.01), (3.0, 0.1), (30.0, 0.5)])
def test_mode_eigenvalues_order_and_trace(xi, nu):
    positive, negative = numerics.mode_eigenvalues(xi, nu)
    assert abs(positive.imag) > abs(negative.imag) > 0
    # The real 4x4 system of ζ̈ + (ν − iμp)ζ̇ + ω²ζ = 0 has trace −2ν, shared by two conjugate
    # pairs: one eigenvalue of each sums to −ν (measured gap 2e-16).
    assert positive.real + negative.real == pytest.approx(-nu, abs=1e-12)
    undamped = numerics.mode_eigenvalues(xi)
    x = math.sqrt(1 + xi)
    assert [abs(v.imag) for v in undamped] == pytest.approx([1 + x, x - 1], rel=1e-12)
    assert [v.real for v in undamped] == pytest.approx([0.0, 0.0], abs=1e-12)


@pytest.mark.parametrize("mode, constant", [("negative", math.cos(math.radians(60.0))),
                                            ("positive", 1 / math.cos(math.radians(60.0)))])
def test_slow_ramp_conserves_eq6(mode, constant):
    # Eq. 7 with p_r = 1 (μp = 2): ψ̇ sin²θ + 2 cos θ = 2 (cos θ_0)^(∓1) all along.
    ramp = numerics.slow_ramp(math.radians(60.0), mode)
    assert ramp["xi"][0] == pytest.approx(1e-6) and ramp["x"][-1] == pytest.approx(5.0)
    eq6 = ramp["psi_rate"] * np.sin(ramp["theta"])**2 + 2.0 * np.cos(ramp["theta"])
    # Measured drift 2.5e-12 (CVODES at reltol 1e-10).
    np.testing.assert_allclose(eq6, 2.0 * constant, atol=1e-9)


def test_paper_numbers():
    n = numerics.paper_numbers()
    assert n["H"] == pytest.approx(20e3 * FOOT)
    assert n["p_r"] == pytest.approx(n["I_x"] * n["p"] / (2 * n["I"]), rel=1e-14)
    # READING.md: h_0 = 300 kft, u_0 = 23 kft/s, γ = 30 deg.
    assert (n["h_0"], n["u"], n["gamma"]) == pytest.approx((300 * KILOFOOT, 23 * KILOFOOT,
                                                            math.radians(30.0)), rel=1e-12)
