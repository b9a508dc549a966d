"""Stale results: result files in the output folder whose netlist has been deleted since they were written.

A batch writes ``DIR/<path>.json`` for each netlist it finds; a netlist
deleted since an earlier run finds no task, so its old result would sit in
the folder, unexplained, beside the current ones. Such a result is stale:
the summary lists it (``"stale"``) and leaves it out of its rows and counts,
so that neither the totals nor ``--resume``'s count of reused results take
it for a current one. A result is judged by the netlist it names (the
absolute path the front end read, else the path as given, against the
current folder): a result of a netlist that still exists, but which this run
did not name, is another run's and is not stale. The files are left in place:
they may be all that is left of the netlist.
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterable

from .summary import sanitized

__all__ = ["stale_results"]

#: the files of the output folder that are no netlist's result
_SUMMARIES = frozenset({"summary.json"})


def _results(out: str) -> Iterable[str]:
    """The result files under ``out`` (relative paths), hidden files and the summary left out."""
    for top, folders, files in os.walk(out):
        folders[:] = sorted(f for f in folders if not f.startswith("."))
        for name in sorted(files):
            relative = os.path.relpath(os.path.join(top, name), out)
            if name.endswith(".json") and not name.startswith(".") and relative not in _SUMMARIES:
                yield relative


def _netlist(document: dict) -> str | None:
    """The absolute path of the netlist a result document was made of, or None when it is no result document."""
    files = document.get("files")
    if isinstance(files, list) and files and isinstance(files[0], dict) and isinstance(files[0].get("path"), str):
        return files[0]["path"]
    netlist = document.get("netlist")
    return os.path.abspath(netlist) if isinstance(netlist, str) else None


def stale_results(out: str, outputs: Iterable[str]) -> list[dict]:
    """``[{"netlist", "output"}]``: each result under ``out`` that is none of ``outputs`` and whose netlist is gone.

    ``outputs`` are the result paths (relative to ``out``) of this run's
    netlists; ``"output"`` is joined to ``out``, ``"netlist"`` is the path the
    result names. Files that are not result documents are left out.
    """
    current = {os.path.normpath(output) for output in outputs}
    stale = []
    for relative in _results(out):
        if relative in current:
            continue
        try:
            with open(os.path.join(out, relative), encoding="utf-8") as stream:
                document = json.load(stream)
        except (OSError, ValueError):
            continue
        netlist = _netlist(document) if isinstance(document, dict) and "status" in document else None
        if netlist is not None and not os.path.exists(netlist):
            stale.append({"netlist": sanitized(str(document.get("netlist"))), "output": os.path.join(out, relative)})
    return stale
