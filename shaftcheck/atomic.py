"""Atomic file output: write to a temporary file in the target directory, fsync, then rename.

An interrupted run therefore never leaves a half-written file under the final name: whatever stops
the write (Ctrl-C, a full disk, a killed process), the target is either the complete new file or
whatever was there before (an older file stays intact, byte for byte). The temporary sibling
``.NAME.XXXX.part`` is removed on every failure that Python sees; only a process killed outright
(SIGKILL, power loss) can leave one behind, and nothing ever reads ``.part`` files.

After the rename the directory itself is fsynced (where the file system allows it), so that the new
name survives a power loss. An OSError that names no file is re-raised naming the target, so that a
message such as "No space left on device" says which file could not be written.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import IO


def fsync_directory(directory: Path) -> None:
    """Best-effort fsync of a directory (makes a rename durable; not every file system supports it)."""
    flags = os.O_RDONLY | getattr(os, "O_DIRECTORY", 0)
    try:
        fd = os.open(directory, flags)
    except OSError:
        return
    try:
        with contextlib.suppress(OSError):
            os.fsync(fd)
    finally:
        os.close(fd)


@contextlib.contextmanager
def atomic_open(
    path: str | os.PathLike[str], mode: str = "w", encoding: str | None = "utf-8"
) -> Iterator[IO]:
    """Open a temporary sibling of ``path`` for writing; rename it onto ``path`` only on success."""
    target = Path(path)
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        binary = "b" in mode
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".part", dir=target.parent)
    except OSError as exc:
        named = _naming(exc, target)
        if named is exc:
            raise
        raise named from exc
    try:
        with os.fdopen(fd, mode, encoding=None if binary else encoding) as handle:
            yield handle
            handle.flush()
            os.fsync(handle.fileno())
        # mkstemp creates the file 0600; give it the mode a plain open() would (0666 less the umask)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, target)
    except BaseException as exc:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        named = _naming(exc, target) if isinstance(exc, OSError) else exc
        if named is exc:
            raise
        raise named from exc
    fsync_directory(target.parent)


def _naming(exc: OSError, target: Path) -> OSError:
    """``exc`` itself when it names a file, else the same error (same errno, so the same OSError
    subclass) naming ``target``."""
    if exc.filename is not None or exc.errno is None:
        return exc
    return OSError(exc.errno, exc.strerror or str(exc), str(target))


def write_text(path: str | os.PathLike[str], text: str) -> None:
    """Atomically write ``text`` (UTF-8) to ``path``."""
    with atomic_open(path, "w") as handle:
        handle.write(text)


def write_bytes(path: str | os.PathLike[str], data: bytes) -> None:
    """Atomically write ``data`` to ``path``."""
    with atomic_open(path, "wb", encoding=None) as handle:
        handle.write(data)
