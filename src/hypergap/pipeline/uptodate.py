"""Whether an output folder already holds the outputs of exactly this run (nothing to redo).

``hypergap run`` into a folder whose ``manifest.json`` was written by a run of the same inputs
and the same code, and whose every listed output still has the SHA-256 the manifest recorded,
has nothing to compute: the outputs are what a new run would write (every stage is
deterministic: seeded samplers, fixed solver settings).  The check is what ``make`` does with
time stamps, done with content hashes instead:

- the **run key** hashes the resolved configuration (:attr:`hypergap.config.RunConfig.hash`:
  every section's settings, the vehicle file's text, the model file's text), the package
  version and the digest of the package's own files (:func:`source_digest`), so an edited
  input or an edited or upgraded hypergap makes the folder out of date;
- every file of the manifest must exist, be a regular file reached through no symbolic link
  and have its recorded hash, so a deleted or edited output makes the folder out of date (the
  run then rebuilds it from the stage cache).

This module imports nothing heavy (no python-control, scipy or matplotlib), so the check costs
a few tens of milliseconds; :func:`hypergap.pipeline.run.run_pipeline` makes it before it loads
the stages.
"""

from __future__ import annotations

import functools
import hashlib
import json
from dataclasses import dataclass
from pathlib import Path

import hypergap
from hypergap import __version__
from hypergap.config import RunConfig
from hypergap.hashing import content_hash
from hypergap.pipeline.manifest import load_manifest, safe_output_file, sha256_file

__all__ = ["StoredRun", "run_key", "source_digest", "stored_run", "tree_digest"]

#: Suffixes of the package files whose content goes into :func:`source_digest`.
SOURCE_SUFFIXES = (".py", ".toml", ".json", ".css", ".js", ".html")


@functools.cache
def source_digest() -> str:
    """SHA-256 (hex) of the hypergap package's own files: relative paths and bytes.

    Every ``*.py`` module and packaged data file (:data:`SOURCE_SUFFIXES`) under the installed
    package, in sorted order; compiled caches excluded.  Computed once per process.
    """
    return tree_digest(Path(hypergap.__file__).resolve().parent)


def tree_digest(root: Path) -> str:
    """SHA-256 (hex) of the :data:`SOURCE_SUFFIXES` files under ``root`` (relative paths and
    bytes, sorted; ``__pycache__`` excluded)."""
    root = Path(root)
    h = hashlib.sha256()
    for path in sorted(p for p in root.rglob("*")
                       if p.suffix in SOURCE_SUFFIXES and "__pycache__" not in p.parts
                       and p.is_file()):
        h.update(path.relative_to(root).as_posix().encode())
        h.update(b"\0")
        h.update(path.read_bytes())
        h.update(b"\0")
    return h.hexdigest()


def run_key(cfg: RunConfig) -> str:
    """The key of a run: configuration, input files, version and code (module docstring)."""
    return content_hash("hypergap run", cfg.hash, __version__, source_digest())


@dataclass(frozen=True)
class StoredRun:
    """The outputs of an earlier run of the same key, found unchanged in the folder.

    Attributes
    ----------
    results : dict
        The content of its ``results.json``.
    manifest : dict
        Its ``manifest.json`` (``stages`` lists each stage's time and whether it was cached).
    """

    results: dict
    manifest: dict


def stored_run(out: Path, key: str) -> StoredRun | None:
    """The earlier run in ``out`` if it has ``key`` and all its outputs are unchanged.

    Parameters
    ----------
    out : pathlib.Path
        Output folder.
    key : str
        :func:`run_key` of the run about to start.

    Returns
    -------
    StoredRun or None
        None when there is no manifest, it is not hypergap's or of another format or key, a
        listed output is missing, not a regular file or changed, or ``results.json`` is not
        among them.
    """
    out = Path(out)
    manifest = load_manifest(out)
    if manifest is None or manifest.get("run_key") != key:
        return None
    files = manifest["files"]
    if "results.json" not in files:
        return None
    for rel, digest in files.items():
        target = safe_output_file(out, rel)
        if target is None or sha256_file(target) != digest:
            return None
    try:
        results = json.loads((out / "results.json").read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, ValueError, RecursionError):
        return None
    if not isinstance(results, dict):
        return None
    return StoredRun(results=results, manifest=manifest)
