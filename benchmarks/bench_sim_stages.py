"""Issue 14, the ascent-simulation stages of a cold default ``hypergap run`` in CPU seconds:
closed-loop ascent, scheduled control, boundary validation (its two axes' worker processes
counted) and the full-model trim, each computed afresh on the run's own surrogate.

Target: each at least 3x below main at 2a6d150 (measured with this benchmark's method on the
same machine: 7.52, 7.90, 7.90 and 4.15 CPU s).  The surrogate and its fidelity refinement come
from a run's stage cache: ``HYPERGAP_BENCH_CACHE=DIR/.cache`` (e.g. a previous
``hypergap run --out DIR``); without it they are computed into a temporary folder first (about
a minute, not timed).  CPU seconds (process + children) do not depend on the machine's load
the way wall times do.  Run with ``python -m benchmarks sim_stages``.
"""

from __future__ import annotations

import os
import resource
import tempfile
import time
from pathlib import Path

from benchmarks._harness import Measurement

#: CPU seconds of each stage at main 2a6d150 (before issue 14's simulation work).
BEFORE = {"closed-loop ascent": 7.52, "scheduled control": 7.90, "boundary validation": 7.90,
          "full-model trim": 4.15}


def _cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return time.process_time() + r.ru_utime + r.ru_stime


def run() -> list[Measurement]:
    from hypergap.config import load_run_config
    from hypergap.dynamics import FlightModel
    from hypergap.hashing import content_hash
    from hypergap.pipeline import ascent_robustness, chain, stages
    from hypergap.pipeline.model_chain import surrogate_chain
    from hypergap.pipeline.runner import Runner, Verbosity
    from hypergap.pipeline.store import StageStore

    cfg = load_run_config(None)
    with tempfile.TemporaryDirectory() as tmp:
        cache = Path(os.environ.get("HYPERGAP_BENCH_CACHE", Path(tmp) / "cache"))
        runner = Runner(StageStore(cache / "stages"), verbosity=Verbosity.QUIET)
        _, full = chain.vehicle_and_full_model(runner, cfg)
        ch = surrogate_chain(runner, cfg, full, cache)
        model = ch.model
        plan = stages.make_plan(model, cfg)
        d0 = stages.design_controller(model, cfg, "ascent start", float(plan.velocity[0]),
                                      float(plan.altitude[0]),
                                      guess=(plan.alpha[0], plan.delta_e[0], plan.phi[0]))
        upstream = content_hash(ch.key, cfg.section_settings("ascent"), cfg.run.earth)
        fresh = Runner(StageStore(Path(tmp) / "fresh"), verbosity=Verbosity.QUIET)
        jobs = {
            "closed-loop ascent": lambda: stages.simulate(model, plan, d0, cfg),
            "scheduled control": lambda: ascent_robustness.schedule_stage(
                fresh, cfg, model, plan, upstream),
            "boundary validation": lambda: ascent_robustness.boundary_stage(
                fresh, cfg, model, d0, upstream),
            "full-model trim": lambda: stages.table2(
                FlightModel.from_full_model(full, earth=cfg.run.earth), cfg, modes=False),
        }
        out = [Measurement("load average (1 min) before", os.getloadavg()[0], "")]
        for name, job in jobs.items():
            c0 = _cpu()
            job()
            cpu = _cpu() - c0
            target = BEFORE[name] / 3.0
            out.append(Measurement(f"{name}: CPU s (main 2a6d150: {BEFORE[name]} s)", cpu, "s",
                                   f"< {target:.2f} s", cpu < target))
        out.append(Measurement("load average (1 min) after", os.getloadavg()[0], ""))
    return out
