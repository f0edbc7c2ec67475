"""Chunked runs: resumption, refusal of another study's chunks, workers and start methods."""

import multiprocessing
import pickle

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


def test_interrupted_run_resumes_to_the_same_table(short_case, grid, reference_table, tmp_path):
    out = tmp_path / "sweep.csv"
    CountingStudy.calls, CountingStudy.fail_on = [], 4
    with pytest.raises(KeyboardInterrupt):
        studies.run_chunks(CountingStudy(short_case), grid, chunk_size=2, out=out,
                           progress=False)
    parts = out.with_name("sweep.csv.parts")
    assert sorted(p.name for p in parts.glob("chunk-*.npz")) == ["chunk-00000.npz",
                                                                 "chunk-00001.npz"]
    assert not out.exists()
    CountingStudy.calls, CountingStudy.fail_on = [], None
    resumed = studies.run_chunks(CountingStudy(short_case), grid, chunk_size=2, out=out,
                                 progress=False)
    assert CountingStudy.calls == [4]  # only the missing chunk was computed
    pd.testing.assert_frame_equal(resumed, reference_table, check_exact=True)
    pd.testing.assert_frame_equal(studies.read_table(out), reference_table, check_exact=True)
    assert not parts.exists()


def test_chunks_of_another_study_are_refused(short_case, grid, tmp_path):
    out = tmp_path / "sweep.csv"
    CountingStudy.calls, CountingStudy.fail_on = [], 2
    with pytest.raises(KeyboardInterrupt):
        studies.run_chunks(CountingStudy(short_case), grid, chunk_size=2, out=out,
                           progress=False)
    other = short_case.with_entry(angle_of_attack=0.1)
    with pytest.raises(CaseError, match="different study"):
        studies.run_chunks(studies.StraightPathStudy(other), grid, chunk_size=2, out=out,
                           progress=False)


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
    assert runner.default_chunk_size(10, 1) == 3       # ceil(10 / 4)
    assert runner.default_chunk_size(1000, 2) == 64    # at most 64
    assert runner.default_chunk_size(1, 8) == 1


@pytest.mark.parametrize("options, field", [({"workers": 0}, "--workers"),
                                            ({"threads": 1.5}, "--threads")])
def test_bad_counts_are_refused(short_case, grid, options, field):
    with pytest.raises(CaseError, match=field):
        studies.run_chunks(studies.StraightPathStudy(short_case), grid, progress=False,
                           **options)


def test_a_study_without_rows_is_refused(short_case, grid):
    with pytest.raises(CaseError, match="no rows"):
        studies.run_chunks(studies.StraightPathStudy(short_case), grid.iloc[:0], progress=False)
