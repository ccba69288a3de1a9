"""Conventions shared by every subcommand (issue #14, CLI): one ``--out`` rule, plain help
texts that fit 80 columns, ``--verbose`` on a cached run, tables within 80 columns, and
subcommands that run the pipeline's own stages (issue #13)."""

from __future__ import annotations

import io
import math
import re
from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from rich.console import Console

import hypergap
from hypergap.cli import ExitStatus, main
from hypergap.cli.common import OUT_ROOT
from hypergap.pipeline.runner import Runner, Verbosity
from hypergap.pipeline.store import StageStore
from hypergap.records import Record
from hypergap.surrogate.build import TableRow
from hypergap.validation import InputError, StageFailure

#: Minimal positional arguments of each subcommand (parsing only: nothing is read or run).
POSITIONALS = {"geometry": [], "aero": ["mesh.stl"], "surrogate": [], "export": ["jsbsim"],
               "run": [], "study": ["study.toml"]}

#: reStructuredText markup that must not reach a terminal: ``literal``, :role:`target`,
#: |substitution|, and a trailing :: literal-block marker.
RST = re.compile(r"``|:[a-z]+:`|\|[A-Za-z_]+\||::\s*$", re.M)


def _help(capsys, argv) -> str:
    with pytest.raises(SystemExit) as exc:
        main([*argv, "--help"])
    assert exc.value.code == 0
    return capsys.readouterr().out


def test_positionals_cover_every_subcommand():
    assert set(POSITIONALS) == set(hypergap.cli.COMMANDS)


def test_the_markup_pattern_finds_markup():
    # the checker itself: each kind of markup it is meant to find is found
    for text in ("see ``model.toml``", "(:mod:`hypergap.pipeline`)", "|version|", "Example::"):
        assert RST.search(text), text
    assert not RST.search("writes DIR/report.html (default hypergap-out/run): R^2, 99.9 %")


@pytest.mark.parametrize("command", [None, *POSITIONALS])
def test_help_is_plain_text_within_80_columns(capsys, monkeypatch, command):
    monkeypatch.setenv("COLUMNS", "80")
    text = _help(capsys, [] if command is None else [command])
    assert not RST.search(text), RST.search(text).group(0)
    wide = [line for line in text.splitlines() if len(line) > 80]
    assert not wide, wide


@pytest.mark.parametrize("command", list(POSITIONALS))
def test_one_out_rule_for_every_subcommand(capsys, monkeypatch, command):
    parser = hypergap.cli.build_parser()
    args = parser.parse_args([command, *POSITIONALS[command]])
    assert args.out == f"{OUT_ROOT}/{command}"
    assert parser.parse_args([command, *POSITIONALS[command], "--out", "x"]).out == "x"
    monkeypatch.setenv("COLUMNS", "200")  # one line per option: the default is on its line
    text = _help(capsys, [command])
    line = next(x for x in text.splitlines() if x.strip().startswith("--out DIR"))
    assert f"(default {OUT_ROOT}/{command})" in line


# --- tables fit 80 columns ---------------------------------------------------------------

def _rows():
    """Table 1 rows with the widest values each column can print."""
    rows = []
    for name in ("CL", "CD", "Cm", "CT"):
        for structure in ("selected", "paper Eq. 20"):
            rows.append(TableRow(coefficient=name, structure=structure, n_terms=200,
                                 vaf=-123.456789, rmse=1.23456e-05, msr=-1.2345e-10,
                                 r2=-0.123456, bias=-1.2345e-06, n_validation=50000,
                                 target_met=False))
    return tuple(rows)


def test_surrogate_table_fits_80_columns_without_cutting_a_cell(monkeypatch, capsys, tmp_path):
    from hypergap.cli.surrogate import _print_summary

    result = SimpleNamespace(table=_rows(), n_failed_training=0, n_failed_validation=0)
    monkeypatch.setenv("COLUMNS", "80")        # not a terminal: rich takes COLUMNS
    _print_summary(result, tmp_path, 1.0)
    text = capsys.readouterr().out
    lines = text.splitlines()
    assert max(len(line) for line in lines) <= 80
    for cell in ("paper Eq. 20", "-123.457", "1.23e-05", "-1.23e-10", "-0.12346", "-1.2e-06",
                 "VAF [%]"):
        assert cell in text, cell            # whole: no wrap, no ellipsis
    assert "…" not in text
    # and at an explicit rich width of 80
    buf = io.StringIO()
    _print_summary(result, tmp_path, 1.0, console=Console(file=buf, width=80))
    assert max(len(line) for line in buf.getvalue().splitlines()) <= 80


