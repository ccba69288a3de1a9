"""The default `hypergap run` end to end: total and per-stage time, peak memory, machine load.

Targets: issue 9, peak memory < 2 GB; issue 14, cold < 20 s on an idle 2-core machine, a
rerun with nothing changed < 2 s and at most 1/10 of the cold run.  The first run is cold
(empty cache); the second reruns into the same folder with nothing changed (every stage and
the report's figures from the cache).  The 1-minute load average before and after is
reported, since the machine is shared: a wall time is only comparable at the same load.
"""

from __future__ import annotations

import os
import tempfile

from benchmarks._harness import Measurement
from hypergap.config import load_run_config
from hypergap.pipeline.run import run_pipeline
from hypergap.pipeline.runner import Verbosity, peak_memory_mib


def _load() -> float:
    return os.getloadavg()[0]


def run() -> list[Measurement]:
    cfg = load_run_config()
    out: list[Measurement] = [Measurement("load average (1 min) before", _load(), "")]
    with tempfile.TemporaryDirectory() as tmp:
        cold = run_pipeline(cfg, tmp, verbosity=Verbosity.QUIET)
        out.append(Measurement("hypergap run, default, cold cache", cold.seconds, "s",
                               "< 20 s idle", cold.seconds < 20.0))
        for name, sec in cold.results["timings"].items():
            if name not in ("total", "peak_memory_mib"):
                out.append(Measurement(f"  stage: {name}", sec, "s"))
        out.append(Measurement("load average (1 min) after cold run", _load(), ""))
        warm = run_pipeline(cfg, tmp, verbosity=Verbosity.QUIET)
        out.append(Measurement("hypergap run, default, rerun (cached)", warm.seconds, "s",
                               "< 2 s", warm.seconds < 2.0))
        out.append(Measurement("rerun / cold", warm.seconds / cold.seconds, "",
                               "<= 0.1", warm.seconds <= 0.1 * cold.seconds))
        for name, sec in warm.results["timings"].items():
            if name not in ("total", "peak_memory_mib") and sec > 0.05:
                out.append(Measurement(f"  rerun stage: {name}", sec, "s"))
    mem = peak_memory_mib()
    out.append(Measurement("peak RSS", mem, "MiB", "< 2048 MiB", mem < 2048.0))
    out.append(Measurement("load average (1 min) after", _load(), ""))
    return out
