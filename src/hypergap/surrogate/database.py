"""The sample database: the original (full) model evaluated at the design points.

The function is evaluated in chunks (bounded memory, a progress callback after every chunk);
its result may be an :class:`~hypergap.vocabulary.AeroCoefficients`-like object (fields
``CL, CD, Cm, CT``, optionally a per-point boolean ``valid``, ``ok`` or ``aero_valid``) or an
array of shape (n, 4). A point is valid when all four coefficients are finite and the function
did not flag it; invalid points are kept, flagged and counted, never silently used. A chunk
whose evaluation raises an arithmetic or linear-algebra error is retried point by point so that
only the failing points are flagged.

Databases are cached as ``database-<hash>.npz`` (parsed with ``allow_pickle=False``) under a cache
folder; the hash covers the caller's key (e.g. the hash of the geometry configuration and the
settings) and the design points themselves, so any change recomputes.
"""

from __future__ import annotations

import io
import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hypergap.fileio import atomic_write_bytes
from hypergap.hashing import content_hash
from hypergap.validation import InputError, check_array
from hypergap.vocabulary import COEFFICIENT_NAMES, VARIABLES
from hypergap.workers import map_forked

__all__ = ["RATE_NAMES", "SampleDatabase", "atomic_write_bytes", "build_database",
           "build_databases", "evaluate_function"]

#: Rate derivatives dC/dq_hat a function result may carry beside CL, CD, Cm, CT (the full
#: model's ``FullModelResult.CL_q`` and ``.Cm_q``), in this order.
RATE_NAMES: tuple[str, ...] = ("CL_q", "Cm_q")

#: Progress callback: ``progress(done, total)`` after every chunk.
ProgressCallback = Callable[[int, int], None]


@dataclass(frozen=True, eq=False)
class SampleDatabase:
    """Coefficients of the original model at the design points.

    Attributes
    ----------
    points : numpy.ndarray
        Shape (n, 5), columns in :data:`VARIABLES` order (SI, rad).
    values : numpy.ndarray
        Shape (n, 4), columns CL, CD, Cm, CT (NaN where the point failed).
    valid : numpy.ndarray of bool
        Shape (n,), whether each point evaluated successfully.
    key : str
        Content hash of the database (cache key).
    from_cache : bool
        Whether it was loaded from the cache.
    rates : numpy.ndarray or None
        Shape (n, 2), the rate derivatives CL_q, Cm_q (dC/dq_hat, q_hat = q c / (2V)) when the
        function returns them (:data:`RATE_NAMES`), else ``None``.
    """

    points: np.ndarray
    values: np.ndarray
    valid: np.ndarray
    key: str
    from_cache: bool = False
    rates: np.ndarray | None = None

    def rate(self, name: str) -> np.ndarray:
        """Column of one rate derivative (``CL_q`` or ``Cm_q``)."""
        if self.rates is None:
            raise InputError("rate", "the database has no rate derivatives (the function "
                                     "returned no CL_q, Cm_q)")
        if name not in RATE_NAMES:
            raise InputError("rate", f"rate {name!r} is not one of {', '.join(RATE_NAMES)}")
        return self.rates[:, RATE_NAMES.index(name)]

    @property
    def n_points(self) -> int:
        """Number of design points."""
        return int(self.points.shape[0])

    @property
    def n_failed(self) -> int:
        """Number of points whose evaluation failed."""
        return int(np.count_nonzero(~self.valid))

    def coefficient(self, name: str) -> np.ndarray:
        """Column of one coefficient (``CL``, ``CD``, ``Cm`` or ``CT``)."""
        if name not in COEFFICIENT_NAMES:
            raise InputError("coefficient", f"coefficient {name!r} is not one of "
                                            f"{', '.join(COEFFICIENT_NAMES)}")
        return self.values[:, COEFFICIENT_NAMES.index(name)]


def _as_rates(result, n: int) -> np.ndarray | None:
    """(n, 2) rate derivatives CL_q, Cm_q of a function result, or None when it has none."""
    if any(getattr(result, k, None) is None for k in RATE_NAMES):
        return None
    return np.stack([np.broadcast_to(np.asarray(getattr(result, k), dtype=float), (n,))
                     for k in RATE_NAMES], axis=1)


def _as_values_rates(result, n: int):
    """(n, 4) values, (n,) flags and (n, 2) rates or None from a function result."""
    rates = _as_rates(result, n)
    vals, flags = _as_values(result, n)
    return vals, flags, rates


