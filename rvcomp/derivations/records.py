"""What a derivation records: its steps, its checks, the differences from the printed paper.

A derivation body receives a :class:`DerivationRecord` and writes into it as
it goes (:meth:`~DerivationRecord.step`, :meth:`~DerivationRecord.identity`,
:meth:`~DerivationRecord.close`, ...); the :func:`derivation` decorator turns
the body into a function returning the frozen :class:`DerivationResult`.
"""

from __future__ import annotations

import functools
import time
from dataclasses import dataclass, field

import numpy as np
import sympy as sp

__all__ = ["Step", "Check", "Discrepancy", "DerivationResult", "DerivationRecord",
           "derivation"]


@dataclass(frozen=True)
class Step:
    """One step of a derivation: what is done and the sympy expression it gives."""

    text: str
    expression: object = None


@dataclass(frozen=True)
class Check:
    """One verification of a derivation.

    Attributes
    ----------
    text : str
        What is checked.
    passed : bool
    kind : str
        ``"symbolic"`` (an identity proved by sympy) or ``"numeric"`` (a
        comparison at sample points with an independent computation).
    detail : str
        The residual, or the largest error against the allowed one.
    """

    text: str
    passed: bool
    kind: str
    detail: str = ""

    def to_dict(self) -> dict:
        """The check for JSON: ``text``, ``passed``, ``kind``, ``detail``."""
        return {"text": self.text, "passed": bool(self.passed), "kind": self.kind,
                "detail": self.detail}


@dataclass(frozen=True)
class Discrepancy:
    """Where the printed paper differs from the derivation.

    Attributes
    ----------
    equation : str
        The printed equation, e.g. ``"Eq. 28"``.
    summary : str
        One line for ``rvcomp verify``.
    printed, derived : sympy expression or str
        The printed form (as READING.md reads the scan; a string when it is
        unreadable) and the derived one.
    correct : str
        ``"derived"`` or ``"printed"``: which is right.
    reason : str
        Why.
    """

    equation: str
    summary: str
    printed: object
    derived: object
    correct: str
    reason: str

    def to_dict(self) -> dict:
        """The discrepancy for JSON, the printed and derived forms as text."""
        return {"equation": self.equation, "summary": self.summary,
                "printed": _as_text(self.printed), "derived": _as_text(self.derived),
                "correct": self.correct, "reason": self.reason}


@dataclass(frozen=True)
class DerivationResult:
    """The outcome of one derivation.

    Attributes
    ----------
    name : str
        Registry name, e.g. ``"eq6_first_integral"``.
    title : str
    equations : tuple of str
        The paper's equations involved, e.g. ``("Eq. 3", "Eq. 6", "Eq. 7")``.
    steps : tuple of Step
    checks : tuple of Check
    discrepancies : tuple of Discrepancy
        Differences from the printed paper (empty when there are none).
    notes : tuple of str
        Remarks that are not discrepancies (scan garbles, approximations and
        the numbers they give).
    elapsed : float
        Wall time [s].
    """

    name: str
    title: str
    equations: tuple
    steps: tuple
    checks: tuple
    discrepancies: tuple = ()
    notes: tuple = ()
    elapsed: float = field(default=0.0, compare=False)

    @property
    def verified(self) -> bool:
        """Whether there is at least one check and every check passed."""
        return bool(self.checks) and all(c.passed for c in self.checks)

    @property
    def failed_checks(self) -> tuple:
        """The checks that did not pass (empty when the derivation is verified)."""
        return tuple(c for c in self.checks if not c.passed)

    @property
    def discrepancy(self) -> str | None:
        """The discrepancies with the printed paper in one line, or None."""
        if not self.discrepancies:
            return None
        return "; ".join(d.summary for d in self.discrepancies)

    def to_dict(self) -> dict:
        """``{name, title, equations, verified, discrepancy, checks, notes}`` for JSON."""
        return {
            "name": self.name, "title": self.title, "equations": list(self.equations),
            "verified": self.verified,
            "discrepancy": [d.to_dict() for d in self.discrepancies] or None,
            "checks": [c.to_dict() for c in self.checks],
            "notes": list(self.notes),
            "elapsed_s": self.elapsed,
        }


def _as_text(obj) -> str:
    if isinstance(obj, str):
        return obj
    if isinstance(obj, (tuple, list)):
        return ", ".join(_as_text(o) for o in obj)
    return sp.sstr(obj)


