"""Appendix A: the dispersion integral G for negative precession and its average Ḡ = −2.

A1-A3: G in y = x − 1 and its real part; A4-A10: the inflection points of
v = Re G; A11-A14: the first-order average v(y_1) = −2; A15: Ḡ → −2 + i·0 as K
grows. Checked against exact inflection points and values of G by mpmath
(:mod:`rvcomp.derivations.quadrature`).
"""

from __future__ import annotations

import itertools
import math

import mpmath
import numpy as np
import sympy as sp

from .numerics import lambdify_mp, lambdify_np
from .quadrature import dispersion_integral, inflection_points, psi_negative
from .records import DerivationRecord, derivation
from .rewriting import split_logs
from .symbols import K, psi_of_y, x, y

__all__ = ["derive_appendix_a_real_part", "derive_appendix_a_inflection_points",
           "derive_appendix_a_first_average", "derive_appendix_a_large_k"]


def _approaches(values, limit) -> bool:
    """Whether |value − limit| falls strictly from each value to the next."""
    return all(abs(a - limit) > abs(b - limit) for a, b in itertools.pairwise(values))


@derivation("appendix_a_real_part", "A1 from Eqs. 19 and 22; A3 as the real part of A1",
            ("Eq. 19", "Eq. 22", "Eq. A1", "Eq. A2", "Eq. A3"))
def derive_appendix_a_real_part(r: DerivationRecord) -> None:
    """A1-A3: G for negative precession; with y = x − 1, Re G = K ∫ sqrt(1+y) sin ψ dy.

    Δψ−(x) = K[ln(1 + x) − x + 1 − ln 2] (Eq. 19) is, with x = 1 + y,
    K[ln(1 + y/2) − y] = ψ(y); and Re(−i e^{iψ}) = sin ψ, Im(−i e^{iψ}) = −cos ψ.
    """
    dpsi19 = -K * (sp.log(2) - 1 + x - sp.log(1 + x))
    exponentA1 = K * (sp.log(1 + x) - x + 1 - sp.log(2))
    r.identity("the exponent of A1 is Δψ− of Eq. 19", dpsi19 - exponentA1, sp.expand)
    psi_of_y = sp.expand_log(exponentA1.subs(x, 1 + y), force=True)
    r.step("A2: x = 1 + y in the exponent", psi_of_y)
    r.identity("ψ(y) = K[ln(1 + y/2) − y]", psi_of_y - psi_of_y, split_logs)
    psi_sym = sp.Symbol("psi", real=True)
    integrand = (-sp.I * K * sp.sqrt(x) * sp.exp(sp.I * psi_sym)).subs(x, 1 + y)
    parts = sp.expand_complex(integrand)
    real_part, imag_part = sp.re(parts), sp.im(parts)
    r.step("the integrand of A1 in y (dx = dy, limits 0 to Y): real and imaginary parts",
           (real_part, imag_part))
    r.identity("Re: K sqrt(1 + y) sin ψ (A3)", real_part - K * sp.sqrt(1 + y) * sp.sin(psi_sym))
    r.identity("Im: −K sqrt(1 + y) cos ψ", imag_part + K * sp.sqrt(1 + y) * sp.cos(psi_sym))
    # Numerically: the complex integral in x (A1) against the real integral in y (A3).
    K_ = 1.68
    f_a1 = lambdify_mp(-sp.I * K * sp.sqrt(x) * sp.exp(sp.I * exponentA1), K, x)
    f_a3 = lambdify_mp(K * sp.sqrt(1 + y) * sp.sin(psi_of_y), K, y)
    uppers = [0.5, 1.5, 3.0, 6.0]
    a1 = [complex(mpmath.quad(lambda s: f_a1(K_, s), mpmath.linspace(1, 1 + v_, 8)))
          for v_ in uppers]
    a3 = [float(mpmath.quad(lambda s: f_a3(K_, s), mpmath.linspace(0, v_, 8))) for v_ in uppers]
    r.close("mpmath: Re of the A1 integral = the A3 integral (K = 1.68, Y to 6)",
            [v_.real for v_ in a1], a3, rtol=1e-12)


@derivation("appendix_a_inflection_points",
            "A4-A10: where v'' = 0; μ_n; the square root of the printed A10",
            ("Eq. A4", "Eq. A5", "Eq. A6", "Eq. A7", "Eq. A8", "Eq. A9", "Eq. A10"))
