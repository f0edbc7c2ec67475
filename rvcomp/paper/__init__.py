"""The whole paper reproduced: every table and stated number, beside rvcomp's.

:func:`reproduce_paper` computes everything (SI inside) for the paper's case:
the numbers the paper states (:mod:`~rvcomp.paper.numbers`), Table 1 in several
readings, the reference density ρ_0 that Table 1 implies, the factor of
Eq. 28, and the agreement of the small-angle Eqs. 10-11 with the exact
Eqs. 8-9 (Fig. 4). :func:`report_markdown` turns the result into the report
that ``rvcomp paper`` prints, and :func:`write_paper` writes it with
``paper.json`` and the figures (drawn by :mod:`rvcomp.plotting`) to a folder.

Modules: :mod:`~rvcomp.paper.numbers` (what the paper states),
:mod:`~rvcomp.paper.table1` (Table 1 and its ρ_0),
:mod:`~rvcomp.paper.reproduce` (:func:`reproduce_paper`),
:mod:`~rvcomp.paper.report` (:func:`report_markdown`),
:mod:`~rvcomp.paper.write` (:func:`write_paper`).

Two points the paper leaves open are settled here:

* Eq. 28 as printed lacks the factor 2 that q = ρu²/2 brings:
  ξ = ω²/p_r² with ω² = C_Nα (ρu²/2) S x_st / I gives
  ρ_1 = 2 p_r² I (x_1² − 1)/(C_Nα u² S x_st). The exact simulation confirms
  it: its lift vector completes the first quarter cycle at the altitude the
  corrected form predicts, not the printed one (H ln 2 ≈ 14 kft higher).
* Table 1 does not state ρ_0. Its CR/θ_0 column fixes H (Eq. 31:
  CR/θ_0 = I K h_1/(m H x_st)), and each h_1 entry then fixes ρ_0 through
  Eq. 30 solved for ρ_0; the five estimates agree to the rounding of the
  printed h_1, and their geometric mean is the implied ρ_0. Only ρ_0/c is
  pinned (c = 2 corrected, 1 printed), so both readings are reported. The
  h_1 column is thus fitted (one parameter for five rows); the spacing of its
  rows and the CR/θ_0 column are predictions, and the report says so.
"""

from .numbers import (
    APPENDIX_B_DAMPING_SUM,
    FIGURE4_THETA0,
    FIGURE56_K,
    PAPER_CORRECTED_AVERAGE,
    PAPER_CORRECTED_VELOCITY,
    PAPER_DAMPING_EXPONENT,
    PAPER_DEFLECTION_LEAD,
    PAPER_EQ23_VELOCITY,
    PAPER_EQ26_VELOCITY,
    PAPER_FIRST_INFLECTION_VALUE,
    PAPER_K,
    PAPER_NEGATIVE_AVERAGE,
    PAPER_SCALE_HEIGHT,
    PAPER_SIMULATED_MEAN_VELOCITY,
    PAPER_TABLE1,
    PaperNumber,
    significant,
)
from .report import report_markdown
from .reproduce import (
    PaperReproduction,
    figure4_agreement,
    reproduce_paper,
    simulated_turn_altitude,
)
from .table1 import (
    implied_reference_density,
    implied_scale_height,
    reference_density_summary,
    table1_readings,
)
from .write import FIGURES, write_paper

__all__ = [
    "APPENDIX_B_DAMPING_SUM",
    "FIGURE4_THETA0",
    "FIGURE56_K",
    "FIGURES",
    "PAPER_CORRECTED_AVERAGE",
    "PAPER_CORRECTED_VELOCITY",
    "PAPER_DAMPING_EXPONENT",
    "PAPER_DEFLECTION_LEAD",
    "PAPER_EQ23_VELOCITY",
    "PAPER_EQ26_VELOCITY",
    "PAPER_FIRST_INFLECTION_VALUE",
    "PAPER_K",
    "PAPER_NEGATIVE_AVERAGE",
    "PAPER_SCALE_HEIGHT",
    "PAPER_SIMULATED_MEAN_VELOCITY",
    "PAPER_TABLE1",
    "PaperNumber",
    "PaperReproduction",
    "figure4_agreement",
    "implied_reference_density",
    "implied_scale_height",
    "reference_density_summary",
    "report_markdown",
    "reproduce_paper",
    "significant",
    "simulated_turn_altitude",
    "table1_readings",
    "write_paper",
]
