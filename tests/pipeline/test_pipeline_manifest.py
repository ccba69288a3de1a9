"""Stale-output cleanup deletes only hypergap's own, unchanged files inside the folder.

The hashes are SHA-256 (FIPS 180-4); the check value of "abc" is the standard's own example.
"""

import hashlib
import json
import os

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hypergap.pipeline.manifest import (
    MANIFEST_FORMAT,
    OutputWarning,
    finalize,
    read_manifest,
    sha256_file,
)


def stage(out, files):
    staging = out / ".staging"
    for rel, text in files.items():
        (staging / rel).parent.mkdir(parents=True, exist_ok=True)
        (staging / rel).write_text(text)
    return staging


def ours(out, files):
    """A manifest as hypergap writes it, listing ``files`` (rel -> sha256 of current content)."""
    (out / "manifest.json").write_text(json.dumps(
        {"generator": "hypergap", "format": MANIFEST_FORMAT, "files": files}))


def test_sha256_matches_fips_180_4_example(tmp_path):
    # FIPS 180-4 / NIST CSRC example: SHA-256("abc")
    f = tmp_path / "abc"
    f.write_bytes(b"abc")
    assert sha256_file(f) == ("ba7816bf8f01cfea414140de5dae2223"
                              "b00361a396177a9cb410ff61f20015ad")


def test_manifest_records_hashes_and_marker(tmp_path):
    out = tmp_path / "out"
    finalize(stage(out, {"a.txt": "1"}), out, {"x": 1}, {})
    m = json.loads((out / "manifest.json").read_text())
    assert m["generator"] == "hypergap" and m["format"] == MANIFEST_FORMAT
    assert m["files"]["a.txt"] == hashlib.sha256(b"1").hexdigest()
    assert m["files"]["results.json"] == sha256_file(out / "results.json")


def test_changed_output_is_kept_with_a_warning(tmp_path):
    out = tmp_path / "out"
    finalize(stage(out, {"t/a.csv": "1", "t/b.csv": "2"}), out, None, {})
    (out / "t" / "b.csv").write_text("edited by the user")
    with pytest.warns(OutputWarning, match="changed"):
        finalize(stage(out, {"t/a.csv": "3"}), out, None, {})
    assert (out / "t" / "b.csv").read_text() == "edited by the user"


@pytest.mark.parametrize("text", [
    "[1, 2]",                                                              # a list
    '{"files": ["notes.txt"]}',                                            # no marker
    '{"generator": "hypergap", "format": 2, "files": 5}',                  # files a number
    '{"generator": "hypergap", "format": 2, "files": {"notes.txt": 5}}',   # wrong types
    '{"generator": "hypergap", "format": 1, "files": {}}',                 # other format
    '{"generator": "someone", "format": 2, "files": {}}',                  # not ours
    "{not json",
    "[" * 100000 + "]" * 100000,                                           # too deep
    b"\xff\xfe binary",
])
def test_foreign_or_malformed_manifest_is_ignored_with_a_warning(tmp_path, text):
    out = tmp_path / "out"
    out.mkdir()
    (out / "notes.txt").write_text("the user's")
    path = out / "manifest.json"
    path.write_bytes(text if isinstance(text, bytes) else text.encode())
    with pytest.warns(OutputWarning):
        assert read_manifest(out) == {}
    with pytest.warns(OutputWarning):
        finalize(stage(out, {"a.txt": "1"}), out, None, {})
    assert (out / "notes.txt").read_text() == "the user's"
    assert json.loads(path.read_text())["generator"] == "hypergap"   # replaced by ours


def test_foreign_manifest_listing_user_files_deletes_nothing(tmp_path):
    # the reported bug: a manifest.json hypergap did not write made it delete the user's files
    out = tmp_path / "out"
    out.mkdir()
    (out / "thesis.tex").write_text("years of work")
    (out / "manifest.json").write_text(json.dumps({"files": ["thesis.tex"]}))
    with pytest.warns(OutputWarning):
        finalize(stage(out, {"a.txt": "1"}), out, None, {})
    assert (out / "thesis.tex").read_text() == "years of work"


def test_nothing_outside_the_folder_or_through_a_symlink(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    outside = tmp_path / "outside.txt"
    outside.write_text("x")
    h = sha256_file(outside)
    real = tmp_path / "real"
    real.mkdir()
    (real / "f.txt").write_text("x")
    os.symlink(real, out / "link")
    os.symlink(outside, out / "file_link")
    (out / "sub").mkdir()
    entries = {"../outside.txt": h, str(outside): h, "sub/../../outside.txt": h,
               "link/f.txt": h, "file_link": h, "./../outside.txt": h}
    ours(out, entries)
    finalize(stage(out, {"a.txt": "1"}), out, None, {})
    assert outside.read_text() == "x" and (real / "f.txt").read_text() == "x"
    assert (out / "file_link").is_symlink()


def test_unchanged_stale_output_is_removed(tmp_path):
    out = tmp_path / "out"
    finalize(stage(out, {"t/a.csv": "1", "t/b.csv": "2"}), out, None, {})
    finalize(stage(out, {"t/a.csv": "3"}), out, None, {})
    assert not (out / "t" / "b.csv").exists() and (out / "t" / "a.csv").read_text() == "3"


@settings(max_examples=60, deadline=None)
@given(st.recursive(st.none() | st.booleans() | st.integers() | st.floats(allow_nan=False)
                    | st.text(max_size=8),
                    lambda c: st.lists(c, max_size=3) | st.dictionaries(st.text(max_size=8), c,
                                                                        max_size=3),
                    max_leaves=12))
def test_any_json_manifest_never_raises_and_never_deletes_user_files(tmp_path_factory, data):
    # invariant: whatever JSON is in manifest.json, finalize completes and the user's file stays
    out = tmp_path_factory.mktemp("o")
    (out / "notes.txt").write_text("mine")
    body = data if not isinstance(data, dict) else {**data, "files": data.get("files")}
    (out / "manifest.json").write_text(json.dumps(body))
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", OutputWarning)
        finalize(stage(out, {"a.txt": "1"}), out, None, {})
    assert (out / "notes.txt").read_text() == "mine"
