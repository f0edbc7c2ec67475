"""Verify Appendix A of Platus's paper: the average of the dispersion integral.

Appendix A argues that, for negative precession, the real part v of the
dispersion integral G (Eq. 22) settles about −2 for a wide range of K, by
taking its "average" where v has an inflection point (v'' = 0, Eqs. A4-A5)
and estimating the first one to first order (A12: y_1 = π/K; A13: v(y_1) = −2).

This script checks that argument twice, by two independent routes:

1. the sympy re-derivation of A1-A15 in :mod:`rvcomp.derivations` (symbolic
   identities, checked against mpmath quadratures), with the misprints it finds
   in A10 and A11;
2. the numerical theory of :mod:`rvcomp.theory` (composite Gauss-Legendre
   quadrature of G, inflection points by bisection): A3 against a plain
   Simpson rule, the exact μ_n against A9 and the printed A10, the first
   inflection point against A12-A13, and the mean level of G against A15,
   over a range of K.

Run::

    python examples/verify_appendix_a.py                 # all of it, about 2 s
    python examples/verify_appendix_a.py --fast          # fewer K values (the test suite)
    python examples/verify_appendix_a.py --plot a.png    # the convergence to A12-A15 with K

The exit status is 1 if any check fails.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from rvcomp import derivations, theory

APPENDIX_A = ("appendix_a_real_part", "appendix_a_inflection_points",
              "appendix_a_first_average", "appendix_a_large_k")
K_VALUES = (0.5, 1.0, 1.68, 2.0, 4.0, 8.0, 20.0, 100.0)
K_VALUES_FAST = (1.0, 1.68, 8.0)


def symbolic_checks(names) -> bool:
    """Run the sympy derivations of Appendix A and print what they found."""
    print("1. sympy re-derivation (rvcomp.derivations)")
    ok = True
    for result in derivations.verify_all(names):
        symbolic = sum(c.kind == "symbolic" for c in result.checks)
        print(f"  {'ok  ' if result.verified else 'FAIL'}  {result.name:30s} "
              f"{', '.join(result.equations)}: {len(result.checks)} checks ({symbolic} symbolic)")
        for check in result.failed_checks:
            print(f"        failed: {check.text}: {check.detail}")
        for d in (d.to_dict() for d in result.discrepancies):
            print(f"        printed paper, {d['equation']}: {d['summary']}")
            print(f"          printed: {d['printed']}")
            print(f"          derived: {d['derived']} (right: the {d['correct']} form)")
        ok &= result.verified
    return ok


def simpson(f, a: float, b: float, n: int = 20000) -> float:
    """Composite Simpson rule on n (even) intervals: an independent quadrature."""
    s = np.linspace(a, b, n + 1)
    w = np.ones(n + 1)
    w[1:-1:2], w[2:-1:2] = 4.0, 2.0
    return float(np.sum(w * f(s)) * (b - a) / (3.0 * n))


def psi_of_y(y, k):
    """ψ(y) = K[ln(1 + y/2) − y], Δψ− of Eq. 19 with x = 1 + y (A2)."""
    return k * (np.log1p(y / 2.0) - y)


def numerical_checks(k_values, count: int) -> tuple[bool, list[dict]]:
    """Appendix A against rvcomp.theory's quadrature of G, for each K."""
    print("\n2. numerical theory (rvcomp.theory)")
    ok, rows = True, []
    print("  A3: Re G (Gauss-Legendre, rvcomp.theory) against K ∫ sqrt(1+y) sin ψ dy (Simpson)")
    for k in k_values:
        upper_y = 6.0
        g = theory.dispersion_integral(1.0 + upper_y, k).item()
        a3 = simpson(lambda y, k=k: k * np.sqrt(1.0 + y) * np.sin(psi_of_y(y, k)), 0.0, upper_y,
                     n=2 * int(np.ceil(2000 * max(1.0, k))))
        error = abs(g.real - a3)
        ok &= error < 1e-8
        print(f"    K = {k:6.2f}: Re G(Y = 6) = {g.real:+.10f}, A3 = {a3:+.10f}, "
              f"difference {error:.1e}")

    print(f"\n  A6-A10: exact inflection points of v (n = 1 … {count}); "
          "μ_n = −ψ(y_n) − (2n − 1)π/2")
    print("    K        largest |arctan(A9)/μ_n − 1|   |A9/μ_n − 1| (μ ≈ tan μ)   "
          "|A10 printed/μ_n − 1|")
    for k in k_values:
        x_n, g_n = theory.dispersion_integral_inflection_points(k, count=count)
        y_n = x_n - 1.0
        n = np.arange(1, count + 1)
        mu = -theory.precession_angle(x_n, k, "negative") - (2 * n - 1) * np.pi / 2
        a9 = (2.0 + y_n) / (2.0 * k * (1.0 + y_n) ** 2)
        a10_printed = np.sqrt(2.0 + y_n) / (2.0 * k * (1.0 + y_n) ** 2)
        exact_error = float(np.max(np.abs(np.arctan(a9) / mu - 1.0)))
        small_error = float(np.max(np.abs(a9 / mu - 1.0)))
        printed_error = float(np.max(np.abs(a10_printed / mu - 1.0)))
        ok &= exact_error < 1e-8 and printed_error > 0.25
        print(f"    {k:6.2f}   {exact_error:24.1e}   {small_error:22.3f}   {printed_error:20.3f}")
        rows.append({"K": k, "y1": y_n[0], "v1": g_n[0].real, "v_n": g_n.real})

    print("\n  A12-A13: the first inflection point against y_1 = π/K and v(y_1) = −2;"
          " A15: the mean level Ḡ")
    print("    K        y_1      π/K    K y_1/π    v(y_1)   K|v(y_1) + 2|   "
          "Ḡ (limit)            Ḡ (inflection)")
    for row in rows:
        k = row["K"]
        mean_level = complex(theory.dispersion_integral_average(k, method="limit"))
        by_inflection = complex(theory.dispersion_integral_average(k, method="inflection",
                                                                   count=count))
        row["G_limit"], row["G_inflection"] = mean_level, by_inflection
        ok &= abs(mean_level - by_inflection) < 5e-3
        print(f"    {k:6.2f}  {row['y1']:7.4f}  {np.pi / k:7.4f}  {k * row['y1'] / np.pi:7.4f}  "
              f"{row['v1']:8.4f}  {k * abs(row['v1'] + 2):13.3f}   "
              f"{mean_level.real:+.4f}{mean_level.imag:+.4f}i   "
              f"{by_inflection.real:+.4f}{by_inflection.imag:+.4f}i")
    large = [r for r in rows if r["K"] >= 8.0]
    ok &= all(abs(r["K"] * r["y1"] / np.pi - 1.0) < 0.05 for r in large)
    ok &= all(abs(r["v1"] + 2.0) < 0.2 for r in large)
    ok &= all(-2.1 < r["G_limit"].real < -1.9 for r in rows if r["K"] >= 1.0)

    print("\n  A14: later half-cycles add nothing on average: the values at the inflection"
          " points alternate about Ḡ, with a shrinking swing")
    for row in rows:
        steps = np.diff(row["v_n"])
        alternates = bool(np.all(np.sign(steps[1:]) == -np.sign(steps[:-1])))
        shrinks = bool(np.all(np.abs(steps[1:]) < np.abs(steps[:-1])))
        ok &= alternates and shrinks
        values = ", ".join(f"{v:.3f}" for v in row["v_n"][:6])
        print(f"    K = {row['K']:6.2f}: v(y_n) = {values}, …  alternating: {alternates}, "
              f"swing shrinking: {shrinks}")
    return ok, rows


