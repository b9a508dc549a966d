"""A shortcut for the plainest cards, so that huge flat netlists parse fast (and without lark).

``R1 1 2 1k``, ``E1 1 0 2 3 10``, ``K1 L1 L2 0.9``, ``V1 1 0 5``: a card of
white-space separated words, none of the characters ``= ( ) , { } ' "``,
neither ``opamp``, ``transformer``, ``gyrator`` nor ``params:`` nor a behavioural keyword as an E, G, F or
H card's fourth word, the fixed number of words of its kind and a
clean number of a normal size as its last word has
one reading in ``spice.lark``; so has an independent source written as a
course writes it, ``V1 1 0 DC 0 AC 1 [phase] [PULSE(0 1 0 1u 1u 1 2)]``
(each part optional, in that order, clean numbers; the waveform written
``KIND(a b ...)`` with as many numbers as it takes), and so have
``.ac dec 10 1 1meg``, ``.tran 1u 1m [tstart [tmax]] [uic]`` and
``.save v(a) v(a,b) i(V1)``; and so has a device card of clean words,
``Q1 c b e qmod 2``, ``M1 d g s b nch w=10u l=1u`` (its nodes, its model, an
area, OFF, then ``name=value`` parameters of one clean number each); and so
has a device's model card of clean numbers, ``.model qn NPN(IS=1f BF=120)``
(its name, a device model type, then ``key=number`` words, in one pair of
parentheses or none); and so has ``.op`` alone. This
module builds the same record the
grammar and `netc.netlist.transformer` build, about twenty times faster than
lark, and without importing it. Anything else (and any value that deserves
a warning) returns None and takes the grammar;
``tests/netlist/test_fastpath.py`` checks that the two agree.
"""

from __future__ import annotations

import math
import re
import sys

from .card import Card
from .kinds import KINDS
from .records import (
    AC_SWEEPS,
    ANALYSIS_WORDS,
    BEHAVIOURAL_WORDS,
    WAVEFORMS,
    AcCard,
    ElementCard,
    ModelCard,
    OpCard,
    OutputsCard,
    Positional,
    Record,
    TranCard,
    WaveformCard,
)

__all__ = ["fast_element", "fast_elements"]

#: a clean number: the mantissa, then at most one of an exponent or a scale factor
_NUMBER = re.compile(r"(([+-]?(?:\d+\.?\d*|\.\d+))(?:[eE][+-]?\d+|(meg|[tgkmunpf]))?)", re.IGNORECASE | re.ASCII)
#: white space other than plain spaces (the front end has made it spaces; other callers may not have)
_ODD_SPACE = re.compile(r"[^\S ]")
#: what ends a word besides spaces, or odd white space: a card holding one is not plain
_SEPARATOR = re.compile(r"[=(),{}'\"]|" + _ODD_SPACE.pattern)
_SCALE = {"t": "e12", "g": "e9", "meg": "e6", "k": "e3", "m": "e-3", "u": "e-6", "n": "e-9", "p": "e-12", "f": "e-15"}
#: scale factors whose reading may be a trap for a quantity (netc.netlist.values warns about them)
_TRAPS = {("m", "resistance"), ("f", "capacitance")}


def _layouts() -> dict[str, tuple]:
    """First letter (either case) -> how its plain card reads, from `netc.netlist.kinds`.

    Each layout is (words on the card, kind, its name, value attribute,
    quantity of the value, positions of the nodes, (attribute, position) of
    the references).
    """
    layouts: dict[str, tuple] = {}
    for kind in KINDS:
        if not kind.plain:
            continue
        if kind.letter in layouts:
            raise ValueError(f"two kinds have plain {kind.letter} cards")
        value = kind.fields[-1]
        nodes = tuple(k + 1 for k, f in enumerate(kind.fields) if f.role == "node")
        refs = tuple((f.attribute, k + 1) for k, f in enumerate(kind.fields) if f.role == "ref")
        layout = (len(kind.fields) + 1, kind, kind.name, value.attribute, value.quantity, nodes, refs)
        layouts[kind.letter] = layouts[kind.letter.lower()] = layout
    return layouts


