"""``.noise``, ``.sens``, ``.tf`` and ``.pz``: the cards, read, and the analyses they give the `Circuit`.

The four cards as ngspice 39 reads them::

    .noise v(out[,ref]) src dec|oct|lin points fstart fstop [points_per_summary]
    .sens v(out[,ref])|i(vsrc) [ac dec|oct|lin points fstart fstop]
    .tf v(out[,ref])|i(vsrc) src
    .pz in+ in- out+ out- vol|cur pol|zer|pz

Each card is read into a record (`read_analysis_card`, at the card's
position; a malformed card is an error at its offending word), and the
record becomes an analysis once the circuit is flat (`assemble_analysis`,
which checks the nodes and sources against it). Values may be numbers with
scale factors or expressions in braces, evaluated with the top-level
parameters.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from typing import NamedTuple

from .diagnostics import NetlistError, Span
from .expressions import Expression, parse_expression
from .preprocess import Card
from .signals import Signal
from .values import read_number

__all__ = [
    "ANALYSIS_CARD_WORDS",
    "AnalysisCard",
    "NoiseAnalysis",
    "SensitivityAnalysis",
    "TransferAnalysis",
    "PoleZeroAnalysis",
    "read_analysis_card",
    "assemble_analysis",
]

#: the directives this module reads
ANALYSIS_CARD_WORDS = frozenset({".noise", ".sens", ".tf", ".pz"})
_SWEEPS = ("dec", "oct", "lin")
#: a word, or a signal v(a[,b]) / i(x) written with or without spaces
_TOKEN = re.compile(r"[vVIi]\s*\(\s*[^(),\s]+\s*(?:,\s*[^(),\s]+\s*)?\)|\{[^{}]*\}|'[^']*'|[^\s,]+")
_SIGNAL = re.compile(r"(?P<kind>[vViI])\s*\(\s*(?P<a>[^,()\s]+)\s*(?:,\s*(?P<b>[^,()\s]+)\s*)?\)")


class _Word(NamedTuple):
    text: str
    span: Span


class AnalysisCard(NamedTuple):
    """One of the four cards: its keyword, its words (with positions) and the whole card's position."""

    keyword: str
    words: tuple[_Word, ...]
    span: Span


@dataclass(frozen=True)
class NoiseAnalysis:
    """``.noise v(out[,ref]) src dec|oct|lin points fstart fstop [points_per_summary]``; frequencies in Hz.

    ``output`` is the voltage whose noise is computed, ``source`` the
    independent source the input-referred noise is referred to.
    """

    output: Signal
    source: str
    variation: str
    points: int
    fstart: float
    fstop: float
    summary: int | None = None
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class SensitivityAnalysis:
    """``.sens OUT [ac dec|oct|lin points fstart fstop]``: DC (``ac`` is None) or AC sensitivities of OUT."""

    output: Signal
    ac: tuple[str, int, float, float] | None = None
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class TransferAnalysis:
    """``.tf OUT src``: the DC transfer function from ``source`` to ``output``, with input and output resistances."""

    output: Signal
    source: str
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class PoleZeroAnalysis:
    """``.pz in+ in- out+ out- vol|cur pol|zer|pz``: poles and/or zeros of v(out+,out-) over the input.

    ``input_kind`` is ``"vol"`` (a voltage between in+ and in-) or ``"cur"``
    (a current pushed from in+ through the input to in-); ``find`` is
    ``"pol"``, ``"zer"`` or ``"pz"``.
    """

    input_nodes: tuple[str, str]
    output_nodes: tuple[str, str]
    input_kind: str
    find: str
    span: Span | None = field(default=None, compare=False, repr=False)

    @property
    def output(self) -> Signal:
        plus, minus = self.output_nodes
        return Signal("v", plus, None if minus == "0" else minus, self.span)


# -- reading ---------------------------------------------------------------------------


