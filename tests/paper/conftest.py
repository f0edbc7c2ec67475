"""The paper's reproduction, computed once for the tests of rvcomp.paper."""

import pytest

from rvcomp import paper


@pytest.fixture(scope="package")
def rep(paper_case, paper_result):
    return paper.reproduce_paper(paper_case, paper_result)
