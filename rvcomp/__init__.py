"""rvcomp: re-entry vehicle dispersion from entry angular misalignment.

A toolkit built on D. H. Platus, "Re-entry Vehicle Dispersion from Entry
Angular Misalignment": the exact motion of Eqs. 1-5 simulated with CasADi and
CVODES, the paper's closed-form theory, sympy re-derivations of its steps,
and the targeting compensation that cancels the misalignment-induced miss.

Quick use::

    import rvcomp
    case = rvcomp.paper_case()
    result = rvcomp.simulate(case)
    result.dispersion_velocity      # complex, m/s
"""

from .case import Case, Entry, SimulationOptions, case_from_dict, load_case, loads_case, paper_case
from .case.vehicle import Vehicle
from .errors import CaseError, PhysicsWarning, RvcompError, SolverError
from .models.earth import Earth
from .simulation import SimulationResult, simulate
from .simulation.trajectory import impact_point, miss, simulate_trajectory

__version__ = "0.1.0"

__all__ = [
    "Case", "Entry", "SimulationOptions", "Vehicle", "SimulationResult",
    "case_from_dict", "load_case", "loads_case", "paper_case", "simulate",
    "Earth", "impact_point", "miss", "simulate_trajectory",
    "CaseError", "PhysicsWarning", "RvcompError", "SolverError",
    "__version__",
]
