"""Chunked runs: resumption, completion, refusal of another study's output, bounded
submission, workers and start methods."""

import json
import multiprocessing
import os
import pickle
import time

import pandas as pd
import pytest

from rvcomp import studies
from rvcomp.errors import CaseError
from rvcomp.studies import runner


class CountingStudy(studies.StraightPathStudy):
    """A study that counts its chunks and can fail on one, like an interrupted run."""

    calls = []
    fail_on = None

    def __call__(self, inputs, threads=1):
        CountingStudy.calls.append(int(inputs.index[0]))
        if CountingStudy.fail_on is not None and int(inputs.index[0]) == CountingStudy.fail_on:
            raise KeyboardInterrupt
        return super().__call__(inputs, threads)


def _interrupt(short_case, grid, out, at=4):
    CountingStudy.calls, CountingStudy.fail_on = [], at
    with pytest.raises(studies.StudyInterrupted) as info:
        studies.run_chunks(CountingStudy(short_case), grid, chunk_size=2, out=out,
                           progress=False)
    CountingStudy.calls, CountingStudy.fail_on = [], None
    return info.value


@pytest.mark.parametrize("name", ["sweep.csv", "sweep.parquet"])
def test_interrupted_run_resumes_to_the_same_table(short_case, grid, reference_table, tmp_path,
                                                   name):
    out = tmp_path / name
    interrupted = _interrupt(short_case, grid, out)
    assert (interrupted.done, interrupted.chunks, interrupted.out) == (2, 3, out)
    folder = out if name.endswith(".parquet") else tmp_path / f"{name}.parts"
    suffix = ".parquet" if name.endswith(".parquet") else ".npz"
    assert sorted(p.name for p in folder.glob("part-*")) == [f"part-00000{suffix}",
                                                             f"part-00001{suffix}"]
    messages = []
    resumed = studies.run_chunks(CountingStudy(short_case), grid, chunk_size=2, out=out,
                                 progress=False, notify=messages.append)
    assert CountingStudy.calls == [4]  # only the missing chunk was computed
    assert messages == [f"resuming: 2 of 3 chunks done ({out})"]
    pd.testing.assert_frame_equal(resumed, reference_table, check_exact=True,
                                  check_index_type=False)
    pd.testing.assert_frame_equal(studies.read_table(out), reference_table,
                                  check_exact=True, check_index_type=False)
    assert not (tmp_path / f"{name}.parts").exists()


def test_a_parquet_table_is_a_dataset_folder_with_its_manifest(short_case, grid,
                                                               reference_table, tmp_path):
    out = tmp_path / "sweep.parquet"
    studies.run_chunks(studies.StraightPathStudy(short_case), grid, chunk_size=4, out=out,
                       progress=False, command="sweep")
    manifest = json.loads((out / "_rvcomp.json").read_text())
    assert manifest["complete"] and manifest["chunks"] == 2 and manifest["chunk_size"] == 4
    assert manifest["fingerprint"] == studies.study_fingerprint(
        studies.StraightPathStudy(short_case), grid)
    # pandas reads the folder as one table (the manifest's underscore keeps it out).
    pd.testing.assert_frame_equal(pd.read_parquet(out), reference_table, check_exact=True,
                                  check_index_type=False)


@pytest.mark.parametrize("name", ["sweep.csv", "sweep.parquet"])
def test_a_complete_table_is_not_recomputed(short_case, grid, reference_table, tmp_path, name):
    out = tmp_path / name
    studies.run_chunks(studies.StraightPathStudy(short_case), grid, chunk_size=2, out=out,
                       progress=False)
    CountingStudy.calls, CountingStudy.fail_on = [], None
    messages = []
    # Another chunk size and worker count: the same study, so the same table.
    again = studies.run_study(CountingStudy(short_case), grid, out=out, progress=False,
                              chunk_size=5, notify=messages.append)
    assert CountingStudy.calls == [] and again.was_complete
    assert "is complete" in messages[0]
    pd.testing.assert_frame_equal(again.frame(), reference_table, check_exact=True,
                                  check_index_type=False)