def read_analysis_card(card: Card) -> AnalysisCard:
    """The words of a ``.noise``/``.sens``/``.tf``/``.pz`` card, each with its position, checked for count.

    Raises
    ------
    NetlistError
        At the card when it has too few or too many words.
    """
    keyword = card.text.split(None, 1)[0].lower()
    words = tuple(_Word(m.group(), card.span_at(m.start())) for m in _TOKEN.finditer(card.text))[1:]
    fewest, most, usage = _ARITY[keyword]
    if not fewest <= len(words) <= most:
        where = words[most].span if len(words) > most else card.span
        hint = f"write {usage}"
        if keyword == ".pz" and words and _SIGNAL.fullmatch(words[0].text):
            hint += " (ngspice's form: four nodes; '.pz v(out) src' is another simulator's)"
        raise NetlistError.at(where, f"{keyword}: {'too many' if len(words) > most else 'too few'} words", hint)
    return AnalysisCard(keyword, words, card.span)


_ARITY = {
    ".noise": (6, 7, ".noise v(out[,ref]) src dec|oct|lin points fstart fstop [points_per_summary]"),
    ".sens": (1, 6, ".sens v(out[,ref]) or .sens v(out) ac dec|oct|lin points fstart fstop"),
    ".tf": (2, 2, ".tf v(out[,ref]) src or .tf i(vsrc) src"),
    ".pz": (6, 6, ".pz in+ in- out+ out- vol|cur pol|zer|pz"),
}


# -- assembling ------------------------------------------------------------------------


def assemble_analysis(card: AnalysisCard, assembler):
    """The analysis of ``card`` in the flat circuit ``assembler`` holds (`netc.netlist.assemble`).

    ``assembler`` answers ``node(name)`` (the circuit's spelling or None),
    ``by_name`` (element by lower-case name) and ``value(value, what)``.

    Raises
    ------
    NetlistError
        At the offending word: an unknown node or source, a bad sweep.
    """
    return _BUILDERS[card.keyword](card, assembler)


def _noise(card: AnalysisCard, asm) -> NoiseAnalysis:
    words = card.words
    output = _signal(words[0], asm, ".noise", currents=False)
    source = _source(words[1], asm, ".noise")
    variation, points, fstart, fstop = _sweep(words[2:6], asm, ".noise", card)
    summary = None
    if len(words) > 6:
        summary = _whole(words[6], asm, ".noise", "the points per summary", least=0)
    return NoiseAnalysis(output, source, variation, points, fstart, fstop, summary or None, card.span)


def _sens(card: AnalysisCard, asm) -> SensitivityAnalysis:
    words = card.words
    output = _signal(words[0], asm, ".sens", currents=True)
    if len(words) == 1:
        return SensitivityAnalysis(output, None, card.span)
    if words[1].text.lower() == "dc" and len(words) == 2:
        return SensitivityAnalysis(output, None, card.span)
    if words[1].text.lower() != "ac" or len(words) != 6:
        raise NetlistError.at(words[1].span, f".sens: expected 'ac' and a sweep after the output, not {words[1].text!r}",
                              "write .sens v(out) or .sens v(out) ac dec 10 1 1meg")  # fmt: skip
    return SensitivityAnalysis(output, _sweep(words[2:6], asm, ".sens ac", card), card.span)


def _tf(card: AnalysisCard, asm) -> TransferAnalysis:
    output = _signal(card.words[0], asm, ".tf", currents=True)
    return TransferAnalysis(output, _source(card.words[1], asm, ".tf"), card.span)


def _pz(card: AnalysisCard, asm) -> PoleZeroAnalysis:
    words = card.words
    nodes = [_node(word, asm, ".pz") for word in words[:4]]
    kind, find = words[4].text.lower(), words[5].text.lower()
    if kind not in ("vol", "cur"):
        raise NetlistError.at(words[4].span, f".pz: the input is 'vol' or 'cur', not {words[4].text!r}",
                              "vol: a voltage between in+ and in-; cur: a current into them")  # fmt: skip
    if find not in ("pol", "zer", "pz"):
        raise NetlistError.at(words[5].span, f".pz: expected 'pol', 'zer' or 'pz', not {words[5].text!r}")
    if nodes[0] == nodes[1]:
        raise NetlistError.at(words[1].span, f".pz: the input nodes are both {nodes[0]!r}")
    if nodes[2] == nodes[3]:
        raise NetlistError.at(words[3].span, f".pz: the output nodes are both {nodes[2]!r}")
    return PoleZeroAnalysis((nodes[0], nodes[1]), (nodes[2], nodes[3]), kind, find, card.span)


