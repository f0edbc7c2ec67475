"""Targeting compensation: the entry correction that cancels a known misalignment's miss.

A targeting model reaches its aim point by choosing the entry flight-path
angle γ and heading χ at a fixed entry point (optionally also the entry
speed u). Given the misalignment θ_0 and its plane, :func:`compensate` finds
the corrected entry whose *misaligned* trajectory (:mod:`rvcomp.models.trajectory`)
impacts the target, with the smallest correction, by solving

    min  (Δγ² + cos²γ Δχ² + (Δu/u_0)²) / (1 mrad)²
    s.t. impact(γ + Δγ, χ + Δχ, u_0 + Δu; θ_0, ψ_0, ...) = target,
         bounds on Δγ, Δχ, Δu,

with IPOPT (``casadi.nlpsol``) and the CVODES integrator embedded: the
constraint Jacobian is exact, from CVODES forward sensitivities, and the
Hessian of the Lagrangian is IPOPT's limited-memory quasi-Newton estimate
(the exact one would need second-order sensitivities, ~50 times dearer, and
changes nothing here: the constraint fixes γ and χ, the objective only the
split with the speed). The objective is the squared change of the entry
velocity vector relative to u_0. The NLP is built once per structure and
cached; the case and the target enter as NLP parameters.

The **aim-point offset** is where the corrected entry would land without the
misalignment, minus the target: the correction a targeting model stores as a
shifted aim point. The **residual miss** is measured by re-simulating the
corrected entry with a second, independent integrator
(:data:`~rvcomp.models.integration.VERIFICATION_INTEGRATOR`, DOP853 at
rtol 1e-9: another method than the NLP's CVODES Adams, accurate to about
6 µm at impact), not taken from the NLP's constraint.

:func:`robust_compensate` minimises the expected squared miss over a sample
of scenarios (plane, magnitude and roll rate drawn from
:class:`RobustSettings`) in one NLP, the trajectories evaluated in parallel
by ``Function.map(N, "thread", 2)``, and compares it out of sample with no
compensation and with the deterministic compensation.
:func:`orientation_sweep` turns the misalignment plane through 360 deg.

:func:`correction_table` solves the compensation over a grid of case fields
(an :class:`xarray.Dataset`, netCDF on disk); :func:`correction_model` fits a
smooth CasADi Function to it, :func:`validate_correction_model` measures its
residual miss by re-simulation, and :func:`write_correction_c_code` exports it
as dependency-free C.
"""

from ..case.targeting import (
                              CORRECTION_VARIABLES,
                              DEFAULT_ANGLE_BOUND,
                              DEFAULT_SPEED_FRACTION,
                              RobustSettings,
                              TargetingSettings,
                              case_targeting_settings,
                              parse_targeting_section,
)
from .ccode import ENTRY_POINT, write_correction_c_code
from .compensation import (
                              CORRECTION_UNIT,
                              SUCCESS_STATUSES,
                              CompensationResult,
                              SolverReport,
                              compensate,
                              compensation_solver,
                              corrected_parameters,
                              correction_bounds,
)
from .correction_model import (
                              MODEL_METHODS,
                              ModelValidation,
                              correction_model,
                              harmonic_degree,
                              model_outputs,
                              validate_correction_model,
)
from .orientation import OrientationSweep, deflection_lead_angle, miss_lead_angle, orientation_sweep
from .robust import (
                              ROBUST_REGULARISATION,
                              RobustCompensationResult,
                              StrategyStatistics,
                              robust_compensate,
                              robust_compensation_solver,
                              sample_scenarios,
)
from .tables import (
                              STATUS_FAILED,
                              STATUS_SOLVED,
                              STATUS_UNSOLVED,
                              CompensationTableStudy,
                              GridAxis,
                              correction_table,
                              failed_points,
                              grid_domain,
                              parse_grid_axis,
                              snake_order,
                              write_netcdf,
)

__all__ = ["CORRECTION_VARIABLES", "DEFAULT_ANGLE_BOUND", "DEFAULT_SPEED_FRACTION",
           "RobustSettings", "TargetingSettings", "case_targeting_settings",
           "parse_targeting_section", "CORRECTION_UNIT", "SUCCESS_STATUSES",
           "CompensationResult", "SolverReport", "compensate", "compensation_solver",
           "corrected_parameters", "correction_bounds", "OrientationSweep", "orientation_sweep",
           "deflection_lead_angle", "miss_lead_angle",
           "ROBUST_REGULARISATION", "RobustCompensationResult", "StrategyStatistics",
           "robust_compensate", "robust_compensation_solver", "sample_scenarios",
           "ENTRY_POINT", "write_correction_c_code", "MODEL_METHODS", "ModelValidation",
           "correction_model", "harmonic_degree", "model_outputs", "validate_correction_model",
           "STATUS_FAILED", "STATUS_SOLVED", "STATUS_UNSOLVED", "CompensationTableStudy",
           "GridAxis", "correction_table",
           "failed_points", "grid_domain", "parse_grid_axis", "snake_order", "write_netcdf"]
