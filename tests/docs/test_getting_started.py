"""docs/getting-started.md quotes no test count or suite time: they change with every commit
and every machine, so a new user would see other numbers."""

import pathlib
import re

PAGE = (pathlib.Path(__file__).resolve().parents[2] / "docs" / "getting-started.md").read_text(
    encoding="utf-8")


def test_no_test_counts_or_suite_times():
    assert not re.search(r"\b\d+ (passed|failed|tests?)\b", PAGE)
    assert not re.search(r"passed in [0-9.]+\s*s", PAGE)
    assert not re.search(r"\d+ bad inputs", PAGE)