def derive_appendix_a_inflection_points(r: DerivationRecord) -> None:
    """A4-A10: tan ψ(y_n) = −f ψ'/f' = 2K(1 + y_n)²/(2 + y_n), so μ_n ≈ (2 + y_n)/(2K(1 + y_n)²).

    v' = f sin ψ with f = K sqrt(1 + y) (A4); v'' = 0 gives A5, which with
    ψ' = −K(1 + y)/(2 + y) is A6. With ψ(y_n) = −[(2n − 1)π/2 + μ_n] (A7),
    tan ψ(y_n) = cot μ_n (A8), so tan μ_n is the reciprocal of A6's right side
    (A9). The printed A10 puts sqrt(2 + y_n) where A9 has (2 + y_n).
    """
    f = K * sp.sqrt(1 + y)
    psi_ = psi_of_y
    v1 = f * sp.sin(psi_)
    v2 = sp.diff(v1, y)
    r.step("A4: v' = f sin ψ; v''", v2)
    tan_a5 = -f * sp.diff(psi_, y) / sp.diff(f, y)
    r.identity("v'' = f' cos ψ (tan ψ − A5's right side): A5",
               v2 - sp.diff(f, y) * sp.cos(psi_) * (sp.sin(psi_) / sp.cos(psi_) - tan_a5),
               sp.expand, sp.cancel)
    r.step("ψ'(y)", sp.factor(sp.diff(psi_, y)))
    r.identity("A6: −f ψ'/f' = 2K(1 + y)²/(2 + y)", tan_a5 - 2 * K * (1 + y)**2 / (2 + y),
               sp.cancel)
    n_, mu_n = sp.Symbol("n", integer=True, positive=True), sp.Symbol("mu_n", positive=True)
    # tan has period π, so one n stands for all; sympy 1.14 evaluates tan((2n − 1)π/2 + μ)
    # wrongly to tan(μ) for a symbolic integer n, hence concrete n here.
    tan_a7 = [sp.tan(-((2 * k - 1) * sp.pi / 2 + mu_n)) for k in range(1, 5)]
    r.step("A7 in tan ψ(y_n), n = 1 … 4", tan_a7)
    r.identity("A8: tan(−[(2n − 1)π/2 + μ_n]) = 1/tan μ_n (n = 1 … 4)",
               sum((v_ - 1 / sp.tan(mu_n))**2 for v_ in tan_a7), lambda e: e.rewrite(sp.tan),
               sp.cancel)
    tan_mu = sp.cancel(1 / tan_a5)
    r.step("A9: tan μ_n = 1/(A6's right side)", tan_mu)
    a9 = (2 + y) / (2 * K * (1 + y)**2)
    r.identity("A9: μ_n ≈ tan μ_n = (2 + y_n)/(2K(1 + y_n)²)", tan_mu - a9, sp.cancel)
    a10_printed = sp.sqrt(2 + y) / (2 * K * (1 + y)**2)
    r.identity("the printed A10 term is A9 times (2 + y_n)^(−1/2), not A9",
               a10_printed / a9 - 1 / sp.sqrt(2 + y), sp.cancel)
    # Numerically: exact inflection points of v (mpmath) at K = 20: μ_n = −ψ(y_n) − (2n−1)π/2.
    K_ = 20.0
    ys = inflection_points(K_, 4, "v")
    mus = [float(-psi_negative(K_, v_) - (2 * i + 1) * mpmath.pi / 2) for i, v_ in enumerate(ys)]
    a9_f, a10_f = lambdify_np(a9, K, y), lambdify_np(a10_printed, K, y)
    r.close("exact μ_n (mpmath, K = 20, n = 1-4) = arctan of A9's value",
            mus, [math.atan(a9_f(K_, v_)) for v_ in ys], rtol=1e-9)
    # μ_n ≈ tan μ_n = z drops z − arctan z: relative to μ_n, z²/3 − (4/45)z⁴ + …
    zs = np.array([a9_f(K_, v_) for v_ in ys])
    r.close("A9's μ_n ≈ tan μ_n errs by the next series term, z²/3 relative (z = A9's value)",
            (zs - np.array(mus)) / np.array(mus), zs**2 / 3, rtol=float(np.max(zs**2)))
    printed_error = max(abs(a10_f(K_, v_) / m_ - 1) for v_, m_ in zip(ys, mus, strict=True))
    r.condition("the printed A10 form misses the exact μ_n by over 25 %", printed_error > 0.25,
                f"largest relative error of the printed form {printed_error:.3f}")
    # The printed term is A9's over sqrt(2 + y_n) (the identity above), so relative to the
    # exact μ_n it errs by −(1 − 1/sqrt(2 + y_n)), up to A9's own z²/3.
    errors = np.array([a10_f(K_, v_) / m_ - 1 for v_, m_ in zip(ys, mus, strict=True)])
    predicted = np.array([-(1 - 1 / math.sqrt(2 + float(v_))) for v_ in ys])
    r.close("the printed A10 misses the exact μ_n (mpmath, K = 20) by 1 − 1/sqrt(2 + y_n)",
            errors, predicted, atol=float(np.max(zs**2)))
    r.discrepancy(
        "Eq. A10", "printed A10 has sqrt(2 + y_n) where A9 gives (2 + y_n)",
        -((2 * n_ - 1) * sp.pi / 2 + a10_printed.subs(y, sp.Symbol("y_n", positive=True))),
        -((2 * n_ - 1) * sp.pi / 2 + a9.subs(y, sp.Symbol("y_n", positive=True))), "derived",
        "A10 only substitutes A9 in A7; the exact inflection points of v (mpmath) give μ_n to "
        "1e-9 with A9's arctan; the square root divides A9's term by sqrt(2 + y_n), so the "
        "printed form misses μ_n by 1 − 1/sqrt(2 + y_n): "
        f"{100 * np.min(-predicted):.0f}-{100 * np.max(-predicted):.0f} % at the first "
        f"{len(ys)} inflection points for K = {K_:g}, {100 * (1 - 1 / math.sqrt(2)):.1f} % "
        "as y_n → 0 and more as y_n grows.")


