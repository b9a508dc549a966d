"""Conditional netlists: ``.if (condition)``, ``.elseif (condition)``, ``.else``, ``.endif``, nested.

ngspice 39 reads them so (each rule checked with ``ngspice -b``; the tests
record the decks):

* a condition is an expression in parentheses (``.if sel == 1`` is an
  error), with the comparisons ``==`` ``=`` ``!=`` ``<>`` ``<`` ``<=`` ``>``
  ``>=`` and ``&&`` ``||`` ``!``; it holds when it is not 0;
* it is evaluated where the cards are instantiated: inside a subcircuit,
  with the instance's parameters, so two instances may take different
  branches; at the top level, with the top-level parameters (defined
  anywhere in the file);
* the first branch whose condition holds is taken, else the ``.else``; the
  element cards, instances and analysis or output directives of the other
  branches are dropped;
* ``.param`` and ``.subckt`` definitions are *not* conditional: ngspice
  reads them wherever they are, so a ``.param`` in a branch not taken
  still counts (netc warns at each such card).

`read_condition` reads the cards, `netc.netlist.hierarchy` arranges the
blocks into `Conditional` items, and `taken` picks the cards of a block.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import NamedTuple

from .diagnostics import NetlistError, Span
from .expressions import Expression, parse_expression
from .limits import Limits
from .preprocess import Card
from .records import ConditionCard

__all__ = ["CONDITION_WORDS", "Conditional", "read_condition", "taken", "every_item"]

#: the directives of a conditional block
CONDITION_WORDS = frozenset({".if", ".elseif", ".else", ".endif"})


class Conditional(NamedTuple):
    """One ``.if`` ... ``.endif`` block: its branches in order, ``(condition, items)``; an ``.else``'s
    condition is None. Items are cards (records) or nested blocks."""

    branches: tuple[tuple[Expression | None, list], ...]
    span: Span


def read_condition(card: Card, *, limits: Limits = Limits()) -> ConditionCard:
    """The record of a ``.if``, ``.elseif``, ``.else`` or ``.endif`` card.

    Raises
    ------
    NetlistError
        At the card when a condition is missing or not in parentheses, or
        when ``.else`` or ``.endif`` has words after it; at the offending
        part of a condition that is not an expression.
    """
    text = card.text
    word = text.split(None, 1)[0]
    keyword = word.lower()
    rest = text[len(word) :]
    start = len(word) + len(rest) - len(rest.lstrip())
    rest = rest.strip()
    if keyword in (".else", ".endif"):
        if rest:
            raise NetlistError.at(card.span_at(start), f"{keyword}: unexpected {rest.split()[0]!r}",
                                  f"{keyword} takes nothing after it")  # fmt: skip
        return ConditionCard(keyword, None, card.span)
    if not (rest.startswith("(") and rest.endswith(")")):
        where = card.span_at(start) if rest else card.span_at(len(text))
        raise NetlistError.at(where, f"{keyword}: expected a condition in parentheses",
                              f"write {keyword} (NAME == VALUE), as ngspice needs the parentheses")  # fmt: skip
    inner = rest[1:-1]
    condition = parse_expression(inner, lambda k: card.span_at(start + 1 + k), limits=limits, what=f"{keyword}: ")
    return ConditionCard(keyword, condition, card.span)


def taken(items: list, decide: Callable[[Expression], bool]) -> Iterator:
    """The cards of ``items`` that a netlist keeps: blocks replaced by the items of the branch taken, nested ones too.

    ``decide(condition)`` says whether a condition holds; it may raise.
    """
    for item in items:
        if type(item) is not Conditional:
            yield item
            continue
        for condition, branch in item.branches:
            if condition is None or decide(condition):
                yield from taken(branch, decide)
                break


def every_item(items: list) -> Iterator:
    """Every card of ``items``, in every branch of every block."""
    for item in items:
        if type(item) is Conditional:
            for _, branch in item.branches:
                yield from every_item(branch)
        else:
            yield item
