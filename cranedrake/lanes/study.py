"""Studies of thousands of lanes: split into chunks, run in-process or on Dask, each finished
chunk written atomically to the study's folder, an interrupted study resumed where it stopped.

A study is a ``LaneSource``: its length; ``lanes(start, stop)``, the lanes of that range (of
one lane kind, ``lanes.kinds``: ``lanes.planar.Lane``, or ``lanes.crane3d.Lane3d``, the crane
in three dimensions, with ``statistics`` naming that kind's), built where the chunk runs: a Dask
worker builds its own lanes, and its
own compiled kernel, from plain data (Drake objects are never pickled); a ``fingerprint`` that
names its content; and ``components``, the number of motion components every lane is padded
to (``lanes.planar.prepare``: the same padding makes a lane's result bit-identical in any chunk).
``LaneList`` is the simplest one, a list of lanes; ``operability.OperabilityLanes`` builds its
lanes from sea states.

``run_study`` runs the chunks not yet in the folder:

* ``scheduler=None`` (the default): in this process, one chunk after another, each on every
  core (the kernel is parallel over lanes);
* ``"local"``: on a ``distributed.LocalCluster`` of ``workers`` processes, one thread each;
* an address (``tcp://host:8786``) or a ``distributed.Client``: on that Dask cluster. Its
  workers need cranedrake installed; they compile the kernel once each (numba caches it on
  disk) and may be killed and restarted: Dask runs a lost chunk again elsewhere.

The folder holds ``study.json`` (what the study is: its fingerprint, lanes, chunk size,
horizon, sample period) and one ``chunk-NNNNN.npz`` per finished chunk, written by this
process (so a cluster needs no shared disk), each by a rename: a chunk is either complete or
absent. Running the same study on the folder again computes only the missing chunks (no chunk
lost, none run twice); a different study in the same folder is refused.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import logging
import math
import os
import pickle
import re
import socket
import sys
import time
import uuid
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from cranedrake.files.outputs import output_folder, save_npz, write_text
from cranedrake.lanes import crane3d as _crane3d  # noqa: F401  (registers its lane kind)
from cranedrake.lanes import planar as _planar
from cranedrake.lanes.kinds import kind_by_statistics, kind_of
from cranedrake.lanes.stepping import motion_components
from cranedrake.params._checks import require

try:  # the study folder's lock (POSIX); elsewhere runs are not locked
    import fcntl
except ImportError:  # pragma: no cover
    fcntl = None
try:  # Dask is needed only for a cluster; in-process studies run without it
    import distributed

    HAVE_DASK = True
except ImportError:  # pragma: no cover - exercised where dask is absent
    distributed = None
    HAVE_DASK = False

try:
    import numba
except ImportError:  # pragma: no cover
    numba = None

#: The study folder's format; a folder of another version is refused, not misread.
VERSION = 1


@dataclass(frozen=True)
class LaneList:
    """A study of the given lanes (module docstring)."""

    items: tuple

    def __post_init__(self):
        object.__setattr__(self, "items", tuple(self.items))
        require(
            len(self.items) > 0,
            "lanes",
            "a non-empty sequence of lanes of one kind",
            type(self.items).__name__,
        )
        kinds = {kind_of(x) for x in self.items}
        require(
            len(kinds) == 1,
            "lanes",
            "lanes of one kind (planar or 3-D, not both)",
            sorted(k.name for k in kinds),
        )

    def __len__(self) -> int:
        return len(self.items)

    def lanes(self, start: int, stop: int) -> list:
        return list(self.items[start:stop])

    @property
    def components(self) -> int:
        return max(motion_components(x.motion).omega.size for x in self.items)

    @property
    def statistics(self) -> tuple:
        """The statistics' names of the lanes' kind."""
        return kind_of(self.items[0]).statistics

    def fingerprint(self) -> str:
        return hashlib.sha256(pickle.dumps(self.items, protocol=4)).hexdigest()


@dataclass
class StudyResult:
    """A finished study: the lanes' statistics (their kind's result, ``planar.BatchResult`` or
    ``crane3d.Batch3dResult``, in lane order), the chunks computed by this call
    and those found already done in the folder."""

    result: object
    computed: list = field(default_factory=list)
    resumed: list = field(default_factory=list)
    wall_s: float = 0.0
    redone: list = field(default_factory=list)  # chunks found unusable and run again


class StudyProgress:
    """A one-line progress bar on a terminal's stderr: lanes done, rate, time left."""

    def __init__(self, label: str = "study", stream=None):
        self.label, self.stream = label, stream if stream is not None else sys.stderr
        self.enabled = self.stream.isatty()
        self.start = time.perf_counter()
        self.first = None
        self.shown = False

    def __call__(self, done: int, total: int, new: int) -> None:
        if not self.enabled:
            return
        now = time.perf_counter()
        if self.first is None:  # the rate counts lanes run now, not those resumed
            self.first = (now, done - new)
        t0, d0 = self.first
        rate = (done - d0) / max(now - t0, 1e-9) if done > d0 else 0.0
        left = (total - done) / rate if rate > 0 else math.inf
        width = 30
        bar = "#" * int(width * done / total)
        eta = f"{left:5.0f} s left" if math.isfinite(left) else "  ? s left"
        print(
            f"\r  {self.label} [{bar:<{width}}] {done}/{total} lanes, {rate:6.1f} lanes/s, {eta}",
            end="",
            file=self.stream,
            flush=True,
        )
        self.shown = True

    def close(self):
        if self.shown:
            print(file=self.stream, flush=True)
            self.shown = False


