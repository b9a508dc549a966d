"""Node lists in parentheses, as ngspice reads them: ``E1 (out 0) (in 0) -10`` is ``E1 out 0 in 0 -10``.

ngspice reads a card's nodes with ``INPgetNetTok``, for which ``(``, ``)``
and ``,`` separate names as white space does; so ``R1 (1 2) 1k``,
``G1 (a,b) (c,d) 1m`` and ``X1 (in 0) sub`` are valid ngspice cards (PySpice
writes them). Before the grammar reads such a card, `without_node_parentheses`
turns the parentheses and commas of its node list into spaces, one for one,
so every column stays where it was. The node list is the card's leading
nodes (and keyword) as its kind lays them out in `netc.netlist.kinds`; for
an ``X`` card, every word before its parameters. Parentheses after the node
list (a waveform's, an expression's) are left alone, and a card without a
``(`` among its nodes is returned as it is.
"""

from __future__ import annotations

from .kinds import KINDS
from .preprocess import Card

__all__ = ["without_node_parentheses"]

_SEPARATORS = "(),"
_WORD_END = " (),="


def _layouts(letter: str) -> list[tuple[tuple[int, str] | None, int]]:
    """((position, keyword) or None, number of words) of the leading node list of each kind with this
    letter, the kinds with a keyword first."""
    found = []
    for kind in KINDS:
        if kind.letter.lower() != letter or kind.instance:
            continue
        lead = []
        for field in kind.fields:
            if field.role not in ("node", "keyword"):
                break
            lead.append(field.what.strip("'") if field.role == "keyword" else None)
        keyword = next(((k, word) for k, word in enumerate(lead) if word is not None), None)
        found.append((keyword, len(lead)))
    return sorted(found, key=lambda layout: layout[0] is None)


def _words(text: str, start: int):
    """(start, end) of each word from ``start``, parentheses and commas read as white space."""
    index, size = start, len(text)
    while index < size:
        if text[index] == " " or text[index] in _SEPARATORS:
            index += 1
            continue
        end = index
        while end < size and text[end] not in _WORD_END:
            end += 1
        if end == index:  # an "=": not a node
            return
        yield index, end
        index = end


def _node_list_end(text: str, head: int) -> int | None:
    """Where the node list of the element card ``text`` (whose name ends at ``head``) ends, or None."""
    letter = text[0].lower()
    words = list(_words(text, head))
    if letter == "x":  # its pins and its subcircuit's name: every word before its parameters
        cut = next((k for k, (start, end) in enumerate(words) if text[start:end].lower() == "params:"
                    or text[end : end + 1] == "="), len(words))  # fmt: skip
        return words[cut - 1][1] if cut else None
    if letter in "efgh" and len(words) > 2 and text[slice(*words[2])].lower() == "poly":
        return words[1][1]  # E1 (out 0) POLY(2) ...: the output's two nodes; POLY(2) keeps its parentheses
    for keyword, count in _layouts(letter):
        if not count or len(words) < count:
            continue
        if keyword is None or text[slice(*words[keyword[0]])].lower() == keyword[1]:
            return words[count - 1][1]
    return None


def without_node_parentheses(card: Card) -> Card:
    """``card`` with the parentheses and commas of its node list made spaces (see the module docstring)."""
    text = card.text
    if text[0] == "." or "(" not in text:
        return card
    head = len(text.split(None, 1)[0])
    end = _node_list_end(text, head)
    if end is None or "(" not in text[head:end]:
        return card
    chars, depth = list(text), 0
    for index in range(head, len(text)):
        char = text[index]
        if index >= end and not (depth and char in " ),"):
            break
        if char == "(":
            depth += 1
        elif char == ")":
            if not depth:
                break
            depth -= 1
        elif char != ",":
            continue
        chars[index] = " "
    return card._replace(text="".join(chars))
