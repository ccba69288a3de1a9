"""Command-line interface: one subcommand per pipeline stage.

Each subcommand lives in its own module of this package and exposes ``register(subparsers)``,
which adds its parser and sets ``handler`` to a function ``(args) -> int``.

Exit statuses (:class:`ExitStatus`, documented in ``docs/results.md`` and ``--help``):

- 0: done;
- 1: an unexpected error, i.e. a bug: Python's traceback is printed (please report it);
- 2: bad input or an output that cannot be written (:class:`~hypergap.validation.InputError`,
  :class:`~hypergap.validation.OutputError`, a missing or unreadable file, ``--out`` in use by
  another hypergap process): one line on stderr, nothing computed;
- 3: a stage could not complete on valid input (:class:`~hypergap.validation.StageFailure`:
  an infeasible ascent, no trim at a design point, an ill-posed robust-control problem).
  ``hypergap run`` still writes its outputs, with the failed stages listed under ``failures``
  in ``results.json`` and in the report, when the failed stage is one later stages can do
  without; otherwise one line on stderr and no outputs;
- 130: interrupted (Ctrl-C); completed stages are cached.

Every command that writes into ``--out`` holds an exclusive lock on that folder
(:func:`hypergap.fileio.output_folder`) from before any computation to the end.
"""

from __future__ import annotations

import argparse
import contextlib
import enum
import importlib
import sys
import warnings

from hypergap import __version__
from hypergap.fileio import output_folder
from hypergap.validation import InputError, StageFailure

#: Subcommand modules, in the order they appear in ``--help``.
COMMANDS: tuple[str, ...] = ("geometry", "aero", "surrogate", "export", "run", "study")


class ExitStatus(enum.IntEnum):
    """Exit statuses of the ``hypergap`` command (the module docstring says when)."""

    OK = 0
    BUG = 1
    USAGE = 2
    STAGE_FAILURE = 3
    INTERRUPTED = 130


EXIT_OK = ExitStatus.OK
EXIT_FAILURE = ExitStatus.BUG
EXIT_USAGE = ExitStatus.USAGE
EXIT_STAGE_FAILURE = ExitStatus.STAGE_FAILURE

EPILOG = """exit status: 0 done; 1 unexpected error (a bug, traceback printed); 2 bad input or an
output that cannot be written (one line, nothing computed); 3 a stage could not complete
on valid input (run: outputs written, failures listed in results.json and the report);
130 interrupted."""


def build_parser() -> argparse.ArgumentParser:
    """Build the top-level parser with every registered subcommand."""
    parser = argparse.ArgumentParser(
        prog="hypergap",
        description=(
            "From a parametric air-breathing hypersonic vehicle to a gap-metric robustness "
            "map of its ascent flight control (Liu et al., Appl. Sci. 2023, 13, 5189)."
        ),
        epilog=EPILOG,
    )
    parser.add_argument("--version", action="version", version=f"hypergap {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        module = importlib.import_module(f"hypergap.cli.{name}")
        module.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``hypergap`` console script; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    handler = getattr(args, "handler", None)
    if handler is None:
        parser.print_help()
        return EXIT_OK
    try:
        with warnings.catch_warnings():
            warnings.showwarning = _show_warning
            out = getattr(args, "out", None)
            with output_folder(out) if out is not None else contextlib.nullcontext():
                return int(handler(args) or EXIT_OK)
    except InputError as exc:
        print(f"hypergap: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except StageFailure as exc:
        stage = getattr(exc, "stage", None)
        where = f"{stage} " if stage else ""
        print(f"hypergap: {where}could not complete: {exc}", file=sys.stderr)
        return EXIT_STAGE_FAILURE
    except (FileNotFoundError, IsADirectoryError, PermissionError) as exc:
        # writes raise OutputError ("cannot write"); what is left here is a file being read
        name = getattr(exc, "filename", None) or ""
        print(f"hypergap: error: cannot read {name}: {exc.strerror or exc}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("hypergap: interrupted; completed stages are cached", file=sys.stderr)
        return ExitStatus.INTERRUPTED


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    print(f"hypergap: warning: {message}", file=sys.stderr)


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
