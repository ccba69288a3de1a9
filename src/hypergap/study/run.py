"""Run a study into an output folder: lock, compute on Dask, write the outputs."""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path

from hypergap.fileio import atomic_write_text, output_folder
from hypergap.report.study_page import study_html
from hypergap.study.config import StudyConfig
from hypergap.study.engine import execute_study
from hypergap.study.evaluate import metric_columns
from hypergap.study.results import (
    best_designs,
    sensitivity,
    summary,
    write_table,
    write_variants,
)
from hypergap.validation import InputError

__all__ = ["StudySummary", "run_study"]


@dataclass(frozen=True)
class StudySummary:
    """What a study produced.

    Attributes
    ----------
    out : pathlib.Path
    rows : list of dict
        One per sample, in sample order.
    summary : dict
        The content of ``study.json``.
    computed : int
        Samples computed by this call (the rest were resumed from ``OUT/samples``).
    """

    out: Path
    rows: list
    summary: dict
    computed: int


def _json_safe(obj):
    if isinstance(obj, float):
        if obj != obj:
            return None
        if obj in (float("inf"), float("-inf")):
            return "inf" if obj > 0 else "-inf"
    if isinstance(obj, dict):
        return {k: _json_safe(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_json_safe(v) for v in obj]
    return obj


def run_study(study: StudyConfig, out: str | os.PathLike, *, workers: int | None = None,
              scheduler: str | None = None, progress=None, on_result=None) -> StudySummary:
    """Compute (or resume) a study and write ``study.parquet``, ``.csv``, ``.json``, ``.html``.

    Parameters
    ----------
    study : StudyConfig
    out : path
        Output folder; locked (:func:`hypergap.fileio.output_folder`) for the duration.
    workers, scheduler
        See :func:`hypergap.study.engine.execute_study`.
    progress, on_result : callable, optional
        Hooks of :func:`~hypergap.study.engine.execute_study`.

    Raises
    ------
    OutputError
        ``out`` is a file, cannot be written or is in use by another hypergap process.
    """
    out = Path(out)
    if workers is not None and workers < 1:
        raise InputError("--workers", f"--workers {workers} must be >= 1")
    with output_folder(out, "--out"):  # refuses a file, an unwritable or a locked folder
        res = execute_study(study, out, workers=workers, scheduler=scheduler,
                            progress=progress, on_result=on_result)
        rows = res.rows
        write_table(study, rows, out)
        best = best_designs(study, rows)
        variants = write_variants(study, best, out)
        sens = sensitivity(study, rows)
        data = summary(study, rows, computed=res.computed, seconds=res.seconds,
                       workers=res.workers, best=variants, sens=sens)
        data["dashboard"] = res.dashboard
        atomic_write_text(out / "study.json", json.dumps(_json_safe(data), indent=1,
                                                         allow_nan=False))
        atomic_write_text(out / "study.html", study_html(
            rows, data, list(study.names), list(metric_columns(study)), variants))
    return StudySummary(out=out, rows=rows, summary=data, computed=res.computed)
