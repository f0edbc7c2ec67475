"""Tables round-trip exactly through CSV and Parquet; another extension is refused."""

import numpy as np
import pandas as pd
import pytest

from rvcomp import studies
from rvcomp.errors import CaseError


@pytest.fixture(scope="module")
def table():
    rng = np.random.default_rng(3)
    return pd.DataFrame({"entry.roll_rate": rng.normal(12.0, 1.0, 7),
                         "v_bar_m_s": rng.normal(0.0, 1.0, 7) * 1e-7,
                         "cycles": np.arange(7)},
                        index=pd.RangeIndex(7, name="point"))


@pytest.mark.parametrize("name", ["t.csv", "t.parquet", "t.pq"])
def test_round_trip_is_exact(table, tmp_path, name):
    studies.write_table(table, tmp_path / name)
    pd.testing.assert_frame_equal(studies.read_table(tmp_path / name), table, check_exact=True)


def test_another_extension_is_refused(table, tmp_path):
    with pytest.raises(CaseError, match="--out"):
        studies.write_table(table, tmp_path / "t.xlsx")
    with pytest.raises(CaseError, match="--out"):
        studies.read_table(tmp_path / "t.xlsx")
    assert not (tmp_path / "t.xlsx").exists()
