"""Which netlists a batch runs: files, folders searched recursively and globs, each with its own result file."""

from __future__ import annotations

import glob
import os
import re
from collections.abc import Iterable, Sequence

from .options import Options
from .tasks import BatchError, Task

__all__ = ["EXTENSIONS", "discover"]

#: the endings (any case) a folder's netlists have
EXTENSIONS = (".cir", ".sp", ".net", ".spice")

_GLOB = re.compile(r"[*?[]")


def _is_netlist(name: str) -> bool:
    return name.lower().endswith(EXTENSIONS)


def _walk(folder: str, skip: str) -> Iterable[str]:
    """Netlists under ``folder``, sorted, hidden folders and the folder ``skip`` left out."""
    for top, folders, files in os.walk(folder):
        folders[:] = sorted(
            f for f in folders if not f.startswith(".") and os.path.realpath(os.path.join(top, f)) != skip
        )
        yield from (os.path.join(top, f) for f in sorted(files) if _is_netlist(f))


def _named(path: str, cwd: str) -> str:
    """A file's result path: the path as given when it lies in the working folder, else its name."""
    relative = os.path.relpath(os.path.abspath(path), cwd)
    return os.path.basename(path) if relative.startswith(os.pardir) else relative


def _found(path: str, cwd: str, skip: str) -> Iterable[tuple[str, str, str]]:
    """``(netlist, output path, folder it was found in)`` for each netlist one PATH names."""
    if os.path.isdir(path):
        for netlist in _walk(path, skip):
            yield netlist, os.path.relpath(netlist, path), path
    elif os.path.isfile(path):
        yield path, _named(path, cwd), os.path.dirname(path) or os.curdir
    elif _GLOB.search(path):
        for match in sorted(glob.glob(path, recursive=True)):
            if os.path.isfile(match) or os.path.isdir(match):
                yield from _found(match, cwd, skip)


def _nothing(path: str) -> str:
    if os.path.isdir(path):
        return f"no netlists ({', '.join(EXTENSIONS)}) in this folder"
    return "nothing matches" if _GLOB.search(path) else "no such file or folder"


def discover(paths: Sequence[str], out: str, *, sandbox: bool | str | os.PathLike = True,
             options: Options | None = None) -> list[Task]:  # fmt: skip
    """The netlists ``paths`` name, in order, each with its result path under ``out``.

    Parameters
    ----------
    paths : files (any extension), folders (searched recursively for `EXTENSIONS`,
        any case, hidden folders skipped) or globs (``*``, ``?``, ``[...]``, ``**``)
    out : the output folder (skipped when it lies inside a searched folder)
    sandbox : True: includes may read only inside the folder a PATH names (a file's
        own folder); False: anywhere; a folder: only inside it
    options : the analysis options every task carries (`netc.batch.options.Options`; None: none)

    Raises
    ------
    BatchError
        When a PATH names no netlist, or two netlists would share a result file.
    """
    cwd, skip = os.getcwd(), os.path.realpath(out)
    tasks, seen, owners = [], set(), {}
    for path in paths:
        found = list(_found(path, cwd, skip))
        if not found:
            raise BatchError(f"{path}: {_nothing(path)}")
        for netlist, relative, folder in found:
            source = os.path.realpath(netlist)
            if source in seen:
                continue
            output = os.path.normpath(relative) + ".json"
            if output in owners:
                raise BatchError(f"{owners[output]} and {netlist} would both write {os.path.join(out, output)}; "
                                 "give their common folder instead of each file")  # fmt: skip
            seen.add(source)
            owners[output] = netlist
            jail = os.path.realpath(folder) if sandbox is True else os.path.realpath(sandbox) if sandbox else None
            tasks.append(Task(len(tasks), netlist, source, output, jail, cwd, options or Options()))
    return tasks