class DerivationRecord:
    """Collects the steps and checks of a derivation while it runs.

    Parameters
    ----------
    name : str
        Registry name of the derivation.
    title : str
        One line saying what is derived from what.
    equations : sequence of str
        The paper's equations involved, e.g. ``("Eq. 3", "Eq. 6")``.
    """

    def __init__(self, name: str, title: str, equations):
        self.name, self.title, self.equations = name, title, tuple(equations)
        self.steps: list[Step] = []
        self.checks: list[Check] = []
        self.discrepancies: list[Discrepancy] = []
        self.notes: list[str] = []
        self.start = time.perf_counter()

    def step(self, text: str, expression=None):
        """Record one step of the derivation and return its expression unchanged.

        Parameters
        ----------
        text : str
            What is done.
        expression : sympy expression, tuple of them, or None
            What it gives.
        """
        self.steps.append(Step(text, expression))
        return expression

    def identity(self, text: str, residual, *simplifiers) -> bool:
        """Check that ``residual`` reduces to zero under ``simplifiers`` applied in turn.

        Parameters
        ----------
        text : str
            The identity, in words.
        residual : sympy expression
            Left side minus right side.
        *simplifiers : callable
            Applied in turn to the residual (default: ``sympy.expand`` alone).

        Returns
        -------
        bool
            Whether the residual reduced to zero (recorded as a symbolic check).
        """
        r = sp.sympify(residual)
        for simplify in simplifiers or (sp.expand,):
            r = simplify(r)
        passed = r == 0
        detail = "residual reduces to 0" if passed else f"residual {sp.sstr(r)[:300]}"
        self.checks.append(Check(text, bool(passed), "symbolic", detail))
        return bool(passed)

    def close(self, text: str, computed, expected, rtol: float = 0.0, atol: float = 0.0,
              what: str = "points") -> bool:
        """Check ``|computed − expected| ≤ atol + rtol |expected|`` element-wise.

        Parameters
        ----------
        text : str
            What is compared with what.
        computed, expected : array_like (complex allowed)
            ``expected`` broadcasts to the shape of ``computed``.
        rtol, atol : float or array_like
            Relative and absolute tolerances (``atol`` may be per element).
        what : str
            What the elements are, for the detail line ("points", "rows", ...).

        Returns
        -------
        bool
            Whether every element is within tolerance and every value finite.
        """
        computed = np.atleast_1d(np.asarray(computed, dtype=complex)).ravel()
        expected = np.broadcast_to(np.asarray(expected, dtype=complex).ravel()
                                   if np.ndim(expected) else expected, computed.shape)
        error = np.abs(computed - expected)
        allowed = np.broadcast_to(np.ravel(atol) if np.ndim(atol) else atol,
                                  computed.shape) + rtol * np.abs(expected)
        finite = bool(np.all(np.isfinite(computed)) and np.all(np.isfinite(expected)))
        passed = finite and bool(np.all(error <= allowed))
        worst = int(np.argmax(error - allowed)) if finite else 0
        detail = (f"largest error {error[worst]:.3g} (allowed {allowed[worst]:.3g}) "
                  f"over {computed.size} {what}" if finite else "non-finite value")
        self.checks.append(Check(text, passed, "numeric", detail))
        return passed

    def condition(self, text: str, passed: bool, detail: str) -> bool:
        """Record a numeric check decided by the caller (a trend, a bound).

        Parameters
        ----------
        text : str
            What is checked.
        passed : bool
            Whether it holds.
        detail : str
            The numbers it was decided on.
        """
        self.checks.append(Check(text, bool(passed), "numeric", detail))
        return bool(passed)

    def discrepancy(self, equation, summary, printed, derived, correct, reason) -> None:
        """Record where the printed paper differs from the derivation.

        Parameters
        ----------
        equation, summary, printed, derived, correct, reason
            The fields of :class:`Discrepancy`, in its order.
        """
        self.discrepancies.append(Discrepancy(equation, summary, printed, derived, correct,
                                              reason))

    def note(self, text: str) -> None:
        """Record a remark that is not a discrepancy (a scan garble, an approximation)."""
        self.notes.append(text)

    def result(self) -> DerivationResult:
        """The frozen :class:`DerivationResult`, timed from the record's creation."""
        return DerivationResult(self.name, self.title, self.equations, tuple(self.steps),
                                tuple(self.checks), tuple(self.discrepancies),
                                tuple(self.notes), time.perf_counter() - self.start)


def derivation(name: str, title: str, equations: tuple):
    """Decorate a derivation body ``body(r: DerivationRecord)`` into ``run() -> DerivationResult``.

    Parameters
    ----------
    name : str
        Registry name (:data:`rvcomp.derivations.DERIVATIONS`).
    title : str
        One line saying what is derived from what.
    equations : tuple of str
        The paper's equations involved.

    Returns
    -------
    callable
        The decorator. The function it returns carries ``derivation_name`` and
        ``equations`` attributes, and the body's name and docstring.
    """
    def decorate(body):
        @functools.wraps(body)
        def run() -> DerivationResult:
            record = DerivationRecord(name, title, equations)
            body(record)
            return record.result()
        run.derivation_name = name
        run.equations = tuple(equations)
        return run
    return decorate
