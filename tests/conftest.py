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
