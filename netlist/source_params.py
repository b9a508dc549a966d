"""The keyword parameters of an independent source beyond DC, AC and its waveform: ``DISTOF1 0``, ``portnum 1 z0 50``.

ngspice reads them anywhere after the nodes, outside parentheses, as a
keyword and its values (``z0 50`` or ``z0=50``); which ones a kind takes is
in its `netc.netlist.kinds` entry (``Param`` with a ``count`` of values).
They are not words of ``spice.lark``: ``freq`` or ``phase`` as keywords there
would stop a parameter of that name being a value (``SIN(0 1 freq)``). So
`split_source_params` takes them out of the card first, turning them into
spaces one for one (every column stays), and the Transformer reads their
values (`netc.netlist.transformer.CardTransformer`, ``extra``).
"""

from __future__ import annotations

from typing import NamedTuple

from .kinds import KINDS, Param
from .preprocess import Card

__all__ = ["Found", "split_source_params"]

#: first letter (lower case) of each source kind -> its keyword parameters by name
_PARAMS = {kind.letter.lower(): {p.name: p for p in kind.params} for kind in KINDS if kind.source}
#: words that start another part of a source card, and so end a keyword's values
_PARTS = frozenset("dc ac pulse sin exp pwl sffm am trnoise trrandom".split())


class Found(NamedTuple):
    """A keyword parameter taken out of a card: its entry, where its keyword is, and its values with their offsets."""

    param: Param
    offset: int
    values: tuple[tuple[str, int], ...]


def _words(text: str, start: int) -> list[tuple[str, int]]:
    """The card's words from ``start`` that are outside parentheses, braces and quotes, with their offsets.

    An expression in braces or quotes is one word; ``=`` is a word of its own.
    """
    words, index, depth, size = [], start, 0, len(text)
    while index < size:
        char = text[index]
        if char == " " or char == ",":
            index += 1
        elif char == "(":
            depth, index = depth + 1, index + 1
        elif char == ")":
            depth, index = max(depth - 1, 0), index + 1
        elif char in "{'\"":
            close = text.find("}" if char == "{" else char, index + 1)
            end = size if close < 0 else close + 1
            if not depth:
                words.append((text[index:end], index))
            index = end
        elif char == "=":
            if not depth:
                words.append(("=", index))
            index += 1
        else:
            end = index
            while end < size and text[end] not in " ,(){}'\"=":
                end += 1
            if not depth:
                words.append((text[index:end], index))
            index = end
    return words


def split_source_params(card: Card) -> tuple[Card, tuple[Found, ...]]:
    """``card`` without its keyword parameters (as spaces), and what they were; other cards pass unchanged."""
    text = card.text
    params = _PARAMS.get(text[0].lower())
    if params is None or not any(name in text.lower() for name in params):
        return card, ()
    words = _words(text, len(text.split(None, 1)[0]))[2:]  # the two nodes come first
    found, blank, k = [], [], 0
    while k < len(words):
        word, offset = words[k]
        param = params.get(word.lower())
        k += 1
        if param is None:
            continue
        taken = [words[k - 1]]
        if k < len(words) and words[k][0] == "=":
            taken.append(words[k])
            k += 1
        values = []
        while len(values) < param.count[1] and k < len(words):
            value = words[k][0]
            if value == "=" or value.lower() in params or value.lower() in _PARTS:
                break
            values.append(words[k])
            k += 1
        found.append(Found(param, offset, tuple(values)))
        blank += taken + values
    chars = list(text)
    for word, start in blank:
        chars[start : start + len(word)] = " " * len(word)
    return card._replace(text="".join(chars)), tuple(found)
