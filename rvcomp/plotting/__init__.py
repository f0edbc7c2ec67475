"""Figures (matplotlib, object-oriented API, no pyplot).

Each function returns the :class:`matplotlib.figure.Figure` it drew so that
scripts can restyle it; :func:`rvcomp.io.save_figure` writes it atomically.
Importing this package selects no backend and leaves :mod:`matplotlib.pyplot`
unimported: a figure gets its canvas only when it is saved.

Modules: :mod:`~rvcomp.plotting.paper` (the paper's Figs. 4, 5-6, 7-8, A1),
:mod:`~rvcomp.plotting.simulation` (v and w of a simulation),
:mod:`~rvcomp.plotting.studies` (Monte Carlo, sweeps, the roll-rate trade),
:mod:`~rvcomp.plotting.targeting` (the orientation sweep of ``compensate``),
:mod:`~rvcomp.plotting.correction` (the validation of a correction model, ``rvcomp table``).
"""

from .correction import plot_correction_validation
from .paper import figure_4, figure_5_6, figure_7_8, figure_a1
from .simulation import plot_transverse_velocity
from .studies import plot_monte_carlo, plot_roll_rate_trade, plot_sweep, roll_resonance_rate
from .targeting import plot_orientation_sweep

__all__ = [
    "figure_4",
    "plot_correction_validation",
    "figure_5_6",
    "figure_7_8",
    "figure_a1",
    "plot_monte_carlo",
    "plot_orientation_sweep",
    "plot_roll_rate_trade",
    "plot_sweep",
    "plot_transverse_velocity",
    "roll_resonance_rate",
]
