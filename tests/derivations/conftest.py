"""Helpers of the derivation tests; the results come from tests/conftest.py, once a session."""


def discrepancies(results, name, equation):
    """The discrepancies one derivation found in one printed equation."""
    return [d for d in results[name].discrepancies if d.equation == equation]


def step_expression(result, starts_with):
    """The expression of the one step of ``result`` whose text starts with ``starts_with``."""
    (step,) = [s for s in result.steps if s.text.startswith(starts_with)]
    return step.expression