_KINDS = _layouts()
_SOURCE_LETTERS = "".join(kind.letter.lower() for kind in KINDS if kind.source)
#: ``name n+ n- [[DC] value] [AC magnitude [phase]]`` of an independent source, clean words
_SOURCE = re.compile(rf"[{_SOURCE_LETTERS}][^\s=(),{{}}'\"]*(?: +[^\s=(),{{}}'\"]+){{2,7}}", re.IGNORECASE | re.ASCII)
#: ``PULSE(0 1 0 1u 1u 1 2)`` at the end of a card: the keyword, then clean words in parentheses
_WAVEFORM = re.compile(r" +(pulse|sin|exp|pwl)\(([^\s=(),{}'\"]+(?: +[^\s=(),{}'\"]+)*)\)\Z", re.IGNORECASE | re.ASCII)
#: ``v(a)``, ``v(a,b)`` or ``i(V1)`` on an output card: kind, then one or two clean words
_SIGNAL = re.compile(r"([vi])\(([^\s=(),{}'\"]+)(?:,([^\s=(),{}'\"]+))?\)", re.IGNORECASE | re.ASCII)
_WORD = re.compile(r"\S+")
#: a device's kind by its letter, with the number of nodes every card of it has
_DEVICES = {kind.letter: (kind, len(kind.required) - 1) for kind in KINDS if kind.models}
#: a word the grammar reads as a VALUE token (a positional word that is a number)
_VALUE_WORD = re.compile(r"[+-]?\.?\d")


def _value(number: str, mantissa: str, scale: str | None, quantity: str | None) -> float | None:
    """The number's value, or None when it deserves a warning (a scale-factor trap, no normal size)."""
    if scale is None:
        value = float(number)
    else:
        scale = scale.lower()
        if (scale, quantity) in _TRAPS:
            return None
        value = float(mantissa + _SCALE[scale])
    if not (math.isfinite(value) and (abs(value) >= sys.float_info.min or not float(mantissa))):
        return None  # too large, too small (underflow) or subnormal: the grammar path says so
    return value


def _word_value(word: str, quantity: str | None) -> float | None:
    match = _NUMBER.fullmatch(word)
    return None if match is None else _value(*match.groups(), quantity)


def _word_values(words: list[str], quantity: str | None) -> tuple[float, ...] | None:
    """The values of ``words``, or None when one of them needs the grammar."""
    values = tuple(_word_value(word, quantity) for word in words)
    return None if None in values else values


#: the card keywords that stay reserved (``E1 1 0 opamp 2 3``, ``E1 1 0 transformer 2 0 10``)
_KEYWORDS = ("opamp", "transformer", "gyrator")
#: a letter of each of them and of ``params:``: a card without one needs no closer look
_KEYWORD_LETTERS = frozenset("pPfFyY")
#: those letters and the separators of `_SEPARATOR`: a printable card (so no odd white space) without any of
#: them needs no closer look at all
_CLEAR = _KEYWORD_LETTERS | frozenset("=(),{}'\"")


def _plain(body: str) -> bool:
    """No word the grammar reads as a keyword of another card shape."""
    low = body.lower()
    if "params:" in low:
        return False
    return not any(word in low and word in low.split() for word in _KEYWORDS)


def _waveform(card: Card, match: re.Match) -> WaveformCard | None:
    """The record of the waveform `_WAVEFORM` found, or None when its count of values is wrong or one is not clean."""
    kind, words = match[1].lower(), match[2].split()
    cls, least, most = WAVEFORMS[kind]
    if len(words) < least or (most is not None and len(words) > most) or kind == "pwl" and len(words) % 2:
        return None
    args = _word_values(words, None)
    return None if args is None else WaveformCard(cls, args, (), card.span_at(match.start(1)))


def _source(card: Card) -> ElementCard | None:
    """The record of ``V1 1 0 DC 0 AC 1 [phase] [PULSE(...)]`` (each part optional, in that order), or None."""
    text, wave = card.text, None
    if text[-1] == ")":
        wave = _WAVEFORM.search(text)
        if wave is None:
            return None
        text = text[: wave.start()]
    if _SOURCE.fullmatch(text) is None or not _plain(text):
        return None
    if wave is not None:
        wave = _waveform(card, wave)
        if wave is None:
            return None
    head, n1, n2, *rest = text.split()
    _, _, name, _, quantity, _, _ = _KINDS[head[0]]
    fields = []
    if rest and rest[0].lower() != "ac":
        rest = rest[1:] if rest[0].lower() == "dc" else rest
        dc = _word_value(rest[0], quantity) if rest else None
        if dc is None:
            return None
        fields.append(("dc", dc))
        rest = rest[1:]
    if rest:
        if rest[0].lower() != "ac" or len(rest) not in (2, 3):
            return None
        magnitude, phase = _word_value(rest[1], quantity), _word_value(rest[2], None) if len(rest) == 3 else 0.0
        if magnitude is None or phase is None:
            return None
        fields += [("ac_magnitude", magnitude), ("ac_phase", phase)]
    if wave is not None:
        fields.append(("waveform", wave))
    if not fields:
        return None
    return ElementCard(name, head, (n1, n2), tuple(fields), (), card[1:4])


