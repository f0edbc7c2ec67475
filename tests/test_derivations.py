"""The sympy re-derivations of the paper: every one verified, every misprint found."""

import json
import math
import shutil
import subprocess

import numpy as np
import pytest
import sympy as sp

from rvcomp import derivations as D
from rvcomp import theory
from rvcomp.models import aerodynamics
from rvcomp.io import dumps_json

#: The printed-paper discrepancies the derivations must find, by derivation.
EXPECTED_DISCREPANCIES = {
    "eq18_precession_slope": {"Eq. 18"},
    "appendix_a_inflection_points": {"Eq. A10"},
    "appendix_a_first_average": {"Eq. A11"},
    "appendix_b_damping": {"Eq. B3"},
    "eq27_31_cross_range": {"Eq. 28", "Eq. 30", "Eq. 31"},
}


@pytest.fixture(scope="module")
def results():
    return {r.name: r for r in D.verify_all()}


def test_registry_covers_the_issue():
    names = D.derivation_names()
    assert len(names) == len(set(names)) == 18
    covered = {eq for name in names for eq in D.DERIVATIONS[name].equations}
    required = {f"Eq. {n}" for n in (3, 6, 7, 8, 9, 10, 11, 13, 14, 15, 17, 18, 19, 20, 23, 27,
                                      28, 29, 30, 31)}
    required |= {f"Eq. A{n}" for n in (1, 3, 5, 6, 9, 10, 12, 13, 14, 15)}
    required |= {"Eq. B3", "Eq. B4", "Eq. B5", "Eq. B6"}
    assert required <= covered
    for name in names:
        assert D.DERIVATIONS[name].__doc__, name
        assert getattr(D, "derive_" + name) is D.DERIVATIONS[name]


@pytest.mark.parametrize("name", D.derivation_names())
def test_every_derivation_is_verified(results, name):
    result = results[name]
    failed = [f"{c.text}: {c.detail}" for c in result.failed_checks]
    assert result.verified, failed
    kinds = {c.kind for c in result.checks}
    # Re-derived symbolically and checked numerically against an independent computation.
    assert kinds == {"symbolic", "numeric"}, kinds
    assert result.steps


@pytest.mark.parametrize("name", D.derivation_names())
def test_discrepancies_found_where_expected_and_only_there(results, name):
    found = {d.equation for d in results[name].discrepancies}
    assert found == EXPECTED_DISCREPANCIES.get(name, set())
    for d in results[name].discrepancies:
        assert d.correct == "derived" and d.reason and d.summary
        assert d.printed is not None and d.derived is not None


def _discrepancy(results, name, equation):
    return [d for d in results[name].discrepancies if d.equation == equation]


def test_eq28_factor_two(results):
    (d,) = _discrepancy(results, "eq27_31_cross_range", "Eq. 28")
    assert sp.cancel(d.derived.rhs / d.printed.rhs) == 2
    # The model's ω² at each density: the derived ρ_1 returns ξ_1 = x_1² − 1, the printed half.
    values = {D.pr: 0.48, D.I: 20.3, D.x1: 2.5, D.C_Na: 1.9, D.u: 7010.0, D.S: 0.164,
              D.x_st: 0.061}
    for form, expected in ((d.derived.rhs, 1.0), (d.printed.rhs, 0.5)):
        rho = float(form.subs(values))
        omega2 = aerodynamics.pitch_frequency_squared(rho, 7010.0, 1.9, 0.164, 0.061, 20.3)
        assert omega2 / 0.48**2 == pytest.approx(expected * (2.5**2 - 1), rel=1e-12)


def test_eq18_sign_of_the_positive_mode(results):
    (d,) = _discrepancy(results, "eq18_precession_slope", "Eq. 18")
    positive, negative = d.derived
    assert sp.cancel(positive - D.K * D.x / (D.x - 1)) == 0
    assert sp.cancel(negative + D.K * D.x / (D.x + 1)) == 0
    assert "unreadable" in d.summary


def test_a10_square_root(results):
    (d,) = _discrepancy(results, "appendix_a_inflection_points", "Eq. A10")
    assert d.printed.has(sp.sqrt(sp.Symbol("y_n", positive=True) + 2))
    assert not d.derived.has(sp.sqrt(sp.Symbol("y_n", positive=True) + 2))


def test_b3_exponent_and_damping_factor(results):
    exponent, damping = _discrepancy(results, "appendix_b_damping", "Eq. B3")
    # (1 + ξ)^(−1/2) printed, (1 + ξ)^(−1/4) derived.
    assert exponent.printed.rhs.has((1 + D.xi)**sp.Rational(-1, 2))
    assert exponent.derived.rhs.has((1 + D.xi)**sp.Rational(-1, 4))
    assert sp.expand(sp.log(damping.derived) + D.b * (D.x - 1)**2) == 0
    assert sp.expand(sp.log(damping.printed) + D.b * (D.x**2 - 1)) == 0


def test_b4_reproduces_the_papers_b(results):
    checks = [c for c in results["appendix_b_damping"].checks if "2.05e-4" in c.text]
    assert checks and all(c.passed for c in checks)
    n = D._paper_numbers()
    b = theory.damping_exponent_b(n["p_r"], n["I"], 20e3 * 0.3048, n["u"], n["m"], n["x_st"],
                                  n["gamma"], n["d"], -5.0, n["C_N_alpha"])
    assert round(b, 6) == pytest.approx(2.05e-4, abs=1e-9)


