"""The report's figures cached by the hash of their inputs (issue #14, "Speed").

Rendering the figures (matplotlib) is most of the report stage; the page itself (HTML text,
with this run's timings) is rebuilt every run.  The figures are a function of the run's typed
results, the configuration and the hypergap version, so their cache key is a digest of their
inputs (:func:`outputs_digest`): the cached stage results in the form the stage store keeps
them (every array's values and shape, every scalar, string and enum), the model and the
configuration; the results recomputed every run (trim envelope, LPV grid, plan, designs) are
covered by the model and configuration they are computed from.

Layout: ``<cache>/figures/<key>/`` holds the figure files as written into ``figures/`` and an
``index.json`` (written last, the completeness marker) mapping each figure name to its caption
and file.  Files are written atomically; the index is parsed as JSON, nothing is unpickled.
A missing, partial or unreadable entry is a miss (the figures are rendered again).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from collections.abc import Callable, Mapping
from enum import Enum
from pathlib import Path

import numpy as np

from hypergap import __version__
from hypergap.fileio import atomic_write_bytes, atomic_write_text
from hypergap.pipeline.store import to_json
from hypergap.records import Record
from hypergap.report.html import Figure

__all__ = ["FigureCache", "outputs_digest", "value_digest"]

#: Outputs fields not digested: recomputed every run from the configuration and the model.
_DERIVED = ("cfg", "vehicle", "full", "trim_rows", "envelope", "lpv", "plan", "heating",
            "designs", "model_file")
_INDEX = "index.json"
_PAGE_ONLY = "_page_"  #: prefix of stored figures that have no file in figures/
_FORMAT = 1


def _feed(h, obj, stack: set[int]) -> None:
    """Feed a canonical byte rendering of ``obj`` into the hash ``h``.

    Canonical over representation, so that a result loaded from the stage cache digests like
    the same result computed: numbers (Python or numpy, 0-d arrays) by the ``repr`` of their
    float value (``bool`` apart); sequences and mappings by their items; objects by their
    class name and fields, however often one is referenced (``stack`` only stops a cycle).
    """
    if obj is None or isinstance(obj, bool | np.bool_ | str):
        h.update(f"{type(obj).__name__[:4]}:{obj!r};".encode())
    elif isinstance(obj, int | float | np.number) or (isinstance(obj, np.ndarray)
                                                       and obj.ndim == 0
                                                       and obj.dtype != object):
        h.update(f"n:{float(obj)!r};".encode())  # repr round-trips: equal iff equal floats
    elif isinstance(obj, Enum):
        h.update(f"e:{type(obj).__name__}.{obj.name};".encode())
    elif isinstance(obj, np.ndarray):
        arr = np.ascontiguousarray(obj)
        if arr.dtype == object:
            h.update(f"o{arr.shape};".encode())
            for v in arr.ravel():
                _feed(h, v, stack)
        else:
            kind = "b" if arr.dtype == bool else "c" if arr.dtype.kind == "c" else "f"
            data = arr.astype({"b": bool, "c": complex, "f": float}[kind])
            h.update(f"a:{kind}{arr.shape};".encode())
            h.update(data.tobytes())
    elif isinstance(obj, bytes | bytearray):
        h.update(f"y{len(obj)};".encode())
        h.update(bytes(obj))
    elif isinstance(obj, Mapping):
        h.update(f"m{len(obj)};".encode())
        for k in sorted(obj, key=str):
            _feed(h, str(k), stack)
            _feed(h, obj[k], stack)
    elif isinstance(obj, list | tuple):
        h.update(f"l{len(obj)};".encode())
        for v in obj:
            _feed(h, v, stack)
    else:
        if id(obj) in stack:  # a cycle
            h.update(b"cycle;")
            return
        stack.add(id(obj))
        h.update(f"<{type(obj).__qualname__}>".encode())
        if dataclasses.is_dataclass(obj):
            for f in dataclasses.fields(obj):
                _feed(h, f.name, stack)
                _feed(h, getattr(obj, f.name), stack)
        elif hasattr(obj, "__dict__"):  # e.g. python-control state-space models
            _feed(h, {k: v for k, v in vars(obj).items() if not callable(v)}, stack)
        else:
            stack.discard(id(obj))
            raise TypeError(f"cannot digest a {type(obj).__name__} for the figure cache")
        stack.discard(id(obj))


def value_digest(*parts) -> str:
    """SHA-256 (hex) of ``parts`` walked as described in the module docstring."""
    h = hashlib.sha256()
    for p in parts:
        _feed(h, p, set())
    return h.hexdigest()


def _stored_form(value):
    """A cached stage result as the stage store keeps it (JSON-round-tripped metadata and the
    arrays), so that a result loaded from the cache digests like the same one computed."""
    if isinstance(value, Record):
        meta, arrays = value.to_record()
        return {"meta": json.loads(to_json(meta)), "arrays": dict(arrays)}
    if isinstance(value, list | tuple):
        return [_stored_form(v) for v in value]
    return value


def outputs_digest(outputs) -> str:
    """Cache key of a run's figures (see the module docstring).

    Digested: the hypergap version, the configuration (hash, text, model-file text), the model
    every later stage used (its model-file text), the failures and the cached stage results in
    their stored form.  Not digested, because they are recomputed every run from exactly those
    inputs (the configuration and the model), deterministically: the vehicle and full model
    (the vehicle text), the trim table and envelope, the LPV grid, the ascent plan, its heating
    and the controller designs.
    """
    cfg = outputs.cfg
    results = {f.name: _stored_form(getattr(outputs, f.name))
               for f in dataclasses.fields(outputs) if f.name not in _DERIVED}
    results["model_file"] = _stored_form(outputs.model_file)
    return value_digest("figures", _FORMAT, __version__, cfg.hash, cfg.text, cfg.model_text,
                        results)[:24]


class FigureCache:
    """Rendered figures under ``folder`` (``<out>/.cache/figures``), by input digest.

    Parameters
    ----------
    folder : path
        Cache folder (created on first store).
    """

    def __init__(self, folder: str | Path) -> None:
        self.folder = Path(folder)

    def figures(self, key: str, figs: Path, render: Callable[[], dict]) -> tuple[dict, bool]:
        """The figures of ``key`` written into ``figs``: from the cache, else ``render()``.

        ``render()`` writes the figure files into ``figs`` and returns ``{name: Figure}``; the
        files and the index are then stored.  Returns ``(figures, hit)``.
        """
        loaded = self.load(key, figs)
        if loaded is not None:
            return loaded, True
        figures = render()
        self.store(key, figs, figures)
        return figures, False

    def load(self, key: str, figs: Path) -> dict | None:
        """Copy the cached files of ``key`` into ``figs``; None when absent or incomplete."""
        entry = self.folder / key
        try:
            index = json.loads((entry / _INDEX).read_text(encoding="utf-8"))
            if index.get("format") != _FORMAT:
                return None
            blobs = {name: (entry / name).read_bytes() for name in index["files"]}
            out = {name: Figure(caption, blobs[file])
                   for name, (caption, file) in index["figures"].items()}
        except (OSError, ValueError, KeyError, TypeError):
            return None
        for name, data in blobs.items():
            if not name.startswith(_PAGE_ONLY):
                atomic_write_bytes(figs / name, data)
        return out

    def store(self, key: str, figs: Path, figures: Mapping[str, Figure]) -> None:
        """Store the files in ``figs`` and the captions of ``figures`` under ``key``."""
        entry = self.folder / key
        files = {p.name: p.read_bytes() for p in sorted(Path(figs).iterdir()) if p.is_file()}
        index_figures = {}
        for name, fig in figures.items():
            file = next((f for f, data in files.items()
                         if Path(f).stem == name and data == fig.png), None)
            if file is None:  # a figure shown on the page without a file of its own
                file = f"{_PAGE_ONLY}{name}.bin"
                files[file] = fig.png
            index_figures[name] = [fig.caption, file]
        for name, data in files.items():
            atomic_write_bytes(entry / name, data)
        atomic_write_text(entry / _INDEX, json.dumps(
            {"format": _FORMAT, "files": sorted(files), "figures": index_figures}, indent=1))
