"""The one progress protocol of hypergap: ``progress(step, done, total)``.

Long computations (database evaluation, fits, boundary searches, ...) take an optional
callback of this shape and call it with a step name, the units done and the units in all.
Where it is shown is the caller's business: ``hypergap run``'s stage runner
(:meth:`hypergap.pipeline.runner.Runner.multi_progress`) draws rich progress bars with counts
and an ETA in a terminal and plain lines otherwise.  Numeric layers import only this module,
never rich.
"""

from __future__ import annotations

from typing import Protocol

__all__ = ["StageProgress", "no_progress"]


class StageProgress(Protocol):
    """``progress(step, done, total)``: ``done`` of ``total`` units of ``step`` finished."""

    def __call__(self, step: str, done: int, total: int) -> None:  # pragma: no cover
        ...


def no_progress(step: str, done: int, total: int) -> None:
    """A :class:`StageProgress` that shows nothing."""
