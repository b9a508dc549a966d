"""Writing results so that a run killed at any instant leaves whole files: a temporary file, then ``os.replace``."""

from __future__ import annotations

import os
import re
import tempfile
import threading

__all__ = ["write_atomic", "write_result", "remove_temporaries"]

_TEMPORARY = re.compile(r"^\..+\.json\.[A-Za-z0-9_]+\.tmp$")
_UMASK_LOCK = threading.Lock()


def write_atomic(path: str, text: str) -> None:
    """Write ``text`` to ``path`` through a synced temporary file in the same folder and ``os.replace``.

    A reader (or a run killed at any instant) sees the old file or the new
    one, never part of one. The file gets the permissions the umask allows.
    """
    folder, name = os.path.split(path)
    descriptor, temporary = tempfile.mkstemp(prefix=f".{name}.", suffix=".tmp", dir=folder or os.curdir)
    try:
        with os.fdopen(descriptor, "w", encoding="utf-8", newline="\n") as stream:
            stream.write(text)
            stream.flush()
            os.fchmod(stream.fileno(), 0o666 & ~_umask())
            os.fsync(stream.fileno())
        os.replace(temporary, path)
    except BaseException:
        os.unlink(temporary)
        raise


def write_result(path: str, text: str) -> None:
    os.makedirs(os.path.dirname(path), exist_ok=True)
    write_atomic(path, text)


def _umask() -> int:
    """The process's umask; reading it means setting it, so writer threads take turns."""
    with _UMASK_LOCK:
        mask = os.umask(0o022)
        os.umask(mask)
    return mask


def remove_temporaries(out: str) -> None:
    """Delete the temporary files a killed run left in ``out``."""
    for top, _, files in os.walk(out):
        for name in files:
            if _TEMPORARY.match(name):
                os.unlink(os.path.join(top, name))
