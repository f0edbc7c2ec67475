"""Writing the reproduction: the figures, ``report.md`` and ``paper.json`` in one folder."""

from __future__ import annotations

import pathlib

from ..io import atomic_write, save_figure, write_json
from .numbers import FIGURE4_THETA0, FIGURE56_K, PAPER_K
from .report import report_markdown
from .reproduce import PaperReproduction, reproduce_paper

__all__ = ["FIGURES", "write_paper"]

FIGURES = ("fig4.png", "fig5.png", "fig6.png", "fig7_fig8.png", "figA1.png")
"""The figure files :func:`write_paper` writes, in order."""


def _figure_drawers(rep: PaperReproduction) -> dict:
    """For each name of :data:`FIGURES`, a function that draws that figure."""
    # matplotlib is imported only when figures are drawn: the numbers need none of it.
    from .. import plotting

    v = rep.case.vehicle
    return {
        "fig4.png": lambda: plotting.figure_4(FIGURE4_THETA0),
        "fig5.png": lambda: plotting.figure_5_6("positive", FIGURE56_K),
        "fig6.png": lambda: plotting.figure_5_6("negative", FIGURE56_K),
        "fig7_fig8.png": lambda: plotting.figure_7_8(rep),
        "figA1.png": lambda: plotting.figure_a1(
            PAPER_K, rep.case.entry.angle_of_attack,
            v.axial_force_coefficient / v.normal_force_slope),
    }


def write_paper(out_dir, rep: PaperReproduction | None = None) -> PaperReproduction:
    """Write the figures (PNG), ``report.md`` and ``paper.json`` to ``out_dir``.

    Every file is written atomically (:mod:`rvcomp.io`).

    Parameters
    ----------
    out_dir : str or os.PathLike
        Folder, created if missing.
    rep : PaperReproduction, optional
        A reproduction already computed; default :func:`reproduce_paper`.

    Returns
    -------
    PaperReproduction
        With ``files`` filled in.
    """
    rep = reproduce_paper() if rep is None else rep
    out = pathlib.Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    drawers = _figure_drawers(rep)
    files = []
    for name in FIGURES:
        save_figure(drawers[name](), out / name)
        files.append(out / name)
    rep.files = files + [out / "report.md", out / "paper.json"]
    with atomic_write(out / "report.md") as f:
        f.write(report_markdown(rep))
    write_json(rep.to_dict(), out / "paper.json")
    return rep
