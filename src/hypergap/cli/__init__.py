"""Command-line interface: one subcommand per pipeline stage.

Each subcommand lives in its own module of this package and exposes ``register(subparsers)``,
which adds its parser and sets ``handler`` to a function ``(args) -> int``.  Bad input
(:class:`hypergap.validation.InputError`, a missing or unreadable file) ends with exit status 2
and a one-line message, never a traceback.
"""

from __future__ import annotations

import os

# hypergap's linear algebra is on small matrices (5-state plants, 10x10 Hamiltonians), where a
# multi-threaded BLAS spends more time waking threads than computing (measured: a 5x5 LU solve
# 4 ms with threads on a busy 2-core machine, microseconds without).  Set before numpy loads;
# an explicit setting in the environment wins.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse  # noqa: E402
import importlib  # noqa: E402
import sys  # noqa: E402

from hypergap import __version__  # noqa: E402
from hypergap.validation import InputError  # noqa: E402

#: Subcommand modules, in the order they appear in ``--help``.
COMMANDS: tuple[str, ...] = ("geometry", "aero", "surrogate", "export", "run")

EXIT_OK = 0
EXIT_FAILURE = 1
EXIT_USAGE = 2


def build_parser() -> argparse.ArgumentParser:
    """Build the top-level parser with every registered subcommand."""
    parser = argparse.ArgumentParser(
        prog="hypergap",
        description=(
            "From a parametric air-breathing hypersonic vehicle to a gap-metric robustness "
            "map of its ascent flight control (Liu et al., Appl. Sci. 2023, 13, 5189)."
        ),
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
        return int(handler(args) or EXIT_OK)
    except InputError as exc:
        print(f"hypergap: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except (FileNotFoundError, IsADirectoryError, PermissionError) as exc:
        name = getattr(exc, "filename", None) or ""
        print(f"hypergap: error: cannot read {name}: {exc.strerror or exc}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("hypergap: interrupted; completed stages are cached", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
