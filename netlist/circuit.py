"""The flattened circuit: elements in netlist order, nodes, analyses and requested outputs."""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field, fields
from functools import cached_property
from itertools import repeat
from operator import attrgetter, is_

from .diagnostics import Diagnostic, Span
from .element_store import Elements, classes_of
from .elements import Element
from .kinds import KIND_NAMED
from .models import Model
from .parameter_trees import ParameterTrees
from .signals import Signal

__all__ = [
    "GROUND",
    "Transient",
    "AcSweep",
    "DcSweep",
    "OperatingPoint",
    "Analysis",
    "InitialCondition",
    "SourceFile",
    "text_sha256",
    "Circuit",
    "stored_elements",
    "replaced",
]

GROUND = "0"


@dataclass(frozen=True)
class Transient:
    """``.tran tstep tstop [tstart [tmax]] [uic]``; times in s."""

    tstep: float
    tstop: float
    tstart: float = 0.0
    tmax: float | None = None
    uic: bool = False
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class AcSweep:
    """``.ac dec|oct|lin points fstart fstop``; frequencies in Hz.

    ``points`` is per decade (dec), per octave (oct) or in all (lin).
    """

    variation: str
    points: int
    fstart: float
    fstop: float
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class DcSweep:
    """``.dc name start stop step [name2 start2 stop2 step2]``: a swept quantity and its values.

    ``source`` is what is swept, as the circuit spells it: an independent
    source (its DC value), a resistor (its resistance), ``TEMP`` (the circuit
    temperature [degrees C]) or a top-level ``.param``; ``kind`` says which
    (``"source"``, ``"resistor"``, ``"temp"``, ``"param"``). ``sweep2`` is the
    outer sweep of a nested pair: for each of its values the whole first
    sweep runs, as in ngspice.
    """

    source: str
    start: float
    stop: float
    step: float
    span: Span | None = field(default=None, compare=False, repr=False)
    kind: str = "source"
    sweep2: DcSweep | None = None


@dataclass(frozen=True)
class OperatingPoint:
    """``.op``."""

    span: Span | None = field(default=None, compare=False, repr=False)


Analysis = Transient | AcSweep | DcSweep | OperatingPoint


@dataclass(frozen=True)
class InitialCondition:
    """``.ic v(node)=value``: a node voltage at t = 0 [V]; also a ``.nodeset`` guess of the operating point."""

    node: str
    voltage: float
    span: Span | None = field(default=None, compare=False, repr=False)


def text_sha256(text: str) -> str:
    """The SHA-256 (hex) of ``text`` encoded as UTF-8: what `SourceFile.sha256` holds for a file of that text."""
    return hashlib.sha256(text.encode("utf-8", "surrogatepass")).hexdigest()


@dataclass(frozen=True)
class SourceFile:
    """A file the front end read for a circuit, or tried to: what the circuit depends on.

    ``path`` names it as the front end resolved it: the netlist as given, an
    included file by its name joined to the folder of the file including it
    (a link in that name is followed when it is read, so re-pointing the link
    changes what is read); ``section`` is the ``.lib`` section taken from it
    (None for the netlist and for ``.include``); ``sha256`` is `text_sha256` of
    its text as read, None when it could not be read or lay outside the
    sandbox, so that its appearing later counts as a change too.
    """

    path: str
    sha256: str | None
    section: str | None = None


class _ElementsField:
    """``Circuit.elements``: kept as given, read as the elements.

    A circuit read from columns is given an `Elements`
    (`netc.netlist.element_store`), whose objects are made on the first read
    of ``circuit.elements``; `stored_elements` is what was given, for the
    front end's checks, which read the columns.
    """

    def __get__(self, circuit, owner=None):
        if circuit is None:
            raise AttributeError("elements")  # (so that the dataclass sees a field without a default)
        stored = circuit.__dict__["elements"]
        return stored.materialized() if type(stored) is Elements else stored

    def __set__(self, circuit, value) -> None:
        circuit.__dict__["elements"] = value  # (under the field's own name: this class's descriptor is read first)


def stored_elements(circuit: Circuit):
    """The elements ``circuit`` was given: a tuple, or an `Elements` whose objects may not be made yet."""
    return circuit.__dict__["elements"]


def replaced(circuit: Circuit, **changes) -> Circuit:
    """``dataclasses.replace(circuit, **changes)`` that leaves its elements as they are stored (not made)."""
    values = {f.name: getattr(circuit, f.name) for f in fields(circuit) if f.name != "elements"}
    return Circuit(elements=changes.pop("elements", stored_elements(circuit)), **{**values, **changes})


