"""The Dask engine: a 2-worker study, a worker killed mid-study, an interrupted and resumed
study, the folder lock, the outputs and the CLI edge.  A metric subset (mass and volume) keeps
each sample at a fraction of a second; the engine's behaviour does not depend on the metric."""

from __future__ import annotations

import json
import os
import signal

import pyarrow.csv as pacsv
import pyarrow.parquet as pq
import pytest
from filelock import FileLock

from hypergap.cli import main
from hypergap.config import load_run_config
from hypergap.fileio import LOCK_NAME
from hypergap.geometry import load_vehicle_config
from hypergap.study import run_study
from hypergap.study.config import parse_study_config
from hypergap.validation import InputError, OutputError

STUDY = """
[study]
method = "lhs"
samples = 8
seed = 1
metrics = ["mass"]
[[parameter]]
key = "wing.leading_edge_sweep_deg"
range = [45.0, 55.0]
[[parameter]]
key = "mass.cg_x"
range = [19.0, 20.0]
"""

REQUIRED = ("wing.leading_edge_sweep_deg", "mass.cg_x", "status", "message",
            "ncsm_ascent_start", "altitude_boundary_m", "velocity_boundary_mps", "seconds")


@pytest.fixture(scope="module")
def cluster():
    """One 2-worker local cluster (processes, one thread each) shared by the tests, as
    ``hypergap study --scheduler`` attaches to one; a worker killed by a test is restarted by
    its nanny."""
    import dask
    from distributed import LocalCluster

    with dask.config.set({"distributed.scheduler.allowed-failures": 2}):
        c = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                         dashboard_address=":0", silence_logs=40)
    yield c.scheduler_address
    c.close()


def _check_rows(rows, n=8):
    assert [r["index"] for r in rows] == list(range(n))  # every sample once, in order
    assert all(r["status"] == "ok" for r in rows), [r["message"] for r in rows]


def test_two_worker_study_of_eight_samples(tmp_path, cluster):
    res = run_study(parse_study_config(STUDY), tmp_path, scheduler=cluster)
    _check_rows(res.rows)
    assert res.computed == 8 and res.summary["workers"] == 2
    table = pq.read_table(tmp_path / "study.parquet")
    assert table.num_rows == 8 and table.column_names[:7] == list(REQUIRED[:7])
    assert set(REQUIRED) <= set(table.column_names)
    csv = pacsv.read_csv(tmp_path / "study.csv")
    assert csv.column_names == table.column_names and csv.num_rows == 8
    # 'given' mass mode: the mass is the default vehicle file's in every variant
    mass = load_vehicle_config(None).mass.mass
    assert all(abs(m - mass) < 1e-9 for m in table.column("mass_kg").to_pylist())
    summary = json.loads((tmp_path / "study.json").read_text())
    assert summary["status_counts"] == {"ok": 8, "failed": 0, "error": 0}
    assert "<img" in (tmp_path / "study.html").read_text()
    # no NCSM computed: no best design; the samples folder holds one file per sample
    assert summary["best_designs"] == []
    assert len(list((tmp_path / "samples").glob("0*.json"))) == 8


def test_best_designs_get_a_runnable_vehicle_and_run_file(tmp_path):
    from hypergap.study.results import write_variants

    study = parse_study_config(STUDY)
    row = {"index": 7, "wing.leading_edge_sweep_deg": 52.5, "mass.cg_x": 19.25}
    [made] = write_variants(study, [row], tmp_path)
    assert made["command"].startswith("hypergap run ")
    run_file = made["command"].split()[2]
    cfg = load_run_config(run_file)  # the command's configuration loads and names the variant
    assert cfg.vehicle_path.name == "00007.toml"
    veh = load_vehicle_config(cfg.vehicle_path)
    assert veh.mass.cg_x == pytest.approx(19.25, abs=1e-12)


def test_a_killed_worker_loses_nothing(tmp_path, cluster):
    killed = []

    def kill_one(row, client):
        if not killed:
            pids = client.run(os.getpid)
            pid = sorted(pids.values())[0]
            os.kill(pid, signal.SIGKILL)
            killed.append(pid)

    res = run_study(parse_study_config(STUDY), tmp_path, scheduler=cluster, on_result=kill_one)
    assert killed
    _check_rows(res.rows)
    assert res.computed == 8


def test_an_interrupted_study_resumes_with_only_the_missing_samples(tmp_path, cluster):
    seen = []

    def stop_after_three(row, client):
        seen.append(row["index"])
        if len(seen) == 3:
            raise KeyboardInterrupt

    study = parse_study_config(STUDY)
    with pytest.raises(KeyboardInterrupt):
        run_study(study, tmp_path, scheduler=cluster, on_result=stop_after_three)
    files = sorted((tmp_path / "samples").glob("0*.json"))
    assert len(files) == 3
    stamps = {p.name: p.stat().st_mtime_ns for p in files}
    res = run_study(study, tmp_path, workers=1)  # its own LocalCluster: the default path
    assert res.computed == 5
    _check_rows(res.rows)
    assert {p.name: p.stat().st_mtime_ns for p in files} == stamps  # not recomputed
    # a third run computes nothing
    assert run_study(study, tmp_path, workers=1).computed == 0


def test_a_locked_folder_and_a_different_study_are_refused(tmp_path):
    study = parse_study_config(STUDY)
    with FileLock(str(tmp_path / LOCK_NAME)):
        with pytest.raises(OutputError, match="another hypergap process"):
            run_study(study, tmp_path, workers=1)
    (tmp_path / "samples").mkdir()
    (tmp_path / "samples" / "study-hash.txt").write_text("something else\n")
    with pytest.raises(InputError, match="different study"):
        run_study(study, tmp_path, workers=1)


def test_cli_bad_study_exits_2_without_traceback(tmp_path, capsys):
    bad = tmp_path / "s.toml"
    bad.write_text(STUDY.replace("[45.0, 55.0]", "[45.0, 95.0]"))
    assert main(["study", str(bad), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "wing.leading_edge_sweep_deg" in err and "95" in err and "Traceback" not in err
