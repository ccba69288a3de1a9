"""The surrogate and surrogate-fidelity stages of a cold default run: CPU seconds (issue 14).

CPU seconds of this process and of its forked workers (``os.times``: user + system, children
included once they are reaped), so the figures are comparable on a shared machine whose load
inflates wall times; the 1-minute load average is reported beside them.  Three measurements:

- the term selection of every fit of the default database's size (1600 training, 400 held-out
  points, the default candidates, selection to 24 terms) on an analytic stand-in response, with
  the batched least-squares updates and with the reference (one ``lstsq`` per candidate);
- the two optimized Latin hypercubes of the default database (1600 and 400 points, 5-D);
- the surrogate stage and then the surrogate-fidelity stage (its refinement round included) of
  the default run, cold: empty database and stage caches.
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

import numpy as np

from benchmarks._harness import Measurement
from hypergap.surrogate import fitting
from hypergap.surrogate.candidates import DEFAULT_CANDIDATES
from hypergap.surrogate.fitting import fit_polynomial
from hypergap.surrogate.sampling import latin_hypercube
from hypergap.surrogate.term_selection import ReferenceSelector, TermSelector

DEG = np.pi / 180
BOUNDS = np.array([[-DEG, 7 * DEG], [-10 * DEG, 25 * DEG], [6.0, 10.0], [0.0, 1.0],
                   [25000.0, 35000.0]])


def _cpu() -> float:
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


def _cpu_of(func):
    c0, w0 = _cpu(), time.perf_counter()
    out = func()
    return out, _cpu() - c0, time.perf_counter() - w0


def _response(x):
    a, d, m, p, h = x.T
    return (np.sin(3 * a + 0.4 * d) + 1.3 / (m + 0.7) + 0.8 * p * np.exp(-a)
            + 2e-5 * h * p * a + 0.05 * d * d / m)


def _selection() -> list[Measurement]:
    xt = latin_hypercube(1600, BOUNDS, seed=1, n_outer=1).points
    xv = latin_hypercube(400, BOUNDS, seed=2, n_outer=1).points

    def fits():
        return [fit_polynomial(xt, _response(xt), candidates=DEFAULT_CANDIDATES[k],
                               ranking=[0, 1, 2, 3, 4], target_vaf=100.0,
                               validation=(xv, _response(xv)), max_terms=24, bounds=BOUNDS)
                for k in ("CL", "CT")]

    fast, cpu_fast, _ = _cpu_of(fits)
    fitting.TermSelector = ReferenceSelector
    try:
        ref, cpu_ref, _ = _cpu_of(fits)
    finally:
        fitting.TermSelector = TermSelector
    same = all(a.terms == b.terms for a, b in zip(fast, ref))
    return [
        Measurement("term selection, 2 fits (1600/400 points, 38 and 50 candidates), batched",
                    cpu_fast, "CPU s"),
        Measurement("term selection, same fits, one lstsq per candidate (reference)", cpu_ref,
                    "CPU s", f">= 3x batched ({cpu_ref / cpu_fast:.0f}x), same terms",
                    bool(same and cpu_ref >= 3.0 * cpu_fast)),
    ]


def _lhs() -> list[Measurement]:
    unit = np.tile([0.0, 1.0], (5, 1))
    _, cpu, _ = _cpu_of(lambda: (latin_hypercube(1600, unit, seed=20230421),
                                 latin_hypercube(400, unit, seed=20230422)))
    return [Measurement("optimized LHS 1600 + 400 points x 5 (ESE, 30 outer)", cpu, "CPU s")]


def _stages() -> list[Measurement]:
    from hypergap.config import load_run_config
    from hypergap.model import FullModel
    from hypergap.pipeline.model_chain import surrogate_chain
    from hypergap.pipeline.runner import Runner, Verbosity
    from hypergap.pipeline.store import StageStore
    from hypergap.pipeline.surrogate_stage import run_surrogate_stage

    cfg = load_run_config()
    full = FullModel.from_config()
    out = [Measurement("load average (1 min) before the stages", os.getloadavg()[0], "")]
    with tempfile.TemporaryDirectory() as tmp:
        cache = Path(tmp)
        runner = Runner(StageStore(cache / "stages"), verbosity=Verbosity.QUIET)
        _, cpu_s, wall_s = _cpu_of(lambda: run_surrogate_stage(runner, cfg, full, cache))
        chain, cpu_f, wall_f = _cpu_of(lambda: surrogate_chain(runner, cfg, full, cache))
    fid = chain.fidelity
    out += [
        Measurement("surrogate stage, cold", cpu_s, "CPU s"),
        Measurement("surrogate stage, cold (wall)", wall_s, "s"),
        Measurement("surrogate fidelity stage (+ plan, controller), cold", cpu_f, "CPU s"),
        Measurement("surrogate fidelity stage, cold (wall)", wall_f, "s"),
        Measurement("fidelity: max nu before -> after",
                    fid.history[-1] if fid else float("nan"), "-",
                    f"from {fid.history[0]:.4f}, target {fid.target:.4f}" if fid else "failed",
                    bool(fid and fid.met)),
        Measurement("load average (1 min) after the stages", os.getloadavg()[0], ""),
    ]
    return out


def run() -> list[Measurement]:
    return _selection() + _lhs() + _stages()


if __name__ == "__main__":  # pragma: no cover
    for m in run():
        print(m)
