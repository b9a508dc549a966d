"""One card to one record: what kind of card it is, then the grammar and the Transformer.

The card's first word decides: element letters netc reads go to
``spice.lark`` (the E, F, G and H behavioural forms POLY, VALUE=, vol= and
cur= among them); TABLE, LAPLACE and the other behavioural forms, switches
and distributed devices are refused naming the element; directives are
parsed (conditions by `netc.netlist.conditionals`), ignored with a warning
(``.four``, ``.plot``...), or refused (``.func``, unknown ones, as ngspice
refuses them).
lark, the grammar and the Transformer are imported on the first card that
needs them: a netlist that `netc.netlist.fastpath` reads whole never loads them.
"""

from __future__ import annotations

import re
from functools import cache
from typing import TYPE_CHECKING

from .analysis_cards import ANALYSIS_CARD_WORDS, read_analysis_card
from .conditionals import CONDITION_WORDS, read_condition
from .diagnostics import Diagnostic, NetlistError, warning
from .fastpath import fast_element
from .kinds import KINDS, LETTERS, REFUSED_LETTERS
from .limits import Limits
from .measures import read_measure_card
from .nodelists import without_node_parentheses
from .preprocess import Card
from .records import BEHAVIOURAL_WORDS, Record
from .source_params import split_source_params
from .steps import read_step_card

if TYPE_CHECKING:
    from lark import Lark

__all__ = ["grammar", "parse_card", "reads_as_card", "PARSED_DIRECTIVES", "IGNORED_DIRECTIVES", "REFUSED_DIRECTIVES"]

#: the behavioural forms of E, F, G and H cards that netc reads (`netc.netlist.behavioural`)
_READ_BEHAVIOURAL = frozenset({"poly", "value", "vol", "cur", "laplace"})
_WORDS = re.compile(r"[^\s=(),{}'\"]+")
#: the first letters of cards netc reads (any case), and of those that may also write a behavioural source
_READ = frozenset("".join(LETTERS).lower() + ".")
_BEHAVIOURAL = frozenset(kind.letter.lower() for kind in KINDS if kind.behavioural)
#: a first word that may be an element name, tried as a card on the title line
_NAME_WITH_A_DIGIT = re.compile(rf"[{''.join(LETTERS).lower()}]\S*\d\S*")
_READ_LETTERS = ", ".join(LETTERS[:-1]) + " and " + LETTERS[-1]

PARSED_DIRECTIVES = frozenset(
    ".title .param .params .subckt .ends .include .inc .lib .endl .ic .tran .ac .dc .op .noise .sens .tf .pz "
    ".print .probe .save .options .option .opt .temp .global .if .elseif .else .endif .model .nodeset .step .meas .measure".split()
)
#: directives read by a module of their own rather than by the grammar
OWN_READERS = {".step": read_step_card}
IGNORED_DIRECTIVES = {
    ".plot": "ignored: netc does not plot from the netlist; use .print or --output",
    ".four": "ignored: netc does not run Fourier analyses",
    ".fourier": "ignored: netc does not run Fourier analyses",
    ".disto": "ignored: netc does not run distortion analyses",
    ".width": "ignored: output width does not apply",
    ".csparam": "ignored: .csparam passes values to ngspice scripts, which netc does not run",
    ".sp": "ignored: netc does not run S-parameter analyses (its ports are sources behind their z0 in every analysis)",
}
REFUSED_DIRECTIVES = {
    ".func": ".func user functions are not supported; write the expression out in braces",
}


@cache
def grammar() -> Lark:
    """The card parser, built once per process from ``spice.lark`` (see `netc.netlist.grammars`).

    lark is imported here, on first use, not with this module (see the module docstring).
    """
    from .grammars import load_grammar

    return load_grammar("spice.lark")


