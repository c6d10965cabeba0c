"""Studies in chunks: in-process and on a Dask LocalCluster bit-identical to one batch, a
worker killed mid-study survived, an interrupted study resumed without a chunk lost or run
twice, and a folder of another study refused."""

import os
import signal
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from test_batch import _random_lanes

from cranedrake import params
from cranedrake.lanes import planar as batch
from cranedrake.lanes import study
from cranedrake.lanes.crane3d import STATISTICS, run_batch3d
from cranedrake.lanes.crane3d_inputs import Lane3d

HORIZON = 120.0


@pytest.fixture(scope="module")
def lanes():
    return _random_lanes(12, seed=5)


@pytest.fixture(scope="module")
def serial(lanes):
    """The reference: every lane in one batch, padded as the study pads."""
    return batch.run_batch(lanes, HORIZON, components=study.LaneList(lanes).components)


def _same(a: batch.BatchResult, b: batch.BatchResult) -> bool:
    return np.array_equal(a.statistics(), b.statistics(), equal_nan=True)


def test_in_process_study_equals_one_batch_and_its_chunks_are_files(tmp_path, lanes, serial):
    source = study.LaneList(lanes)
    seen = []
    run = study.run_study(
        source,
        tmp_path,
        HORIZON,
        chunk_size=5,
        progress=lambda done, total, new: seen.append((done, total, new)),
    )
    assert _same(run.result, serial)
    assert sorted(run.computed) == [0, 1, 2] and run.resumed == []
    assert sorted(p.name for p in tmp_path.glob("chunk-*.npz")) == [
        "chunk-00000.npz",
        "chunk-00001.npz",
        "chunk-00002.npz",
    ]
    assert seen[0] == (0, 12, 0) and seen[-1] == (12, 12, 2)
    assert not list(tmp_path.glob(".*.tmp"))  # no temporary file left


@dataclass(frozen=True)
class KillsItsWorker(study.LaneList):
    """The lanes of ``LaneList``, but the first process to build chunk 1's lanes dies there
    (SIGKILL: no cleanup, as when a node is lost); the marker file says it happened."""

    marker: str = ""

    def lanes(self, start, stop):
        if start == 3 and not os.path.exists(self.marker):
            Path(self.marker).write_text(str(os.getpid()))
            os.kill(os.getpid(), signal.SIGKILL)
        return super().lanes(start, stop)


@pytest.mark.skipif(not study.HAVE_DASK, reason="dask[distributed] is not installed")
def test_a_two_worker_local_cluster_survives_a_killed_worker_bit_identically(
    tmp_path, lanes, serial
):
    """On a LocalCluster of two processes (one Dask cluster for both checks: starting one costs
    more than the study), a worker killed mid-study is replaced, every chunk is written once,
    and the result is the serial run's to the last bit."""
    marker = tmp_path / "killed"
    source = KillsItsWorker(tuple(lanes), marker=str(marker))
    run = study.run_study(
        source, tmp_path / "study", HORIZON, chunk_size=3, scheduler="local", workers=2
    )
    assert marker.exists() and int(marker.read_text()) != os.getpid()  # a worker died
    assert sorted(run.computed) == [0, 1, 2, 3]  # every chunk, each written once
    assert _same(run.result, serial)


def test_an_interrupted_study_resumes_where_it_stopped(tmp_path, lanes, serial):
    source = study.LaneList(lanes)

    def stop_after_two_chunks(done, total, new):
        if done >= 4:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        study.run_study(source, tmp_path, HORIZON, chunk_size=2, progress=stop_after_two_chunks)
    first = sorted(p.name for p in tmp_path.glob("chunk-*.npz"))
    assert first == ["chunk-00000.npz", "chunk-00001.npz"]
    stamps = {name: (tmp_path / name).stat().st_mtime_ns for name in first}
    run = study.run_study(source, tmp_path, HORIZON, chunk_size=2)
    assert run.resumed == [0, 1] and sorted(run.computed) == [2, 3, 4, 5]  # none twice
    assert {name: (tmp_path / name).stat().st_mtime_ns for name in first} == stamps
    assert _same(run.result, serial)
    again = study.run_study(source, tmp_path, HORIZON, chunk_size=2)
    assert again.computed == [] and _same(again.result, serial)


def test_a_folder_of_another_study_is_refused(tmp_path, lanes):
    study.run_study(study.LaneList(lanes[:2]), tmp_path, 10.0, chunk_size=2)
    with pytest.raises(ValueError, match="different study.*fingerprint"):
        study.run_study(study.LaneList(lanes[:3]), tmp_path, 10.0, chunk_size=2)
    with pytest.raises(ValueError, match="different study.*horizon"):
        study.run_study(study.LaneList(lanes[:2]), tmp_path, 20.0, chunk_size=2)
    loose = tmp_path / "loose"
    loose.mkdir()
    (loose / "chunk-00000.npz").write_bytes(b"")
    with pytest.raises(ValueError, match="no study.json"):
        study.run_study(study.LaneList(lanes[:2]), loose, 10.0)


def test_bad_study_arguments_name_the_parameter(tmp_path, lanes):
    source = study.LaneList(lanes[:2])
    with pytest.raises(ValueError, match="chunk_size must be a whole number >= 1"):
        study.run_study(source, tmp_path, 10.0, chunk_size=0)
    with pytest.raises(ValueError, match="scheduler must be None"):
        study.run_study(source, tmp_path / "s", 10.0, scheduler="nowhere")
    with pytest.raises(ValueError, match="lanes must be a non-empty sequence"):
        study.LaneList([])


def test_a_study_of_3d_lanes_equals_its_batch(tmp_path):
    crane = params.tacs1_3d(slew_angle=0.3)
    law = params.SwingFeedback(
        params.DelayedFeedback(0.1, 2.5, 0.05), params.DelayedFeedback(0.05, 2.5, 0.05)
    )
    lanes = [
        Lane3d(
            crane,
            params.tacs1_resonant_motion(crane.crane),
            law if i % 2 else None,
            theta0=0.01 * i,
        )
        for i in range(4)
    ]
    run = study.run_study(study.LaneList(lanes), tmp_path, 30.0, chunk_size=3)
    assert run.result.stats.shape == (4, len(STATISTICS))
    assert _same(run.result, run_batch3d(lanes, 30.0, components=4))
