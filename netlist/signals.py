"""Output signals: ``v(n)``, ``v(a,b)`` and ``i(X)``, as written on the command line or ``.print``.

Each may take one of ngspice's vector forms (``vdb(n)``, ``vm``, ``vp``, ``vr``,
``vi``; ``idb(X)``, ``im``, ``ip``, ``ir``, ``ii``): 20 log10 of the magnitude,
the magnitude, the phase in radians (ngspice's unit), the real part or the
imaginary part of the signal (`FORMS`).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from .diagnostics import NetlistError, Span

__all__ = ["Signal", "parse_signal", "FORMS"]

#: ngspice's vector forms: the letters after v or i, and what each takes of the (complex) signal
FORMS = {"db": "20 log10 |x|", "m": "|x|", "p": "arg x [rad]", "r": "Re x", "i": "Im x"}
_SIGNAL = re.compile(
    r"^\s*(?P<kind>[vViI])(?P<form>db|m|p|r|i)?\s*\(\s*(?P<a>[^,()\s]+)\s*(?:,\s*(?P<b>[^,()\s]+)\s*)?\)\s*$"
)


@dataclass(frozen=True)
class Signal:
    """A node voltage ``v(a)``, a voltage difference ``v(a,b)`` or a branch current ``i(X)``.

    For a current, ``a`` is the element name and ``b`` is None.
    """

    kind: str
    a: str
    b: str | None = None
    span: Span | None = field(default=None, compare=False, repr=False)
    form: str | None = None

    def __str__(self) -> str:
        inner = self.a if self.b is None else f"{self.a},{self.b}"
        return f"{self.kind}{self.form or ''}({inner})"

    @property
    def base(self) -> Signal:
        """The signal without its vector form (``v(out)`` of ``vdb(out)``)."""
        return Signal(self.kind, self.a, self.b, self.span)


def parse_signal(text: str, span: Span | None = None) -> Signal:
    """Read ``v(n)``, ``v(a,b)`` or ``i(X)``, or a vector form of one (``vdb(n)``...); ground may be ``0`` or ``gnd``.

    Raises
    ------
    NetlistError
        When the text is not one of the three forms.
    """
    match = _SIGNAL.match(text) or _form_match(text)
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
    form = match["form"].lower() if match["form"] else None
    return Signal(kind, a, b, span, form)


def _form_match(text: str):
    """The match of a vector form written in capitals (``VDB(out)``): the form's letters compared in lower case."""
    head, paren, rest = text.partition("(")
    return _SIGNAL.match(head.lower() + paren + rest) if paren else None
