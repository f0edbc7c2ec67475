import json
import os
import stat

import numpy as np
import pytest

from rvcomp.io import atomic_write, dumps_json, write_json


def test_atomic_write_leaves_nothing_on_failure(tmp_path):
    target = tmp_path / "out.csv"
    target.write_text("old\n")
    with pytest.raises(RuntimeError):
        with atomic_write(target) as file:
            file.write("half a ")
            raise RuntimeError("interrupted")
    assert target.read_text() == "old\n"
    assert list(tmp_path.iterdir()) == [target]


def test_atomic_write_gives_the_usual_file_mode(tmp_path):
    target = tmp_path / "out.json"
    write_json({"a": 1}, target)
    mask = os.umask(0)
    os.umask(mask)
    assert stat.S_IMODE(target.stat().st_mode) == 0o666 & ~mask


def test_json_has_no_nan_and_takes_numpy():
    text = dumps_json({"x": np.float64(1.5), "y": np.array([1, 2]), "z": float("nan")})
    assert json.loads(text) == {"x": 1.5, "y": [1, 2], "z": None}
