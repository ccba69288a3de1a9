"""The up-to-date check of ``hypergap run`` (:mod:`hypergap.pipeline.uptodate`): a folder is up
to date only for the same run key and only while every output it lists is unchanged."""

import json
import os

import pytest

from hypergap.config import load_run_config
from hypergap.pipeline.manifest import finalize
from hypergap.pipeline.uptodate import run_key, source_digest, stored_run


def _write_run(out, key, files=None):
    """A finished run's folder as :func:`finalize` leaves it, with run key ``key``."""
    staging = out / ".staging"
    for rel, text in (files or {"report.html": "<p>r</p>", "tables/t.csv": "a,b\n1,2\n"}).items():
        (staging / rel).parent.mkdir(parents=True, exist_ok=True)
        (staging / rel).write_text(text)
    finalize(staging, out, {"failures": [], "value": 1.5}, {"run_key": key, "stages": []})


def test_same_key_and_unchanged_outputs_is_up_to_date(tmp_path):
    _write_run(tmp_path, "k1")
    stored = stored_run(tmp_path, "k1")
    assert stored is not None and stored.results["value"] == 1.5
    assert stored.manifest["run_key"] == "k1"


@pytest.mark.parametrize("change", ["key", "edit", "delete", "symlink", "no-manifest",
                                    "foreign", "no-results"])
def test_anything_changed_is_out_of_date(tmp_path, change):
    _write_run(tmp_path, "k1")
    key = "k1"
    csv = tmp_path / "tables" / "t.csv"
    if change == "key":
        key = "k2"
    elif change == "edit":  # same size, different bytes
        csv.write_text("a,b\n1,3\n")
    elif change == "delete":
        csv.unlink()
    elif change == "symlink":  # an output replaced by a link to a file of the same content
        target = tmp_path / "elsewhere.csv"
        target.write_text(csv.read_text())
        csv.unlink()
        os.symlink(target, csv)
    elif change == "no-manifest":
        (tmp_path / "manifest.json").unlink()
    elif change == "foreign":
        m = json.loads((tmp_path / "manifest.json").read_text())
        m["generator"] = "someone else"
        (tmp_path / "manifest.json").write_text(json.dumps(m))
    elif change == "no-results":
        (tmp_path / "results.json").unlink()
    if change == "foreign":
        with pytest.warns(UserWarning, match="not a manifest written by hypergap"):
            assert stored_run(tmp_path, key) is None
    else:
        assert stored_run(tmp_path, key) is None


def test_run_key_follows_configuration_and_code(tmp_path, monkeypatch):
    from hypergap.pipeline import uptodate

    base = load_run_config(None)
    k0 = run_key(base)
    assert run_key(load_run_config(None)) == k0  # deterministic
    cfg = tmp_path / "run.toml"
    cfg.write_text("[lpv]\neps_max = 0.3\n")
    assert run_key(load_run_config(cfg)) != k0  # a changed setting
    monkeypatch.setattr(uptodate, "source_digest", lambda: "edited code")
    assert run_key(base) != k0  # edited (or upgraded) code


def test_source_digest_follows_every_source_file_and_ignores_caches(tmp_path):
    from hypergap.pipeline.uptodate import tree_digest

    (tmp_path / "pkg" / "__pycache__").mkdir(parents=True)
    (tmp_path / "pkg" / "a.py").write_text("x = 1\n")
    (tmp_path / "pkg" / "data.toml").write_text("k = 1\n")
    d0 = tree_digest(tmp_path / "pkg")
    (tmp_path / "pkg" / "__pycache__" / "a.cpython-311.pyc").write_bytes(b"\0")
    (tmp_path / "pkg" / "notes.txt").write_text("not a source")
    assert tree_digest(tmp_path / "pkg") == d0           # caches and other files ignored
    (tmp_path / "pkg" / "data.toml").write_text("k = 2\n")
    assert tree_digest(tmp_path / "pkg") != d0           # an edited data file counts
    (tmp_path / "pkg" / "data.toml").write_text("k = 1\n")
    (tmp_path / "pkg" / "a.py").rename(tmp_path / "pkg" / "b.py")
    assert tree_digest(tmp_path / "pkg") != d0           # so does a renamed module
    assert source_digest() == source_digest()            # the installed package: once
