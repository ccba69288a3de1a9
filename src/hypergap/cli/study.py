"""``hypergap study STUDY.toml --out DIR [--workers N | --scheduler ADDRESS]``."""

from __future__ import annotations

import argparse
import sys

from hypergap.cli.common import add_out


def register(sub) -> None:
    """Add the ``study`` subcommand."""
    p = sub.add_parser(
        "study",
        help="trade study over vehicle parameters (lhs, grid, sobol, morris) on Dask",
        description="Evaluate many variants of the vehicle (geometry -> full model -> trim -> "
        "LQI -> NCSM, gap-margin boundaries, ...) on a Dask cluster; writes DIR/study.parquet, "
        "study.csv, study.json, study.html and DIR/samples (resumable). See docs/study.md.",
    )
    p.add_argument("study", help="study TOML file")
    add_out(p, "study")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--workers", type=int, default=None,
                   help="local cluster size (default: one single-threaded worker per core)")
    g.add_argument("--scheduler", default=None,
                   help="address of an existing Dask scheduler, e.g. tcp://host:8786")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(handler=_handle)


def _handle(args: argparse.Namespace) -> int:
    from rich.console import Console

    from hypergap.pipeline.runner import Verbosity, progress_display
    from hypergap.study import load_study_config, run_study  # dask: only when it runs

    study = load_study_config(args.study)
    console = Console(stderr=True, quiet=args.quiet)
    shown = []
    try:
        with progress_display(console, Verbosity.QUIET if args.quiet else Verbosity.NORMAL
                              ) as show:
            def progress(done: int, total: int, dashboard: str) -> None:
                if dashboard and not shown:
                    console.print(f"Dask dashboard: {dashboard}")
                    shown.append(dashboard)
                show("samples", done, total)

            res = run_study(study, args.out, workers=args.workers, scheduler=args.scheduler,
                            progress=progress)
    except KeyboardInterrupt:
        print(f"hypergap: interrupted; finished samples are kept in {args.out}/samples; "
              "rerun the same command to resume", file=sys.stderr)
        return 130
    c = res.summary["status_counts"]
    console.print(f"{len(res.rows)} samples ({res.computed} computed now): "
                  + ", ".join(f"{v} {k}" for k, v in c.items())
                  + f"; wrote {res.out / 'study.html'}")
    # failed samples are a result of the study; an 'error' row (a bug or a lost task) is not
    return 1 if c.get("error", 0) else 0
