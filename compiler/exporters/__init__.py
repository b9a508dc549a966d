"""Exporters: a compiled model in the formats other tools read.

``EXPORTERS`` maps a ``--format`` name to ``(function, binary)``: the function
takes a ``StateSpace`` and returns text (``binary`` False) or bytes. Each
exporter imports its optional dependency inside the function, and maps
names a target refuses at the boundary (``compiler.exporters.names``).
"""

from __future__ import annotations

import json
from collections.abc import Callable

__all__ = ["EXPORTERS", "export"]


def _json(model) -> str:
    return json.dumps(model.to_json(), indent=2) + "\n"


#: format name -> (exporter, writes bytes)
EXPORTERS: dict[str, tuple[Callable, bool]] = {
    "json": (_json, False),
}


def export(model, fmt: str):
    """``model`` in format ``fmt``: a str, or bytes for binary formats."""
    function, _ = EXPORTERS[fmt]
    return function(model)
