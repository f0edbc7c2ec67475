"""Tables round-trip exactly through CSV and Parquet; another extension is refused."""

import numpy as np
import pandas as pd
import pytest
from hypothesis import given
from hypothesis import strategies as st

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


@given(st.lists(st.floats(allow_nan=False, width=64), min_size=1, max_size=20))
def test_a_csv_float_column_reads_back_as_the_same_floats(tmp_path_factory, values):
    # A column of exact zeros (Eq. 27's downrange in the plane psi0 = 0) came back as
    # integers when floats were written with %.17g.
    path = tmp_path_factory.mktemp("csv") / "t.csv"
    table = pd.DataFrame({"x_m": np.asarray(values, dtype=float), "zero_m": 0.0})
    studies.write_table(table, path)
    back = studies.read_table(path)
    assert back["x_m"].dtype == float and back["zero_m"].dtype == float
    assert back["x_m"].tolist() == table["x_m"].tolist()
