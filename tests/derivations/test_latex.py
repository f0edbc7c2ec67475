"""The LaTeX document of the derivations: ASCII, balanced, every result in it."""

import shutil
import subprocess

import pytest

from rvcomp.derivations import latex_document, latex_text


def test_latex_document(derivation_results):
    text = latex_document(list(derivation_results.values()))
    assert text.startswith(r"\documentclass") and text.rstrip().endswith(r"\end{document}")
    assert text.isascii() and "?" not in text      # every unicode symbol has a LaTeX form
    assert text.count(r"\section{") == len(derivation_results)
    for line in text.splitlines():
        assert line.count("$") % 2 == 0, line
        assert line.count("{") == line.count("}"), line
    assert text.count(r"\begin{") == text.count(r"\end{")
    assert "18 of 18 derivations verified; 8 differences from the printed paper" in text


@pytest.mark.parametrize("plain, latex", [
    ("θ_0", r"$\theta _{0}$"),
    ("M_ψ̇", r"M$_{\dot{\psi}}$"),
    ("x_st", r"x$_{st}$"),
    ("(1 + ξ)^(−1/4)", r"(1 + $\xi$)$^{-1/4}$"),
    ("100 % & #", r"100 \% \& \#"),
    ("a_", r"a\_"),
    ("word_x", r"word\_x"),
    ("ψ̇ sin²θ", r"$\dot{\psi}$ sin$^2\theta$"),
])
def test_latex_text(plain, latex):
    assert latex_text(plain) == latex


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("pdflatex") is None, reason="needs a TeX installation")
def test_latex_document_compiles(derivation_results, tmp_path):
    tex = tmp_path / "derivations.tex"
    tex.write_text(latex_document(list(derivation_results.values())))
    proc = subprocess.run(["pdflatex", "-interaction=nonstopmode", "-halt-on-error", tex.name],
                          cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout[-2000:]
    assert (tmp_path / "derivations.pdf").stat().st_size > 50_000
