"""Shared fixtures (the paper's case and its simulation, once per session) and test profiles.

Hypothesis profiles: ``ci`` (the default) draws the same examples on every run, so a CI
failure reproduces; ``thorough`` (``HYPOTHESIS_PROFILE=thorough pytest``) draws ten times as
many, new ones each run, for local hunting.
"""

import os

import pytest
from hypothesis import settings

import rvcomp

settings.register_profile("ci", derandomize=True, deadline=None, print_blob=True)
settings.register_profile("thorough", derandomize=False, deadline=None, print_blob=True)
PROFILE = os.environ.get("HYPOTHESIS_PROFILE", "ci")
settings.load_profile(PROFILE)


def examples(count: int) -> int:
    """The number of hypothesis examples for a test that draws ``count`` under ``ci``."""
    return count * (10 if PROFILE == "thorough" else 1)

FT = 0.3048
KFT = 304.8


@pytest.fixture(scope="session")
def paper_case():
    return rvcomp.paper_case()


@pytest.fixture(scope="session")
def paper_result(paper_case):
    return rvcomp.simulate(paper_case)


@pytest.fixture(scope="session")
def derivation_results():
    """Every registered derivation's result, by name (``verify_all`` once, about 8 s)."""
    from rvcomp import derivations

    return {result.name: result for result in derivations.verify_all()}


#: Counts of bad inputs tried by the robustness tests, reported at the end of the run.
BAD_INPUTS = {"tried": 0, "rejected_cleanly": 0}


def record_bad_input(rejected_cleanly: bool) -> None:
    BAD_INPUTS["tried"] += 1
    BAD_INPUTS["rejected_cleanly"] += int(rejected_cleanly)


def pytest_terminal_summary(terminalreporter):
    if BAD_INPUTS["tried"]:
        terminalreporter.write_sep(
            "-", f"robustness: {BAD_INPUTS['tried']} bad inputs tried, "
                 f"{BAD_INPUTS['rejected_cleanly']} rejected cleanly with the field named")
