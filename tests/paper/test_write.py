"""write_paper: the figures, report.md and paper.json, written whole."""

import json

import pytest

import rvcomp.io
from rvcomp import paper
from rvcomp.io import dumps_json


@pytest.fixture(scope="module")
def written(rep, tmp_path_factory):
    out = tmp_path_factory.mktemp("paper") / "p"
    return out, paper.write_paper(out, rep)


def test_every_file_is_written(written):
    out, rep = written
    assert [f.name for f in rep.files] == list(paper.FIGURES) + ["report.md", "paper.json"]
    assert sorted(p.name for p in out.iterdir() if p.name != rvcomp.io.MARKER_FILE) == sorted(
        f.name for f in rep.files)
    assert all(rvcomp.io.written_by(f)["command"] == "paper" for f in rep.files)
    for name in paper.FIGURES:
        data = (out / name).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 30_000, name


def test_report_and_json_are_what_the_reproduction_gives(written):
    out, rep = written
    assert (out / "report.md").read_text() == paper.report_markdown(rep)
    assert (out / "report.md").read_text().endswith("* `paper.json`\n")
    assert json.loads((out / "paper.json").read_text()) == json.loads(dumps_json(rep.to_dict()))


def test_writing_draws_without_pyplot(written):
    # The figures are drawn with matplotlib.figure.Figure: no pyplot figure is left open.
    import sys

    if "matplotlib.pyplot" in sys.modules:     # another test may have imported it
        assert sys.modules["matplotlib.pyplot"].get_fignums() == []