def _ac(card: Card) -> AcCard | None:
    """The record of ``.ac dec|oct|lin points fstart fstop``, or None."""
    words = card.text.split()
    if len(words) != 5 or words[1].lower() not in AC_SWEEPS:
        return None
    values = (_word_value(words[2], None), _word_value(words[3], "frequency"), _word_value(words[4], "frequency"))
    return None if None in values else AcCard(words[1].lower(), *values, card.span)


def _tran(card: Card) -> TranCard | None:
    """The record of ``.tran tstep tstop [tstart [tmax]] [uic]``, or None."""
    _, *words = card.text.split()
    uic = bool(words) and words[-1].lower() == "uic"
    values = _word_values(words[:-1] if uic else words, "time")
    if values is None or not 2 <= len(values) <= 4:
        return None
    return TranCard(values, uic, card.span)


def _outputs(card: Card) -> OutputsCard | None:
    """The record of ``.save``, ``.print`` or ``.probe`` with ``v(a)``, ``v(a,b)``, ``i(V1)`` and analysis names, or None."""
    signals = []
    words = _WORD.finditer(card.text)
    next(words)  # the directive
    for word in words:
        match = _SIGNAL.fullmatch(word[0])
        if match is not None and (match[1] in "vV" or match[3] is None):
            signals.append((match[1].lower(), match[2], match[3], card.span_at(word.start())))
        elif match is not None or word[0].lower() not in ANALYSIS_WORDS:
            return None
    return OutputsCard(tuple(signals), card.span)


def _device(card: Card) -> ElementCard | None:
    """The record of a device card of clean words (see the module docstring), or None."""
    text = card.text
    kind, count = _DEVICES[text[0].upper()]
    if not _BRACKETS.isdisjoint(text) or not _plain(text):
        return None
    words = text.split()  # (spaces only: `_other` sent a card with other white space to the grammar)
    if len(words) < count + 2:
        return None
    at = 0
    for word in words[: count + 1]:  # each word's place: the next place it is found
        at = text.find(word, at) + len(word)
    if "=" in text[:at]:
        return None
    named = _PARAMS[kind.name]
    positional, params, off = [], [], False
    for word in words[count + 1 :]:
        start = at = text.find(word, at)
        at += len(word)
        if "=" in word:
            key, _, written = word.partition("=")
            param = named.get(key.lower())
            if param is None or param.name == "off" or param.ignored or param.count != (1, 1) or not written:
                return None
            value = _word_value(written, param.quantity)
            if value is None:
                return None
            params.append((param.attribute, value))
        elif params or word.lower() == "off" and not positional:
            return None
        elif word.lower() == "off":
            off = True
        else:
            value = None
            if _VALUE_WORD.match(word):
                value = _word_value(word, "ratio")
                if value is None:
                    return None
            positional.append(Positional((word, value, card.span_at(start))))
    if not positional:  # no model name: the grammar's error says so
        return None
    fields = (("positional", tuple(positional)), *((("off", True),) if off else ()), *params)
    nodes = tuple(map(sys.intern, words[1 : count + 1]))
    return ElementCard(kind.name, words[0], nodes, fields, (), card[1:4])


#: the characters that make a device card the grammar's
_BRACKETS = frozenset("(),{}'\"")
#: each device kind's parameters by name (the first of a name, as a search of ``kind.params`` finds it)
_PARAMS = {kind.name: {p.name: p for p in reversed(kind.params)} for kind, _ in _DEVICES.values()}


