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
from hypergap.records import Record
from hypergap.workers import map_forked

LINE = re.compile(r"^  (?P<step>.+): (?P<done>\d+)/(?P<total>\d+) \(\d+\.\d s\)$")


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


@pytest.fixture(scope="module")
def toy_ascent():
    """The analytic toy vehicle (tests/guidance/toy_vehicle.py), a short constant-q ascent on
    it and the default run's ascent-start controller there."""
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).parents[1] / "guidance"))
    from toy_vehicle import toy_model

    from hypergap.config import load_run_config
    from hypergap.guidance import ConstantDynamicPressurePhase, CruisePhase, plan_ascent
    from hypergap.pipeline import stages

    model = toy_model()
    cfg = load_run_config(None, overrides={"control.schedule_points": 8})
    plan = plan_ascent(model, (ConstantDynamicPressurePhase(95e3, 6.5, 6.6), CruisePhase(5.0)))
    design = stages.design_controller(
        model, cfg, "ascent start", float(plan.velocity[0]), float(plan.altitude[0]),
        guess=(plan.alpha[0], plan.delta_e[0], plan.phi[0]))
    return model, cfg, plan, design


def _progress_lines(text: str, stage: str) -> dict[str, list[tuple[int, int]]]:
    """The plain progress lines of one computed stage, by step: [(done, total), ...]."""
    lines = text.splitlines()
    assert lines[0] == f"{stage} ..." and re.fullmatch(rf"  {stage}: \d+\.\d\d s", lines[-1])
    assert "" not in lines and "\x1b" not in text  # no blank lines, no escape codes
    steps: dict[str, list[tuple[int, int]]] = {}
    for line in lines[1:-1]:
        m = LINE.match(line)
        assert m, line
        steps.setdefault(m["step"], []).append((int(m["done"]), int(m["total"])))
    return steps


def _assert_counts_rise_to_total(counts):
    done = [d for d, _ in counts]
    assert len({t for _, t in counts}) == 1 and done == sorted(done)
    assert done[0] == 0 and done[-1] == counts[0][1]


def test_closed_loop_ascent_and_scheduled_control_print_plain_progress(tmp_path, toy_ascent):
    from hypergap.pipeline.ascent_robustness import schedule_stage
    from hypergap.pipeline.chain import _simulation_job

    model, cfg, plan, design = toy_ascent
    runner, buf = _runner(tmp_path)
    runner.run_job(_simulation_job(cfg, model, plan, design, "upstream"))
    steps = _progress_lines(buf.getvalue(), "closed-loop ascent")
    assert list(steps) == ["closed-loop ascent: flight time [s]"]
    counts = steps["closed-loop ascent: flight time [s]"]
    _assert_counts_rise_to_total(counts)
    assert counts[0][1] == int(np.ceil(plan.duration))  # whole seconds of the plan's flight
    assert len(counts) == 5  # start, the three quarters, end

    runner, buf = _runner(tmp_path)
    schedule_stage(runner, cfg, model, plan, "upstream")
    steps = _progress_lines(buf.getvalue(), "scheduled control")
    assert list(steps) == ["scheduled control: ascent samples covered",
                           "scheduled control: flight time [s]"]
    for counts in steps.values():
        _assert_counts_rise_to_total(counts)
    assert steps["scheduled control: ascent samples covered"][0][1] == 8


def test_dumb_terminal_gets_plain_lines(tmp_path, monkeypatch):
    # rich cannot redraw a line on TERM=dumb: a live display there would leave one blank line
    # per stage (the stray line after "surrogate ..." of issue 14), so progress is plain lines
    monkeypatch.setenv("TERM", "dumb")
    buf = io.StringIO()
    runner = Runner(StageStore(tmp_path), console=Console(file=buf, force_terminal=True,
                                                          width=100))
    assert runner.console.is_terminal and not runner.live
    _work(runner)
    lines = buf.getvalue().splitlines()
    assert "" not in lines and all(LINE.match(s) for s in lines[1:-1]), lines


def _counted(k: int, progress) -> tuple[int, int]:
    for i in range(k + 1):
        progress(f"item {k}", i, k)
    import os
    return k * k, os.getpid()


@pytest.mark.parametrize("workers", [1, 2])
def test_reporting_map_forwards_each_items_counts_and_keeps_the_order(workers):
    from hypergap.workers import map_forked_reporting

    seen, finished = [], []
    got = map_forked_reporting(_counted, [3, 1, 4], progress=lambda *c: seen.append(c),
                               workers=workers, order=[2, 0, 1],
                               on_result=lambda i, r: finished.append(i))
    assert [v for v, _ in got] == [9, 1, 16]  # in the items' order, whatever the order given
    assert sorted(finished) == [0, 1, 2]
    for k in (3, 1, 4):  # every item's start and end arrive (throttling keeps both)
        counts = [(d, t) for s, d, t in seen if s == f"item {k}"]
        assert counts[0] == (0, k) and counts[-1] == (k, k)
        assert [d for d, _ in counts] == sorted(d for d, _ in counts)
    if workers == 2:
        import os
        assert all(pid != os.getpid() for _, pid in got)
    with pytest.raises(ValueError, match="permutation"):
        map_forked_reporting(_counted, [1, 2], progress=lambda *c: None, order=[0, 0])


