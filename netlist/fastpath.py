"""A shortcut for the plainest element cards, so that huge flat netlists parse fast.

``R1 1 2 1k``, ``E1 1 0 2 3 10``, ``K1 L1 L2 0.9``, ``V1 1 0 5``: a card of
white-space separated words, none of the characters ``= ( ) , { } ' "`` and
neither ``opamp`` nor ``params:``, the fixed number of words of its kind and a
clean number as its last word has
one reading in ``spice.lark``, and this module builds the same record the
grammar and `netlist.transformer` build, about twenty times faster than
lark. Anything else (and any value that deserves a warning) returns None
and takes the grammar; ``tests/netlist/test_fastpath.py`` checks that the
two agree.
"""

from __future__ import annotations

import math
import re

from .elements import CCCS, CCVS, VCCS, VCVS, Capacitor, CurrentSource, Inductor, MutualInductance
from .elements import Resistor, VoltageSource
from .preprocess import Card
from .records import ElementCard

__all__ = ["fast_element"]

_SPECIAL = re.compile(r"[=(),{}'\"]")
#: a number with at most one of an exponent or a scale factor, and nothing after it
_CLEAN = re.compile(r"([+-]?(?:\d+\.?\d*|\.\d+))(?:[eE]([+-]?\d+)|(meg|[tgkmunpf]))?", re.IGNORECASE)
_SCALE = {"t": "e12", "g": "e9", "meg": "e6", "k": "e3", "m": "e-3", "u": "e-6", "n": "e-9", "p": "e-12", "f": "e-15"}
#: words the grammar keeps for itself: a card naming a node so takes the grammar (and its error)
_RESERVED = {"opamp", "params:"}
#: scale factors whose reading may be a trap for a quantity (netlist.values warns about them)
_TRAPS = {("m", "resistance"), ("f", "capacitance")}
#: first letter -> (words on the card, class, value field, quantity of the value)
_KINDS = {
    "r": (4, Resistor, "resistance", "resistance"),
    "c": (4, Capacitor, "capacitance", "capacitance"),
    "l": (4, Inductor, "inductance", "inductance"),
    "v": (4, VoltageSource, "dc", "voltage"),
    "i": (4, CurrentSource, "dc", "current"),
    "e": (6, VCVS, "gain", "ratio"),
    "g": (6, VCCS, "transconductance", "conductance"),
    "f": (5, CCCS, "gain", "ratio"),
    "h": (5, CCVS, "transresistance", "resistance"),
    "k": (4, MutualInductance, "coupling", "ratio"),
}


def fast_element(card: Card) -> ElementCard | None:
    """The record of a plain element card, or None when the card needs the grammar."""
    text = card.text
    if _SPECIAL.search(text):
        return None
    words = text.split()
    kind = _KINDS.get(words[0][0].lower())
    if kind is None or len(words) != kind[0]:
        return None
    count, cls, field, quantity = kind
    word = words[-1]
    number = _CLEAN.fullmatch(word)
    if number is None:
        return None
    scale = number[3]
    if scale is None:
        value = float(word)
    else:
        scale = scale.lower()
        if (scale, quantity) in _TRAPS:
            return None
        value = float(number[1] + _SCALE[scale])
    if not math.isfinite(value):
        return None
    if any(w.lower() in _RESERVED for w in words):
        return None
    fields = ((field, value),)
    if count == 5:
        return ElementCard(cls, words[0], (words[1], words[2]), fields, (("control", words[3]),), card.span)
    if cls is MutualInductance:
        return ElementCard(cls, words[0], (), fields, (("inductor1", words[1]), ("inductor2", words[2])), card.span)
    return ElementCard(cls, words[0], tuple(words[1:-1]), fields, (), card.span)
