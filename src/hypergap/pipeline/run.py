"""``hypergap run``: every stage on one vehicle, cached, with the report and machine outputs.

:func:`run_pipeline` locks the output folder (:func:`hypergap.fileio.output_folder`: a second
run into it is refused), then checks whether the folder already holds this run's outputs
unchanged (:mod:`hypergap.pipeline.uptodate`: same configuration, input files and code); if so
it returns them without loading any stage.  Otherwise :func:`hypergap.pipeline.chain.execute`
runs the stages, each loaded from the stage cache when its inputs are unchanged.
"""

from __future__ import annotations

import os
import time
from dataclasses import dataclass
from pathlib import Path

from hypergap.config import RunConfig
from hypergap.fileio import output_folder
from hypergap.pipeline.runner import Runner, Verbosity
from hypergap.pipeline.store import StageStore
from hypergap.pipeline.uptodate import StoredRun, run_key, stored_run
from hypergap.validation import StageFailure

__all__ = ["RunSummary", "failure_record", "run_pipeline"]


@dataclass(frozen=True)
class RunSummary:
    """What a run produced.

    Attributes
    ----------
    out : pathlib.Path
        Output folder.
    results : dict
        The content of ``results.json``.
    ok : bool
        False when a stage could not complete (the report says which and why).
    seconds : float
        Wall time of the run [s].
    failures : tuple of dict
        The stages that could not complete (:func:`failure_record` entries).
    """

    out: Path
    results: dict
    ok: bool
    seconds: float
    failures: tuple = ()


def failure_record(stage: str, exc: StageFailure) -> dict:
    """The ``failures`` entry of a stage that could not complete.

    Keys: ``stage`` (stage name), ``kind`` (exception class, e.g. ``"AscentInfeasible"``),
    ``field`` (what it is about, may be empty) and ``reason`` (the message).
    """
    return {"stage": stage, "kind": type(exc).__name__, "field": exc.field,
            "reason": str(exc)}


def run_pipeline(cfg: RunConfig, out: str | os.PathLike, *,
                 verbosity: int = Verbosity.NORMAL) -> RunSummary:
    """Run every stage of the method on the configured vehicle and write the outputs.

    Parameters
    ----------
    cfg : RunConfig
        Validated run configuration (:func:`hypergap.config.load_run_config`).
    out : path
        Output folder (created; its ``.cache`` subfolder keeps the stage cache).
    verbosity : int
        :class:`~hypergap.pipeline.runner.Verbosity` level.

    Returns
    -------
    RunSummary

    Raises
    ------
    InputError
        Bad input; :class:`~hypergap.validation.OutputError` (an InputError) when ``out``
        cannot be written or another process is writing into it.  Checked before any
        computation.
    StageFailure
        A stage up to the LPV grid could not complete (``exc.stage`` names it).

    Notes
    -----
    When ``out`` already holds the unchanged outputs of a run with the same
    :func:`~hypergap.pipeline.uptodate.run_key` they are returned as they are (no stage is
    loaded, no file written); delete any output file, or change an input, to run again.
    """
    t_start = time.perf_counter()
    with output_folder(out):
        out = Path(out)
        key = run_key(cfg)
        stored = stored_run(out, key)
        if stored is not None:
            return _up_to_date(stored, out, verbosity, t_start)
        from hypergap.pipeline.chain import execute  # every stage's code: only when needed

        return execute(cfg, out, verbosity, key)


def _up_to_date(stored: StoredRun, out: Path, verbosity: int, t_start: float) -> RunSummary:
    """The summary of an earlier run whose outputs are this run's (nothing recomputed); its
    steps are listed as cached when verbose, as every step taken from a cache is."""
    runner = Runner(StageStore(out / ".cache" / "stages"), verbosity=verbosity)
    for stage in stored.manifest.get("stages", ()):
        if isinstance(stage, dict) and isinstance(stage.get("name"), str):
            runner.record(stage["name"], str(stage.get("key", "")), 0.0, True)
    seconds = time.perf_counter() - t_start
    failures = tuple(f for f in stored.results.get("failures", ()) if isinstance(f, dict))
    runner.log(f"[green]up to date[/green] {out / 'report.html'}: configuration, input files "
               f"and code unchanged since the run that wrote it ({seconds:.2f} s)")
    for f in failures:
        runner.log(f"[yellow]could not complete[/yellow] {f.get('stage')}: {f.get('reason')}")
    return RunSummary(out=out, results=stored.results, ok=not failures, seconds=seconds,
                      failures=failures)


