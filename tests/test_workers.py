"""hypergap.workers.map_forked: results in order, independent of the worker count, and serial
where forking is unsafe (a thread other than the main one, a daemon process); the surrogate
database evaluated on both cores equals the one evaluated in this process."""

import os
import threading

import numpy as np

from hypergap.surrogate.database import evaluate_function
from hypergap.workers import map_forked


def _pid(_):
    return os.getpid()


def test_forks_from_the_main_thread_and_keeps_the_order():
    out = map_forked(lambda x: (x * x, os.getpid()), list(range(6)), workers=2)
    assert [v for v, _ in out] == [x * x for x in range(6)]
    assert any(pid != os.getpid() for _, pid in out)  # computed in worker processes


def test_serial_from_another_thread():
    # forking a process whose other threads may hold locks can deadlock the child (Dask
    # runs its tasks in threads): map_forked stays in this process there
    got = {}

    def body():
        got["pids"] = map_forked(_pid, [0, 1, 2], workers=2)

    t = threading.Thread(target=body)
    t.start()
    t.join()
    assert got["pids"] == [os.getpid()] * 3


def _toy(points):
    x = np.asarray(points)
    vals = np.stack([np.sin(x[:, 0]) + x[:, 2], x[:, 1] ** 2, x[:, 3] * x[:, 4], x[:, 0]], axis=1)
    return vals


def test_database_on_two_workers_equals_one(monkeypatch):
    rng = np.random.default_rng(3)
    pts = rng.uniform(0.0, 1.0, (50, 5))
    monkeypatch.setattr("hypergap.workers.available_workers", lambda: 1)
    one = evaluate_function(_toy, pts, chunk_size=7)
    monkeypatch.setattr("hypergap.workers.available_workers", lambda: 2)
    seen = []
    two = evaluate_function(_toy, pts, chunk_size=7, progress=lambda d, n: seen.append((d, n)))
    # the same code on the same chunks in another process: bit-for-bit the same database
    np.testing.assert_array_equal(one[0], two[0])
    np.testing.assert_array_equal(one[1], two[1])
    np.testing.assert_allclose(two[0], _toy(pts), rtol=1e-15)
    assert seen == [(min(50, 7 * k), 50) for k in range(1, 9)]


def _map_in_daemon(queue):
    queue.put((os.getpid(), map_forked(_pid, [0, 1, 2], workers=2)))


def test_serial_inside_a_daemon_process():
    # a daemon process may not have children (e.g. a Dask worker's multiprocessing process):
    # map_forked evaluates the items in it, in order
    import multiprocessing

    ctx = multiprocessing.get_context("fork")
    queue = ctx.Queue()
    proc = ctx.Process(target=_map_in_daemon, args=(queue,), daemon=True)
    proc.start()
    pid, pids = queue.get(timeout=30)  # a child that tried to fork would die: Empty here
    proc.join(timeout=30)
    assert proc.exitcode == 0 and pids == [pid] * 3
