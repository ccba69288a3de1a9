"""Progress output when not a terminal, and the forked map of independent stage pieces (#14)."""

from __future__ import annotations

import io
import re
from dataclasses import dataclass

import numpy as np
import pytest
from rich.console import Console

from hypergap.pipeline.runner import Runner, Verbosity
from hypergap.pipeline.store import StageStore
from hypergap.pipeline.workers import map_forked
from hypergap.records import Record

LINE = re.compile(r"^  (?P<step>[^:]+): (?P<done>\d+)/(?P<total>\d+) \(\d+\.\d s\)$")


@dataclass(frozen=True)
class Value(Record):
    x: float


def _runner(tmp_path, verbosity=Verbosity.NORMAL):
    buf = io.StringIO()
    console = Console(file=buf, force_terminal=False, width=100)
    return Runner(StageStore(tmp_path), verbosity=verbosity, console=console), buf


def _work(runner, n=8):
    def compute():
        with runner.multi_progress() as progress:
            for i in range(n + 1):
                progress("trials", i, n)
        return Value(1.0)
    return runner.stage("demo", {"n": n}, (), compute, Value)


def test_plain_lines_when_not_a_terminal(tmp_path):
    runner, buf = _runner(tmp_path)
    assert not runner.live
    _work(runner)
    lines = buf.getvalue().splitlines()
    assert lines[0] == "demo ..."
    assert re.fullmatch(r"  demo: \d+\.\d\d s", lines[-1])
    body = [LINE.match(s) for s in lines[1:-1]]
    assert all(body), lines
    # a line at the start, at each quarter and at the end: 0, 2, 4, 6, 8 of 8
    assert [int(m["done"]) for m in body] == [0, 2, 4, 6, 8]
    assert {m["step"] for m in body} == {"trials"} and {m["total"] for m in body} == {"8"}
    assert "" not in lines and "\x1b" not in buf.getvalue()  # no blank lines, no escapes


def test_cached_rerun_and_quiet_print_no_progress(tmp_path):
    runner, buf = _runner(tmp_path)
    _work(runner)
    again, buf2 = _runner(tmp_path)
    _work(again)
    assert buf2.getvalue() == ""  # a cache hit is reported at --verbose only
    quiet, buf3 = _runner(tmp_path / "q", Verbosity.QUIET)
    _work(quiet)
    assert buf3.getvalue() == ""


def _square_sum(k: int) -> float:
    rng = np.random.default_rng(k)  # seeded per item: the result cannot depend on the worker
    a = rng.standard_normal((30, 30))
    return float(np.trace(a @ a.T))


@pytest.mark.parametrize("workers", [1, 2, 3])
def test_forked_map_is_ordered_and_independent_of_workers(workers):
    seen = []
    got = map_forked(_square_sum, range(5), workers=workers,
                     progress=lambda d, n: seen.append((d, n)))
    expected = [_square_sum(k) for k in range(5)]
    # same code on the same inputs in another process: bit-identical
    assert np.array_equal(np.array(got), np.array(expected))
    assert seen[0] == (0, 5) and seen[-1] == (5, 5)


def _fails(k: int) -> int:
    if k == 2:
        raise ArithmeticError("item 2")
    return k


def test_forked_map_propagates_a_worker_exception():
    with pytest.raises(ArithmeticError, match="item 2"):
        map_forked(_fails, range(4), workers=2)
    with pytest.raises(ValueError, match="workers"):
        map_forked(_fails, range(4), workers=0)
