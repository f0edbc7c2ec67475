"""The derivations as a LaTeX document: steps, checks and discrepancies.

The step and check texts are plain unicode (θ_0, ψ̇, (1 + ξ)^(−1/4));
:func:`latex_text` turns them into ASCII LaTeX, and :func:`latex_document`
writes a standalone article from the results of
:func:`rvcomp.derivations.verify_all` (``rvcomp verify --latex``).
"""

from __future__ import annotations

import re

import sympy as sp

__all__ = ["latex_text", "latex_document"]


_LATEX_TEXT = {
    "θ": r"\theta", "ψ": r"\psi", "ξ": r"\xi", "ω": r"\omega", "μ": r"\mu", "ν": r"\nu",
    "ρ": r"\rho", "γ": r"\gamma", "ε": r"\varepsilon", "π": r"\pi", "Δ": r"\Delta",
    "α": r"\alpha", "ζ": r"\zeta", "τ": r"\tau", "∓": r"\mp", "±": r"\pm", "≈": r"\approx",
    "→": r"\to", "≠": r"\neq", "≤": r"\le", "≥": r"\ge", "×": r"\times", "·": r"\cdot",
    "∫": r"\int", "√": r"\surd", "∞": r"\infty", "−": "-", "∝": r"\propto", "≪": r"\ll",
    "≫": r"\gg", "…": r"\dots", "Ḡ": r"\bar{G}", "ẋ": r"\dot{x}", "²": "^2", "³": "^3",
    "⁴": "^4", "⁰": "^0", "¹": "^1", "₀": "_0", "₁": "_1", "′": "'",
}
_COMBINING = {"\u0307": r"\dot", "\u0308": r"\ddot", "\u0304": r"\bar"}
_SPECIAL = {"\\": r"\textbackslash{}", "{": r"\{", "}": r"\}", "$": r"\$", "&": r"\&",
            "#": r"\#", "%": r"\%", "_": r"\_", "^": r"\^{}", "~": r"\~{}"}
_MATH_SPECIAL = {"%": r"\%", "&": r"\&", "#": r"\#", "$": r"\$", "{": r"\{", "}": r"\}",
                 " ": r"\ ", "~": r"\sim "}


def _math_char(text: str, i: int) -> tuple[str | None, int]:
    """The math-mode LaTeX of the symbol at ``text[i]`` (with a combining accent), or None."""
    ch = text[i]
    accent = _COMBINING.get(text[i + 1]) if i + 1 < len(text) else None
    if accent:
        return f"{accent}{{{_LATEX_TEXT.get(ch, ch)}}}", i + 2
    if ch in _LATEX_TEXT:
        command = _LATEX_TEXT[ch]
        return command + (" " if command[-1].isalpha() else ""), i + 1
    return None, i


def _mathify(text: str) -> str:
    """``text`` as the body of a math group (inside a super- or subscript)."""
    out, i = [], 0
    while i < len(text):
        latex, j = _math_char(text, i)
        if latex is not None:
            out.append(latex)
            i = j
            continue
        ch = text[i]
        out.append(_MATH_SPECIAL.get(ch, ch if ord(ch) < 128 else "?"))
        i += 1
    return "".join(out)


def _is_symbol_before(text: str, i: int) -> bool:
    """Whether ``text[:i]`` ends in a one- or two-letter symbol (x_st, θ_0, C_A), not a word."""
    j = i
    while j > 0 and (text[j - 1].isalnum() or text[j - 1] in _COMBINING):
        j -= 1
    word = "".join(ch for ch in text[j:i] if ch not in _COMBINING)
    return 1 <= len(word) <= 2


def latex_text(text: str) -> str:
    """Plain text with the unicode mathematics of the step descriptions, as ASCII LaTeX.

    Greek letters and operators become math symbols, a combining dot an
    accent, ``_0``, ``_st`` or ``_ψ̇`` a subscript and ``^(…)`` a superscript;
    adjacent math pieces are merged into one ``$…$``.
    """
    return _join_segments(_segments(text))


def _segments(text: str) -> list[tuple[bool, str]]:
    """``text`` as a list of (is_math, latex) pieces, one per character or script."""
    segments: list[tuple[bool, str]] = []
    i = 0
    while i < len(text):
        ch = text[i]
        if ch in "_^" and i + 1 < len(text) and (ch == "^" or _is_symbol_before(text, i)):
            script, j = _script(text, i)
            if script is not None:
                segments.append((True, script))
                i = j
                continue
        latex, j = _math_char(text, i)
        if latex is not None:
            segments.append((True, latex))
            i = j
            continue
        segments.append((False, _SPECIAL.get(ch, ch if ord(ch) < 128 else "?")))
        i += 1
    return segments