#: the device model types (``NPN``...), upper case
_DEVICE_MODELS = frozenset(model for kind in KINDS for model in kind.models if kind.nonlinear)
#: an identifier: a model's name or type, a parameter's key
_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def _model(card: Card) -> ModelCard | None:
    """The record of ``.model NAME TYPE(key=number ...)`` (the parentheses optional), or None."""
    text = card.text
    if any(char in text for char in ",{}'\""):
        return None
    opened = text.find("(")
    if opened >= 0 and (text.count("(") != 1 or text.count(")") != 1 or text[-1] != ")"):
        return None
    if opened < 0 and ")" in text:
        return None
    head = text[:opened] if opened >= 0 else text
    words = [(match[0], match.start()) for match in _WORD.finditer(head)]
    if len(words) < 3 or any(_IDENTIFIER.fullmatch(word) is None for word, _ in words[1:3]):
        return None
    (_, _), (name, _), (kind, _) = words[:3]
    if kind.upper() not in _DEVICE_MODELS or (opened >= 0 and len(words) != 3):
        return None
    params = []
    items = words[3:] if opened < 0 else [(m[0], opened + 1 + m.start()) for m in _WORD.finditer(text[opened + 1 : -1])]
    for word, at in items:
        key, equals, written = word.partition("=")
        if not equals or _IDENTIFIER.fullmatch(key) is None:
            return None
        value = _word_value(written, None)
        if value is None:
            return None
        params.append((key, value, card.span_at(at)))
    return ModelCard(name, kind.upper(), tuple(params), card.span)


def _op(card: Card) -> OpCard | None:
    """The record of ``.op`` with nothing after it, or None (what follows is the grammar's error)."""
    return OpCard(card.span) if len(card.text.split()) == 1 else None


#: directive -> its reader
_DIRECTIVES = {".ac": _ac, ".tran": _tran, ".save": _outputs, ".print": _outputs, ".probe": _outputs,
               ".model": _model, ".op": _op}  # fmt: skip


def _other(card: Card) -> Record | None:
    """The record of a card that is not an element's name, nodes and clean value: a directive or a source with more parts, or None."""
    text = card.text
    if _ODD_SPACE.search(text) is not None:
        return None
    if text[0].upper() in _DEVICES:
        return _device(card)
    if text[0] != ".":
        return _source(card)
    read = _DIRECTIVES.get(text.split(None, 1)[0].lower())
    return None if read is None or not _plain(text) else read(card)


def fast_element(card: Card) -> Record | None:
    """The record of a plain card, or None when the card needs the grammar."""
    return fast_elements([card])[0]


def fast_elements(cards: list[Card]) -> list[Record | None]:
    """`fast_element` of every card, in one loop.

    A value written on many cards (``1k``) is read once, and its cards share
    one ``fields`` tuple: two objects fewer a card for the garbage collector.
    A card that is printable and holds no character of `_CLEAR` (one quick
    test) can hold neither a separator nor a keyword; any other takes the
    regular expressions.
    """
    kinds, new, intern, separator, number, clear = (_KINDS, tuple.__new__, sys.intern, _SEPARATOR.search,
                                                    _NUMBER.fullmatch, _CLEAR.isdisjoint)  # fmt: skip
    shared: dict[tuple[str, str, str], tuple | None] = {}  # (number, field, quantity) -> fields, None for the grammar
    records: list[Record | None] = []
    append = records.append
    for card in cards:
        text = card.text
        words = text.split()
        kind = kinds.get(text[0])
        if kind is None or len(words) != kind[0]:
            append(_other(card))
            continue
        plain = text.isprintable() and clear(text)
        if not plain and separator(text) is not None:
            append(_other(card))
            continue
        count, spec, name, field, quantity, node_at, ref_at = kind
        key = (words[-1], field, quantity)
        fields = shared.get(key, key)
        if fields is key:
            match = number(key[0])
            value = None if match is None else _value(*match.groups(), quantity)
            fields = shared[key] = None if value is None else ((field, value),)
        if fields is None:
            append(_other(card))
            continue
        if not plain and not _KEYWORD_LETTERS.isdisjoint(text) and not _plain(text):
            append(None)
            continue
        if spec.behavioural and words[3].lower() in BEHAVIOURAL_WORDS:  # E1 1 0 poly 2 ...: the grammar refuses it
            append(None)
            continue
        where = card[1:4]  # file, line, column
        # node names recur on several cards: one string each (less memory, and hashed once)
        if node_at == (1, 2) and not ref_at:
            refs, nodes = (), (intern(words[1]), intern(words[2]))  # a third of tuple(map(intern, words))'s time
        else:
            refs = tuple((attribute, words[k]) for attribute, k in ref_at)
            nodes = tuple(intern(words[k]) for k in node_at)
        append(new(ElementCard, (name, words[0], nodes, fields, refs, where)))
    return records