@pytest.mark.parametrize("name", ["sweep.csv", "sweep.parquet"])
def test_a_finished_table_of_other_inputs_needs_force(short_case, grid, tmp_path, name):
    out = tmp_path / name
    studies.run_chunks(studies.StraightPathStudy(short_case), grid, chunk_size=3, out=out,
                       progress=False)
    other = grid.assign(**{"entry.roll_rate": grid["entry.roll_rate"] + 0.5})
    with pytest.raises(CaseError, match="another study.*--force"):
        studies.run_chunks(studies.StraightPathStudy(short_case), other, chunk_size=3, out=out,
                           progress=False)
    table = studies.run_chunks(studies.StraightPathStudy(short_case), other, chunk_size=3,
                               out=out, progress=False, force=True)
    pd.testing.assert_frame_equal(studies.read_table(out), table, check_exact=True,
                                  check_index_type=False)


def test_chunks_of_another_study_are_refused(short_case, grid, tmp_path):
    out = tmp_path / "sweep.csv"
    _interrupt(short_case, grid, out, at=2)
    other = short_case.with_entry(angle_of_attack=0.1)
    with pytest.raises(CaseError, match="unfinished chunks of another study"):
        studies.run_chunks(studies.StraightPathStudy(other), grid, chunk_size=2, out=out,
                           progress=False)


def test_a_resumed_run_keeps_the_stored_chunk_size(short_case, grid, reference_table, tmp_path):
    out = tmp_path / "sweep.parquet"
    _interrupt(short_case, grid, out, at=2)
    with pytest.raises(CaseError, match="--chunk-size"):
        studies.run_chunks(studies.StraightPathStudy(short_case), grid, chunk_size=3, out=out,
                           progress=False)
    # Without a chunk size, the stored one (2) is taken, whatever the worker count.
    table = studies.run_chunks(CountingStudy(short_case), grid, out=out, progress=False)
    assert CountingStudy.calls == [2, 4]
    pd.testing.assert_frame_equal(table, reference_table, check_exact=True,
                                  check_index_type=False)


def test_a_file_rvcomp_did_not_write_is_not_replaced(short_case, grid, tmp_path):
    out = tmp_path / "sweep.csv"
    out.write_text("my own notes\n")
    with pytest.raises(CaseError, match="not written by rvcomp"):
        studies.run_chunks(studies.StraightPathStudy(short_case), grid, out=out, progress=False)
    assert out.read_text() == "my own notes\n"
    folder = tmp_path / "data.parquet"
    folder.mkdir()
    (folder / "mine.txt").write_text("keep")
    with pytest.raises(CaseError, match="folder that rvcomp did not write"):
        studies.run_chunks(studies.StraightPathStudy(short_case), grid, out=folder,
                           progress=False, force=True)
    assert (folder / "mine.txt").read_text() == "keep"


class DrawCounter:
    """A row source that records how many chunks were drawn."""

    def __init__(self, table):
        self.table, self.drawn = table, 0

    def __len__(self):
        return len(self.table)

    def fingerprint(self):
        return "draw counter"

    def chunks(self, size):
        for start in range(0, len(self.table), size):
            self.drawn += 1
            yield self.table.iloc[start:start + size]


def test_workers_get_a_few_chunks_ahead_not_all(short_case):
    # Bounded memory: with 2 workers at most 2 x 2 chunks are drawn beyond those finished.
    grid = studies.sweep_grid({"entry.roll_rate": [6.0 + 0.1 * k for k in range(24)]})
    source = DrawCounter(grid)
    ahead = []
    studies.run_chunks(studies.StraightPathStudy(short_case), source, chunk_size=2, workers=2,
                       progress=False, on_chunk=lambda k, t: ahead.append(source.drawn))
    finished = range(1, len(ahead) + 1)
    assert max(d - f for d, f in zip(ahead, finished, strict=True)) <= 4
    assert source.drawn == 12


