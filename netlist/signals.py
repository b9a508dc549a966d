"""Output signals: ``v(n)``, ``v(a,b)`` and ``i(X)``, as written on the command line or ``.print``."""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from .diagnostics import NetlistError, Span

__all__ = ["Signal", "parse_signal"]

_SIGNAL = re.compile(r"^\s*(?P<kind>[vViI])\s*\(\s*(?P<a>[^,()\s]+)\s*(?:,\s*(?P<b>[^,()\s]+)\s*)?\)\s*$")


@dataclass(frozen=True)
class Signal:
    """A node voltage ``v(a)``, a voltage difference ``v(a,b)`` or a branch current ``i(X)``.

    For a current, ``a`` is the element name and ``b`` is None.
    """

    kind: str
    a: str
    b: str | None = None
    span: Span | None = field(default=None, compare=False, repr=False)

    def __str__(self) -> str:
        inner = self.a if self.b is None else f"{self.a},{self.b}"
        return f"{self.kind}({inner})"


def parse_signal(text: str, span: Span | None = None) -> Signal:
    """Read ``v(n)``, ``v(a,b)`` or ``i(X)``; ground may be written ``0`` or ``gnd``.

    Raises
    ------
    NetlistError
        When the text is not one of the three forms.
    """
    match = _SIGNAL.match(text)
    if not match or (match["kind"].lower() == "i" and match["b"] is not None):
        raise NetlistError.at(
            span,
            f"cannot read the signal {text.strip()!r}",
            "write v(NODE), v(NODE1,NODE2) or i(ELEMENT)",
        )
    kind = match["kind"].lower()
    a, b = match["a"], match["b"]
    if kind == "v":
        a = "0" if a.lower() == "gnd" else a
        b = None if b is None else ("0" if b.lower() == "gnd" else b)
    return Signal(kind, a, b, span)
