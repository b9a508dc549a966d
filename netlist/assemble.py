"""The top-level directives to the `Circuit`'s analyses, outputs, initial conditions and options.

Values are evaluated with the top-level parameters; node and element names
are checked against the flattened circuit and written in its spelling.
"""

from __future__ import annotations

import dataclasses
import math
from functools import cached_property

from .analysis_cards import AnalysisCard, assemble_analysis
from .circuit import AcSweep, DcSweep, InitialCondition, OperatingPoint, Transient
from .conditionals import taken
from .diagnostics import Diagnostic, LimitError, NetlistError, Span, warning
from .elements import Element
from .kinds import KIND_NAMED
from .limits import Limits
from .measures import MeasureCard
from .params import Scope
from .records import (
    AcCard,
    DcCard,
    IcCard,
    NodesetCard,
    OpCard,
    OptionsCard,
    OutputsCard,
    TempCard,
    TitleCard,
    TranCard,
)
from .signals import Signal
from .steps import StepCard
from .sweeps import sweep_count

__all__ = ["assemble_directives"]


class _Assembler:
    def __init__(self, elements: list[Element], spelling: dict[str, str], scope: Scope, diagnostics: list[Diagnostic],
                 limits: Limits):  # fmt: skip
        self.limits = limits
        self.elements = elements
        self.spelling = spelling
        self.scope = scope
        self.diagnostics = diagnostics
        self.title: str | None = None
        self.analyses: list = []
        self.outputs: dict[Signal, None] = {}  # in order, each once (a set would lose the order)
        self.initial: list[InitialCondition] = []
        self.nodesets: list[InitialCondition] = []
        self.options: list[tuple[str, object]] = []
        self.option_spans: dict[str, Span] = {}  # option name -> where it was last set
        self.steps: list[StepCard] = []
        self.measures: list[MeasureCard] = []

    @cached_property
    def by_name(self) -> dict[str, Element]:
        return {e.name.lower(): e for e in self.elements}

    def value(self, value, what: str) -> float:
        return self.scope.value(value, what)

    def node(self, name: str) -> str | None:
        key = name.lower()
        return "0" if key in ("0", "gnd") else self.spelling.get(key)

    def tran(self, card: TranCard) -> None:
        values = [self.value(v, ".tran: ") for v in card.values]
        tstep, tstop, tstart, tmax = (values + [0.0, None])[:4]
        problems = [
            (tstep <= 0, f"the time step must be positive, not {tstep:g}"),
            (tstop <= 0, f"the stop time must be positive, not {tstop:g}"),
            (tstart < 0, f"the start time must not be negative, not {tstart:g}"),
            (tstart >= tstop > 0, f"the start time {tstart:g} s is not before the stop time {tstop:g} s"),
            (tmax is not None and tmax < 0, f"the largest step must be positive, not {tmax}"),
        ]
        for bad, message in problems:
            if bad:
                raise NetlistError.at(card.span, f".tran: {message}")
        self.check_points(card, ".tran", (tstop - tstart) / tstep + 1, f"steps of {tstep:g} s from {tstart:g} s to {tstop:g} s",
                          "give a larger time step")  # fmt: skip
        self.analyses.append(Transient(tstep, tstop, tstart, tmax or None, card.uic, card.span))

    def ac(self, card: AcCard) -> None:
        points = self.value(card.points, ".ac: ")
        fstart, fstop = self.value(card.fstart, ".ac: "), self.value(card.fstop, ".ac: ")
        if points != int(points) or points < 1:
            raise NetlistError.at(
                card.span, f".ac: the number of points must be a whole number of at least 1, not {points:g}"
            )
        if card.variation != "lin" and fstart <= 0:
            raise NetlistError.at(
                card.span, f".ac {card.variation}: the start frequency must be positive, not {fstart:g}"
            )
        if fstart < 0 or fstop < fstart:
            raise NetlistError.at(card.span, f".ac: the sweep {fstart:g} Hz to {fstop:g} Hz goes backwards or below 0")
        octaves = {"dec": math.log10, "oct": math.log2}.get(card.variation)
        count = points if octaves is None else points * octaves(fstop / fstart) + 1
        self.check_points(card, ".ac", count, f"frequencies from {fstart:g} Hz to {fstop:g} Hz",
                          "give fewer points" + {"dec": " per decade", "oct": " per octave"}.get(card.variation, ""))  # fmt: skip
        self.analyses.append(AcSweep(card.variation, int(points), fstart, fstop, card.span))

    def dc(self, card: DcCard) -> None:
        inner = self.dc_sweep(card, card.source, card.start, card.stop, card.step)
        outer = self.dc_sweep(card, *card.nested) if card.nested else None
        count = sweep_count(inner.start, inner.stop, inner.step) * (
            sweep_count(outer.start, outer.stop, outer.step) if outer else 1
        )
        ranges = [f"{s.source} from {s.start:g} to {s.stop:g}" for s in (inner, outer) if s is not None]
        self.check_points(card, ".dc", count, "values of " + " and ".join(ranges), "give a larger step")
        self.analyses.append(dataclasses.replace(inner, sweep2=outer))

    def dc_sweep(self, card: DcCard, name: str, start, stop, step) -> DcSweep:
        """One sweep of a ``.dc`` card: a V or I source, a resistor, ``TEMP`` or a top-level ``.param`` (netc's extension)."""
        start, stop, step = (self.value(v, ".dc: ") for v in (start, stop, step))
        element = self.by_name.get(name.lower())
        if element is not None and KIND_NAMED[element.kind].source:
            kind, name = "source", element.name
        elif element is not None and element.kind == "resistor":
            kind, name = "resistor", element.name
            if min(start, stop) <= 0:
                raise NetlistError.at(
                    card.span, f".dc: a resistance must be positive; {name} would go to {min(start, stop):g}"
                )
        elif name.lower() == "temp":
            kind, name = "temp", "TEMP"
        elif self.scope.values.get(name.lower()) is not None:
            kind = "param"
        else:
            raise NetlistError.at(card.span, f".dc: {name!r} is not an independent source, a resistor, TEMP or a .param",
                                  "ngspice sweeps V and I sources, resistors and TEMP")  # fmt: skip
        if step == 0 or (stop - start) * step < 0:
            raise NetlistError.at(card.span, f".dc: the step {step:g} does not lead from {start:g} to {stop:g}")
        return DcSweep(name, start, stop, step, card.span, kind)

    def check_points(self, card, word: str, count: float, what: str, hint: str) -> None:
        """Refuse an analysis of more than ``limits.max_points`` points before anything is computed."""
        limit = self.limits.max_points
        if not count <= limit:  # also when the count overflowed to inf
            raise LimitError.at(card.span, f"{word}: {count:.3g} {what} are more than {limit} points",
                                f"{hint}, or raise Limits.max_points")  # fmt: skip

    def ic(self, card: IcCard | NodesetCard) -> None:
        word, found = (".ic", self.initial) if isinstance(card, IcCard) else (".nodeset", self.nodesets)
        for written, value, span in card.items:
            node = self.node(written)
            if node is None or node == "0":
                why = "is ground" if node == "0" else "is not connected to any element"
                self.diagnostics.append(warning(span, f"{word}: node {written!r} {why}; ignored"))
                continue
            found.append(InitialCondition(node, self.value(value, f"{word}: "), span))

    def outputs_card(self, card: OutputsCard) -> None:
        for written, a, b, span in card.signals:
            kind, form = written[0], written[1:] or None
            if form is not None and not self.names_something(kind, a, b):
                # a vector form of nothing: warned and dropped, as before netc read the forms (ngspice goes on too)
                shown = f"{written}({a}{',' + b if b else ''})"
                self.diagnostics.append(
                    warning(span, f"{shown} ignored: the circuit has no such {'element' if kind == 'i' else 'node'}")
                )
                continue
            if kind == "i":
                element = self.by_name.get(a.lower())
                if element is None or not KIND_NAMED[element.kind].branches:
                    raise NetlistError.at(
                        span, f"i({a}): no element {a!r} with a current", "write i(ELEMENT) with a two-terminal element"
                    )
                signal = Signal("i", element.name, None, span, form)
            else:
                nodes = [self.node(n) or self.port_node(n) for n in (a, b) if n is not None]
                for written, node in zip((a, b), nodes):
                    if node is None:
                        known = ", ".join(list(self.spelling.values())[:8]) + (
                            ", ..." if len(self.spelling) > 8 else ""
                        )
                        raise NetlistError.at(span, f"v({a}{',' + b if b else ''}): no node {written!r} in the circuit",
                                              f"its nodes: {known}")  # fmt: skip
                signal = Signal("v", nodes[0], nodes[1] if len(nodes) > 1 else None, span, form)
            self.outputs.setdefault(signal)

    def names_something(self, kind: str, a: str, b: str | None) -> bool:
        """Whether ``i(a)`` names an element with a current, or ``v(a[,b])`` nodes of the circuit."""
        if kind == "i":
            element = self.by_name.get(a.lower())
            return element is not None and bool(KIND_NAMED[element.kind].branches)
        return all(self.node(n) is not None or self.port_node(n) for n in (a, b) if n is not None)

    def port_node(self, name: str) -> str | None:
        """The spelling of RF port's internal node ``name``, ngspice's ``V1#res``, else None
        (`netc.netlist.circuit.Circuit.port_source`)."""
        base, mark, rest = name.lower().rpartition("#")
        source = self.by_name.get(base) if mark and rest == "res" else None
        return f"{source.name}#res" if getattr(source, "is_port", False) else None

    def add(self, record) -> None:
        if isinstance(record, TitleCard):
            self.title = record.text
        elif isinstance(record, TranCard):
            self.tran(record)
        elif isinstance(record, AcCard):
            self.ac(record)
        elif isinstance(record, DcCard):
            self.dc(record)
        elif isinstance(record, AnalysisCard):
            self.analyses.append(assemble_analysis(record, self))
        elif isinstance(record, OpCard):
            self.analyses.append(OperatingPoint(record.span))
        elif isinstance(record, (IcCard, NodesetCard)):
            self.ic(record)
        elif isinstance(record, OutputsCard):
            self.outputs_card(record)
        elif isinstance(record, OptionsCard):
            self.options.extend((name, self.value(value, ".options: ") if not isinstance(value, (str, bool)) else value)
                                for name, value, _ in record.options)  # fmt: skip
            self.option_spans.update((name, span) for name, _, span in record.options)
        elif isinstance(record, MeasureCard):
            self.measures.append(record)
        elif isinstance(record, StepCard):
            self.steps.append(record)
        elif isinstance(record, TempCard):
            self.options.extend(("temp", self.value(v, ".temp: ")) for v in record.values[:1])


