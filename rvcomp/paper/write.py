"""Writing the reproduction: the figures, ``report.md`` and ``paper.json`` in one folder."""

from __future__ import annotations

import pathlib

from .. import io
from ..display import ENGLISH_UNITS, DisplayUnits
from ..errors import CaseError
from .numbers import FIGURE4_THETA0, FIGURE56_K, PAPER_K
from .report import report_markdown
from .reproduce import PaperReproduction, reproduce_paper

__all__ = ["FIGURES", "PAPER_FILES", "check_paper_folder", "write_paper"]

FIGURES = ("fig4.png", "fig5.png", "fig6.png", "fig7_fig8.png", "figA1.png")
"""The figure files :func:`write_paper` writes, in order."""

PAPER_FILES = FIGURES + ("report.md", "paper.json")
"""Every file :func:`write_paper` writes, in order."""

#: The command whose files :func:`write_paper` writes (in the folders' markers).
_COMMAND = "paper"


def check_paper_folder(out_dir, force: bool = False, option: str = "--out") -> pathlib.Path:
    """Check the folder of :func:`write_paper` before any work (:mod:`rvcomp.io`'s policy).

    The folder may be new, but not its parent; in an existing folder, a file
    of :data:`PAPER_FILES` that rvcomp's ``paper`` did not write is kept
    unless ``force``, and a folder in its place is refused.

    Parameters
    ----------
    out_dir : str or os.PathLike
        The folder.
    force : bool
        Replace files rvcomp did not write (``--force``).
    option : str
        The option named in errors.

    Returns
    -------
    pathlib.Path

    Raises
    ------
    CaseError
        Naming ``option`` and the path refused.
    """
    out = io.check_output_folder(option, out_dir)
    for name in PAPER_FILES:
        path = out / name
        if path.is_dir():
            raise CaseError(option, str(path), "is an existing folder, where rvcomp writes "
                            f"the file {name!r}; move it or choose another --out")
        if (path.exists() or path.is_symlink()) and not force:
            previous = io.written_by(path)
            if previous is None or previous.get("command") != _COMMAND:
                who = (f"was written by 'rvcomp {previous['command']}'" if previous is not None
                       else "exists and was not written by rvcomp")
                raise CaseError(option, str(path), f"{who}; pass --force to replace it, or "
                                "choose another folder")
    return out


def _figure_drawers(rep: PaperReproduction, units: DisplayUnits) -> dict:
    """For each name of :data:`FIGURES`, a function that draws that figure."""
    # matplotlib is imported only when figures are drawn: the numbers need none of it.
    from .. import plotting

    v = rep.case.vehicle
    return {
        "fig4.png": lambda: plotting.figure_4(FIGURE4_THETA0),
        "fig5.png": lambda: plotting.figure_5_6("positive", FIGURE56_K),
        "fig6.png": lambda: plotting.figure_5_6("negative", FIGURE56_K),
        "fig7_fig8.png": lambda: plotting.figure_7_8(rep, units),
        "figA1.png": lambda: plotting.figure_a1(
            PAPER_K, rep.case.entry.angle_of_attack,
            v.axial_force_coefficient / v.normal_force_slope),
    }


def write_paper(out_dir, rep: PaperReproduction | None = None, *,
                force: bool = False,
                units: DisplayUnits = ENGLISH_UNITS) -> PaperReproduction:
    """Write the figures (PNG), ``report.md`` and ``paper.json`` to ``out_dir``.

    Every file is written atomically and marked as rvcomp's (:mod:`rvcomp.io`);
    the folder is checked first (:func:`check_paper_folder`).

    Parameters
    ----------
    out_dir : str or os.PathLike
        Folder, created if missing (its parent must exist).
    rep : PaperReproduction, optional
        A reproduction already computed; default :func:`reproduce_paper`.
    force : bool
        Replace files in the folder that rvcomp did not write.
    units : rvcomp.display.DisplayUnits
        The unit system of ``report.md`` and of the axes of Figs. 7-8 (default English,
        the paper's own); ``paper.json`` is SI.

    Returns
    -------
    PaperReproduction
        With ``files`` filled in.

    Raises
    ------
    CaseError
        A missing parent folder, or a file rvcomp did not write (without ``force``).
    """
    out = check_paper_folder(out_dir, force)
    rep = reproduce_paper() if rep is None else rep
    out.mkdir(exist_ok=True)  # its parent exists: check_paper_folder refuses a missing one
    drawers = _figure_drawers(rep, units)
    for name in FIGURES:
        io.save_figure(drawers[name](), out / name, command=_COMMAND)
    rep.files = [out / name for name in PAPER_FILES]
    with io.atomic_write(out / "report.md") as f:
        f.write(report_markdown(rep, units))
    io.record_output(out / "report.md", _COMMAND)
    io.write_json(rep.to_dict(), out / "paper.json", command=_COMMAND)
    return rep