def _as_values(result, n: int) -> tuple[np.ndarray, np.ndarray]:
    """(n, 4) values and (n,) flags from a function result."""
    if all(hasattr(result, k) for k in COEFFICIENT_NAMES):
        cols = [np.broadcast_to(np.asarray(getattr(result, k), dtype=float), (n,))
                for k in COEFFICIENT_NAMES]
        vals = np.stack(cols, axis=1)
        flags = np.ones(n, dtype=bool)
        for name in ("valid", "ok", "aero_valid"):
            if hasattr(result, name):
                flags &= np.broadcast_to(np.asarray(getattr(result, name), dtype=bool), (n,))
                break
        return vals, flags
    arr = np.asarray(result, dtype=float)
    if arr.shape == (n, 4):
        return arr, np.ones(n, dtype=bool)
    if arr.shape == (4, n):
        return arr.T.copy(), np.ones(n, dtype=bool)
    raise InputError("func", f"the function must return CL, CD, Cm, CT fields or an (n, 4) "
                             f"array; got {type(result).__name__} of shape {np.shape(result)}")


def evaluate_function(func: Callable, points, *, chunk_size: int = 256,
                      progress: ProgressCallback | None = None
                      ) -> tuple[np.ndarray, np.ndarray]:
    """Evaluate ``func`` on ``points`` in chunks.

    Parameters
    ----------
    func : callable
        Maps an (m, 5) array to coefficients for the m points (see the module docstring).
    points : array_like, shape (n, 5)
        Points, columns in :data:`VARIABLES` order.
    chunk_size : int
        Points per call.
    progress : callable, optional
        ``progress(done, total)`` after each chunk.

    Returns
    -------
    values : numpy.ndarray
        Shape (n, 4); NaN rows where a point failed.
    valid : numpy.ndarray of bool
        Shape (n,).
    """
    return _evaluate(func, points, chunk_size, progress)[:2]


def _evaluate(func, points, chunk_size, progress):
    """:func:`evaluate_function` plus the (n, 2) rate derivatives (or None)."""
    return _evaluate_many([(func, points)], chunk_size, [progress])[0]


def _check_points(points) -> np.ndarray:
    X = check_array("points", points, ndim=2)
    if X.shape[1] != len(VARIABLES):
        raise InputError("points", f"points must have {len(VARIABLES)} columns "
                                   f"({', '.join(VARIABLES)}), got {X.shape[1]}")
    return X


def _evaluate_many(requests, chunk_size, progresses):
    """(values, valid, rates or None) of every ``(func, points)`` request.

    Each request's points are cut into chunks of ``chunk_size`` (from its first point, as if
    it were evaluated alone: the chunks, and so the values, do not depend on the other
    requests).  The chunks of all requests are independent: they are evaluated side by side in
    forked worker processes (:func:`hypergap.workers.map_forked`, results in order, the same
    code per chunk whatever the worker count, so a database does not depend on it), in one pool,
    so that the cores stay busy across the requests' last, partial chunks.
    ``progresses[r](done, n_r)`` follows request r's points after each of its chunks.
    """
    if chunk_size < 1:
        raise InputError("chunk_size", f"chunk_size = {chunk_size} must be >= 1")
    Xs = [_check_points(X) for _, X in requests]
    jobs = [(r, start) for r, X in enumerate(Xs) for start in range(0, X.shape[0], chunk_size)]

    def chunk_progress(done: int, total: int) -> None:  # chunks done, in order
        if not done:
            return
        r, start = jobs[done - 1]
        if progresses[r] is not None:
            n = Xs[r].shape[0]
            progresses[r](min(n, start + chunk_size), n)

    results = map_forked(lambda job: _evaluate_chunk(requests[job[0]][0],
                                                     Xs[job[0]][job[1]:job[1] + chunk_size]),
                         jobs, progress=chunk_progress)
    out = []
    for r, X in enumerate(Xs):
        n = X.shape[0]
        values = np.full((n, 4), np.nan)
        valid = np.zeros(n, dtype=bool)
        rates = None  # allocated at the first result that carries CL_q, Cm_q
        for (rj, start), (vals, flags, rts) in zip(jobs, results):
            if rj != r:
                continue
            stop = min(n, start + chunk_size)
            ok = flags & np.all(np.isfinite(vals), axis=1)
            if rts is not None:
                ok &= np.all(np.isfinite(rts), axis=1)
                rates = np.full((n, 2), np.nan) if rates is None else rates
                rates[start:stop][ok] = rts[ok]
            values[start:stop][ok] = vals[ok]
            valid[start:stop] = ok
        out.append((values, valid, rates))
    return out


