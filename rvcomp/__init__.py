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

The subpackages, each for one concern: :mod:`rvcomp.case` (cases, vehicles,
atmospheres, case files), :mod:`rvcomp.models` (the CasADi equations),
:mod:`rvcomp.simulation` (one case through a model), :mod:`rvcomp.theory`
(the paper's closed forms), :mod:`rvcomp.derivations` (the sympy
re-derivations), :mod:`rvcomp.targeting` (the compensation NLPs),
:mod:`rvcomp.studies` (sweeps, Monte Carlo, the roll-rate trade),
:mod:`rvcomp.paper` (the paper's numbers reproduced), :mod:`rvcomp.plotting`
(figures) and :mod:`rvcomp.cli` (the command line).

The names below are imported on first use, so ``import rvcomp`` costs little
and a command loads only what it needs.
"""

import importlib

__version__ = "0.1.0"

#: Where each top-level name lives.
_HOMES = {
    "Case": "rvcomp.case", "Entry": "rvcomp.case", "SimulationOptions": "rvcomp.case",
    "case_from_dict": "rvcomp.case", "load_case": "rvcomp.case", "loads_case": "rvcomp.case",
    "paper_case": "rvcomp.case", "Vehicle": "rvcomp.case.vehicle",
    "study_fields": "rvcomp.case.fields",
    "CaseError": "rvcomp.errors", "PhysicsWarning": "rvcomp.errors",
    "RvcompError": "rvcomp.errors", "SolverError": "rvcomp.errors",
    "Earth": "rvcomp.models.earth",
    "SimulationResult": "rvcomp.simulation", "simulate": "rvcomp.simulation",
    "impact_point": "rvcomp.simulation.trajectory", "miss": "rvcomp.simulation.trajectory",
    "simulate_trajectory": "rvcomp.simulation.trajectory",
}

__all__ = [*_HOMES, "__version__"]


def __getattr__(name):
    home = _HOMES.get(name)
    if home is None:
        raise AttributeError(f"module 'rvcomp' has no attribute {name!r}")
    value = getattr(importlib.import_module(home), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted({*globals(), *_HOMES})
