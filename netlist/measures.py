"""``.meas``/``.measure`` cards as ngspice 39 reads them (tran, ac and dc).

::

    .meas tran|ac|dc NAME TRIG SIG VAL=v [TD=t] [RISE|FALL|CROSS=n|LAST] TARG SIG VAL=v [...]
    .meas ... NAME TRIG AT=x TARG ...
    .meas ... NAME WHEN SIG=v|SIG2 [TD=t] [RISE|FALL|CROSS=n|LAST]
    .meas ... NAME FIND SIG WHEN SIG2=v [...]      .meas ... NAME FIND SIG AT=x
    .meas ... NAME AVG|MIN|MAX|MIN_AT|MAX_AT|PP|RMS|INTEG SIG [TD=t] [FROM=x] [TO=x]
    .meas ... NAME DERIV SIG AT=x | WHEN SIG2=v [...]
    .meas ... NAME PARAM='expression'   (of the measurements above it and the .param values)

Signals are netc's (``v(n)``, ``i(X)``) or their vector forms (``vdb(n)``...);
numbers are SPICE numbers. `netc.solvers.measure` evaluates the records.
"""

from __future__ import annotations

import re
from typing import NamedTuple

from .diagnostics import NetlistError, Span
from .preprocess import Card
from .signals import Signal, parse_signal
from .values import read_number

__all__ = ["Condition", "MeasureCard", "read_measure_card", "LAST", "KINDS"]

#: ``RISE=LAST`` and the like: the last such crossing
LAST = -2
#: the measurement keywords
KINDS = frozenset("trig when find avg min max min_at max_at pp rms integ integral deriv derivative".split())
_ANALYSES = ("tran", "ac", "dc")
_PARAMS = frozenset({"val", "td", "rise", "fall", "cross", "from", "to", "at"})


class Condition(NamedTuple):
    """Where a TRIG, TARG or WHEN takes place: ``signal`` crossing ``value`` (or ``signal2``), or ``at`` itself.

    ``count`` and ``edge`` say which crossing: the ``count``-th (``LAST`` for
    the last) ``"rise"``, ``"fall"`` or ``"cross"``; ``edge`` None is the first
    crossing of any kind. Crossings before ``td`` do not count.
    """

    signal: Signal | None = None
    value: float | None = None
    signal2: Signal | None = None
    at: float | None = None
    td: float = 0.0
    edge: str | None = None
    count: int = 1


class MeasureCard(NamedTuple):
    """One ``.meas`` card: its analysis, result name, kind (lower case) and arguments."""

    analysis: str
    name: str
    kind: str
    signal: Signal | None
    condition: Condition | None  # WHEN, FIND ... WHEN, DERIV ... WHEN, TRIG
    target: Condition | None  # TARG
    at: float | None
    start: float | None  # FROM=
    stop: float | None  # TO=
    td: float
    span: Span
    expression: object = None  # PARAM=: an `netc.netlist.expressions.Expression`


def _words(text: str) -> list[str]:
    """The card's words, ``a = b`` joined to ``a=b`` and parentheses kept whole (``v(a, b)``)."""
    text = re.sub(r"\s*=\s*", "=", text)
    text = re.sub(r"\(\s*([^()]*?)\s*\)", lambda m: "(" + re.sub(r"\s*,\s*", ",", m[1]) + ")", text)
    return text.split()


def _number(word: str, span: Span, what: str) -> float:
    number = read_number(word)
    if number is None:
        raise NetlistError.at(span, f"{what}: cannot read {word!r} as a number", "write a SPICE number (1m, 2.5k)")
    return number.value


def _signal(word: str, span: Span) -> Signal:
    try:
        return parse_signal(word, span)
    except NetlistError:
        raise NetlistError.at(span, f".meas: cannot read the signal {word!r}",
                              "write v(NODE), v(NODE1,NODE2), i(ELEMENT) or a vector form such as vdb(NODE)") from None  # fmt: skip


def _params(words: list[str], span: Span, what: str) -> dict[str, object]:
    """``NAME=value`` words (and a bare ``LAST``) as a dict; RISE/FALL/CROSS as ``("edge", (kind, count))``."""
    found: dict[str, object] = {}
    for word in words:
        key, equals, value = word.partition("=")
        key = key.lower()
        if word.lower() == "last":
            found["edge"] = ("cross", LAST)
            continue
        if not equals or key not in _PARAMS or not value:
            raise NetlistError.at(
                span, f"{what}: cannot read {word!r}", "write VAL=, TD=, RISE=, FALL=, CROSS=, FROM=, TO= or AT="
            )
        if key in ("rise", "fall", "cross"):
            count = LAST if value.lower() == "last" else _number(value, span, what)
            if count != LAST and (count != int(count) or count < 1):
                raise NetlistError.at(span, f"{what}: {key.upper()}= takes a count of at least 1 or LAST, not {value}")
            found["edge"] = (key, int(count))
        else:
            found[key] = _number(value, span, what)
    return found


