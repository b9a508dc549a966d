"""Reading netlist files safely: regular files only, bounded size, any encoding, optional sandbox."""

from __future__ import annotations

import os
import stat

__all__ = ["read_text", "inside", "FileProblem"]


class FileProblem(Exception):
    """A file cannot be read; the message says why in user terms."""


def inside(path: str, folder: str) -> bool:
    """Whether ``path`` resolves (symbolic links followed) to somewhere inside ``folder``."""
    real, root = os.path.realpath(path), os.path.realpath(folder)
    return os.path.commonpath([real, root]) == root


def read_text(path: str, *, max_bytes: int) -> str:
    """The text of the regular file ``path``, decoded as UTF-8 (Latin-1 when it is not).

    Devices, FIFOs and folders are refused without being read: the file is
    opened non-blocking and checked with ``fstat`` before any byte is read.

    Raises
    ------
    FileProblem
        When the file does not exist, is not a regular file, cannot be read
        or is larger than ``max_bytes``.
    """
    try:
        descriptor = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0))
    except FileNotFoundError:
        raise FileProblem(f"no such file: {path}") from None
    except IsADirectoryError:
        raise FileProblem(f"{path} is a folder, not a netlist file") from None
    except OSError as exc:
        raise FileProblem(f"cannot open {path}: {exc.strerror}") from None
    try:
        info = os.fstat(descriptor)
        if stat.S_ISDIR(info.st_mode):
            raise FileProblem(f"{path} is a folder, not a netlist file")
        if not stat.S_ISREG(info.st_mode):
            raise FileProblem(f"{path} is not a regular file (a device, FIFO or socket); netc reads only files")
        if info.st_size > max_bytes:
            raise FileProblem(f"{path} is larger than {max_bytes} bytes")
        handle = os.fdopen(descriptor, "rb")
    except BaseException:
        os.close(descriptor)
        raise
    with handle:
        try:
            data = handle.read(max_bytes + 1)
        except OSError as exc:
            raise FileProblem(f"cannot read {path}: {exc.strerror}") from None
    if len(data) > max_bytes:
        raise FileProblem(f"{path} is larger than {max_bytes} bytes")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        return data.decode("latin-1")
