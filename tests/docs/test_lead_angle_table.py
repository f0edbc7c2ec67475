"""The lead angles that docs/frames.md, the README and the how-to quote are the ones the code
computes today (docs/frames.md defines λ; one function computes it)."""

import math
import pathlib
import re

import pytest

from rvcomp import paper, targeting

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def leads(paper_case, paper_result):
    rep = paper.reproduce_paper(paper_case, paper_result)
    sweep = targeting.orientation_sweep(paper_case)
    return {"Eq. 23": rep.deflection_plane["lead_eq23_rad"],
            "simulation": rep.deflection_plane["lead_simulation_rad"],
            "corrected": rep.deflection_plane["lead_closed_form_rad"],
            "3-D": sweep.deflection_lead()}


def _table(page: str) -> dict:
    """{first cell: λ [deg]} of the lead-angle table of docs/frames.md."""
    section = page.split("## The lead angle of the deflection")[1].split("\n## ")[0]
    rows = [line.split("|")[1:-1] for line in section.splitlines() if line.startswith("| `")]
    return {cells[0].strip(): float(cells[-1].strip().rstrip("°").replace("−", "-"))
            for cells in rows}


@pytest.mark.slow
def test_frames_table_lists_the_computed_lead_angles(leads):
    table = _table((ROOT / "docs" / "frames.md").read_text(encoding="utf-8"))
    assert len(table) == 4
    expected = [leads["Eq. 23"], leads["simulation"], leads["corrected"], leads["3-D"]]
    assert list(table.values()) == [round(math.degrees(x), 1) for x in expected]
    assert all(x < 0 for x in table.values())     # p > 0: toward decreasing ψ


@pytest.mark.slow
def test_readme_and_howto_quote_the_3d_lead_angle(leads):
    shown = f"{math.degrees(leads['3-D']):.1f}".replace("-", "−")
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert f"λ = {shown[:-2]}°" in readme                  # rounded to the degree there
    howto = (ROOT / "docs" / "howto" / "compensate.md").read_text(encoding="utf-8")
    assert f"λ = {shown}°" in howto
    # The prose says λ; pasted command output (fenced) is what the commands print.
    for text in (readme, howto):
        prose = re.sub(r"```.*?```", "", text, flags=re.S)
        assert not re.search(r"lead(s|ing)? the (misalignment )?plane by", prose)
