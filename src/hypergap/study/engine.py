"""The Dask engine of ``hypergap study``: submit, gather as completed, write, resume.

* Cluster: a :class:`distributed.LocalCluster` (one single-threaded worker process per core,
  or ``workers``), or an existing scheduler at ``scheduler`` (e.g. one started by
  dask-jobqueue on SLURM, ``docs/study.md``).
* At most ``batch`` tasks are in flight; results are taken with
  :func:`distributed.as_completed` and each is written atomically to ``OUT/samples/NNNNN.json``
  as it arrives.  A rerun with the same study skips every sample whose file exists, so an
  interrupted study recomputes only the missing ones.
* A task whose worker dies is rescheduled by the scheduler (up to ``retries`` times, set as
  ``distributed.scheduler.allowed-failures`` on the local cluster) and a task that raises is
  resubmitted ``retries`` times (``Client.submit(retries=...)``); a sample that still fails
  becomes an ``error`` row that is not written to ``samples/``, so the next run retries it.
* the caller locks ``OUT`` (:func:`hypergap.fileio.output_folder`), so two studies never share it.
"""

from __future__ import annotations

import json
import math
import os
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from hypergap import __version__
from hypergap.fileio import atomic_write_text
from hypergap.hashing import content_hash
from hypergap.study.config import StudyConfig
from hypergap.study.design import sample_design
from hypergap.study.evaluate import Status, evaluate_sample, metric_columns
from hypergap.validation import InputError

__all__ = ["StudyRun", "execute_study", "read_samples", "study_hash"]

SAMPLES = "samples"


@dataclass(frozen=True)
class StudyRun:
    """What the engine did.

    Attributes
    ----------
    rows : list of dict
        One row per sample, in sample order.
    computed : int
        Samples computed by this call (the others were read from ``OUT/samples``).
    seconds : float
        Wall time [s].
    workers : int
        Worker threads of the cluster.
    dashboard : str
        Dask dashboard address ('' when none).
    """

    rows: list
    computed: int
    seconds: float
    workers: int
    dashboard: str


def study_hash(study: StudyConfig) -> str:
    """Content hash of what determines the samples and their results."""
    return content_hash("study", study.text, study.run.hash, study.vehicle_text, __version__)


def _encode(row: dict) -> str:
    def fix(v):
        if isinstance(v, float) and not math.isfinite(v):
            return None if math.isnan(v) else ("inf" if v > 0 else "-inf")
        return v
    return json.dumps({k: fix(v) for k, v in row.items()}, indent=1, allow_nan=False)


def _decode(text: str, columns) -> dict:
    row = json.loads(text)
    for c in columns:
        v = row.get(c)
        row[c] = math.nan if v is None else (math.inf if v == "inf" else
                                             -math.inf if v == "-inf" else v)
    return row


def read_samples(out: Path, study: StudyConfig, points) -> dict[int, dict]:
    """Rows already in ``OUT/samples`` that match this study's points (index -> row)."""
    folder = out / SAMPLES
    cols = metric_columns(study)
    done: dict[int, dict] = {}
    if not folder.is_dir():
        return done
    for i, x in enumerate(points):
        p = folder / f"{i:05d}.json"
        if not p.is_file():
            continue
        try:
            row = _decode(p.read_text(encoding="utf-8"), cols)
        except (json.JSONDecodeError, UnicodeDecodeError):
            continue  # cannot happen with atomic writes; recompute rather than trust it
        if all(math.isclose(row.get(k, math.nan), float(v), rel_tol=0, abs_tol=1e-12)
               for k, v in zip(study.names, x)):
            done[i] = row
    return done


def _client(workers: int | None, scheduler: str | None, retries: int):
    import dask
    from distributed import Client, LocalCluster

    if scheduler:
        try:
            client = Client(scheduler, timeout="20s")
        except OSError as exc:
            raise InputError("--scheduler", f"--scheduler {scheduler!r}: cannot connect: {exc}"
                             ) from exc
        return client, None
    n = workers or os.cpu_count() or 1
    with dask.config.set({"distributed.scheduler.allowed-failures": retries}):
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                               dashboard_address=":0", silence_logs=40)
        client = Client(cluster)
    return client, cluster


def execute_study(study: StudyConfig, out: Path, *, workers: int | None = None,
                  scheduler: str | None = None, progress=None,
                  on_result: Callable | None = None) -> StudyRun:
    """Compute every missing sample of ``study`` on Dask; return all rows.

    Parameters
    ----------
    study : StudyConfig
    out : Path
        Output folder (already locked by the caller).
    workers : int, optional
        Local cluster size (default: one per core).
    scheduler : str, optional
        Address of an existing scheduler (``tcp://host:8786``).
    progress : callable, optional
        ``progress(done, total, dashboard)`` after each result.
    on_result : callable, optional
        ``on_result(row, client)`` after each result is written (tests use it to kill a worker
        or interrupt the study).
    """
    t0 = time.perf_counter()
    points = sample_design(study)
    folder = out / SAMPLES
    folder.mkdir(parents=True, exist_ok=True)
    stamp = folder / "study-hash.txt"
    h = study_hash(study)
    if stamp.is_file() and stamp.read_text().strip() != h:
        raise InputError("--out", f"--out {str(out)!r} holds the samples of a different study; "
                                  "use a new folder (or delete it)")
    atomic_write_text(stamp, h + "\n")
    rows = read_samples(out, study, points)
    missing = [i for i in range(len(points)) if i not in rows]
    total = len(points)
    if not missing:
        return StudyRun([rows[i] for i in range(total)], 0, time.perf_counter() - t0, 0, "")
    from distributed import as_completed

    client, cluster = _client(workers, scheduler, study.retries)
    try:
        threads = sum(client.nthreads().values()) or 1
        dashboard = client.dashboard_link or ""
        batch = study.batch or 4 * threads
        if progress:
            progress(len(rows), total, dashboard)
        todo = iter(missing)

        def submit(i):
            values = dict(zip(study.names, (float(v) for v in points[i])))
            fut = client.submit(evaluate_sample, study, i, values, retries=study.retries,
                                key=f"hypergap-study-{h[:12]}-{i}", pure=False)
            index_of[fut.key] = i
            return fut

        index_of: dict[str, int] = {}
        first = [submit(i) for _, i in zip(range(batch), todo)]
        ac = as_completed(first, with_results=False)
        computed = 0
        for fut in ac:
            i = index_of[fut.key]
            try:
                row = fut.result()
                atomic_write_text(folder / f"{i:05d}.json", _encode(row))
            except Exception as exc:  # noqa: BLE001 -- engine failure: an 'error' row, retried next run
                values = dict(zip(study.names, (float(v) for v in points[i])))
                row = {"index": i, **values, **{c: math.nan for c in metric_columns(study)},
                       "status": Status.ERROR.value,
                       "message": f"engine: {type(exc).__name__}: {exc}", "seconds": math.nan,
                       "cpu_seconds": math.nan,
                       "timings": {}}
            rows[i] = row
            computed += 1
            nxt = next(todo, None)
            if nxt is not None:
                ac.add(submit(nxt))
            if progress:
                progress(len(rows), total, dashboard)
            if on_result:
                on_result(row, client)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    return StudyRun([rows[i] for i in range(total)], computed, time.perf_counter() - t0,
                    threads, dashboard)
