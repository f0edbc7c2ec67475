"""The shared result behaviour: short repr and summary() (rvcomp.results)."""

import dataclasses

import numpy as np
import pytest

from rvcomp.results import ResultMixin, short_repr


@dataclasses.dataclass(repr=False)
class _Example(ResultMixin):
    miss: float
    solution: np.ndarray
    label: str

    def _report(self, units):
        return f"miss {units.convert(self.miss, 'length'):.4g} {units.unit('length')}"


def test_the_repr_is_one_short_line_whatever_the_arrays():
    text = repr(_Example(0.3048, np.zeros((8, 4001)), "paper"))
    assert text == "_Example(miss=0.3048, solution=<array 8x4001>, label='paper')"


def test_short_repr_shows_the_named_fields_only():
    assert short_repr(_Example(1.0, np.arange(3.0), "x"), ("solution",)) == \
        "_Example(solution=[0, 1, 2])"


def test_summary_takes_the_unit_system():
    example = _Example(0.3048, np.zeros(1), "x")
    assert example.summary("english") == "miss 1 ft"
    assert example.summary("si") == "miss 0.3048 m"
    with pytest.raises(Exception, match="--units"):
        example.summary("furlongs")
