"""What decides that a stored result is current: the netlist's content and that of the files it includes."""

from __future__ import annotations

import hashlib
import os
import re
from collections.abc import Sequence

from .tasks import Task

__all__ = ["fingerprint", "is_current"]

_INCLUDE = re.compile(
    r"""^[ \t]*\.(?:include|inc|lib)[ \t]+(?:"([^"]+)"|'([^']+)'|(\S+))""", re.IGNORECASE | re.MULTILINE
)
_MAX_INCLUDES = 1000


def _sha256(path: str) -> str | None:
    try:
        with open(path, "rb") as stream:
            return hashlib.sha256(stream.read()).hexdigest()
    except OSError:
        return None


def fingerprint(source: str) -> dict:
    """``{"sha256": ..., "includes": {path: sha256 or None}}`` of a netlist and every file it may include.

    Includes are found by their cards (``.include``, ``.inc``, ``.lib``, any
    case) in the netlist and, recursively, in what they include, relative
    to the including file; a file that cannot be read is None, so that its
    appearing later counts as a change too.
    """
    includes: dict[str, str | None] = {}
    stack = [source]
    while stack and len(includes) < _MAX_INCLUDES:
        current = stack.pop()
        try:
            with open(current, "rb") as stream:
                text = stream.read().decode("latin-1")
        except OSError:
            continue
        for match in _INCLUDE.finditer(text):
            path = os.path.normpath(os.path.join(os.path.dirname(current), next(g for g in match.groups() if g)))
            if path not in includes and path != source:
                includes[path] = _sha256(path)
                stack.append(path)
    return {"sha256": _sha256(source), "includes": includes}


def is_current(document: dict, task: Task, analyses: Sequence[str], stamp: dict, version: str) -> bool:
    """Whether a stored result answers this run: same netlist and includes, analyses, sandbox and netc."""
    return (
        document.get("source") == stamp
        and document.get("analyses") == list(analyses)
        and document.get("sandbox") == task.sandbox
        and document.get("netc") == version
        and document.get("netlist") == task.netlist
    )
