"""The HTML page of ``hypergap run``: one section per stage, every table beside the paper's
values, rendered only from the run's typed results (issue 13).

:func:`render` reads the frozen stage results of :class:`~hypergap.pipeline.outputs.Outputs`
(and the summaries :mod:`hypergap.pipeline.results` derives from them), the figures of
:func:`~hypergap.pipeline.report_figures.make_figures` and the run's :class:`RunTimings`;
never the results.json dictionary.  The sections live in :mod:`report_summary`,
:mod:`report_sections`, :mod:`report_robustness` and :mod:`report_whole_ascent`.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass

import numpy as np

from hypergap import __version__
from hypergap.pipeline.report_figures import Surface, make_figures
from hypergap.pipeline.report_robustness import robustness_section
from hypergap.pipeline.report_sections import (
    ascent_section,
    lpv_section,
    surrogate_section,
    trim_section,
    vehicle_section,
)
from hypergap.pipeline.report_summary import summary_section
from hypergap.pipeline.report_whole_ascent import whole_ascent_section
from hypergap.report.html import HtmlReport, Table
from hypergap.report.numbers import eng

__all__ = ["RunTimings", "Surface", "make_figures", "render"]

INTRO = ("From the parametric vehicle to the gap-margin robustness map of its ascent control, "
         "following Liu et al., Appl. Sci. 2023, 13, 5189. Every table shows the paper's value "
         "beside ours where one exists; the paper's vehicle differs from ours, so agreement in "
         "trend and order of magnitude is what to look for.")


@dataclass(frozen=True)
class RunTimings:
    """Time and memory of the run up to its report.

    Attributes
    ----------
    stages : tuple of (str, float, bool, bool)
        (stage name, wall time [s], loaded from the cache, computed side by side with other
        stages in a worker process) in run order.
    peak_memory_mib : float
        Peak resident memory of the process so far [MiB].
    elapsed_s : float
        Wall time of the run until this page [s] (side-by-side stages overlap, so it is less
        than the sum of the stage times).
    """

    stages: tuple[tuple[str, float, bool, bool], ...]
    peak_memory_mib: float
    elapsed_s: float

    @classmethod
    def from_runner(cls, runner, peak_memory_mib: float, report_s: float = 0.0) -> RunTimings:
        """From a :class:`~hypergap.pipeline.runner.Runner`'s stage records and clock, plus
        the report stage's time so far (``report_s`` [s]: mesh, tables and figures)."""
        stages = tuple((r.name, float(r.seconds), bool(r.cached), bool(r.side_by_side))
                       for r in runner.records)
        return cls(stages + (("report (until this page)", float(report_s), False, False),),
                   float(peak_memory_mib), float(runner.elapsed))

    @property
    def total_s(self) -> float:
        """Sum of the stage times until this page [s]."""
        return float(sum(s for _, s, _, _ in self.stages))


def render(o, figures: dict, timings: RunTimings) -> str:
    """The HTML page of a run (``o``: :class:`~hypergap.pipeline.outputs.Outputs`)."""
    rep = HtmlReport("hypergap run report", INTRO)
    if o.failures:
        sec = rep.section("Stages that could not complete")
        for f in o.failures:
            sec.paragraph(f"{f['stage']}: {f['reason']} ({f['kind']})", css="warn")
    summary_section(rep, o)
    for section in (vehicle_section, surrogate_section, trim_section, lpv_section,
                    ascent_section, robustness_section, whole_ascent_section):
        section(rep, o, figures)
    run_section(rep, o, timings)
    return rep.render()


def run_section(rep, o, timings: RunTimings) -> None:
    """Provenance, total time, peak memory and the stage timings."""
    sec = rep.section("Run")
    sec.table(Table("Provenance", ("item", "value"), (
        ("hypergap", __version__), ("python", sys.version.split()[0]),
        ("numpy", np.__version__), ("config", o.cfg.source or "built-in default run"),
        ("vehicle", str(o.cfg.vehicle_path) if o.cfg.vehicle_path else "built-in default"),
        ("config hash", o.cfg.hash), ("seed", o.cfg.run.seed))))
    cached = sum(1 for _, _, hit, _ in timings.stages if hit)
    side = [name for name, _, hit, par in timings.stages if par and not hit]
    overlap = (f" {len(side)} stages ran side by side in worker processes, so their times "
               "overlap (the figures' time is part of the report's as well): the table's "
               "times add up to more than the wall time." if side else "")
    sec.paragraph(f"Wall time of the run until this page was written: "
                  f"{eng(timings.elapsed_s, 3)} s over {len(timings.stages)} stages ({cached} "
                  f"loaded from the cache); peak memory {eng(timings.peak_memory_mib, 4)} MiB."
                  f"{overlap} The final wall time (with writing results.json and moving the "
                  "files in place) is in manifest.json and results.json, written after this "
                  "page.")
    sec.table(Table("Stage timings (this run; cached stages show their load time)",
                    ("stage", "time [s]", "cached", "side by side"),
                    tuple((name, eng(s, 3), "yes" if hit else "no", "yes" if par else "no")
                          for name, s, hit, par in timings.stages)))