@dataclass(frozen=True)
class Circuit:
    """A flattened netlist, ready to compile.

    ``elements`` are in netlist order with hierarchical names (``X1.R1``);
    ``nodes`` are the non-ground nodes in order of first appearance, each in
    the spelling it first had (names compare case-insensitively);
    ``models`` the ``.model`` cards the devices use, evaluated, in order of
    first use (`model` finds one by name); ``nodesets`` the ``.nodeset``
    guesses of the operating point; ``options`` the ``.options`` settings
    in order (name, value), ``option_spans`` where each name was last set;
    ``diagnostics`` holds the warnings the front end gave; ``files`` every
    file it read, in the order read, the netlist first (each once per
    section), which decide the circuit with the options it was read with;
    ``parameters`` the expressions behind the top level's numbers
    (`ParameterTrees`, read by the symbolic answers);
    ``steps`` holds the ``.step`` cards (`netc.netlist.steps.StepCard`), which
    a `netc.netlist.variants.Deck` runs; ``measures`` the ``.meas`` cards
    (`netc.netlist.measures.MeasureCard`), which the tran, ac and dc results
    measure.
    """

    title: str
    elements: tuple[Element, ...] = _ElementsField()  # type: ignore[assignment]
    nodes: tuple[str, ...]
    analyses: tuple[Analysis, ...] = ()
    outputs: tuple[Signal, ...] = ()
    initial_conditions: tuple[InitialCondition, ...] = ()
    nodesets: tuple[InitialCondition, ...] = ()
    models: tuple[Model, ...] = ()
    options: tuple[tuple[str, object], ...] = ()
    option_spans: tuple[tuple[str, Span], ...] = field(default=(), compare=False, repr=False)
    instances: tuple[str, ...] = ()
    steps: tuple = ()
    measures: tuple = ()
    diagnostics: tuple[Diagnostic, ...] = ()
    file: str = "<string>"
    files: tuple[SourceFile, ...] = field(default=(), compare=False, repr=False)
    parameters: ParameterTrees = field(default=ParameterTrees(), compare=False, repr=False)

    @cached_property
    def _by_name(self) -> dict[str, Element]:
        return dict(zip(map(str.lower, map(attrgetter("name"), self.elements)), self.elements))

    @cached_property
    def _node_spelling(self) -> dict[str, str]:
        spelling = dict(zip(map(str.lower, self.nodes), self.nodes))
        spelling.update({GROUND: GROUND, "gnd": GROUND})
        return spelling

    @cached_property
    def nonlinear(self) -> bool:
        """Whether the circuit has a device or a behavioural source: its operating point needs Newton's method."""
        return any(KIND_NAMED[cls.kind].nonlinear for cls in classes_of(stored_elements(self)))  # (kind is per class)

    @cached_property
    def ac_resistances(self) -> bool:
        """Whether a resistor has an ``ac=`` resistance of its own (`netc.netlist.resistors.for_ac`).

        Read from the elements made one by one: a plain card kept as a column has none.
        """
        stored = stored_elements(self)
        elements = stored.objects if type(stored) is Elements else stored
        if not any(hasattr(cls, "ac_resistance") for cls in set(map(type, elements))):  # (elements are slotted)
            return False
        return not all(map(is_, map(getattr, elements, repeat("ac_resistance"), repeat(None)), repeat(None)))

    def element(self, name: str) -> Element:
        """The element called ``name`` (any case); KeyError when there is none."""
        return self._by_name[name.lower()]

    def model(self, name: str) -> Model:
        """The model called ``name`` (any case) in the circuit's spelling (``X1.qmod``); KeyError when there is none."""
        return {m.name.lower(): m for m in self.models}[name.lower()]

    def has_element(self, name: str) -> bool:
        return name.lower() in self._by_name

    def node(self, name: str) -> str:
        """The circuit's spelling of node ``name`` (any case); KeyError when there is none."""
        return self._node_spelling[name.lower()]

    def port_source(self, node: str):
        """The RF port whose internal node ``node`` is (ngspice's ``V1#res``, any case), else None.

        ngspice puts a port's source behind its z0 with an internal node between
        them: v(V1#res) - v(n-) is the source's value. netc's port row holds the
        same relation without the node (`netc.netlist.elements.VoltageSource`),
        so the node is a signal, not an unknown.
        """
        base, mark, rest = node.lower().rpartition("#")
        if not mark or rest != "res":
            return None
        source = self._by_name.get(base)
        return source if getattr(source, "is_port", False) else None

    def analysis(self, kind: type) -> Analysis | None:
        """The last analysis card of the given class, or None."""
        found = [a for a in self.analyses if isinstance(a, kind)]
        return found[-1] if found else None

    @property
    def warnings(self) -> tuple[Diagnostic, ...]:
        return tuple(d for d in self.diagnostics if d.severity == "warning")