def _threads_here() -> None:
    """On a Dask worker, the kernel uses the worker's threads (not every core of the host,
    which its sibling workers share)."""
    if numba is None or distributed is None:
        return
    try:
        nthreads = distributed.get_worker().state.nthreads
    except ValueError:  # not on a worker
        return
    numba.set_num_threads(max(1, min(int(nthreads), numba.config.NUMBA_NUM_THREADS)))


def run_chunk(
    source,
    start: int,
    stop: int,
    horizon: float,
    sample_period,
    components: int,
    statistics_from: float = 0.0,
    compiled: bool = True,
) -> np.ndarray:
    """The statistics (stop - start, len(source.statistics)) of lanes [start, stop) of
    ``source``: the task a worker runs."""
    _threads_here()
    lanes = source.lanes(start, stop)
    result = kind_of(lanes[0]).run(
        lanes,
        horizon,
        sample_period,
        components=components,
        compiled=compiled,
        statistics_from=statistics_from,
    )
    return result.statistics()


def _plan(source, horizon, sample_period, chunk_size, statistics_from) -> dict:
    return {
        "version": VERSION,
        "fingerprint": source.fingerprint(),
        "lanes": len(source),
        "statistics": list(getattr(source, "statistics", _planar.STATISTICS)),
        "chunk_size": int(chunk_size),
        "horizon": float(horizon),
        "statistics_from": float(statistics_from),
        "sample_period": None if sample_period is None else float(sample_period),
        "components": int(source.components),
    }


def _chunk_path(folder: Path, index: int) -> Path:
    return folder / f"chunk-{index:05d}.npz"


#: The file a running study holds locked (``study_lock``).
LOCK = ".lock"