def _evaluate_chunk(func, chunk: np.ndarray):
    """(values, flags, rates or None) of one chunk; a chunk that raises an arithmetic or
    linear-algebra error is evaluated point by point, so only the failing points are lost."""
    m = chunk.shape[0]
    try:
        return _as_values_rates(func(chunk), m)
    except (ArithmeticError, np.linalg.LinAlgError):
        pass
    vals = np.full((m, 4), np.nan)
    flags = np.zeros(m, dtype=bool)
    rts = None
    for i in range(m):          # isolate the failing points only
        try:
            v, f, r = _as_values_rates(func(chunk[i:i + 1]), 1)
        except (ArithmeticError, np.linalg.LinAlgError):
            continue
        vals[i], flags[i] = v[0], f[0]
        if r is not None:
            rts = np.full((m, 2), np.nan) if rts is None else rts
            rts[i] = r[0]
    return vals, flags, rts


def build_database(func: Callable, points, *, chunk_size: int = 256,
                   progress: ProgressCallback | None = None,
                   cache_dir: str | os.PathLike | None = None,
                   cache_key: object = "") -> SampleDatabase:
    """Evaluate ``func`` at ``points`` (chunked), using and filling the cache.

    Parameters
    ----------
    func, points, chunk_size, progress
        As in :func:`evaluate_function`.
    cache_dir : path, optional
        Cache folder; ``None`` disables caching.
    cache_key : JSON-able
        What identifies the function (e.g. the geometry config hash and settings).

    Returns
    -------
    SampleDatabase
    """
    return build_databases([(func, points, cache_key)], chunk_size=chunk_size,
                           progress=[progress], cache_dir=cache_dir)[0]


def build_databases(requests, *, chunk_size: int = 256, progress=None,
                    cache_dir: str | os.PathLike | None = None) -> list[SampleDatabase]:
    """:func:`build_database` of several ``(func, points, cache_key)`` requests, the chunks of
    those not in the cache evaluated in one pool of workers (:func:`_evaluate_many`); each
    database is the one :func:`build_database` gives alone.

    Parameters
    ----------
    requests : sequence of (callable, array_like (n, 5), JSON-able)
        Function, points and cache key of each database.
    chunk_size : int
        Points per call.
    progress : sequence of callables or None, optional
        ``progress[r](done, n_r)`` after each chunk of request r.
    cache_dir : path, optional
        Cache folder; ``None`` disables caching.

    Returns
    -------
    list of SampleDatabase
        In the order of ``requests``.
    """
    progresses = list(progress) if progress is not None else [None] * len(requests)
    out: list[SampleDatabase | None] = []
    todo = []
    for r, (func, points, cache_key) in enumerate(requests):
        X = _check_points(points)  # refused before it is hashed or looked up
        key = content_hash("hypergap-database/1", cache_key, X)
        path = Path(cache_dir) / f"database-{key}.npz" if cache_dir is not None else None
        db = _load(path, X, key) if path is not None else None
        if db is not None and progresses[r] is not None:
            progresses[r](X.shape[0], X.shape[0])
        out.append(db)
        if db is None:
            todo.append((r, func, X, key, path))
    evaluated = _evaluate_many([(func, X) for _, func, X, _, _ in todo], chunk_size,
                               [progresses[r] for r, *_ in todo])
    for (r, _, X, key, path), (V, ok, R) in zip(todo, evaluated):
        if path is not None:
            buf = io.BytesIO()
            arrays = {"points": X, "values": V, "valid": ok}
            if R is not None:
                arrays["rates"] = R
            np.savez(buf, **arrays)
            atomic_write_bytes(path, buf.getvalue())
        out[r] = _frozen(X, V, ok, key, False, R)
    return out


def _load(path: Path, X: np.ndarray, key: str) -> SampleDatabase | None:
    """The cached database of ``X`` at ``path``, or None (missing, unreadable or not these
    points: recomputed)."""
    if not path.is_file():
        return None
    try:
        with np.load(path, allow_pickle=False) as data:
            P, V, ok = data["points"], data["values"], data["valid"].astype(bool)
            R = data["rates"] if "rates" in data.files else None
    except (OSError, ValueError, KeyError):
        return None
    if P.shape == X.shape and np.array_equal(P, X) and V.shape == (X.shape[0], 4):
        return _frozen(X, V, ok, key, True, R)
    return None


def _frozen(X, V, ok, key, from_cache, rates=None) -> SampleDatabase:
    X, V, ok = np.array(X, dtype=float), np.array(V, dtype=float), np.array(ok, dtype=bool)
    arrays = [X, V, ok]
    if rates is not None:
        rates = np.array(rates, dtype=float)
        arrays.append(rates)
    for a in arrays:
        a.flags.writeable = False
    return SampleDatabase(points=X, values=V, valid=ok, key=key, from_cache=from_cache,
                          rates=rates)