_BUILDERS = {".noise": _noise, ".sens": _sens, ".tf": _tf, ".pz": _pz}


def _node(word: _Word, asm, what: str) -> str:
    node = asm.node(word.text)
    if node is None:
        raise NetlistError.at(word.span, f"{what}: no node {word.text!r} in the circuit")
    return node


def _signal(word: _Word, asm, what: str, *, currents: bool) -> Signal:
    match = _SIGNAL.fullmatch(word.text)
    if match is None or (match["kind"].lower() == "i" and (match["b"] is not None or not currents)):
        forms = "v(NODE), v(NODE1,NODE2) or i(VSOURCE)" if currents else "v(NODE) or v(NODE1,NODE2)"
        raise NetlistError.at(word.span, f"{what}: cannot read the output {word.text!r}", f"write {forms}")
    if match["kind"].lower() == "i":
        element = asm.by_name.get(match["a"].lower())
        if element is None or element.kind != "vsource":
            raise NetlistError.at(word.span, f"{what}: {match['a']!r} is not a voltage source",
                                  "i(...) names a voltage source, as in ngspice")  # fmt: skip
        return Signal("i", element.name, None, word.span)
    nodes = [_node(_Word(name, word.span), asm, what) for name in (match["a"], match["b"]) if name is not None]
    minus = nodes[1] if len(nodes) > 1 and nodes[1] != "0" else None
    return Signal("v", nodes[0], minus, word.span)


def _source(word: _Word, asm, what: str) -> str:
    element = asm.by_name.get(word.text.lower())
    if element is None or element.kind not in ("vsource", "isource"):
        raise NetlistError.at(word.span, f"{what}: {word.text!r} is not an independent source",
                              "name a V or I source of the circuit")  # fmt: skip
    return element.name


def _number(word: _Word, asm, what: str) -> float:
    text = word.text
    if text[:1] in "{'":
        expression: Expression = parse_expression(text[1:-1], lambda offset: word.span, what=f"{what}: ")
        return asm.value(expression, f"{what}: ")
    number = read_number(text)
    if number is None:
        raise NetlistError.at(word.span, f"{what}: expected a number, not {text!r}")
    return number.value


def _whole(word: _Word, asm, what: str, name: str, *, least: int) -> int:
    value = _number(word, asm, what)
    if value != int(value) or value < least:
        raise NetlistError.at(word.span, f"{what}: {name} must be a whole number of at least {least}, not {value:g}")
    return int(value)


def _sweep(words, asm, what: str, card: AnalysisCard) -> tuple[str, int, float, float]:
    variation = words[0].text.lower()
    if variation not in _SWEEPS:
        raise NetlistError.at(words[0].span, f"{what}: the sweep is dec, oct or lin, not {words[0].text!r}")
    points = _whole(words[1], asm, what, "the number of points", least=1)
    fstart, fstop = _number(words[2], asm, what), _number(words[3], asm, what)
    if fstart <= 0 and variation != "lin":
        raise NetlistError.at(words[2].span, f"{what}: the start frequency must be positive, not {fstart:g}")
    if fstart < 0 or fstop < fstart:
        raise NetlistError.at(
            words[3].span, f"{what}: the sweep {fstart:g} Hz to {fstop:g} Hz goes backwards or below 0"
        )
    octaves = {"dec": math.log10, "oct": math.log2}.get(variation)
    count = points if octaves is None else points * octaves(fstop / fstart) + 1
    asm.check_points(card, what, count, f"frequencies from {fstart:g} Hz to {fstop:g} Hz", "give fewer points")
    return variation, points, fstart, fstop