@contextlib.contextmanager
def study_lock(folder):
    """Hold ``folder``'s lock for a run: a second run on the same folder (another process, or
    the CLI's ``--fresh``) is refused at once with a ``StudyBusy`` naming the folder and the
    holder's process, instead of computing the same chunks twice. An advisory ``flock``,
    released when the run ends or its process dies (none where the platform has no
    ``fcntl``)."""
    folder = output_folder(folder)
    path = folder / LOCK
    handle = open(path, "a+")
    try:
        if fcntl is not None:
            try:
                fcntl.flock(handle.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                handle.seek(0)
                holder = handle.read().strip() or "another process"
                raise StudyBusy(
                    f"study folder {folder} is in use by {holder}: wait for that run to "
                    "finish (it resumes nothing twice), or use another output folder"
                ) from None
            handle.seek(0)
            handle.truncate()
            handle.write(f"process {os.getpid()} on {socket.gethostname()}\n")
            handle.flush()
        yield folder
    finally:
        handle.close()


class StudyBusy(RuntimeError):
    """Another run holds the study folder (``study_lock``)."""


def study_folder_foreign(folder: Path) -> str | None:
    """What in ``folder`` a study did not write, or None: the folder a ``--fresh`` may remove.
    A study writes ``study.json`` and ``chunk-NNNNN.npz`` (and their temporary files), in the
    folder or in its ``roundN`` folders (``operability.run``'s rounds)."""
    if not folder.is_dir() or folder.is_symlink():
        return "it is not a folder"

    def ours(p: Path) -> bool:
        name = p.name
        return (
            name in ("study.json", LOCK)
            or (name.startswith("chunk-") and name.endswith(".npz"))
            or (name.startswith(".") and name.endswith(".tmp"))
        )

    for p in folder.rglob("*"):
        parent_ok = p.parent == folder or re.fullmatch(r"round\d+", p.parent.name) is not None
        if p.is_dir() and not p.is_symlink():
            fine = p.parent == folder and re.fullmatch(r"round\d+", p.name) is not None
        else:
            fine = parent_ok and ours(p)
        if not fine:
            return f"such as {p.relative_to(folder).as_posix()}"
    return None


def _open_folder(folder: Path, plan: dict) -> None:
    manifest = folder / "study.json"
    if manifest.exists():
        try:
            found = json.loads(manifest.read_text())
        except (OSError, ValueError) as exc:
            raise ValueError(
                f"study folder {folder}: study.json cannot be read ({exc}); "
                "delete the folder or choose another"
            ) from None
        if found != plan:
            differ = sorted(k for k in set(plan) | set(found) if plan.get(k) != found.get(k))
            raise ValueError(
                f"study folder {folder} holds a different study's runs (it differs in "
                f"{', '.join(differ)}): run with --fresh to start again (the CLI), choose "
                "another output folder, or delete this one"
            )
        return
    for stale in folder.glob("chunk-*.npz"):  # chunks without a manifest belong to nobody
        raise ValueError(
            f"study folder {folder} has chunk files ({stale.name}) but no "
            "study.json: delete them or choose another folder"
        )
    write_text(manifest, json.dumps(plan, indent=1, sort_keys=True) + "\n")


def _load_chunk(path: Path, start: int, stop: int, columns: int, fingerprint: str):
    """(stats, None) of a finished chunk, or (None, why) when it cannot be used: unreadable
    (truncated, empty, not a chunk), another study's or an older release's (the fingerprint
    inside it), or the wrong lanes or shape. Read without pickles."""
    try:
        with np.load(path, allow_pickle=False) as f:
            stats, lanes = np.asarray(f["stats"]), np.asarray(f["lanes"])
            found = str(f["fingerprint"]) if "fingerprint" in f.files else None
    except (OSError, ValueError, EOFError, KeyError, zipfile.BadZipFile) as exc:
        return None, f"unreadable ({type(exc).__name__})"
    if found != fingerprint:
        return None, "not this study's (its fingerprint differs or is missing)"
    if tuple(lanes.tolist()) != (start, stop) or stats.shape != (stop - start, columns):
        return None, f"holds lanes {tuple(lanes.tolist())} of shape {stats.shape}"
    if stats.dtype.kind != "f":
        return None, f"holds {stats.dtype} statistics"
    return stats, None


#: The most LocalCluster processes a study starts (a typo like --workers 100000 is refused).
MAX_WORKERS = max(64, 4 * (os.cpu_count() or 1))
#: How long a scheduler address may take to answer before a study starts [s].
CONNECT_TIMEOUT = 5.0


def _check_workers(workers) -> None:
    require(
        isinstance(workers, int) and 1 <= workers <= MAX_WORKERS,
        "workers",
        f"a whole number in [1, {MAX_WORKERS}] (4 per core here, at least 64)",
        workers,
    )


def check_scheduler(scheduler, workers: int = 2) -> None:
    """Refuse, before a study's work starts, what ``_client`` would fail on later: a
    LocalCluster of more than ``MAX_WORKERS`` processes, and a scheduler address that does not
    answer within ``CONNECT_TIMEOUT`` (the connection is made, then closed)."""
    if scheduler is None or isinstance(scheduler, distributed.Client if HAVE_DASK else ()):
        return
    if scheduler == "local":
        _check_workers(workers)
        return
    client, _ = _client(scheduler, workers, timeout=CONNECT_TIMEOUT)
    client.close()


def _client(scheduler, workers: int, timeout: float = 30.0):
    """(client, owned): a Dask client for ``scheduler`` (module docstring); ``owned`` when
    this call made it (and must close it and its cluster)."""
    if not HAVE_DASK:
        raise RuntimeError(
            "scheduler: a Dask cluster needs dask[distributed] installed "
            "(pip install 'dask[distributed]'); scheduler=None runs in-process"
        )
    if isinstance(scheduler, distributed.Client):
        return scheduler, False
    if scheduler == "local":
        _check_workers(workers)
        cluster = distributed.LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
            silence_logs=logging.ERROR,
        )
        return distributed.Client(cluster), True
    require(
        isinstance(scheduler, str) and ":" in scheduler,
        "scheduler",
        "None (in-process), 'local' (a LocalCluster), a scheduler address "
        "such as tcp://host:8786, or a distributed.Client",
        scheduler,
    )
    try:
        return distributed.Client(scheduler, timeout=f"{timeout:g}s"), True
    except (OSError, TimeoutError) as exc:
        raise RuntimeError(
            f"scheduler {scheduler}: no Dask scheduler answered within {timeout:g} s "
            f"({type(exc).__name__}); check the address, or run without --scheduler"
        ) from None


