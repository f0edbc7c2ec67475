"""rvcomp.plotting has no side effects: no pyplot, no backend switch, no studies import; its
figures save through rvcomp.io.save_figure."""

import os
import subprocess
import sys
import textwrap

import pytest
from matplotlib.figure import Figure

from rvcomp.io import save_figure
from rvcomp.plotting._style import in_unit, legend_below, mark_origin, new_figure

ISOLATED = textwrap.dedent("""
    import sys
    import matplotlib
    backend = dict.__getitem__(matplotlib.rcParams, "backend")
    import rvcomp.plotting
    from rvcomp.io import save_figure
    assert "matplotlib.pyplot" not in sys.modules, "importing rvcomp.plotting imported pyplot"
    assert "rvcomp.studies" not in sys.modules, "rvcomp.plotting imported rvcomp.studies"
    assert dict.__getitem__(matplotlib.rcParams, "backend") == backend, "backend switched"
    save_figure(rvcomp.plotting.figure_a1(1.68), sys.argv[1])
    assert "matplotlib.pyplot" not in sys.modules, "drawing and saving imported pyplot"
    assert dict.__getitem__(matplotlib.rcParams, "backend") == backend, "backend switched"
    print(backend)
""")


def test_import_and_drawing_leave_matplotlib_alone(tmp_path):
    # A fresh interpreter, so that nothing another test imported can hide an import. The
    # user has chosen the svg backend, which matplotlib.use("Agg") at import used to override.
    env = {**os.environ, "MPLBACKEND": "svg"}
    png = tmp_path / "a1.png"
    run = subprocess.run([sys.executable, "-c", ISOLATED, str(png)], env=env,
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip() == "svg"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_new_figure_is_a_plain_figure_that_saves_as_png(tmp_path):
    fig, (left, right) = new_figure((4, 2), 1, 2, sharey=True)
    assert type(fig) is Figure and len(fig.axes) == 2
    left.plot([0, 1], [0, 1])
    save_figure(fig, tmp_path / "f.png")
    data = (tmp_path / "f.png").read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 1000


def test_in_unit_converts():
    # 1 kft = 304.8 m; 1 rev/s = 2π rad/s.
    assert in_unit(3048.0, "m", "kft") == pytest.approx(10.0, rel=1e-12)
    assert in_unit([2 * 3.141592653589793], "rad/s", "rev/s")[0] == pytest.approx(1.0,
                                                                                  rel=1e-12)


def test_legend_below_and_origin_marker():
    fig, ax = new_figure((3, 3))
    mark_origin(ax, "target")
    legend = legend_below(ax, fontsize=7.5, ncol=2, offset=-0.2)
    (line,) = ax.get_lines()
    assert list(line.get_xdata()) == [0.0] and line.get_marker() == "+"
    assert [t.get_text() for t in legend.get_texts()] == ["target"]
    assert legend.get_bbox_to_anchor().transformed(ax.transAxes.inverted()).y0 == \
        pytest.approx(-0.2)
