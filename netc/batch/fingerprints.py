"""What decides that a stored result is current: the files the front end read for it, and that they read the same now.

A worker keeps what the front end read for its netlist (`Circuit.files`:
the netlist, then every ``.include`` and ``.lib`` file in the order read,
with the section taken and the SHA-256 of the text, None for a file that
could not be read or that the sandbox refused), also when the netlist is
rejected, and stores it in the result document as ``"files"``. A result
is current when it was made by this netc for the same netlist, analyses,
options and sandbox, and every one of its files still reads the same
(`netc.netlist.includes.unchanged`): then reading the netlist again would
read the same text from the same files. One reader decides both what a
circuit is and what it depends on, so ``--resume`` sees every change the
front end would (a section of a library, a file behind a link, a file that
has appeared). A result whose worker died has no files: it is never current.
"""

from __future__ import annotations

from collections.abc import Sequence

from netc.netlist.circuit import SourceFile
from netc.netlist.includes import unchanged

from .tasks import Task

__all__ = ["fingerprint", "is_current"]


def fingerprint(files: Sequence[SourceFile] | None) -> list[dict] | None:
    """The ``"files"`` of a result document: ``[{"path", "section", "sha256"}, ...]``, the netlist first.

    None when what the netlist depends on is unknown (its worker died).
    """
    if files is None:
        return None
    return [{"path": f.path, "section": f.section, "sha256": f.sha256} for f in files]


def is_current(document: dict, task: Task, analyses: Sequence[str], version: str) -> bool:
    """Whether a stored result answers this run: same netlist, analyses, options, sandbox and netc, and its files unchanged.

    Raises
    ------
    KeyError, TypeError
        When ``document`` is not a result document.
    """
    files = document.get("files")
    same = (
        document.get("netlist") == task.netlist
        and document.get("analyses") == list(analyses)
        and document.get("options") == task.options.to_json()
        and document.get("sandbox") == task.sandbox
        and document.get("netc") == version
        and isinstance(files, list)
        and bool(files)
        and files[0]["path"] == task.source
    )
    if not same:
        return False
    return unchanged([SourceFile(f["path"], f["sha256"], f["section"]) for f in files], sandbox=task.sandbox)
