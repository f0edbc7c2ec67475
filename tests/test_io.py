import json
import os
import stat

import numpy as np
import pytest

from rvcomp import io
from rvcomp.errors import CaseError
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


# --- the output-file policy ----------------------------------------------------------------


def test_atomic_write_names_a_folder_not_its_temporary_file(tmp_path):
    folder = tmp_path / "paper.json"
    folder.mkdir()
    with pytest.raises(IsADirectoryError) as info:
        write_json({"a": 1}, folder)
    assert info.value.filename == str(folder)
    assert list(folder.iterdir()) == []


@pytest.mark.parametrize("name, kinds, words", [
    ("t.xlsx", "table", [".csv", ".parquet"]),
    ("noext", "figure", ["no extension", ".png", ".pdf"]),
    ("f.json.bak", "json", [".bak", ".json"]),
])
def test_an_unknown_extension_is_refused_naming_the_option(tmp_path, name, kinds, words):
    with pytest.raises(CaseError) as info:
        io.check_output_path("--thing", tmp_path / name, kinds)
    assert info.value.field == "--thing"
    assert all(w in str(info.value) for w in words)


def test_the_format_is_the_extensions(tmp_path):
    assert io.output_format("--out", "a/b.PQ", "table") == ("table", "parquet")
    assert io.output_format("--plot", "x.jpeg", "figure") == ("figure", "jpeg")
    assert io.output_format("--x", "x.json", ("table", "json")) == ("json", "json")
    assert io.output_format("--out", "t.nc", "netcdf") == ("netcdf", "netcdf")
    assert io.output_format("--c-code", "m.h", "c") == ("c", "c")
    with pytest.raises(CaseError, match=r"--out.*\.nc"):
        io.output_format("--out", "t.csv", "netcdf")


def test_a_missing_folder_is_refused_not_created(tmp_path):
    with pytest.raises(CaseError, match="does not exist") as info:
        io.check_output_path("--out", tmp_path / "a" / "b" / "t.csv", "table")
    assert str(tmp_path / "a" / "b") in str(info.value)
    assert not (tmp_path / "a").exists()


def test_a_folder_is_refused_as_a_file(tmp_path):
    (tmp_path / "x.png").mkdir()
    with pytest.raises(CaseError, match="existing folder") as info:
        io.check_output_path("--plot", tmp_path / "x.png", "figure", force=True)
    assert str(tmp_path / "x.png") in str(info.value)


def test_only_the_commands_own_unchanged_files_are_replaced(tmp_path):
    path = tmp_path / "s.json"
    path.write_text("{}\n")                                  # the user's
    with pytest.raises(CaseError, match="not written by rvcomp.*--force"):
        io.check_output_path("--out", path, "json", command="simulate")
    assert io.check_output_path("--out", path, "json", force=True, command="simulate").exists
    write_json({"a": 1}, path, command="simulate")            # now rvcomp simulate's
    checked = io.check_output_path("--out", path, "json", command="simulate")
    assert checked.previous["command"] == "simulate"
    with pytest.raises(CaseError, match="written by 'rvcomp simulate'"):
        io.check_output_path("--out", path, "json", command="compensate")
    path.write_text('{"edited": true}\n')                    # edited since: the user's again
    assert io.written_by(path) is None
    with pytest.raises(CaseError, match="not written by rvcomp"):
        io.check_output_path("--out", path, "json", command="simulate")
    marker = json.loads((tmp_path / io.MARKER_FILE).read_text())
    assert set(marker) == {"s.json"} and len(marker["s.json"]["sha256"]) == 64


def test_a_figure_is_saved_in_its_extensions_format(tmp_path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from rvcomp.io import save_figure
    figure = plt.figure()
    magic = {"f.png": b"\x89PNG", "f.jpg": b"\xff\xd8\xff", "f.pdf": b"%PDF", "f.svg": b"<?xm"}
    for name, head in magic.items():
        save_figure(figure, tmp_path / name, command="test")
        assert (tmp_path / name).read_bytes()[:len(head)] == head
        assert io.written_by(tmp_path / name)["command"] == "test"
    with pytest.raises(CaseError, match="--plot"):
        save_figure(figure, tmp_path / "f")
    plt.close(figure)


def test_an_output_folder_may_be_new_but_not_its_parent(tmp_path):
    assert io.check_output_folder("--out", tmp_path / "report") == tmp_path / "report"
    with pytest.raises(CaseError, match="does not exist"):
        io.check_output_folder("--out", tmp_path / "a" / "report")
    (tmp_path / "f").write_text("x")
    with pytest.raises(CaseError, match="existing file"):
        io.check_output_folder("--out", tmp_path / "f")
    assert io.output_format("--latex", "d.tex", "latex") == ("latex", "latex")