def test_on_chunk_sees_every_chunk_once(short_case, grid, reference_table):
    seen = []
    table = studies.run_chunks(studies.StraightPathStudy(short_case), grid, chunk_size=4,
                               progress=False, on_chunk=lambda k, t: seen.append((k, len(t))))
    assert sorted(seen) == [(0, 4), (1, 2)]
    pd.testing.assert_frame_equal(table, reference_table, check_exact=True)


def test_workers_and_chunk_size_do_not_change_the_table(short_case, grid, reference_table):
    table = studies.run_chunks(studies.StraightPathStudy(short_case), grid, chunk_size=3,
                               workers=2, progress=False)
    pd.testing.assert_frame_equal(table, reference_table, check_exact=True)


def test_spawned_workers_give_the_same_table(short_case, grid, reference_table):
    # "spawn" (macOS and Windows's default) pickles the study to fresh interpreters, which
    # build their own integrators.
    table = studies.run_chunks(studies.StraightPathStudy(short_case), grid, chunk_size=3,
                               workers=2, progress=False,
                               mp_context=multiprocessing.get_context("spawn"))
    pd.testing.assert_frame_equal(table, reference_table, check_exact=True)


def test_a_study_pickles_to_an_equal_study(short_case):
    study = studies.StraightPathStudy(short_case, miss=True)
    again = pickle.loads(pickle.dumps(study))
    assert again == study and again.fingerprint() == study.fingerprint()


def test_default_chunk_size():
    assert runner.default_chunk_size(10, 1) == 3            # ceil(10 / 4)
    assert runner.default_chunk_size(1000, 2) == 125
    assert runner.default_chunk_size(10**6, 2) == 8192      # at most 8192: 123 files
    assert runner.default_chunk_size(1, 8) == 1


@pytest.mark.parametrize("options, field", [({"workers": 0}, "--workers"),
                                            ({"threads": 1.5}, "--threads"),
                                            ({"chunk_size": 0}, "--chunk-size")])
def test_bad_counts_are_refused(short_case, grid, options, field):
    with pytest.raises(CaseError, match=field):
        studies.run_chunks(studies.StraightPathStudy(short_case), grid, progress=False,
                           **options)


def test_a_study_without_rows_is_refused(short_case, grid):
    with pytest.raises(CaseError, match="no rows"):
        studies.run_chunks(studies.StraightPathStudy(short_case), grid.iloc[:0], progress=False)


def test_more_than_99999_chunks_are_found(tmp_path):
    store = studies.ChunkStore(tmp_path / "t.parquet", "f", 1, 123456)
    frame = pd.DataFrame({"x": [1.0]}, index=pd.RangeIndex(100000, 100001, name="sample"))
    store.write(100000, frame)
    store.write(3, frame)
    assert store.path(100000).name == "part-100000.parquet"
    assert store.done() == {3, 100000}


_PARENT = os.getpid()


def _stuck_in_a_child(x):
    if os.getpid() != _PARENT:
        time.sleep(60)      # as a child that inherited a lock held at the fork would be
    return 2 * x


def _dies_in_a_child(x):
    if os.getpid() != _PARENT:
        os._exit(3)
    return 2 * x


def test_a_forked_call_that_never_answers_is_made_here(monkeypatch):
    from rvcomp.studies import runner

    monkeypatch.setattr(runner._ForkedCall, "TIMEOUT", 0.5)
    started = time.monotonic()
    call = runner._ForkedCall(_stuck_in_a_child, 21)
    assert call.result() == 42
    assert time.monotonic() - started < 10      # not the child's 60 s
    assert not call._process.is_alive()


def test_a_forked_call_whose_child_dies_is_made_here():
    from rvcomp.studies import runner

    call = runner._ForkedCall(_dies_in_a_child, 21)
    assert call.result() == 42
