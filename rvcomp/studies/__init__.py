"""Studies at scale: seeded sampling, sweeps, Monte Carlo to impact and their statistics.

A study evaluates one model for many variations of a case: a grid of values
for one or two fields (:func:`sweep`), or samples drawn from the distributions
of the case's ``[uncertainty]`` section (:func:`monte_carlo`). Both return a
:class:`pandas.DataFrame` with one row per variation, inputs and outputs in
SI, and can write it as CSV or Parquet.

Modules
    :mod:`~rvcomp.studies.sampling`
        Seeded draws from the ``[uncertainty]`` distributions (parsed in
        :mod:`rvcomp.case.uncertainty`), the same whatever the backend.
    :mod:`~rvcomp.studies.runner`
        Chunks of rows evaluated in this process, in worker processes or on
        Dask, each stored as it completes so that a run resumes.
    :mod:`~rvcomp.studies.store`
        The finished chunks on disk: a partitioned Parquet dataset, or the
        parts of a CSV; what makes a study resumable and a finished one
        complete.
    :mod:`~rvcomp.studies.columns`
        Trajectory parameters of many rows built from the study-field
        columns, without a Case per row.
    :mod:`~rvcomp.studies.batch`
        One CasADi ``Function.map`` call per chunk (straight-path states,
        impact points, ground misses), the failing row named.
    :mod:`~rvcomp.studies.tables`
        Tables as CSV or Parquet.
    :mod:`~rvcomp.studies.statistics`
        CEP and the covariance ellipse of impact points.
    :mod:`~rvcomp.studies.sweep`
        V̄, h_1 and the ground miss on a grid, beside the closed forms.
    :mod:`~rvcomp.studies.montecarlo`
        Impact points of sampled entries, uncompensated and compensated.
    :mod:`~rvcomp.studies.trade`
        The roll-rate design trade: entry misalignment against a body-fixed trim.
    :mod:`~rvcomp.studies.trim_response`
        Closed forms of a rolling body's response to that trim.

Parallelism comes from worker processes (``workers``) or a Dask cluster
(``client``). CasADi's ``"thread"`` map (``threads``) is available but, measured
on a 2-core machine, does not make CVODES integrations faster (see
:mod:`rvcomp.studies.batch`).
"""

from ..case.uncertainty import Distribution, Uncertainty, parse_uncertainty_section
from .batch import ground_misses, integrate_batch
from .montecarlo import (
    MonteCarloResult,
    MonteCarloStudy,
    monte_carlo,
    monte_carlo_integrator,
    monte_carlo_study,
)
from .runner import (
    StudyInterrupted,
    StudyTable,
    default_chunk_size,
    run_chunks,
    run_study,
    study_fingerprint,
)
from .sampling import SampleSource, check_rows, draw_samples, field_stream, sample_source
from .statistics import (
    chi2_2dof_radius,
    circular_error_probable,
    covariance_ellipse,
    impact_statistics,
)
from .store import ChunkStore
from .sweep import (
    StraightPathStudy,
    SweepResult,
    closed_form_summary,
    parse_quantity_range,
    parse_sweep_parameter,
    summarise_straight_path,
    sweep,
    sweep_grid,
    warn_outside_theory,
)
from .tables import read_table, write_table

__all__ = [
    # the [uncertainty] section (rvcomp.case.uncertainty) and sampling
    "Distribution", "Uncertainty", "parse_uncertainty_section", "draw_samples", "field_stream",
    "check_rows", "SampleSource", "sample_source",
    # sweeps
    "sweep", "sweep_grid", "SweepResult", "warn_outside_theory", "parse_sweep_parameter",
    "parse_quantity_range", "StraightPathStudy",
    "summarise_straight_path", "closed_form_summary",
    # Monte Carlo
    "monte_carlo", "monte_carlo_study", "monte_carlo_integrator", "MonteCarloStudy",
    "MonteCarloResult",
    # statistics
    "circular_error_probable", "chi2_2dof_radius", "covariance_ellipse", "impact_statistics",
    # running, batches and tables
    "run_study", "run_chunks", "StudyTable", "StudyInterrupted", "default_chunk_size",
    "study_fingerprint", "ChunkStore", "integrate_batch",
    "ground_misses", "read_table", "write_table",
]
