"""Every section of a case file is checked by one rule: a TOML table of known keys."""

import pytest

from rvcomp.case import loads_case, paper_case_path
from rvcomp.errors import CaseError

PAPER = paper_case_path().read_text(encoding="utf-8")


@pytest.mark.parametrize("section", ["vehicle", "entry", "simulation", "atmosphere"])
def test_an_unknown_key_is_named_with_the_allowed_ones(section):
    text = PAPER.replace(f"[{section}]", f'[{section}]\nbogus_key = "1 m"', 1)
    with pytest.raises(CaseError, match=rf'{section}\.bogus_key = "1 m": unknown key; '
                                        r"allowed keys are [a-z_]+, "):
        loads_case(text)


@pytest.mark.parametrize("section, body", [
    ("targeting", 'earth = "flat"\nbogus = 1'),
    ("targeting.robust", "bogus = 1"),
    ("aerodynamics", "mach = [2, 30]\nbogus = [1, 2]"),
    ("wind", 'altitude = ["0 km", "20 km"]\nbogus = [1, 2]'),
])
def test_every_optional_section_names_its_unknown_key(section, body):
    with pytest.raises(CaseError, match=rf"{section}\.bogus = .*unknown key; allowed keys are"):
        loads_case(PAPER + f"\n[{section}]\n{body}\n")


def test_a_section_that_is_not_a_table_names_itself():
    # The message used to read "([section])" for every section.
    with pytest.raises(CaseError, match=r"must be a TOML table \(\[targeting\]\)"):
        loads_case('targeting = "flat"\n' + PAPER)