@derivation("appendix_a_first_average", "A11-A14: y_1 = π/K, v(y_1) = −2, later half-cycles add 0",
            ("Eq. A3", "Eq. A10", "Eq. A11", "Eq. A12", "Eq. A13", "Eq. A14"))
def derive_appendix_a_first_average(r: DerivationRecord) -> None:
    """A11-A14 to first order in y: ψ ≈ −Ky/2, y_1 = π/K, v(y_1) = −2, Δv = 0 afterwards.

    The series of ln(1 + y/2) printed as A11 has its bracket's powers one too
    high; only its first term is used, so A12-A14 are unaffected.
    """
    u_ = sp.Symbol("u", positive=True)
    series = sp.series(sp.log(1 + u_), u_, 0, 4).removeO()
    bracket = sp.expand(series / u_)
    r.step("ln(1 + u) = u[…] with u = y/2, to order u³", sp.Eq(sp.log(1 + u_), u_ * bracket))
    printed_bracket = 1 - u_**2 / 2 + u_**3 / 3
    r.identity("the bracket is 1 − u/2 + u²/3", bracket - (1 - u_ / 2 + u_**2 / 3))
    first = sp.series(psi_of_y, y, 0, 2).removeO()
    r.step("ψ(y) to first order in y", first)
    r.identity("ψ ≈ −K y/2", first + K * y / 2, sp.expand)
    y1 = sp.solve(sp.Eq(first, -sp.pi / 2), y)[0]
    r.step("A12: ψ(y_1) = −π/2 (μ_1 neglected)", sp.Eq(sp.Symbol("y_1"), y1))
    r.identity("y_1 = π/K", y1 - sp.pi / K)
    v_y1 = sp.integrate(K * sp.sin(first), (y, 0, y1))
    r.step("A13: K ∫_0^{y_1} sin(−Ky/2) dy (sqrt(1 + y) ≈ 1)", v_y1)
    r.identity("v(y_1) = −2", v_y1 + 2)
    n_ = sp.Symbol("n", integer=True, positive=True)
    s_ = sp.Symbol("s")
    dv = -2 * sp.integrate(sp.sin(s_), (s_, (2 * n_ - 1) * sp.pi / 2, (2 * n_ + 1) * sp.pi / 2))
    r.step("A14: −2 ∫ sin s ds over a later half-cycle, s = Ky/2", dv)
    r.identity("A14 = 0 for every n", dv)
    # Numerically: the exact first inflection point and v there approach A12, A13 as K grows.
    ks = [5.0, 20.0, 100.0, 400.0]
    y1s = [inflection_points(k_, 1, "v")[0] for k_ in ks]
    ratio = [k_ * v_ / math.pi for k_, v_ in zip(ks, y1s, strict=True)]
    r.condition("exact K y_1/π → 1 as K grows (mpmath, K = 5, 20, 100, 400)",
                _approaches(ratio, 1.0) and abs(ratio[-1] - 1) < 1e-2,
                "K y_1/π = " + ", ".join(f"{v_:.5f}" for v_ in ratio))
    v_exact = [dispersion_integral(k_, v_).real for k_, v_ in zip(ks, y1s, strict=True)]
    r.condition("exact v(y_1) → −2 as K grows",
                _approaches(v_exact, -2.0) and abs(v_exact[-1] + 2) < 1e-2,
                "v(y_1) = " + ", ".join(f"{v_:.5f}" for v_ in v_exact))
    r.discrepancy(
        "Eq. A11", "printed A11 series has its bracket's powers one too high",
        sp.Eq(sp.log(1 + u_), u_ * printed_bracket), sp.Eq(sp.log(1 + u_), u_ * bracket),
        "derived",
        "ln(1 + u) = u − u²/2 + u³/3 − …, so u[1 − u/2 + u²/3 − …] (u = y_n/2); only the first "
        "term enters A12-A14, which are unaffected.")


