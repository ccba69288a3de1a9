"""File output: atomic writes and an exclusively locked output folder.

Atomic writes: data goes to a temporary file in the target's folder, is flushed to disk, and is
then moved over the target with :func:`os.replace` (atomic on POSIX and Windows for one file
system), so an interrupted write never leaves a half-written file.  The new file gets the usual
permissions (0666 less the umask; ``mkstemp`` alone gives 0600).  A file that cannot be written
raises :class:`~hypergap.validation.OutputError` ("cannot write PATH: reason").

Output folders: :func:`output_folder` checks that a folder can be written (before any heavy
computation) and holds an exclusive lock on it (the ``filelock`` package: ``fcntl.flock`` on
POSIX, ``msvcrt.locking`` on Windows) for as long as a command writes into it.  A second
process is refused at once rather than made to wait: two runs into one folder are almost always
a mistake, and a silent wait of a minute looks like a hang.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path

import filelock

from hypergap.validation import OutputError

__all__ = ["LOCK_NAME", "atomic_write_bytes", "atomic_write_text", "output_folder"]

#: Name of the lock file inside a locked output folder.
LOCK_NAME = ".hypergap.lock"


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _cannot_write(path, exc: OSError) -> OutputError:
    return OutputError(str(path), f"cannot write {str(path)!r}: {exc.strerror or exc}")


def atomic_write_bytes(path: str | os.PathLike, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically; create the folder if needed; return the path.

    Raises
    ------
    OutputError
        If the folder cannot be created or the file cannot be written.
    """
    p = Path(path)
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=p.parent)
    except OSError as exc:
        raise _cannot_write(p, exc) from exc
    try:
        os.fchmod(fd, 0o666 & ~_umask())
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, p)
    except BaseException as exc:
        if os.path.exists(tmp):
            os.unlink(tmp)
        if isinstance(exc, OSError):
            raise _cannot_write(p, exc) from exc
        raise
    return p


def atomic_write_text(path: str | os.PathLike, text: str) -> Path:
    """Write ``text`` (UTF-8, newlines as given) to ``path`` atomically."""
    return atomic_write_bytes(path, text.encode("utf-8"))


def ensure_writable_folder(path: str | os.PathLike, name: str = "--out") -> list[Path]:
    """Create ``path`` if needed and check that a file can be created in it.

    Returns
    -------
    list of pathlib.Path
        The folders this call created, outermost first (empty if ``path`` existed).

    Raises
    ------
    OutputError
        ``path`` (or a parent) is a file, or the folder cannot be created or written to.
    """
    p = Path(path)
    try:  # inside the try: a name longer than the file system allows raises ENAMETOOLONG here
        if p.exists() and not p.is_dir():
            raise OutputError(name, f"cannot write {name} {str(p)!r}: it exists and is not a "
                                    "folder")
        created = [q for q in (p, *p.parents) if not q.exists()][::-1]
    except OSError as exc:
        raise OutputError(name, f"cannot write {name} {_shown(p)!r}: "
                                f"{exc.strerror or exc}") from None
    try:
        p.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(prefix=".hypergap-probe.", dir=p)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        _remove_empty(created)
        raise OutputError(name, f"cannot write {name} {_shown(p)!r}: "
                                f"{exc.strerror or exc}") from exc
    return created


def _shown(p: Path) -> str:
    """The path for a one-line message (a path of thousands of characters is elided)."""
    text = str(p)
    return text if len(text) <= 200 else text[:100] + "..." + text[-40:]


def _remove_empty(created: list[Path]) -> None:
    for q in reversed(created):
        with contextlib.suppress(OSError):
            q.rmdir()


@contextlib.contextmanager
def output_folder(path: str | os.PathLike, name: str = "--out") -> Iterator[Path]:
    """Check that ``path`` can be written and hold an exclusive lock on it.

    Re-entrant within one thread (a command that locks its folder may call a library function
    that locks it again).  If this call created the folder and the body fails before anything
    but the lock file is in it, the folder is removed again, so a refused input leaves nothing.

    Parameters
    ----------
    path : path
        Output folder (created if needed).
    name : str
        Option name for the messages.

    Yields
    ------
    pathlib.Path
        The folder.

    Raises
    ------
    OutputError
        The folder cannot be written, or another process holds its lock.
    """
    p = Path(path)
    created = ensure_writable_folder(p, name)
    lock_path = p / LOCK_NAME
    lock = filelock.FileLock(lock_path, timeout=0, is_singleton=True)
    try:
        lock.acquire()
    except filelock.Timeout:
        raise OutputError(name, f"cannot write {name} {str(p)!r}: another hypergap process is "
                                f"writing into it (lock {lock_path}); wait for it to finish "
                                "or choose another folder") from None
    ok = False
    try:
        yield p
        ok = True
    finally:
        lock.release()
        if created and not ok and not lock.is_locked:
            with contextlib.suppress(OSError):
                if set(os.listdir(p)) <= {LOCK_NAME}:
                    with contextlib.suppress(FileNotFoundError):
                        lock_path.unlink()
                    _remove_empty(created)
