"""The text reports of the paper's reproduction and verification (``rvcomp paper``, ``verify``).

:func:`paper_report` is the Markdown report ``rvcomp paper`` prints and writes
as report.md (:func:`rvcomp.paper.report_markdown`), in the units of
``--units`` (English, the paper's own, for its case; in SI the paper's
values are shown converted, with the digits it printed). ``paper.json``
holds them in SI. :func:`verification_report` is what
``rvcomp verify`` prints.
"""

from __future__ import annotations

from ..display import ENGLISH_UNITS, DisplayUnits

__all__ = ["paper_report", "verification_report"]


def paper_report(reproduction, units: DisplayUnits = ENGLISH_UNITS) -> str:
    """The Markdown report of the paper's reproduction, in ``units``.

    Parameters
    ----------
    reproduction : PaperReproduction
        What :func:`rvcomp.paper.reproduce_paper` computed.
    units : rvcomp.display.DisplayUnits
        The unit system (default English, the paper's own).

    Returns
    -------
    str
    """
    from ..paper.report import report_markdown

    return report_markdown(reproduction, units)


def _equations(result) -> str:
    return ", ".join(e.replace("Eq. ", "") for e in result.equations)


def verification_report(results, wall: float, verbose: bool = False) -> str:
    """The text ``rvcomp verify`` prints: one line per derivation, then the misprints in full.

    It prints equations, residuals and relative errors, no physical results,
    so it takes no unit system.

    Parameters
    ----------
    results : list of DerivationResult
        What :func:`rvcomp.derivations.verify_all` returned.
    wall : float
        Wall time of the derivations [s].
    verbose : bool
        Also every passed check and the notes.

    Returns
    -------
    str
        The lines printed by ``rvcomp verify``.
    """
    width = max(len(r.name) for r in results)
    lines = ["rvcomp verify: the paper's derivations re-derived with sympy", ""]
    for result in results:
        status = "ok" if result.verified else "FAILED"
        line = f"  {status:<6}  {result.name:<{width}}  Eqs. {_equations(result)}"
        if result.discrepancy:
            line += f"  | printed paper: {result.discrepancy}"
        lines.append(line)
        shown = result.checks if verbose else result.failed_checks
        for check in shown:
            mark = "pass" if check.passed else "FAIL"
            lines.append(f"            {mark} [{check.kind}] {check.text}: {check.detail}")
        if verbose:
            lines += [f"            note: {note}" for note in result.notes]
    discrepancies = [d for r in results for d in r.discrepancies]
    if discrepancies:
        lines += ["", "printed paper against the derivation:"]
        for d in discrepancies:
            lines.append(f"  {d.equation}: {d.summary}")
            lines.append(f"      printed: {d.to_dict()['printed']}")
            lines.append(f"      derived: {d.to_dict()['derived']}")
            lines.append(f"      right:   the {d.correct} form; {d.reason}")
    checks = sum(len(r.checks) for r in results)
    verified = sum(r.verified for r in results)
    lines += ["", f"  {verified} of {len(results)} derivations verified ({checks} checks, "
                  f"{sum(1 for r in results for c in r.checks if c.kind == 'symbolic')} "
                  f"symbolic), {len(discrepancies)} printed-paper discrepancies, "
                  f"{wall:.1f} s"]
    return "\n".join(lines)