@derivation("appendix_a_large_k", "A15: Ḡ = −2 + i·0 for large K",
            ("Eq. A1", "Eq. A3", "Eq. A13", "Eq. A15"))
def derive_appendix_a_large_k(r: DerivationRecord) -> None:
    """A15: the average of G tends to −2 (real) as K grows; its imaginary part to 0.

    Integrating by parts with dψ: K ∫ f sin ψ dy = [−K(f/ψ') cos ψ]_0^Y + R and
    −K ∫ f cos ψ dy = [−K(f/ψ') sin ψ]_0^Y + R', where R, R' carry an extra
    factor 1/K. −K f/ψ' = (2 + y)/sqrt(1 + y) is 2 at y = 0: the lower limit
    gives the constant −2 in v and 0 in w, the upper limit the oscillation
    about it. The inflection points of v and w pick out the constants as K
    grows (checked numerically).
    """
    f = sp.sqrt(1 + y)
    psi_ = psi_of_y
    amplitude = sp.cancel(-K * f / sp.diff(psi_, y))
    r.step("−K f/ψ' with f = sqrt(1 + y)", amplitude)
    r.identity("−K f/ψ' = (2 + y)/sqrt(1 + y), independent of K",
               amplitude - (2 + y) / sp.sqrt(1 + y), sp.cancel)
    boundary_v = amplitude * sp.cos(psi_)
    boundary_w = amplitude * sp.sin(psi_)
    remainder_v = K * sp.diff(f / sp.diff(psi_, y), y) * sp.cos(psi_)
    remainder_w = K * sp.diff(f / sp.diff(psi_, y), y) * sp.sin(psi_)
    r.identity("by parts (v): d/dy[(2+y)/sqrt(1+y) cos ψ] + R'(y) = K f sin ψ",
               sp.diff(boundary_v, y) + remainder_v - K * f * sp.sin(psi_), sp.expand, sp.cancel)
    r.identity("by parts (w): d/dy[(2+y)/sqrt(1+y) sin ψ] + R'_w(y) = −K f cos ψ",
               sp.diff(boundary_w, y) + remainder_w + K * f * sp.cos(psi_), sp.expand, sp.cancel)
    r.step("constant from the lower limit y = 0 (v, w)",
           (-boundary_v.subs(y, 0), -boundary_w.subs(y, 0)))
    r.identity("the lower limit gives −2 to v and 0 to w: Ḡ = −2",
               -boundary_v.subs(y, 0) + 2 + sp.I * boundary_w.subs(y, 0))
    r.identity("the remainders' amplitude K d/dy(f/ψ') = −d/dy[(2 + y)/sqrt(1 + y)] does not "
               "grow with K while cos ψ, sin ψ oscillate at rate ~K: R, R_w are O(1/K)",
               sp.cancel(K * sp.diff(f / sp.diff(psi_, y), y))
               + sp.diff((2 + y) / sp.sqrt(1 + y), y),
               sp.cancel)
    # Numerically (mpmath): v at its first inflection point and w at its first one, growing K.
    ks = [2.0, 5.0, 10.0, 20.0, 50.0, 100.0]
    v_first = [dispersion_integral(k_, inflection_points(k_, 1, "v")[0]).real for k_ in ks]
    w_first = [dispersion_integral(k_, inflection_points(k_, 1, "w")[0]).imag for k_ in ks]
    r.condition("v(y_1) → −2 monotonically (K = 2 … 100)",
                _approaches(v_first, -2.0),
                "v = " + ", ".join(f"{v_:.4f}" for v_ in v_first))
    r.condition("w at its first inflection point → 0 monotonically (K = 2 … 100)",
                _approaches(w_first, 0.0),
                "w = " + ", ".join(f"{v_:.4f}" for v_ in w_first))
    scaled = ([k_ * abs(v_ + 2) for k_, v_ in zip(ks, v_first, strict=True)]
              + [k_ * abs(w_) for k_, w_ in zip(ks, w_first, strict=True)])
    r.condition("both deviations fall as 1/K (K·deviation bounded, between 0.5 and 3)",
                all(0.5 < s_ < 3.0 for s_ in scaled[2:6] + scaled[8:]),
                "K·|v + 2| = " + ", ".join(f"{s_:.3f}" for s_ in scaled[:6])
                + "; K·|w| = " + ", ".join(f"{s_:.3f}" for s_ in scaled[6:]))


