"""netc's warnings as Python warnings: `NetcWarning` carries one diagnostic, `issue` sends them.

The library keeps its warnings in ``Circuit.diagnostics``, ``model.diagnostics``
and the like; the API functions that load or compile also issue each of them
once per call as a `NetcWarning` (a ``UserWarning``), so a script or a
notebook sees them without looking. The warning points at the caller's line
(the first frame outside netc), and Python's default filter shows a repeated
warning once per line. The CLI prints diagnostics itself, so it turns these
off; ``warnings.simplefilter("ignore", netc.NetcWarning)`` does the same in
a script, ``"error"`` makes them exceptions.
"""

from __future__ import annotations

import sys
import warnings
from collections.abc import Iterable

__all__ = ["NetcWarning", "issue"]


class NetcWarning(UserWarning):
    """A warning of netc's; ``diagnostic`` is the ``Diagnostic`` it carries (position, message, hint)."""

    def __init__(self, diagnostic):
        super().__init__(diagnostic.format())
        self.diagnostic = diagnostic


def _caller_level() -> int:
    """The ``stacklevel`` of the first frame outside netc, counted from `issue`'s caller."""
    frame, level = sys._getframe(2), 1
    while frame is not None and frame.f_globals.get("__name__", "").partition(".")[0] == "netc":
        frame, level = frame.f_back, level + 1
    return level


def issue(diagnostics: Iterable) -> None:
    """Issue each warning among ``diagnostics`` once (errors are raised, never issued)."""
    level = _caller_level() + 1
    for diagnostic in dict.fromkeys(d for d in diagnostics if d.severity == "warning"):
        warnings.warn(NetcWarning(diagnostic), stacklevel=level)
