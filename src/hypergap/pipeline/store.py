"""Content-hashed stage cache and atomic file output.

Every stage result the pipeline caches is a set of JSON-able scalars plus numpy arrays, stored
as ``<cache>/<stage>-<hash>.json`` and ``.npz`` (loaded with ``allow_pickle=False``: a cache file
is parsed, never unpickled).  The hash covers the stage name, the hypergap version, the stage's
own settings and the hashes of the stages it reads, so a changed input invalidates exactly the
stages downstream of it.  Files are written to a temporary name in the target folder and moved
into place with :func:`os.replace`, so an interrupted run never leaves a half-written file.
"""

from __future__ import annotations

import io
import json
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hypergap import __version__
from hypergap.fileio import atomic_write_bytes, atomic_write_text
from hypergap.hashing import content_hash

#: Metadata key that marks a stored stage complete (written last, with the JSON).
COMPLETE_KEY = "__complete__"

__all__ = ["COMPLETE_KEY", "StageStore", "atomic_write_bytes", "atomic_write_text", "content_hash"]


def _jsonable(obj):
    if isinstance(obj, Mapping):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, float) and not np.isfinite(obj):
        return None
    return obj


def to_json(obj, *, indent: int | None = 2) -> str:
    """JSON text of nested mappings/lists/arrays; non-finite floats become ``null``."""
    return json.dumps(_jsonable(obj), indent=indent, allow_nan=False)


@dataclass(frozen=True)
class CachedStage:
    """A stage's cached output: JSON-able ``meta`` and named numpy ``arrays``."""

    meta: dict
    arrays: dict


class StageStore:
    """The on-disk cache of pipeline stages under ``folder``.

    Parameters
    ----------
    folder : path
        Cache folder (created on first write).
    """

    def __init__(self, folder: str | os.PathLike) -> None:
        self.folder = Path(folder)

    def key(self, stage: str, settings, *upstream: str) -> str:
        """Cache key of ``stage`` given its settings and the keys of its inputs."""
        return f"{stage}-{content_hash(stage, __version__, settings, list(upstream))}"

    def load(self, key: str) -> CachedStage | None:
        """Return the cached stage, or None when absent or unreadable (then it is recomputed)."""
        meta_path = self.folder / f"{key}.json"
        arr_path = self.folder / f"{key}.npz"
        if not meta_path.exists():
            return None
        try:
            meta = json.loads(meta_path.read_text())
            arrays: dict = {}
            if arr_path.exists():
                with np.load(arr_path, allow_pickle=False) as data:
                    arrays = {k: data[k] for k in data.files}
        except (OSError, ValueError, json.JSONDecodeError):
            return None
        if meta.get(COMPLETE_KEY) is not True:
            return None
        return CachedStage(meta=meta, arrays=arrays)

    def save(self, key: str, meta: Mapping, arrays: Mapping | None = None) -> CachedStage:
        """Store a stage atomically: the arrays first, then the JSON that marks it complete."""
        arrays = dict(arrays or {})
        if arrays:
            buf = io.BytesIO()
            np.savez(buf, **{k: np.asarray(v) for k, v in arrays.items()})
            atomic_write_bytes(self.folder / f"{key}.npz", buf.getvalue())
        full = dict(meta)
        full[COMPLETE_KEY] = True
        atomic_write_text(self.folder / f"{key}.json", to_json(full))
        return CachedStage(meta=json.loads(to_json(full)), arrays=arrays)