# --- --verbose on a cached run ------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class _Value(Record):
    x: np.ndarray


def _runner(tmp_path, level):
    buf = io.StringIO()
    return Runner(StageStore(tmp_path), verbosity=level,
                  console=Console(file=buf, width=80)), buf


def test_verbose_prints_every_step_of_a_cached_run(tmp_path):
    compute = lambda: _Value(np.arange(3.0))  # noqa: E731
    first, _ = _runner(tmp_path, Verbosity.NORMAL)
    first.stage("stage a", {"k": 1}, (), compute, _Value)
    for level, shown in ((Verbosity.VERBOSE, True), (Verbosity.NORMAL, False)):
        runner, buf = _runner(tmp_path, level)
        _, value = runner.stage("stage a", {"k": 1}, (), compute, _Value)
        runner.timed("step b", lambda: None)
        assert [r.cached for r in runner.records] == [True, False]
        np.testing.assert_array_equal(value.x, [0.0, 1.0, 2.0])
        text = buf.getvalue()
        assert ("stage a: cached" in text) is shown
        assert (re.search(r"step b: \d+\.\d\d s", text) is not None) is shown


def test_quiet_and_verbose_exclude_each_other(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["run", "--quiet", "--verbose"])
    assert exc.value.code == ExitStatus.USAGE
    assert "not allowed with" in capsys.readouterr().err


# --- subcommands run the pipeline's stages ------------------------------------------------

def test_geometry_runs_the_pipelines_geometry_stage(monkeypatch, tmp_path, capsys):
    import hypergap.pipeline.chain as run

    def failing(config):
        raise StageFailure("no closed surface")

    # the pipeline's geometry stage tags its failure with its name: the subcommand reports it
    monkeypatch.setattr(run, "build_vehicle", failing)
    assert main(["geometry", "--out", str(tmp_path / "g")]) == ExitStatus.STAGE_FAILURE
    err = capsys.readouterr().err.strip()
    assert err == "hypergap: geometry could not complete: no closed surface"


def test_geometry_verbose_prints_the_stage_time(tmp_path, capsys):
    assert main(["geometry", "--out", str(tmp_path / "g"), "--verbose"]) == 0
    captured = capsys.readouterr()
    assert re.search(r"^  geometry: \d+\.\d\d s$", captured.err, re.M)
    assert "hypergap geometry:" in captured.out
    assert main(["geometry", "--out", str(tmp_path / "g"), "--quiet"]) == 0
    assert capsys.readouterr().out == ""


# --- export's trim flags share the [export] keys' declarations (hypothesis) ----------------

_MACH = st.floats(allow_nan=True, allow_infinity=True, width=64)
_ALT = st.floats(allow_nan=True, allow_infinity=True, width=64)


@settings(max_examples=40, deadline=None, database=None)
@given(mach=_MACH, altitude_km=_ALT)
def test_export_trim_flags_are_the_config_keys(mach, altitude_km):
    from hypergap.cli.export import _overrides
    from hypergap.config import load_run_config

    args = hypergap.cli.build_parser().parse_args(
        ["export", "jsbsim", f"--mach={mach!r}", f"--altitude-km={altitude_km!r}"])
    ok_mach = math.isfinite(mach) and 1.5 <= mach <= 25.0     # [export] mach range
    ok_alt = math.isfinite(altitude_km) and 0.0 <= altitude_km <= 80.0
    if ok_mach and ok_alt:
        cfg = load_run_config(None, overrides=_overrides(args))
        # the km -> m scaling and back: exact to a rounding of the product
        assert cfg.export.mach == mach
        assert cfg.export.altitude == pytest.approx(altitude_km * 1e3, rel=1e-15, abs=1e-12)
    else:
        flag = "--mach" if not ok_mach else "--altitude-km"
        with pytest.raises(InputError) as exc:
            load_run_config(None, overrides=_overrides(args))
        assert exc.value.field == flag and flag in str(exc.value)