def _refusal(card: Card) -> str | None:
    """Why this card cannot be compiled, or None."""
    head = card.text.split(None, 1)[0]
    letter = head[0].lower()
    if letter in REFUSED_LETTERS:
        return f"{head}: {REFUSED_LETTERS[letter]}"
    if letter in _BEHAVIOURAL:
        words = _WORDS.findall(card.text)
        keyword = next((w.lower() for w in words[3:4] if w.lower() in BEHAVIOURAL_WORDS), None)
        if keyword and keyword not in _READ_BEHAVIOURAL:
            return f"{head}: {keyword.upper()} sources are not supported; netc reads VALUE=, POLY and B sources"
    if letter in _READ:
        return None
    return f"{head}: unknown element letter {head[0]!r}; netc reads {_READ_LETTERS} cards"


def parse_card(card: Card, diagnostics: list[Diagnostic], *, limits: Limits = Limits()) -> Record | None:
    """The record of ``card`` read with the grammar, or None for a directive ignored with a warning.

    (`netc.netlist.fastpath.fast_element` reads the plainest element cards faster;
    the front end tries it first.)

    Raises
    ------
    NetlistError
        At the card or the offending token when it is unsupported or malformed.
    """
    text = card.text
    head = text.split(None, 1)[0]
    if head[0] == ".":
        word = head.lower()
        if word in IGNORED_DIRECTIVES:
            diagnostics.append(warning(card.span, f"{word} {IGNORED_DIRECTIVES[word]}"))
            return None
        if word in REFUSED_DIRECTIVES:
            raise NetlistError.at(card.span, REFUSED_DIRECTIVES[word])
        if word not in PARSED_DIRECTIVES:
            raise NetlistError.at(card.span, f"unknown directive {head}", "ngspice refuses it too; check the spelling")
        if word in CONDITION_WORDS:
            return read_condition(card, limits=limits)
        if word in ANALYSIS_CARD_WORDS:
            return read_analysis_card(card)
        if word in (".meas", ".measure"):
            return read_measure_card(card, diagnostics)
        if word in OWN_READERS:
            return OWN_READERS[word](card)
    else:
        refusal = _refusal(card)
        if refusal:
            raise NetlistError.at(card.span, refusal)
        card = without_node_parentheses(card)
    card, extra = split_source_params(card)
    return _read(card, head, diagnostics, limits, extra)


def _read(card: Card, head: str, diagnostics: list[Diagnostic], limits: Limits, extra=()) -> Record:
    """The grammar's and the Transformer's record of ``card`` (both imported here, on the first card that needs them)."""
    from lark.exceptions import UnexpectedInput, VisitError

    from .lark_errors import card_syntax_error, unwrap
    from .transformer import CardTransformer

    try:
        tree = grammar().parse(card.text)
    except UnexpectedInput as exc:
        raise card_syntax_error(exc, card.text, card.span_at, head) from None
    try:
        return CardTransformer(card, diagnostics, limits, extra).transform(tree)
    except VisitError as exc:
        raise unwrap(exc) from None


def reads_as_card(line: str) -> bool:
    """Whether ``line`` would be a valid element card or directive (used on the title line).

    Only lines whose first word is a directive or an element name with a
    digit (``R1``, ``Vin2``) are tried: an ordinary title often reads as a
    valid card too ("Lab 3 question 2" is an inductor ``Lab`` from node 3 to
    node ``question``, "RC filter 1k 1u" a resistor ``RC``), but element
    names in a netlist carry a number, and titles start with a word.
    """
    words = line.split()
    if not words:
        return False
    head = words[0].lower()
    if head not in PARSED_DIRECTIVES and not _NAME_WITH_A_DIGIT.fullmatch(head):
        return False
    card = Card(line, "<title>", 1, 1)
    if fast_element(card) is not None:
        return True
    from lark.exceptions import UnexpectedInput  # the grammar's, imported with it (see the module docstring)

    try:
        grammar().parse(line)
    except UnexpectedInput:
        return False
    return True
