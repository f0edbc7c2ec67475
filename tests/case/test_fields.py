"""The public list of study fields, and the docs table that must list exactly the same."""

import math
import pathlib

import pytest

import rvcomp.case
from rvcomp.case import fields as fields_module
from rvcomp.case import paper_case
from rvcomp.case.fields import STUDY_FIELDS, StudyField, nominal_value, study_fields
from rvcomp.errors import CaseError
from rvcomp.units import parse_quantity

ROOT = pathlib.Path(__file__).resolve().parents[2]
PAGE = ROOT / "docs" / "api" / "fields.md"


def _docs_table() -> dict:
    """{field: (kind, SI unit)} of the table of docs/api/fields.md."""
    rows = {}
    for line in PAGE.read_text(encoding="utf-8").splitlines():
        cells = [c.strip() for c in line.split("|")[1:-1]]
        if len(cells) == 4 and cells[0].startswith("`"):
            unit = "" if cells[2] == "—" else cells[2].strip("`")
            rows[cells[0].strip("`")] = (cells[1], unit)
    return rows


def test_the_docs_table_lists_exactly_the_study_fields():
    table = _docs_table()
    fields = study_fields()
    assert list(table) == list(fields)
    assert table == {name: (f.kind, f.unit) for name, f in fields.items()}


def test_study_fields_covers_the_fields_a_study_resolves():
    fields = study_fields()
    assert set(fields) == set(STUDY_FIELDS)
    assert all(isinstance(f, StudyField) and f.description for f in fields.values())
    assert rvcomp.case.study_fields is study_fields


def test_the_si_unit_of_each_field_is_the_unit_its_values_are_held_in():
    # The nominal value of each field of the paper case, written as "<value> <SI unit>" and
    # parsed back, is the same number: the unit the table states is the one the case holds.
    case = paper_case()
    for name, field in study_fields().items():
        section, key = name.split(".", 1)
        if section not in ("entry", "vehicle") or getattr(getattr(case, section), key) is None:
            continue
        value = nominal_value(case, name)
        text = f"{value!r} {field.unit}".strip() if field.unit else value
        assert math.isclose(parse_quantity(text, field.kind, name), value, rel_tol=1e-12), name


def test_an_unknown_field_points_to_the_list():
    with pytest.raises(CaseError) as info:
        fields_module.resolve_field("entry.rollrate", "--param")
    assert "study_fields()" in info.value.allowed and "entry.roll_rate" in info.value.allowed
    assert str(info.value).startswith('--param = "entry.rollrate": ')
