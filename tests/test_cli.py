"""The console script: --version and --help, exit statuses, the output folder's lock and write
checks."""

import json
import os
import subprocess
import sys
import textwrap

import pytest

import hypergap
from hypergap.cli import ExitStatus, main
from hypergap.validation import InputError, StageFailure


def test_version(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    assert hypergap.__version__ in out


def test_help_runs_as_module():
    proc = subprocess.run(
        [sys.executable, "-m", "hypergap", "--help"], capture_output=True, text=True, check=False
    )
    assert proc.returncode == 0
    assert "hypergap" in proc.stdout


# --- exit statuses, output folder lock, write failures (issue 12) -------------------------


def _env():
    env = dict(os.environ)
    src = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "src")
    env["PYTHONPATH"] = src + os.pathsep + env.get("PYTHONPATH", "")
    return env


def run_cli(args, cwd):
    return subprocess.run([sys.executable, "-m", "hypergap", *args], capture_output=True,
                          text=True, cwd=cwd, check=False, env=_env())


def test_exit_statuses_are_distinct_and_documented():
    assert [int(s) for s in ExitStatus] == [0, 1, 2, 3, 130]
    text = hypergap.cli.build_parser().format_help()
    for code in ("0 done", "1 unexpected", "2 bad", "3 a stage", "130"):
        assert code in " ".join(text.split())
    assert not issubclass(StageFailure, ValueError)


def _fake_command(monkeypatch, exc):
    """`hypergap geometry` whose handler raises ``exc`` (the CLI's dispatch is under test)."""
    from hypergap.cli import geometry

    def handler(args):
        raise exc

    monkeypatch.setattr(geometry, "handler", handler)


def test_stage_failure_exits_3_in_one_line(monkeypatch, tmp_path, capsys):
    from hypergap.guidance import AscentInfeasible
    from hypergap.robust import IllPosedError

    for exc in (AscentInfeasible("not enough thrust at Mach 7.2"),
                IllPosedError("P", "no stabilizing solution")):
        _fake_command(monkeypatch, exc)
        assert main(["geometry", "--out", str(tmp_path / "g")]) == ExitStatus.STAGE_FAILURE
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and "could not complete" in err[0] and str(exc) in err[0]


def test_bad_input_exits_2_and_a_bug_is_not_swallowed(monkeypatch, tmp_path, capsys):
    _fake_command(monkeypatch, InputError("wing.span", "wing.span = -1 m is outside [0, inf]"))
    assert main(["geometry", "--out", str(tmp_path / "g")]) == ExitStatus.USAGE
    assert "wing.span" in capsys.readouterr().err
    assert not (tmp_path / "g").exists()      # the refused command leaves no folder behind
    _fake_command(monkeypatch, ZeroDivisionError("a bug"))
    with pytest.raises(ZeroDivisionError):
        main(["geometry", "--out", str(tmp_path / "g")])


def _no_work(monkeypatch):
    """Make every command's handler fail the test if it is reached."""
    import importlib

    for name in hypergap.cli.COMMANDS:
        module = importlib.import_module(f"hypergap.cli.{name}")
        attr = "handler" if hasattr(module, "handler") else "_handle"
        monkeypatch.setattr(module, attr,
                            lambda args: pytest.fail("computation started before the check"))


@pytest.mark.parametrize("command", ["geometry", "surrogate", "run"])
def test_out_under_a_file_is_a_write_failure_before_any_work(tmp_path, monkeypatch, capsys,
                                                             command):
    (tmp_path / "file").write_text("x")
    _no_work(monkeypatch)
    for out, needle in ((tmp_path / "file" / "out", "Not a directory"),
                        (tmp_path / "file", "exists and is not a folder")):
        assert main([command, "--out", str(out)]) == ExitStatus.USAGE
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith("hypergap: error: cannot write")
        assert needle in err[0] and "cannot read" not in err[0]


def test_write_failure_from_the_console_script_has_no_traceback(tmp_path):
    (tmp_path / "file").write_text("x")
    proc = run_cli(["run", "--out", str(tmp_path / "file" / "out")], tmp_path)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert proc.stderr.startswith("hypergap: error: cannot write")


def test_second_process_on_the_same_out_is_refused(tmp_path, monkeypatch, capsys):
    # two processes: a holder in a child process, the refused commands in this one
    out = tmp_path / "out"
    holder = subprocess.Popen(
        [sys.executable, "-c", textwrap.dedent(f"""
            import sys
            from hypergap.fileio import output_folder
            with output_folder({str(out)!r}):
                print("locked", flush=True)
                sys.stdin.readline()
        """)], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, env=_env())
    try:
        assert holder.stdout.readline().strip() == "locked"
        with monkeypatch.context() as m:
            _no_work(m)
            for command in ("geometry", "surrogate", "run"):
                assert main([command, "--out", str(out)]) == ExitStatus.USAGE
                err = capsys.readouterr().err.strip().splitlines()
                assert len(err) == 1 and "another hypergap process" in err[0], err
        assert [p.name for p in out.iterdir()] == [".hypergap.lock"]   # nothing written
    finally:
        holder.communicate("\n", timeout=120)
    assert holder.returncode == 0
    # released: the same folder can be used again
    assert main(["geometry", "--out", str(out)]) == ExitStatus.OK


def test_geometry_outputs_are_strict_json_with_a_manifest(tmp_path):
    assert main(["geometry", "--out", str(tmp_path / "g")]) == 0
    g = tmp_path / "g"

    def strict(text):
        return json.loads(text, parse_constant=lambda c: pytest.fail(f"{c} in JSON"))

    summary = strict((g / "summary.json").read_text())
    manifest = strict((g / "manifest.json").read_text())
    assert summary["quadrature"]["wetted_area"] > 0
    assert set(manifest["files"]) == {"vehicle.stl", "vehicle.vtu", "three_view.png",
                                      "isometric.png", "summary.json"}
    assert not (g / ".staging").exists()


def test_degenerate_summary_is_refused_naming_the_key():
    from hypergap.cli.geometry import check_summary_finite

    with pytest.raises(InputError, match="quadrature.wetted_area") as err:
        check_summary_finite({"volume": 1.0, "quadrature": {"wetted_area": float("nan")}})
    assert err.value.field == "quadrature.wetted_area"
    check_summary_finite({"volume": 1.0, "n_faces": 10, "name": "x", "cg": [1.0, 0.0, 0.0]})
