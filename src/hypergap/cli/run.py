"""``hypergap run [CONFIG] --out DIR``: the whole chain with a report."""

from __future__ import annotations

import argparse
import sys

from hypergap.cli import ExitStatus
from hypergap.cli.common import add_out, add_verbosity, verbosity
from hypergap.config import load_run_config
from hypergap.pipeline.requirements import Requirement
from hypergap.pipeline.run import run_pipeline
from hypergap.pipeline.runner import Verbosity


def register(sub) -> None:
    """Add the ``run`` subcommand."""
    p = sub.add_parser(
        "run",
        help="run every stage on the default vehicle (or CONFIG) and write the report",
        description="geometry -> full model -> database -> surrogate -> trim envelope -> LPV "
        "grid -> ascent plan -> controller -> closed-loop ascent -> robustness maps, cached "
        "by content hash in DIR/.cache; writes DIR/report.html, results.json, tables, "
        "figures, the mesh, the model file and a manifest.  Exit status 3 when a stage could not "
        "complete (the outputs are still written; see 'failures' in results.json).",
    )
    p.add_argument("config", nargs="?", default=None,
                   help="run configuration TOML (default: the built-in default run)")
    add_out(p, "run")
    p.add_argument("--model", default=None, metavar="FILE",
                   help="run on this coefficient model file (docs/model-file.md) instead of "
                        "the vehicle's surrogate: the geometry and surrogate stages are "
                        "skipped (the [run] model key; relative to the working directory)")
    add_verbosity(p)
    p.set_defaults(handler=_handle)


def _handle(args: argparse.Namespace) -> int:
    cfg = load_run_config(args.config, overrides={"run.model": args.model})
    level = verbosity(args)
    summary = run_pipeline(cfg, args.out, verbosity=level)
    if level > Verbosity.QUIET:
        print_requirements(summary.results.get("requirements", ()))
    if summary.ok:
        return ExitStatus.OK
    for f in summary.failures:
        print(f"hypergap: {f['stage']} could not complete: {f['reason']}", file=sys.stderr)
    return ExitStatus.STAGE_FAILURE


def print_requirements(reqs, file=None) -> None:
    """CLI summary of the targets and requirements: counts, then each one not met."""
    reqs = [Requirement.from_dict(r) for r in reqs]
    if not reqs:
        return
    met = sum(1 for r in reqs if r.met is True)
    print(f"requirements: {met} of {len(reqs)} met", file=file)
    for r in reqs:
        if r.met is not True:
            value = "n/a" if r.value is None else f"{r.value:.6g}"
            unit = f" {r.unit}" if r.unit else ""
            print(f"  {r.status}: {r.name} = {value}{unit} (required {r.op} {r.required:g}{unit})",
                  file=file)