def _condition(words: list[str], span: Span, what: str, *, with_val: bool) -> Condition:
    """A TRIG/TARG part (``SIG VAL=v ...`` or ``AT=x``) or a WHEN part (``SIG=v ...``)."""
    if not words:
        raise NetlistError.at(span, f"{what}: the signal is missing")
    if words[0].lower().startswith("at="):
        return Condition(at=_number(words[0][3:], span, what))
    if with_val:
        signal, rest = _signal(words[0], span), words[1:]
        params = _params(rest, span, what)
        if "val" not in params:
            raise NetlistError.at(span, f"{what}: VAL= is missing", "write TRIG v(in) VAL=0.5 RISE=1")
        value, signal2 = params["val"], None
    else:
        left, equals, right = words[0].partition("=")
        if not equals or not right:
            raise NetlistError.at(span, f"{what}: write SIG=VALUE or SIG=SIG2 after WHEN, not {words[0]!r}")
        signal = _signal(left, span)
        number = read_number(right)
        value, signal2 = (number.value, None) if number is not None else (None, _signal(right, span))
        params = _params(words[1:], span, what)
    edge, count = params.get("edge", (None, 1))
    return Condition(signal, value, signal2, params.get("at"), params.get("td", 0.0), edge, count)


_PARAM = re.compile(r"^\S+\s+(\S+)\s+(\S+)\s+param\s*=\s*(['\"{])(.*)['\"}]\s*$", re.I)


def read_measure_card(card: Card, diagnostics: list | None = None) -> MeasureCard | None:
    """The `MeasureCard` of a ``.meas``/``.measure`` card.

    A ``PARAM=`` expression netc's expressions cannot read (ngspice's ``?:``)
    is warned about in ``diagnostics`` and the card dropped (None).

    Raises
    ------
    NetlistError
        At the card, when it is not one of ngspice's forms (see the module docstring).
    """
    span = Span(card.file, card.line, card.column)
    param = _PARAM.match(card.text)
    if param is not None:
        return _param_card(param, card, span, diagnostics)
    words = _words(card.text)[1:]
    if len(words) < 3 or words[0].lower() not in _ANALYSES:
        raise NetlistError.at(span, ".meas: write .meas tran|ac|dc NAME KIND ...", "e.g. .meas tran tmax MAX v(out)")
    analysis, name, kind, rest = words[0].lower(), words[1], words[2].lower(), words[3:]
    kind = {"integral": "integ", "derivative": "deriv"}.get(kind, kind)
    what = f".meas {name}"
    if kind not in KINDS:
        raise NetlistError.at(span, f"{what}: unknown measurement {words[2]!r}",
                              "ngspice measures TRIG/TARG, WHEN, FIND, AVG, MIN, MAX, PP, RMS, INTEG and DERIV")  # fmt: skip
    if kind == "when":
        return MeasureCard(analysis, name, kind, None, _condition(rest, span, what, with_val=False), None,
                           None, None, None, 0.0, span)  # fmt: skip
    if kind == "trig":
        lower = [w.lower() for w in rest]
        if "targ" not in lower:
            raise NetlistError.at(span, f"{what}: TRIG needs its TARG", "write ... TARG v(out) VAL=0.5 RISE=1")
        split = lower.index("targ")
        trig = _condition(rest[:split], span, what + " TRIG", with_val=True)
        targ = _condition(rest[split + 1 :], span, what + " TARG", with_val=True)
        return MeasureCard(analysis, name, kind, None, trig, targ, None, None, None, 0.0, span)
    if not rest:
        raise NetlistError.at(span, f"{what}: the signal is missing")
    signal, rest = _signal(rest[0], span), rest[1:]
    if kind in ("find", "deriv"):
        if rest and rest[0].lower() == "when":
            return MeasureCard(analysis, name, kind, signal, _condition(rest[1:], span, what, with_val=False), None,
                               None, None, None, 0.0, span)  # fmt: skip
        params = _params(rest, span, what)
        if "at" not in params:
            raise NetlistError.at(
                span, f"{what}: {kind.upper()} needs AT= or WHEN", f"write {kind.upper()} v(out) AT=1m"
            )
        return MeasureCard(analysis, name, kind, signal, None, None, params["at"], None, None, 0.0, span)
    params = _params(rest, span, what)
    return MeasureCard(analysis, name, kind, signal, None, None, None, params.get("from"), params.get("to"),
                       params.get("td", 0.0), span)  # fmt: skip


def _param_card(match, card: Card, span: Span, diagnostics: list | None) -> MeasureCard | None:
    """``.meas ANALYSIS NAME PARAM='expression'``."""
    from .diagnostics import warning
    from .expressions import parse_expression

    analysis, name, text = match[1].lower(), match[2], match[4]
    if analysis not in _ANALYSES:
        raise NetlistError.at(span, ".meas: write .meas tran|ac|dc NAME PARAM='expression'")
    try:
        expression = parse_expression(text, lambda offset: span, what=f".meas {name}: ")
    except NetlistError as exc:
        if diagnostics is not None:
            diagnostics.append(warning(span, f".meas {name} ignored: {exc.diagnostics[0].message}",
                                       "netc's expressions have no ?: ; write the test as a separate measurement"))  # fmt: skip
        return None
    return MeasureCard(analysis, name, "param", None, None, None, None, None, None, 0.0, span, expression)
