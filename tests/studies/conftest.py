"""Fixtures of the studies' tests: cases with an [uncertainty] section and the runs they share."""

import numpy as np
import pytest

from rvcomp import studies
from rvcomp.case import loads_case, paper_case_path

from ..conftest import FT

PAPER = paper_case_path().read_text()

UNCERTAINTY = """
[uncertainty]
seed = 7
samples = 12
angle_of_attack = {dist = "rayleigh", scale = "3 deg"}
misalignment_orientation = {dist = "uniform", low = "0 deg", high = "360 deg"}
"""


@pytest.fixture(scope="package")
def uncertain_case():
    """The paper's case with θ_0 Rayleigh(3 deg) in a uniform plane, seed 7."""
    return loads_case(PAPER + UNCERTAINTY, name="uncertain")


@pytest.fixture(scope="package")
def short_case(paper_case):
    """The paper's case stopped at 200 kft: a quick straight-path study."""
    return paper_case.with_simulation(stop_altitude=200e3 * FT, output_points=801)


@pytest.fixture(scope="package")
def grid():
    """Six roll rates from 6 to 14 rad/s."""
    return studies.sweep_grid({"entry.roll_rate": np.linspace(6, 14, 6)})


@pytest.fixture(scope="package")
def reference_table(short_case, grid):
    """The short study in this process, in chunks of two rows."""
    return studies.run_chunks(studies.StraightPathStudy(short_case), grid, chunk_size=2,
                              progress=False)


@pytest.fixture(scope="package")
def monte_carlo_result(uncertain_case):
    """16 samples of the uncertain case, seed 7, in this process."""
    return studies.monte_carlo(uncertain_case, 16, 7, progress=False)
