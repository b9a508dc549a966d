"""Source positions, diagnostics and the error tree every netc error is rooted in."""

from __future__ import annotations

import difflib
from collections.abc import Sequence
from dataclasses import dataclass

__all__ = [
    "Span",
    "Diagnostic",
    "NetcError",
    "NetlistError",
    "LimitError",
    "CircuitError",
    "error",
    "warning",
    "suggestion",
]


@dataclass(frozen=True, order=True, slots=True)
class Span:
    """A position in a source file: 1-based line and column."""

    file: str
    line: int
    column: int = 1

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}"


@dataclass(frozen=True)
class Diagnostic:
    """One message about the input: ``severity`` is ``"error"`` or ``"warning"``.

    ``span`` is where the problem is (``None`` when it is about the whole
    circuit); ``hint`` says, where possible, how to fix it.
    """

    severity: str
    span: Span | None
    message: str
    hint: str | None = None

    def format(self) -> str:
        """``FILE:LINE:COL: severity: message``, then the hint on its own line."""
        where = f"{self.span}: " if self.span is not None else ""
        text = f"{where}{self.severity}: {self.message}"
        if self.hint:
            text += f"\n    hint: {self.hint}"
        return text

    def to_json(self) -> dict:
        span = self.span
        return {
            "severity": self.severity,
            "file": span.file if span else None,
            "line": span.line if span else None,
            "column": span.column if span else None,
            "message": self.message,
            "hint": self.hint,
        }


def error(span: Span | None, message: str, hint: str | None = None) -> Diagnostic:
    return Diagnostic("error", span, message, hint)


def warning(span: Span | None, message: str, hint: str | None = None) -> Diagnostic:
    return Diagnostic("warning", span, message, hint)


class NetcError(Exception):
    """Root of every error netc raises; carries the diagnostics that explain it.

    The warnings gathered before the failure travel with it, so a caller
    that prints the error loses nothing.
    """

    def __init__(self, *diagnostics: Diagnostic):
        self.diagnostics: tuple[Diagnostic, ...] = tuple(diagnostics)
        super().__init__(self.__str__())

    @classmethod
    def at(cls, span: Span | None, message: str, hint: str | None = None) -> NetcError:
        """The error of one positioned message."""
        return cls(error(span, message, hint))

    @property
    def errors(self) -> tuple[Diagnostic, ...]:
        return tuple(d for d in self.diagnostics if d.severity == "error")

    def __str__(self) -> str:
        return "\n".join(d.format() for d in self.diagnostics)


class NetlistError(NetcError):
    """The netlist text or its hierarchy is malformed or unsupported."""


class LimitError(NetlistError):
    """The input exceeds a resource limit (size, depth, element count)."""


class CircuitError(NetcError):
    """The circuit is well formed but has no unique model or the request has no answer."""


def suggestion(name: str, choices: Sequence[str], *, shown: int = 8) -> str:
    """A did-you-mean hint for ``name`` among ``choices``, else what there is.

    >>> suggestion("v(ot)", ["i(R1)", "v(out)"])
    'did you mean v(out)?'
    >>> suggestion("x", ["a", "b"]), suggestion("x", [])
    ('the circuit has a, b', 'the circuit has none')
    """
    choices = list(choices)
    close = difflib.get_close_matches(name, choices, n=3)
    if close:
        return "did you mean " + " or ".join(close) + "?"
    listed = ", ".join(choices[:shown]) + (", ..." if len(choices) > shown else "")
    return f"the circuit has {listed}" if choices else "the circuit has none"
