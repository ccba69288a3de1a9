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
    stages : tuple of (str, float, bool)
        (stage name, wall time [s], loaded from the cache) in run order.
    peak_memory_mib : float
        Peak resident memory of the process so far [MiB].
    """

    stages: tuple[tuple[str, float, bool], ...]
    peak_memory_mib: float

    @classmethod
    def from_runner(cls, runner, peak_memory_mib: float, report_s: float = 0.0) -> RunTimings:
        """From a :class:`~hypergap.pipeline.runner.Runner`'s stage records, plus the
        report stage's time so far (``report_s`` [s]: mesh, tables and figures)."""
        stages = tuple((r.name, float(r.seconds), bool(r.cached)) for r in runner.records)
        return cls(stages + (("report (until this page)", float(report_s), False),),
                   float(peak_memory_mib))

    @property
    def total_s(self) -> float:
        """Sum of the stage times until this page [s]."""
        return float(sum(s for _, s, _ in self.stages))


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
    cached = sum(1 for _, _, hit in timings.stages if hit)
    sec.paragraph(f"Total time of the run until this page was written: "
                  f"{eng(timings.total_s, 3)} s over {len(timings.stages)} stages ({cached} "
                  f"loaded from the cache); peak memory {eng(timings.peak_memory_mib, 4)} MiB. "
                  "The final wall time (with writing results.json and moving the files in "
                  "place) is in manifest.json and results.json, written after this page.")
    sec.table(Table("Stage timings (this run; cached stages show their load time)",
                    ("stage", "time [s]", "cached"),
                    tuple((name, eng(s, 3), "yes" if hit else "no")
                          for name, s, hit in timings.stages)))
