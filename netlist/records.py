"""What one parsed card says, before parameters are evaluated and subcircuits expanded.

A value here is a float (a number read from the card) or an `Expression`
still to be evaluated in the scope where the card is instantiated. The
tables both readers of cards share (`netc.netlist.transformer` and
`netc.netlist.fastpath`) are here too.
"""

from __future__ import annotations

from typing import NamedTuple

from .diagnostics import Span
from .elements import Element
from .expressions import Expression
from .kinds import KINDS
from .waveforms import Exponential, PiecewiseLinear, Pulse, Sine

__all__ = [
    "Value",
    "ELEMENT_KINDS",
    "WAVEFORMS",
    "AC_SWEEPS",
    "ANALYSIS_WORDS",
    "BEHAVIOURAL_WORDS",
    "ElementCard",
    "Positional",
    "WaveformCard",
    "ParamDef",
    "ParamCard",
    "SubcktCard",
    "EndsCard",
    "IncludeCard",
    "LibCard",
    "EndlCard",
    "IcCard",
    "NodesetCard",
    "ModelCard",
    "TranCard",
    "AcCard",
    "DcCard",
    "OpCard",
    "OutputsCard",
    "OptionsCard",
    "TempCard",
    "GlobalCard",
    "TitleCard",
    "ConditionCard",
    "Record",
]

Value = float | Expression
#: element kind -> class (`netc.netlist.kinds` says the rest)
ELEMENT_KINDS: dict[str, type[Element]] = {kind.name: kind.cls for kind in KINDS}
#: waveform keyword -> (class, fewest and most positional arguments; None: no limit)
WAVEFORMS = {"pulse": (Pulse, 2, 8), "sin": (Sine, 2, 6), "exp": (Exponential, 2, 6), "pwl": (PiecewiseLinear, 2, None)}
#: the sweep types of ``.ac``
AC_SWEEPS = ("dec", "oct", "lin")
#: analysis names a ``.print`` card may carry (``.print tran v(3)``), skipped without a warning
ANALYSIS_WORDS = frozenset({"tran", "ac", "dc", "op", "noise", "disto", "tf", "sens", "pz"})
#: words that make an E, G, F or H card behavioural when they come fourth (``E1 1 0 poly 2 ...``)
BEHAVIOURAL_WORDS = frozenset(
    {"poly", "value", "table", "laplace", "freq", "vol", "cur", "and", "or", "nand", "nor", "ch"}
)


class Positional(tuple):
    """A device card's word after its fixed nodes: ``(text, value or None, span)``, value its reading as a
    value; which word is the model is decided when the hierarchy is flattened (`netc.netlist.devices`)."""

    __slots__ = ()


class WaveformCard(NamedTuple):
    """``PULSE(...)``, ``SIN(...)``, ``EXP(...)`` or ``PWL(...)`` with unevaluated arguments."""

    cls: type
    args: tuple[Value, ...]
    named: tuple[tuple[str, Value], ...]
    span: Span


class ElementCard(NamedTuple):
    """An element card: kind, name, nodes (in the class's field order) and other fields.

    ``refs`` name other elements (F/H controls, K inductors); they are
    resolved in the scope of the instance that holds the card. For an ``X``
    card the kind is ``"subckt"``, ``nodes`` are its pins and ``fields``
    holds ``subckt`` (the name) and ``params`` (a tuple of `ParamDef`).
    ``where`` is ``(file, line, column)``, an exact tuple of a string and
    numbers, which the garbage collector stops tracking (a `Span` a card
    would be a million more tracked objects; the record itself, a named
    tuple, stays tracked).
    """

    kind: str
    name: str
    nodes: tuple[str, ...]
    fields: tuple[tuple[str, object], ...]
    refs: tuple[tuple[str, str], ...]
    where: tuple[str, int, int]

    @property
    def cls(self) -> type[Element]:
        """The element class the card builds."""
        return ELEMENT_KINDS[self.kind]

    @property
    def span(self) -> Span:
        return Span(*self.where)


class ParamDef(NamedTuple):
    """``name=value`` on a ``.param``, ``.subckt`` or ``X`` card."""

    name: str
    value: Expression
    span: Span


class ParamCard(NamedTuple):
    params: tuple[ParamDef, ...]
    span: Span


class SubcktCard(NamedTuple):
    """``.subckt name pins... [params: a=1 ...]``."""

    name: str
    pins: tuple[str, ...]
    params: tuple[ParamDef, ...]
    span: Span


class EndsCard(NamedTuple):
    name: str | None
    span: Span


class IncludeCard(NamedTuple):
    path: str
    span: Span


class LibCard(NamedTuple):
    """``.lib file section`` (a reference) or ``.lib section`` (in a library: where it starts)."""

    path: str
    section: str | None
    span: Span


class EndlCard(NamedTuple):
    name: str | None
    span: Span


class IcCard(NamedTuple):
    """``.ic v(n)=x ...``: (node, value, span) triples."""

    items: tuple[tuple[str, Value, Span], ...]
    span: Span


class NodesetCard(NamedTuple):
    """``.nodeset v(n)=x ...``: (node, value, span) triples, the Newton guesses of the operating point."""

    items: tuple[tuple[str, Value, Span], ...]
    span: Span


class ModelCard(NamedTuple):
    """``.model NAME TYPE(PARAM=value ...)``, with or without the parentheses.

    ``type`` is upper case (``NPN``). Each parameter is (name as written,
    value, span): the value is a `Value`, or the word itself when it does
    not read as a number (``mfg=NXP``, ``version=3.3.0``), which the
    compiler reports if the parameter is one it uses.
    """

    name: str
    type: str
    params: tuple[tuple[str, object, Span], ...]
    span: Span


class TranCard(NamedTuple):
    values: tuple[Value, ...]
    uic: bool
    span: Span


class AcCard(NamedTuple):
    variation: str
    points: Value
    fstart: Value
    fstop: Value
    span: Span


class DcCard(NamedTuple):
    """``.dc name start stop step [name2 start2 stop2 step2]``; ``nested`` is the second sweep's (name, start, stop, step)."""

    source: str
    start: Value
    stop: Value
    step: Value
    nested: tuple[str, Value, Value, Value] | None
    span: Span


class OpCard(NamedTuple):
    span: Span


class OutputsCard(NamedTuple):
    """``.print``/``.probe``/``.save``: (kind, a, b, span) signals kept in card order."""

    signals: tuple[tuple[str, str, str | None, Span], ...]
    span: Span


class OptionsCard(NamedTuple):
    options: tuple[tuple[str, object, Span], ...]
    span: Span


class TempCard(NamedTuple):
    values: tuple[Value, ...]
    span: Span


class GlobalCard(NamedTuple):
    nodes: tuple[str, ...]
    span: Span


class TitleCard(NamedTuple):
    text: str
    span: Span


class ConditionCard(NamedTuple):
    """``.if (condition)``, ``.elseif (condition)``, ``.else`` or ``.endif`` (`netc.netlist.conditionals`)."""

    keyword: str
    condition: Expression | None
    span: Span


Record = (
    ElementCard
    | ParamCard
    | SubcktCard
    | EndsCard
    | IncludeCard
    | LibCard
    | EndlCard
    | IcCard
    | NodesetCard
    | ModelCard
    | TranCard
    | AcCard
    | DcCard
    | OpCard
    | OutputsCard
    | OptionsCard
    | TempCard
    | GlobalCard
    | TitleCard
    | ConditionCard
)
