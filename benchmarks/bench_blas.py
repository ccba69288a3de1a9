"""Small-matrix kernels and the BLAS thread setting (issue 12).

``hypergap.robust.nu_gap`` on random stable 6-state plants, called from plain Python in a
fresh interpreter with no BLAS environment variable (``OPENBLAS_NUM_THREADS``,
``OMP_NUM_THREADS`` and ``MKL_NUM_THREADS`` removed; ``OPENBLAS_CORETYPE``, if the machine
sets it, is left alone), three ways:

- *library*: as shipped, the kernels limit BLAS to one thread themselves (hypergap._blas);
- *unlimited*: the limit switched off, BLAS at its default thread count (the behaviour before
  issue 12 for a user who imports the library);
- *env=1*: ``OPENBLAS_NUM_THREADS=1`` in the environment (what the CLI used to set).

Side by side, the grid-based ``nugap`` PyPI package (8192-point contour, its default) on the
same SISO plants.  Targets (issue 12): the library at least as fast as ``nugap`` on SISO
plants, and >= 300 evaluations/s on 2x2 plants.  Also the cost of entering and leaving
:func:`hypergap._blas.single_blas_thread` (outermost and nested).

Rates are given both per CPU second (the harness's one-core figure: with one BLAS thread the
process CPU time is the one-core time even on a shared machine) and per wall second (what a
user waits; inflated when other jobs share the machine).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time

from benchmarks._harness import Measurement

N_PAIRS = 100
_BLAS_ENV = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def _plants(m: int, p: int, count: int, seed: int):
    import control
    import numpy as np

    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        a = rng.standard_normal((6, 6))
        a -= (np.max(np.real(np.linalg.eigvals(a))) + 0.5) * np.eye(6)
        b = rng.standard_normal((6, m))
        c = rng.standard_normal((p, 6))
        out.append(control.ss(a, b, c, np.zeros((p, m))))
    return out


def _rate(func, count: int) -> tuple[float, float]:
    best_c = best_w = float("inf")
    for _ in range(3):
        c0, w0 = time.process_time(), time.perf_counter()
        func()
        best_c = min(best_c, time.process_time() - c0)
        best_w = min(best_w, time.perf_counter() - w0)
    return count / best_c, count / best_w


def _worker(mode: str) -> dict:
    from hypergap import _blas
    from hypergap.robust import nu_gap

    if mode == "unlimited":
        _blas._controllers = []  # no library to limit: BLAS keeps its default thread count
    out: dict = {"blas": _blas.blas_libraries() if mode != "unlimited" else []}
    siso = _plants(1, 1, N_PAIRS + 1, seed=12)
    mimo = _plants(2, 2, N_PAIRS + 1, seed=13)
    nu_gap(siso[0], siso[1])  # warm-up (imports, caches)

    def pairs(ps):
        return lambda: [nu_gap(ps[i], ps[i + 1], tol=1e-4) for i in range(N_PAIRS)]

    out["siso"] = _rate(pairs(siso), N_PAIRS)
    out["mimo"] = _rate(pairs(mimo), N_PAIRS)
    if mode == "library":
        try:
            import nugap
        except ImportError:
            out["nugap"] = None
        else:
            lti = [nugap.from_control(P) for P in siso]
            nugap.nu_gap(lti[0], lti[1])
            vals = [nugap.nu_gap(lti[i], lti[i + 1]) for i in range(N_PAIRS)]
            ours = [float(nu_gap(siso[i], siso[i + 1], tol=1e-4)) for i in range(N_PAIRS)]
            out["nugap"] = _rate(
                lambda: [nugap.nu_gap(lti[i], lti[i + 1]) for i in range(N_PAIRS)], N_PAIRS
            )
            out["nugap_max_diff"] = max(abs(a - b) for a, b in zip(vals, ours, strict=True))
        n = 20_000
        t0 = time.perf_counter()
        for _ in range(n):
            with _blas.single_blas_thread():
                pass
        out["enter_outer_us"] = (time.perf_counter() - t0) / n * 1e6
        with _blas.single_blas_thread():
            t0 = time.perf_counter()
            for _ in range(n):
                with _blas.single_blas_thread():
                    pass
            out["enter_nested_us"] = (time.perf_counter() - t0) / n * 1e6
    return out


def _spawn(mode: str, env_threads: str | None) -> dict:
    env = {k: v for k, v in os.environ.items() if k not in _BLAS_ENV}
    if env_threads is not None:
        env["OPENBLAS_NUM_THREADS"] = env_threads
    res = subprocess.run(
        [sys.executable, "-m", "benchmarks.bench_blas", "--worker", mode],
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    return json.loads(res.stdout.strip().splitlines()[-1])


def run() -> list[Measurement]:
    lib = _spawn("library", None)
    unl = _spawn("unlimited", None)
    env1 = _spawn("library", "1")
    blas = ", ".join(f"{api} x{n}" for api, _, n in lib["blas"]) or "none found"
    ms = [
        Measurement(f"BLAS libraries at default (no env): {blas}", len(lib["blas"]), "libs"),
    ]
    for key, label in (("mimo", "2x2"), ("siso", "SISO")):
        target = ">= 300" if key == "mimo" else ""
        for name, r in (("library, no env", lib), ("unlimited, no env", unl), ("env=1", env1)):
            cpu, wall = r[key]
            judged = key == "mimo" and name == "library, no env"
            ms.append(
                Measurement(
                    f"nu_gap 6 states {label} tol 1e-4, {name}, CPU",
                    cpu,
                    "1/s",
                    target if judged else "",
                    (cpu >= 300) if judged else None,
                )
            )
            ms.append(Measurement("  same, wall clock (machine shared)", wall, "1/s"))
    if lib.get("nugap") is None:
        ms.append(Measurement("nugap package: not installed", float("nan"), ""))
    else:
        cpu, wall = lib["nugap"]
        ours_cpu, ours_wall = lib["siso"]
        ms += [
            Measurement("nugap.nu_gap 6 states SISO (n=8192), no env, CPU", cpu, "1/s"),
            Measurement("  same, wall clock (machine shared)", wall, "1/s"),
            Measurement(
                "hypergap / nugap SISO speed ratio, CPU",
                ours_cpu / cpu,
                "x",
                ">= 1",
                ours_cpu >= cpu,
            ),
            Measurement("  same, wall clock", ours_wall / wall, "x"),
            Measurement("  max |nu_hypergap - nu_nugap| over the pairs", lib["nugap_max_diff"], ""),
        ]
    ms += [
        Measurement("single_blas_thread enter+exit, outermost", lib["enter_outer_us"], "us"),
        Measurement("single_blas_thread enter+exit, nested", lib["enter_nested_us"], "us"),
    ]
    return ms


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--worker":
        print(json.dumps(_worker(sys.argv[2])))
    else:
        for m in run():
            print(m)