def _nested(k: int, progress):
    import os
    return os.getpid(), map_forked(lambda x: os.getpid(), [0, 1, 2], workers=2)


def test_a_map_inside_a_worker_runs_in_that_worker():
    # the workers already occupy the cores: a nested map does not fork grandchildren
    from hypergap.workers import map_forked_reporting

    for pid, inner in map_forked_reporting(_nested, [0, 1], progress=lambda *c: None,
                                           workers=2):
        assert inner == [pid] * 3


def _job(name, value=None, fail=None, cost=1.0, slow=0.0):
    from hypergap.pipeline.runner import StageJob
    from hypergap.validation import StageFailure

    def compute(progress):
        progress(f"{name}: steps", 0, 2)
        if fail == "stage":
            raise StageFailure(f"{name} cannot complete")
        if fail == "bug":
            raise ZeroDivisionError(name)
        import time
        time.sleep(slow)
        progress(f"{name}: steps", 2, 2)
        return Value(value)

    return StageJob(name, {"v": value}, ("up",), compute, Value, cost=cost)


def test_side_by_side_jobs_store_record_and_carry_stage_failures(tmp_path):
    from hypergap.validation import StageFailure

    runner, buf = _runner(tmp_path)
    jobs = [_job("a", 1.0), _job("b", 2.0, cost=5.0), _job("c", fail="stage")]
    out = runner.run_jobs(jobs)
    assert [o.x for o in out[:2]] == [1.0, 2.0] and isinstance(out[2], StageFailure)
    assert {r.name for r in runner.records} == {"a", "b"}  # a failed stage has no record
    assert all(not r.cached and r.seconds >= 0 for r in runner.records)
    assert all(r.side_by_side for r in runner.records)  # their times overlap (the report says)
    from hypergap.pipeline.report_page import RunTimings

    timings = RunTimings.from_runner(runner, 1.0)
    assert [st[3] for st in timings.stages] == [True, True, False]  # + the report's own row
    assert 0.0 < timings.elapsed_s and timings.total_s >= sum(r.seconds for r in runner.records)
    text = buf.getvalue()
    assert "a: steps: 2/2" in text and "b: steps: 2/2" in text  # the workers' counts, here
    again, _ = _runner(tmp_path)
    out2 = again.run_jobs(jobs[:2])  # both stored: loaded, nothing computed
    assert [o.x for o in out2] == [1.0, 2.0] and all(r.cached for r in again.records)
    assert not any(r.side_by_side for r in again.records)


def test_side_by_side_jobs_propagate_a_bug_and_keep_the_finished_ones(tmp_path):
    runner, _ = _runner(tmp_path)
    # the bug raises at once; "a" (started first, slower) still finishes and is stored
    jobs = [_job("a", 1.0, cost=9.0, slow=0.5), _job("bug", fail="bug")]
    with pytest.raises(ZeroDivisionError):
        runner.run_jobs(jobs)
    again, _ = _runner(tmp_path)
    assert again.cached("a", {"v": 1.0}, ("up",), Value)


def _ill_posed(k: int, progress):
    from hypergap.robust._ss import IllPosedError

    raise IllPosedError(f"plant {k}", "no stabilizing Riccati solution")


def test_stage_failures_of_every_kind_come_back_from_a_worker():
    # a StageFailure travels back from a worker as a value (Runner.run_jobs): every subclass
    # must unpickle whatever its constructor (IllPosedError(field, message) did not: the pool
    # broke with a traceback instead of the failure being recorded)
    import pickle

    from hypergap.guidance.plan import AscentInfeasible
    from hypergap.robust._ss import IllPosedError
    from hypergap.validation import StageFailure, TrimInfeasible
    from hypergap.workers import map_forked_reporting

    for exc in (StageFailure("a", field="x"), TrimInfeasible("b", field="y"),
                IllPosedError("P", "no solution"), AscentInfeasible("c")):
        exc.stage = "stage"
        back = pickle.loads(pickle.dumps(exc))
        assert type(back) is type(exc) and str(back) == str(exc)
        assert (back.field, back.reason, back.stage) == (exc.field, exc.reason, "stage")
    with pytest.raises(IllPosedError, match="no stabilizing") as info:
        map_forked_reporting(_ill_posed, [0, 1], progress=lambda *c: None, workers=2)
    assert info.value.field in ("plant 0", "plant 1")


def _raise_or_mark(k: int, progress):
    import os
    import time

    if k == 0:
        raise ArithmeticError("item 0")
    time.sleep(0.3)
    open(os.path.join(os.environ["HYPERGAP_TEST_MARKS"], str(k)), "w").close()
    return k


def test_an_error_starts_no_further_item(tmp_path, monkeypatch):
    # items are handed out at most `workers` at a time: once one raises, the queued ones are
    # not run (the running one finishes), and the error is raised
    from hypergap.workers import map_forked_reporting

    monkeypatch.setenv("HYPERGAP_TEST_MARKS", str(tmp_path))
    with pytest.raises(ArithmeticError, match="item 0"):
        map_forked_reporting(_raise_or_mark, list(range(6)), progress=lambda *c: None,
                             workers=2)
    ran = sorted(int(p.name) for p in tmp_path.iterdir())
    assert ran == [1]  # item 1 was running beside item 0; items 2-5 never started