def test_paper_numbers_reproduced_in_the_checks(results):
    """The paper's −2.90, −2.75 ft/s, Ḡ = −2.0 and −1.78 are compared, not just printed."""
    texts = {c.text: c for r in results.values() for c in r.checks}
    for needle in ("−2.90 ft/s", "−2.75 ft/s", "paper's −2.0", "paper's −1.78", "Table 1"):
        hits = [c for t, c in texts.items() if needle in t]
        assert hits and all(c.passed for c in hits), needle


def test_exact_simulation_mean_against_the_corrected_integral(paper_result):
    # V = l p_r θ_0 Ḡ with the Eq. 25 factor, Ḡ by the mpmath quadrature, against the exact mean.
    n = D._paper_numbers()
    amplitude = sp.sqrt(1 + D.y) * (sp.cos(n["theta_0"] / sp.sqrt(1 + D.y))
                                    - n["C_A"] / n["C_N_alpha"])
    g, spread = D._average_g(paper_result.K, amplitude)
    assert spread < 0.01
    velocity = n["I"] / (n["m"] * n["x_st"]) * n["p_r"] * n["theta_0"] * g
    assert velocity == pytest.approx(paper_result.mean_over_cycles(0, 3).real, rel=0.01)


def test_mpmath_dispersion_integral_is_independent_of_theory():
    uppers = np.array([0.3, 1.0, 4.0])
    for k in (0.8, 5.0):
        mine = [D._dispersion_integral(k, v) for v in uppers]
        assert np.allclose(mine, theory.dispersion_integral(1 + uppers, k), rtol=1e-9,
                           atol=1e-12)


def test_inflection_points_satisfy_a6():
    k = 7.0
    for n, y_n in enumerate(D._inflection_points(k, 3), start=1):
        psi = k * (math.log(1 + y_n / 2) - y_n)
        assert math.tan(psi) == pytest.approx(2 * k * (1 + y_n)**2 / (2 + y_n), rel=1e-9)
        assert -(2 * n - 1) * math.pi / 2 - math.pi / 2 < psi < -(2 * n - 1) * math.pi / 2


def test_slow_ramp_conserves_eq6():
    ramp = D._slow_ramp(math.radians(60.0), "negative")
    constant = ramp["psi_rate"] * np.sin(ramp["theta"])**2 + 2.0 * np.cos(ramp["theta"])
    assert np.allclose(constant, 2.0 * math.cos(math.radians(60.0)), atol=1e-8)


# --- the verification machinery can fail -------------------------------------------------


def test_a_wrong_identity_fails():
    record = D._Record("t", "t", ("Eq. 0",))
    assert not record.identity("x is not x + 1", D.x - (D.x + 1))
    assert record.identity("x is x", D.x - D.x)
    result = record.result()
    assert not result.verified and len(result.failed_checks) == 1


def test_a_numeric_mismatch_or_nan_fails():
    record = D._Record("t", "t", ())
    assert not record.close("off", [1.0, 2.0], [1.0, 2.1], rtol=1e-3)
    assert not record.close("nan", [float("nan")], [1.0], atol=1.0)
    assert record.close("on", [1.0, 2.0], [1.0, 2.0 + 1e-12], rtol=1e-9)
    assert not D.DerivationResult("t", "t", (), (), ()).verified  # no check is not verified


def test_a_derivation_that_raises_is_reported_failed(monkeypatch):
    def broken():
        """Broken on purpose."""
        raise ZeroDivisionError("boom")
    broken.equations = ("Eq. 0",)
    monkeypatch.setitem(D.DERIVATIONS, "broken", broken)
    result = D.run_derivation("broken")
    assert not result.verified
    assert "ZeroDivisionError: boom" in result.checks[0].detail
    with pytest.raises(KeyError):
        D.run_derivation("no_such_derivation")


# --- output --------------------------------------------------------------------------------


def test_results_serialise_to_json(results):
    data = json.loads(dumps_json([r.to_dict() for r in results.values()]))
    assert {"name", "equations", "verified", "discrepancy"} <= set(data[0])
    by_name = {d["name"]: d for d in data}
    assert by_name["eq6_first_integral"]["discrepancy"] is None
    eq28 = by_name["eq27_31_cross_range"]["discrepancy"][0]
    assert eq28["equation"] == "Eq. 28" and "2*I*p_r**2" in eq28["derived"]


def test_latex_document(results):
    text = D.latex_document(list(results.values()))
    assert text.startswith(r"\documentclass") and text.rstrip().endswith(r"\end{document}")
    assert text.isascii() and "?" not in text      # every unicode symbol has a LaTeX form
    assert text.count(r"\section{") == len(results)
    for line in text.splitlines():
        assert line.count("$") % 2 == 0, line
        assert line.count("{") == line.count("}"), line
    assert text.count(r"\begin{") == text.count(r"\end{")


@pytest.mark.parametrize("plain, latex", [
    ("θ_0", r"$\theta _{0}$"),
    ("M_ψ̇", r"M$_{\dot{\psi}}$"),
    ("x_st", r"x$_{st}$"),
    ("(1 + ξ)^(−1/4)", r"(1 + $\xi$)$^{-1/4}$"),
    ("100 % & #", r"100 \% \& \#"),
    ("a_", r"a\_"),
])
def test_latex_text(plain, latex):
    assert D.latex_text(plain) == latex


@pytest.mark.skipif(shutil.which("pdflatex") is None, reason="needs a TeX installation")
def test_latex_document_compiles(results, tmp_path):
    tex = tmp_path / "derivations.tex"
    tex.write_text(D.latex_document(list(results.values())))
    proc = subprocess.run(["pdflatex", "-interaction=nonstopmode", "-halt-on-error", tex.name],
                          cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout[-2000:]
    assert (tmp_path / "derivations.pdf").stat().st_size > 50_000
