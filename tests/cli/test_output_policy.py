"""The output-file policy in simulate, compensate, trade, verify and paper (rvcomp.io).

Each command refuses, with exit status 2 and the option named, an extension it
cannot write, a missing folder and a file it did not write (without --force),
and does so before any work: the work itself is replaced by a function that
fails the test if it is called.
"""

import json

import pytest

import rvcomp.derivations
import rvcomp.paper
import rvcomp.simulation
import rvcomp.studies.trade
import rvcomp.targeting
from rvcomp import io
from rvcomp.cli import main

COMMANDS = {
    "simulate": ["simulate"],
    "compensate": ["compensate"],
    "trade": ["trade"],
}


@pytest.fixture
def no_work(monkeypatch):
    """Make every command's computation fail loudly: a refusal must come before it."""

    def computed(*args, **kwargs):
        raise AssertionError("the command did work before checking its outputs")

    monkeypatch.setattr(rvcomp.simulation, "simulate", computed)
    monkeypatch.setattr(rvcomp.targeting, "compensate", computed)
    monkeypatch.setattr(rvcomp.studies.trade, "roll_rate_trade", computed)
    monkeypatch.setattr(rvcomp.derivations, "verify_all", computed)
    monkeypatch.setattr(rvcomp.paper, "reproduce_paper", computed)


def _refused(argv, capsys, option: str, *words) -> str:
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert option in err and "Traceback" not in err
    for word in words:
        assert word in err
    return err


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_an_unknown_figure_extension_is_refused(command, tmp_path, capsys, no_work):
    for name in ("x.unknownext", "noext"):
        _refused([*COMMANDS[command], "--plot", str(tmp_path / name)], capsys, "--plot",
                 ".png")
        assert not (tmp_path / name).exists()


@pytest.mark.parametrize("command", sorted(COMMANDS))
@pytest.mark.parametrize("option, name", [("--out", "r.json"), ("--plot", "f.png")])
def test_a_missing_folder_is_refused_not_created(command, option, name, tmp_path, capsys,
                                                 no_work):
    missing = tmp_path / "missing"
    _refused([*COMMANDS[command], option, str(missing / name)], capsys, option, str(missing))
    assert not missing.exists()


@pytest.mark.parametrize("command", sorted(COMMANDS))
@pytest.mark.parametrize("option, name", [("--out", "r.json"), ("--plot", "f.png")])
def test_a_file_the_command_did_not_write_is_kept(command, option, name, tmp_path, capsys,
                                                  no_work):
    foreign = tmp_path / name
    foreign.write_text("the user's")
    _refused([*COMMANDS[command], option, str(foreign)], capsys, option, "--force")
    assert foreign.read_text() == "the user's"


@pytest.mark.parametrize("command", ["simulate", "compensate"])
def test_the_history_follows_the_same_policy(command, tmp_path, capsys, no_work):
    _refused([command, "--history", str(tmp_path / "h.txt")], capsys, "--history",
             ".csv or .parquet")
    _refused([command, "--history", str(tmp_path / "missing" / "h.csv")], capsys,
             "--history", "does not exist")
    foreign = tmp_path / "h.csv"
    foreign.write_text("the user's")
    _refused([command, "--history", str(foreign)], capsys, "--history", "--force")
    assert foreign.read_text() == "the user's"


def test_a_file_another_command_wrote_is_kept(tmp_path, capsys, no_work):
    out = tmp_path / "r.json"
    io.write_json({"a": 1}, out, command="trade")
    _refused(["simulate", "--out", str(out)], capsys, "--out", "rvcomp trade")


def test_simulate_replaces_a_file_with_force_and_its_own_without(tmp_path, capsys):
    out, plot, history = tmp_path / "r.json", tmp_path / "f.jpg", tmp_path / "h.csv"
    for path in (out, plot, history):
        path.write_text("the user's")
    argv = ["simulate", "--out", str(out), "--plot", str(plot), "--history", str(history)]
    assert main([*argv, "--force"]) == 0
    capsys.readouterr()
    assert json.loads(out.read_text())["K"] > 0
    assert plot.read_bytes()[:3] == b"\xff\xd8\xff"         # JPEG, as the extension says
    assert history.read_text().startswith("time_s")
    for path in (out, plot, history):
        assert io.written_by(path)["command"] == "simulate"
    assert main(argv) == 0                                  # its own files: no --force needed
    assert not list(tmp_path.glob(".*.tmp"))


def test_verify_latex_follows_the_policy(tmp_path, capsys, no_work):
    _refused(["verify", "--latex", str(tmp_path / "d.txt")], capsys, "--latex", ".tex")
    _refused(["verify", "--latex", str(tmp_path / "missing" / "d.tex")], capsys, "--latex",
             "does not exist")
    foreign = tmp_path / "d.tex"
    foreign.write_text("the user's")
    _refused(["verify", "--latex", str(foreign)], capsys, "--latex", "--force")
    assert foreign.read_text() == "the user's"


def test_verify_latex_is_marked_as_its_own(tmp_path, capsys):
    tex = tmp_path / "d.tex"
    tex.write_text("the user's")
    argv = ["verify", "appendix_a_inflection_points", "--latex", str(tex)]
    assert main([*argv, "--force"]) == 0
    assert io.written_by(tex)["command"] == "verify"
    assert main(argv) == 0


def test_paper_out_in_a_missing_folder_is_refused(tmp_path, capsys, no_work):
    missing = tmp_path / "missing"
    _refused(["paper", "--out", str(missing / "paper")], capsys, "--out", str(missing))
    assert not missing.exists()


def test_paper_keeps_files_it_did_not_write(tmp_path, capsys, no_work):
    report = tmp_path / "report.md"
    report.write_text("the user's")
    _refused(["paper", "--out", str(tmp_path)], capsys, "--out", "--force", str(report))
    assert report.read_text() == "the user's"
    (tmp_path / "report.md").unlink()
    (tmp_path / "fig4.png").mkdir()
    _refused(["paper", "--out", str(tmp_path)], capsys, "--out", "folder")


def test_paper_folder_accepts_its_own_files_and_forced_ones(tmp_path):
    from rvcomp.paper.write import check_paper_folder

    new = tmp_path / "new"
    assert check_paper_folder(new) == new and not new.exists()
    (tmp_path / "report.md").write_text("the user's")
    assert check_paper_folder(tmp_path, force=True) == tmp_path
    (tmp_path / "report.md").unlink()
    io.write_json({}, tmp_path / "paper.json", command="paper")
    assert check_paper_folder(tmp_path) == tmp_path


def test_atomic_write_does_not_create_a_missing_folder(tmp_path):
    with pytest.raises(FileNotFoundError, match="missing"):
        with io.atomic_write(tmp_path / "missing" / "x.txt") as file:
            file.write("x")
    assert not (tmp_path / "missing").exists()


@pytest.mark.parametrize("command", ["simulate", "compensate", "trade", "verify", "paper"])
def test_help_offers_force_and_any_figure_format(command, capsys):
    with pytest.raises(SystemExit):
        main([command, "--help"])
    text = capsys.readouterr().out
    assert "--force" in text and "FILE.png" not in text