def run_study(
    source,
    folder,
    horizon: float,
    sample_period: float | None = None,
    chunk_size: int = 64,
    scheduler=None,
    workers: int = 2,
    progress=None,
    compiled: bool = True,
    statistics_from: float = 0.0,
    echo=None,
) -> StudyResult:
    """Run the study ``source`` into ``folder`` (module docstring) and return every lane's
    statistics (``planar.run_batch``'s, with its ``horizon``, ``sample_period`` and
    ``statistics_from``). ``progress(done_lanes, total_lanes, new_lanes)`` is called as chunks
    finish
    (``StudyProgress`` draws a bar); raising from it (KeyboardInterrupt) stops the study with
    the finished chunks kept. A finished chunk that cannot be used (``_load_chunk``: damaged,
    another study's) is run again, with a line to ``echo``."""
    require(
        isinstance(chunk_size, int) and chunk_size >= 1,
        "chunk_size",
        "a whole number >= 1 of lanes",
        chunk_size,
    )
    start_time = time.perf_counter()
    n = len(source)
    require(n >= 1, "study", "at least one lane", n)
    with study_lock(folder) as folder:
        return _run_study_locked(
            source, folder, horizon, sample_period, chunk_size, scheduler, workers, progress,
            compiled, statistics_from, echo, start_time,
        )  # fmt: skip


def _run_study_locked(
    source,
    folder,
    horizon,
    sample_period,
    chunk_size,
    scheduler,
    workers,
    progress,
    compiled,
    statistics_from,
    echo,
    start_time,
) -> StudyResult:
    n = len(source)
    plan = _plan(source, horizon, sample_period, chunk_size, statistics_from)
    _open_folder(folder, plan)
    bounds = [(i, a, min(a + chunk_size, n)) for i, a in enumerate(range(0, n, chunk_size))]
    names = tuple(getattr(source, "statistics", _planar.STATISTICS))
    stats = np.full((n, len(names)), np.nan)
    done, todo = [], []
    say = echo if echo is not None else (lambda message: None)
    redone = []
    for i, a, b in bounds:
        path = _chunk_path(folder, i)
        if path.exists() or path.is_symlink():
            got, why = _load_chunk(path, a, b, len(names), plan["fingerprint"])
            if got is not None:
                stats[a:b] = got
                done.append(i)
                continue
            say(f"{path}: {why}; its runs are done again")
            redone.append(i)
        todo.append((i, a, b))
    lanes_done = sum(b - a for i, a, b in bounds if i in set(done))
    computed = []
    report = progress if progress is not None else (lambda *a: None)
    report(lanes_done, n, 0)
    args = (horizon, sample_period, plan["components"], statistics_from)

    def finish(i, a, b, chunk_stats):
        nonlocal lanes_done
        save_npz(
            _chunk_path(folder, i),
            {
                "stats": chunk_stats,
                "lanes": np.array([a, b]),
                "fingerprint": np.array(plan["fingerprint"]),
            },
        )
        stats[a:b] = chunk_stats
        computed.append(i)
        lanes_done += b - a
        report(lanes_done, n, b - a)

    if todo and scheduler is None:
        for i, a, b in todo:
            finish(i, a, b, run_chunk(source, a, b, *args, compiled=compiled))
    elif todo:
        client, owned = _client(scheduler, workers)
        futures = {}
        try:
            remote = client.scatter(source, broadcast=True)
            token = uuid.uuid4().hex[:12]
            for i, a, b in todo:
                fut = client.submit(
                    run_chunk,
                    remote,
                    a,
                    b,
                    *args,
                    compiled=compiled,
                    key=f"cranedrake-chunk-{i}-{token}",
                )
                futures[fut] = (i, a, b)
            for fut in distributed.as_completed(list(futures)):
                finish(*futures[fut], fut.result())
        finally:
            if futures:
                client.cancel(list(futures))
            if owned:
                cluster = client.cluster
                client.close()
                if cluster is not None:
                    cluster.close()
    result = kind_by_statistics(names).result_from_statistics(stats)
    return StudyResult(
        result,
        computed=computed,
        resumed=done,
        wall_s=time.perf_counter() - start_time,
        redone=redone,
    )
