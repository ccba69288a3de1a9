"""The output folder's ``manifest.json`` and the move of a staged set of outputs into place.

The manifest says which files hypergap wrote into the folder and their SHA-256 (FIPS 180-4)
at that time.  When a later run (or ``hypergap geometry``) writes into the same folder, the
outputs of the earlier run that it does not write again are removed, so the folder holds one
consistent set; but only files that

- are listed in a manifest that is hypergap's (``"generator": "hypergap"`` and
  ``"format": MANIFEST_FORMAT``; anything else, malformed or not, is ignored with a warning),
- lie inside the folder by a relative path without ``..``, reached through no symbolic link,
- are regular files whose content still has the recorded hash (a file the user changed since
  is kept, with a warning).
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import stat
import warnings
from pathlib import Path, PurePosixPath

from hypergap.fileio import atomic_write_text
from hypergap.pipeline.store import to_json

__all__ = ["MANIFEST_FORMAT", "MANIFEST_NAME", "OutputWarning", "finalize", "load_manifest",
           "read_manifest", "safe_output_file", "sha256_file"]

MANIFEST_NAME = "manifest.json"
#: Version of the manifest layout; a manifest of another format is not used for cleanup.
MANIFEST_FORMAT = 2
GENERATOR = "hypergap"


class OutputWarning(UserWarning):
    """Something in the output folder was left alone (a foreign manifest, a changed file)."""


def sha256_file(path: Path) -> str:
    """Hex SHA-256 of a file's bytes, read in 1 MiB blocks."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def read_manifest(out: Path) -> dict[str, str]:
    """The ``{relative path: sha256}`` files of hypergap's manifest in ``out``.

    Empty when there is none; empty with an :class:`OutputWarning` when there is one that is
    unreadable, not JSON, not hypergap's, of another format, or with a malformed ``files``.
    """
    manifest = load_manifest(out)
    return {} if manifest is None else dict(manifest["files"])


def load_manifest(out: Path, *, warn: bool = True) -> dict | None:
    """hypergap's whole manifest in ``out`` (its ``files`` validated), or None when there is
    none or it is not a valid one of this format (with an :class:`OutputWarning` if ``warn``;
    see :func:`read_manifest`)."""
    path = Path(out) / MANIFEST_NAME
    if not path.exists():
        return None

    def ignored(why: str) -> None:
        if warn:
            warnings.warn(f"{path}: {why}; no earlier outputs are removed", OutputWarning,
                          stacklevel=4)
        return None

    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, ValueError, RecursionError) as exc:
        return ignored(f"not a readable JSON manifest ({type(exc).__name__})")
    if not isinstance(data, dict) or data.get("generator") != GENERATOR:
        return ignored("not a manifest written by hypergap")
    if data.get("format") != MANIFEST_FORMAT:
        return ignored(f"manifest format {data.get('format')!r}, expected {MANIFEST_FORMAT}")
    files = data.get("files")
    if not isinstance(files, dict) or not all(
            isinstance(k, str) and isinstance(v, str) for k, v in files.items()):
        return ignored("'files' is not a mapping of paths to SHA-256 digests")
    return data


def safe_output_file(out: Path, rel: str) -> Path | None:
    """``out / rel`` if it is a regular file inside ``out`` reached through no symlink."""
    pure = PurePosixPath(rel)
    if (not rel or pure.is_absolute() or "\\" in rel
            or any(part in ("", ".", "..") for part in pure.parts)):
        return None
    p = out
    for part in pure.parts:
        p = p / part
        try:
            mode = os.lstat(p).st_mode
        except OSError:
            return None
        if stat.S_ISLNK(mode):
            return None
    return p if stat.S_ISREG(mode) else None


def _remove_stale(out: Path, old: dict[str, str], keep: set[str]) -> None:
    for rel, digest in sorted(old.items()):
        if rel in keep or rel == MANIFEST_NAME:
            continue
        target = safe_output_file(out, rel)
        if target is None:
            continue
        if sha256_file(target) != digest:
            warnings.warn(f"{target} changed since hypergap wrote it; kept", OutputWarning,
                          stacklevel=3)
            continue
        target.unlink()


def finalize(staging: Path, out: Path, results: dict | None, manifest: dict) -> None:
    """Move the staged outputs into ``out`` (file by file, atomically); manifest last.

    Parameters
    ----------
    staging : pathlib.Path
        Folder holding the complete new set of outputs (removed afterwards).
    out : pathlib.Path
        Output folder.
    results : dict or None
        Written as ``results.json`` (strict JSON: non-finite numbers become ``null``);
        None writes none.
    manifest : dict
        Provenance written to ``manifest.json`` with ``generator``, ``format`` and ``files``
        (relative path -> SHA-256) added.

    Notes
    -----
    Outputs an earlier hypergap run listed in its manifest that this one did not write are
    removed under the rules of this module's docstring.
    """
    staging, out = Path(staging), Path(out)
    if results is not None:
        atomic_write_text(staging / "results.json", to_json(results))
    new_files = {p.relative_to(staging).as_posix(): sha256_file(p)
                 for p in sorted(staging.rglob("*")) if p.is_file()}
    old_files = read_manifest(out)
    for rel in new_files:
        dst = out / rel
        dst.parent.mkdir(parents=True, exist_ok=True)
        os.replace(staging / rel, dst)
    shutil.rmtree(staging, ignore_errors=True)
    _remove_stale(out, old_files, set(new_files))
    manifest = dict(manifest, generator=GENERATOR, format=MANIFEST_FORMAT, files=new_files)
    atomic_write_text(out / MANIFEST_NAME, to_json(manifest))
