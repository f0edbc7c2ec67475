"""The derivations run once per test session; the tests of tests/derivations share the results."""

import pytest

from rvcomp import derivations


@pytest.fixture(scope="session")
def derivation_results():
    """Every registered derivation's result, by name (``verify_all`` once, about 8 s)."""
    return {result.name: result for result in derivations.verify_all()}


def discrepancies(results, name, equation):
    """The discrepancies one derivation found in one printed equation."""
    return [d for d in results[name].discrepancies if d.equation == equation]


def step_expression(result, starts_with):
    """The expression of the one step of ``result`` whose text starts with ``starts_with``."""
    (step,) = [s for s in result.steps if s.text.startswith(starts_with)]
    return step.expression