def plot(rows, path: str) -> None:
    """K y_1/π, v(y_1) and Re Ḡ against K: the approach to Appendix A's large-K limits."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from rvcomp.io import save_figure

    k = np.array([r["K"] for r in rows])
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    left.semilogx(k, [r["K"] * r["y1"] / np.pi for r in rows], "o-",
                  label="exact first inflection point, K y₁/π")
    left.axhline(1.0, color="k", ls="--", lw=1, label="Eq. A12: y₁ = π/K")
    left.set_xlabel("K [-]")
    left.set_ylabel("K y₁ / π [-]")
    left.set_title("first inflection point of v")
    left.legend(loc="lower right")
    left.grid(alpha=0.3, which="both")
    right.semilogx(k, [r["v1"] for r in rows], "o-", label="v(y₁), exact")
    right.semilogx(k, [r["G_limit"].real for r in rows], "s-", label="Re Ḡ, mean level")
    right.axhline(-2.0, color="k", ls="--", lw=1, label="Eqs. A13, A15: −2")
    right.set_xlabel("K [-]")
    right.set_ylabel("v = Re G [-]")
    right.set_title("average of the dispersion integral")
    right.legend(loc="lower right")
    right.grid(alpha=0.3, which="both")
    save_figure(fig, path)
    plt.close(fig)
    print(f"\nfigure written to {path}")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--fast", action="store_true",
                        help="three values of K and fewer inflection points (the test suite)")
    parser.add_argument("--plot", metavar="FILE.png", help="draw the convergence with K")
    args = parser.parse_args(argv)
    k_values = K_VALUES_FAST if args.fast else K_VALUES
    ok = symbolic_checks(APPENDIX_A)
    numeric_ok, rows = numerical_checks(k_values, count=6 if args.fast else 10)
    ok &= numeric_ok
    if args.plot:
        plot(rows, args.plot)
    print("\nAppendix A " + ("verified" if ok else "NOT verified: see the failures above"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
