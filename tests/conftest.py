"""Shared fixtures: the paper's case and its simulation, computed once per session."""

import pytest

import rvcomp

FT = 0.3048
KFT = 304.8


@pytest.fixture(scope="session")
def paper_case():
    return rvcomp.paper_case()


@pytest.fixture(scope="session")
def paper_result(paper_case):
    return rvcomp.simulate(paper_case)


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
