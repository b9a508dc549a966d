"""`Card`: one logical card of a netlist, with the source map back to its file positions."""

from __future__ import annotations

from bisect import bisect_right
from typing import NamedTuple

from .diagnostics import Span

__all__ = ["Card"]


class Card(NamedTuple):
    """One logical card: its text (continuations joined by one space) and its source map.

    A named tuple, without a ``__dict__``: a big netlist makes a million of
    these. (The garbage collector still tracks each: CPython stops tracking
    only exact tuples of untracked items, never a subclass.)

    Attributes
    ----------
    text : the card, comments and ``+`` markers removed, without surrounding spaces
    file, line, column : where the card's first character is (1-based)
    pieces : for joined cards, ``(offset, line, column)`` of each continuation's
        first character, where offset counts from the start of ``text``
    """

    text: str
    file: str
    line: int
    column: int
    pieces: tuple = ()

    @property
    def span(self) -> Span:
        return Span(self.file, self.line, self.column)

    def span_at(self, offset: int) -> Span:
        """The source position of character ``offset`` of the text (the end of the card when past it)."""
        if self.pieces and offset >= self.pieces[0][0]:
            index = bisect_right([p[0] for p in self.pieces], offset) - 1
            start, line, column = self.pieces[index]
            return Span(self.file, line, column + offset - start)
        return Span(self.file, self.line, self.column + offset)

    def __repr__(self) -> str:
        return f"Card({self.text!r} at {self.span})"
