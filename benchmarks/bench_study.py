"""``hypergap study``: one sample's CPU cost, Dask scheduler overhead, 1- vs 2-worker throughput.

* ``study sample cpu``: CPU seconds of one full-model sample of the default vehicle at its own
  parameter values with the default metrics (issue #17 target: <= 10 s on one core) and with
  the example study's ``mass, design, modes, ncsm``; the per-stage CPU and wall breakdown is
  printed.
* ``study scheduler overhead``: wall time per no-op task through a 1-worker LocalCluster
  (submit + run + gather as completed), which bounds a central scheduler's throughput.
* ``study 2-worker speed-up``: steady throughput of 2 workers over 1 on 16 CPU-bound samples
  (``design`` metric, full model; target >= 1.8), each worker warmed by one sample first
  (its imports and first calls; the cluster start is not timed either): what a long study
  sees.  Only meaningful on an otherwise idle machine.

``HYPERGAP_BENCH_STUDY=quick`` runs only the overhead, ``=scaling`` the overhead and the
speed-up (not the per-sample CPU).
"""

from __future__ import annotations

import os
import time

from benchmarks._harness import Measurement
from hypergap.study.config import parse_study_config
from hypergap.study.evaluate import evaluate_sample

ONE = """
[study]
method = "grid"
{extra}
[[parameter]]
key = "wing.leading_edge_sweep_deg"
values = {values}
"""


METRICS_CHEAP = 'metrics = ["mass", "design", "modes", "ncsm"]'


def _noop(i):
    return i


def _overhead(n: int = 400) -> float:
    from distributed import Client, LocalCluster, as_completed

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                      dashboard_address=":0", silence_logs=40) as cluster, Client(cluster) as c:
        c.submit(_noop, -1).result()  # warm
        t = time.perf_counter()
        for _ in as_completed([c.submit(_noop, i, pure=False) for i in range(n)]):
            pass
        return (time.perf_counter() - t) / n


def _warm(study_text: str) -> None:
    """One sample in this worker: its imports and first-call costs, paid before the timing."""
    evaluate_sample(parse_study_config(study_text), 0, {"wing.leading_edge_sweep_deg": 55.0})


def _throughput(workers: int, n: int) -> float:
    """Samples per second of ``run_study`` on an attached, warmed ``workers``-worker cluster
    (``--scheduler`` route): the steady throughput of a long study, without the cluster start
    and the workers' first imports, which a study of hundreds of samples amortizes."""
    import tempfile

    from distributed import Client, LocalCluster

    from hypergap.study import run_study

    text = ONE.format(extra='metrics = ["design"]', values=[55.0 - 0.5 * k for k in range(n)])
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                      dashboard_address=":0", silence_logs=40) as cluster, \
            Client(cluster) as client, tempfile.TemporaryDirectory() as out:
        client.run(_warm, ONE.format(extra='metrics = ["design"]', values=[55.0]))
        res = run_study(parse_study_config(text), out, scheduler=cluster.scheduler_address)
    return n / res.summary["wall_seconds"]


def run() -> list[Measurement]:
    out = []
    dt = _overhead()
    out.append(Measurement("study scheduler overhead", dt * 1e3, "ms/task", ""))
    for cores in (100, 1000):
        out.append(Measurement(f"study scheduler limit ({cores} cores busy)",
                               min(cores, 1 / dt), "tasks/s", "1/overhead caps it"))
    mode = os.environ.get("HYPERGAP_BENCH_STUDY", "")
    if mode == "quick":
        return out
    if mode == "scaling":
        return out + _speed_up()
    for label, extra in (("default metrics", ""),
                         ("mass, design, modes, ncsm", METRICS_CHEAP)):
        study = parse_study_config(ONE.format(extra=extra, values=[55.0]))
        row = evaluate_sample(study, 0, {"wing.leading_edge_sweep_deg": 55.0})
        print(f"sample ({label}) stages [s CPU]:", row["cpu_timings"], "[s wall]:",
              row["timings"], "status:", row["status"], row["message"])
        out.append(Measurement(f"study sample cpu ({label}, full model)",
                               row["cpu_seconds"], "s", "<= 10", row["cpu_seconds"] <= 10.0))
    return out + _speed_up()


def _speed_up() -> list[Measurement]:
    t1, t2 = _throughput(1, 16), _throughput(2, 16)
    return [Measurement("study throughput, 1 worker", t1 * 60, "samples/min", ""),
            Measurement("study throughput, 2 workers", t2 * 60, "samples/min", ""),
            Measurement("study 2-worker speed-up", t2 / t1, "x", ">= 1.8", t2 / t1 >= 1.8)]
