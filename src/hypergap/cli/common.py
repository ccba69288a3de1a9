"""Pieces every subcommand shares: the ``--out`` rule, the verbosity flags and the stage cache.

One rule for ``--out`` (docs/cli.md): every subcommand writes into one folder, ``--out DIR``,
optional everywhere, with the default ``hypergap-out/COMMAND`` (``hypergap-out/run``,
``hypergap-out/geometry``, ...), so two subcommands run without ``--out`` never write into the
same folder.  The folder is created if missing and locked while the command runs
(:func:`hypergap.fileio.output_folder`).
"""

from __future__ import annotations

import argparse
import contextlib
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING

from hypergap.config import SECTIONS, RunConfig
from hypergap.options import Kind, Option, add_flag
from hypergap.pipeline.runner import Runner, Verbosity
from hypergap.pipeline.store import StageStore

if TYPE_CHECKING:
    from hypergap.pipeline.surrogate_stage import SurrogateStage

__all__ = ["OUT_ROOT", "add_cache_flags", "add_out", "add_verbosity", "config_option",
           "out_option", "stage_runner", "surrogate_of", "verbosity"]

#: Parent of the default output folders: ``--out`` defaults to ``OUT_ROOT/COMMAND``.
OUT_ROOT = "hypergap-out"


def out_option(command: str) -> Option:
    """The declaration of ``--out`` for ``command`` (default ``hypergap-out/COMMAND``)."""
    return Option("out", Kind.STR, f"{OUT_ROOT}/{command}",
                  doc="output folder, created if missing and locked while the command runs")


def config_option(dotted: str) -> Option:
    """The declaration of the run-configuration key ``section.key`` (a flag overriding it
    shares it: :func:`hypergap.options.add_flag`)."""
    section, key = dotted.split(".")
    return next(o for o in SECTIONS[section] if o.key == key)


def add_out(parser: argparse.ArgumentParser, command: str) -> None:
    """Add ``--out DIR`` with the one rule of every subcommand (:func:`out_option`)."""
    add_flag(parser, "--out", out_option(command), dotted=None, metavar="DIR")


def add_verbosity(parser: argparse.ArgumentParser) -> None:
    """Add ``--quiet`` and ``--verbose`` (mutually exclusive)."""
    g = parser.add_mutually_exclusive_group()
    g.add_argument("--quiet", action="store_true", help="print errors only")
    g.add_argument("--verbose", action="store_true",
                   help="also print every step with its time, the steps taken from the cache "
                        "included")


def verbosity(args: argparse.Namespace) -> int:
    """The :class:`~hypergap.pipeline.runner.Verbosity` of ``--quiet`` / ``--verbose``."""
    if getattr(args, "quiet", False):
        return Verbosity.QUIET
    return Verbosity.VERBOSE if getattr(args, "verbose", False) else Verbosity.NORMAL


def add_cache_flags(parser: argparse.ArgumentParser) -> None:
    """Add ``--cache DIR`` and ``--no-cache`` (the stage cache of ``hypergap run``)."""
    parser.add_argument("--cache", default=None, metavar="DIR",
                        help="stage and database cache folder (default: OUT/.cache, as hypergap "
                             "run; give RUN/.cache to reuse the stages of 'hypergap run --out "
                             "RUN')")
    parser.add_argument("--no-cache", action="store_true",
                        help="neither read nor keep a cache (a temporary one is used and "
                             "removed)")


@contextlib.contextmanager
def stage_runner(args: argparse.Namespace, out: Path) -> Iterator[tuple[Runner, Path]]:
    """A stage runner on the cache folder of ``--cache`` / ``--no-cache`` (default OUT/.cache).

    Yields ``(runner, cache)``; a ``--no-cache`` folder is removed on exit.
    """
    with tempfile.TemporaryDirectory() as tmp:
        cache = (Path(tmp) if getattr(args, "no_cache", False)
                 else Path(args.cache) if getattr(args, "cache", None) else out / ".cache")
        yield Runner(StageStore(cache / "stages"), verbosity=verbosity(args)), cache


def surrogate_of(runner: Runner, cfg: RunConfig, cache: Path) -> SurrogateStage:
    """The pipeline's geometry, full-model and surrogate stages on ``cfg``'s vehicle.

    The same stages and cache keys as ``hypergap run`` (:mod:`hypergap.pipeline.surrogate_stage`),
    so a run's cache folder given as ``cache`` is reused.
    """
    from hypergap.pipeline.chain import vehicle_and_full_model  # the stages: loaded when used
    from hypergap.pipeline.surrogate_stage import run_surrogate_stage

    _, full = vehicle_and_full_model(runner, cfg)
    return run_surrogate_stage(runner, cfg, full, cache)[1]