def _holds(condition, scope: Scope, diagnostics: list[Diagnostic]) -> bool:
    """Whether a top-level ``.if`` condition holds; one that cannot be evaluated is an error, and false."""
    try:
        return scope.value(condition) != 0
    except NetlistError as exc:
        diagnostics.extend(exc.diagnostics)
        return False


def assemble_directives(directives: list, elements: list[Element], spelling: dict[str, str], scope: Scope,
                        diagnostics: list[Diagnostic], *, limits: Limits = Limits()) -> dict:  # fmt: skip
    """The Circuit fields the top-level directives give: title, analyses, outputs, initial conditions, nodesets, options.

    Errors are appended to ``diagnostics`` at the card (an analysis of more
    than ``limits.max_points`` points is one); the title is None when no
    ``.title`` card replaces the first line. A ``.if`` block keeps the
    directives of the branch its condition (in the top-level parameters) takes.
    """
    assembler = _Assembler(elements, spelling, scope, diagnostics, limits)
    for record in taken(directives, lambda condition: _holds(condition, scope, diagnostics)):
        try:
            assembler.add(record)
        except LimitError as exc:
            raise LimitError(*diagnostics, *exc.diagnostics) from None
        except NetlistError as exc:
            diagnostics.extend(exc.diagnostics)
    return {
        "title": assembler.title,
        "analyses": tuple(assembler.analyses),
        "outputs": tuple(assembler.outputs),  # the keys, in order
        "initial_conditions": tuple(assembler.initial),
        "nodesets": tuple(assembler.nodesets),
        "options": tuple(assembler.options),
        "option_spans": tuple(assembler.option_spans.items()),
        "steps": tuple(assembler.steps),
        "measures": tuple(assembler.measures),
    }