def _script(text: str, i: int) -> tuple[str | None, int]:
    """The sub- or superscript that ``text[i]`` (``_`` or ``^``) opens, or None.

    ``^(…)`` takes the balanced parentheses, ``_st`` a run of up to three
    letters or digits, ``_ψ̇`` one symbol with its accent.
    """
    ch = text[i]
    if ch == "^" and text[i + 1] == "(":
        depth, j = 0, i + 1
        while j < len(text):
            depth += {"(": 1, ")": -1}.get(text[j], 0)
            if depth == 0:
                break
            j += 1
        return "^{" + _mathify(text[i + 2:j]) + "}", j + 1
    run = re.match("[A-Za-z0-9α-ω]{1,3}(?![A-Za-z0-9_\u0304\u0307\u0308])", text[i + 1:])
    if run:
        return f"{ch}{{{_mathify(run.group(0)).strip()}}}", i + 1 + len(run.group(0))
    latex, j = _math_char(text, i + 1)
    if latex is not None:
        return f"{ch}{{{latex.strip()}}}", j
    return None, i


def _join_segments(segments: list[tuple[bool, str]]) -> str:
    """The pieces joined, each run of adjacent math pieces in one ``$…$``."""
    out: list[str] = []
    for k, (is_math, piece) in enumerate(segments):
        opens = is_math and (k == 0 or not segments[k - 1][0])
        closes = is_math and (k == len(segments) - 1 or not segments[k + 1][0])
        out.append(("$" if opens else "") + piece.rstrip() if closes else
                   ("$" if opens else "") + piece)
        if closes:
            out.append("$")
    return "".join(out)


def _escape(text: str) -> str:
    """Plain text for LaTeX with its special characters escaped (names, file names)."""
    return "".join(_SPECIAL.get(ch, ch) for ch in text)


def _latex_math(obj) -> str:
    if isinstance(obj, str):
        return r"\text{" + latex_text(obj) + "}"
    if isinstance(obj, (tuple, list)):
        return (r"\begin{gathered} " + r" \\ ".join(_latex_math(o) for o in obj)
                + r" \end{gathered}")
    return sp.latex(obj)


def latex_document(results) -> str:
    """The derivations' steps, checks and discrepancies as a standalone LaTeX document."""
    lines = [
        r"\documentclass[10pt]{article}",
        r"\usepackage{amsmath,amssymb}",
        r"\usepackage[margin=2cm]{geometry}",
        r"\allowdisplaybreaks",
        r"\sloppy",
        r"\title{rvcomp: symbolic verification of Platus, ``Re-entry Vehicle Dispersion from "
        r"Entry Angular Misalignment''}",
        r"\author{rvcomp verify}",
        r"\date{}",
        r"\begin{document}",
        r"\maketitle",
        latex_text(f"{sum(r_.verified for r_ in results)} of {len(results)} derivations verified; "
                   f"{sum(len(r_.discrepancies) for r_ in results)} differences from the printed "
                   "paper. Each step was computed by sympy; each check is symbolic (an identity "
                   "reduced to zero) or numeric (against the CasADi model, mpmath quadrature, the "
                   "exact simulation or the paper's numbers)."),
    ]
    for result in results:
        lines += _result_lines(result)
    lines.append(r"\end{document}")
    return "\n".join(lines) + "\n"


def _result_lines(result) -> list[str]:
    """One derivation's section: its steps, checks, discrepancies and notes."""
    lines = [
        r"\section{" + latex_text(result.title) + "}",
        r"\noindent\textbf{" + _escape(result.name) + r"}: "
        + latex_text(", ".join(result.equations)) + r". \textbf{"
        + ("verified" if result.verified else "NOT verified") + r"}.",
        r"\begin{enumerate}",
    ]
    for step in result.steps:
        lines.append(r"\item " + latex_text(step.text))
        if step.expression is not None:
            lines.append(r"\[ " + _latex_math(step.expression) + r" \]")
    lines.append(r"\end{enumerate}")
    lines.append(r"\paragraph{Checks}")
    lines.append(r"\begin{itemize}")
    for check in result.checks:
        mark = "passed" if check.passed else "FAILED"
        lines.append(r"\item[" + mark + "] (" + check.kind + ") " + latex_text(check.text)
                     + r" \emph{" + latex_text(check.detail) + "}")
    lines.append(r"\end{itemize}")
    for disc in result.discrepancies:
        lines += [
            r"\paragraph{Printed paper, " + latex_text(disc.equation) + "} "
            + latex_text(disc.summary) + ".",
            r"Printed: \[ " + _latex_math(disc.printed) + r" \]",
            r"Derived: \[ " + _latex_math(disc.derived) + r" \]",
            r"Right: the " + disc.correct + " form. " + latex_text(disc.reason),
        ]
    for note in result.notes:
        lines.append(r"\paragraph{Note} " + latex_text(note))
    return lines
