"""Typed circuit elements: one frozen dataclass per card kind, values in SI units.

Every class quotes its card. Node names are strings (ground is ``"0"``);
names compare case-insensitively elsewhere but keep the user's spelling here.
Elements are data only: what each kind is (its card, branches and names)
is written once in `netc.netlist.kinds`, and how it enters the equations
lives in ``netc.compiler.mna.stamps``.
"""

from __future__ import annotations

from dataclasses import MISSING, dataclass, field, fields
from typing import ClassVar

from .diagnostics import Span
from .waveforms import Waveform, initial_value

__all__ = [
    "Element",
    "Resistor",
    "Capacitor",
    "Inductor",
    "MutualInductance",
    "VoltageSource",
    "CurrentSource",
    "VCVS",
    "VCCS",
    "CCCS",
    "CCVS",
    "OpAmp",
    "IdealTransformer",
    "Gyrator",
    "SubcircuitCall",
    "IndependentSource",
    "two_terminal_builder",
]


@dataclass(frozen=True, slots=True)
class Element:
    """Base of every element: its name and where its card is."""

    name: str
    span: Span | None = field(default=None, compare=False, kw_only=True, repr=False)

    kind: ClassVar[str] = "element"
    value_field: ClassVar[str | None] = None

    @property
    def nodes(self) -> tuple[str, ...]:
        """The nodes the element connects, in card order."""
        raise NotImplementedError

    @property
    def value(self) -> float | None:
        """The element's defining number in SI (resistance, capacitance, gain, DC value...)."""
        return getattr(self, self.value_field) if self.value_field else None


@dataclass(frozen=True, slots=True)
class _TwoTerminal(Element):
    n_pos: str
    n_neg: str

    @property
    def nodes(self) -> tuple[str, ...]:
        return (self.n_pos, self.n_neg)


@dataclass(frozen=True, slots=True)
class Resistor(_TwoTerminal):
    """``Rname n+ n- resistance [ac=...] [m=...] ...`` [ohm]; see `netc.netlist.resistors`.

    ``ac_resistance`` is the resistance of the AC analysis when the card
    gives one of its own (``ac=``), else None. ``noisy`` is False for a
    noiseless resistor (``noisy=0``), None when the card does not say
    (noisy, as in ngspice); ``noise_temperature`` [degrees C] is
    the temperature of its thermal noise when ``dtemp=`` moves it from the
    circuit's, else None.
    """

    resistance: float
    ac_resistance: float | None = None
    noisy: bool | None = None
    noise_temperature: float | None = None
    kind: ClassVar[str] = "resistor"
    value_field: ClassVar[str] = "resistance"


@dataclass(frozen=True, slots=True)
class Capacitor(_TwoTerminal):
    """``Cname n+ n- capacitance [IC=v0]`` [F]; ``ic`` is v(n+) - v(n-) at t = 0 [V]."""

    capacitance: float
    ic: float | None = None
    kind: ClassVar[str] = "capacitor"
    value_field: ClassVar[str] = "capacitance"


@dataclass(frozen=True, slots=True)
class Inductor(_TwoTerminal):
    """``Lname n+ n- inductance [IC=i0]`` [H]; ``ic`` is the current n+ -> n- at t = 0 [A]."""

    inductance: float
    ic: float | None = None
    kind: ClassVar[str] = "inductor"
    value_field: ClassVar[str] = "inductance"


@dataclass(frozen=True, slots=True)
class MutualInductance(Element):
    """``Kname L1 L2 k``: coupling factor k between two inductors, M = k sqrt(L1 L2)."""

    inductor1: str
    inductor2: str
    coupling: float
    kind: ClassVar[str] = "mutual"
    value_field: ClassVar[str] = "coupling"

    @property
    def nodes(self) -> tuple[str, ...]:
        return ()


@dataclass(frozen=True, slots=True)
class _Source(_TwoTerminal):
    """``dc`` None (the card gives no DC value) becomes the waveform's value at t = 0, or 0 without one."""

    dc: float | None = None
    ac_magnitude: float = 0.0
    ac_phase: float = 0.0
    waveform: Waveform | None = None
    value_field: ClassVar[str] = "dc"

    def __post_init__(self):
        if self.dc is None:
            object.__setattr__(self, "dc", 0.0 if self.waveform is None else initial_value(self.waveform))


@dataclass(frozen=True, slots=True)
class VoltageSource(_Source):
    """``Vname n+ n- [DC] v [AC mag [phase]] [PULSE(...)|SIN(...)|EXP(...)|PWL(...)]``.

    v(n+) - v(n-) = the source value [V]; ``ac_phase`` in degrees. Its current
    i(V) flows from n+ through the source to n- (SPICE's sign). ``dc`` is the
    value of ``.op``: the card's DC value (``DC 0`` included), or, when the
    card gives none, the waveform's value at t = 0, as ngspice takes it.
    ``port`` and ``z0`` [ohm] make it an RF port (`is_port`), whose row is
    v(n+) - v(n-) - z0 i(V) = the source value in every analysis.
    """

    port: float | None = None
    z0: float = 50.0
    kind: ClassVar[str] = "vsource"

    @property
    def is_port(self) -> bool:
        """Whether the source is an RF port (``portnum n [z0 r]``): the source behind a series resistance z0.

        As in ngspice 39, a port number or a z0 that is not positive leaves an ordinary source.
        """
        return self.port is not None and self.port > 0 and self.z0 > 0


@dataclass(frozen=True, slots=True)
class CurrentSource(_Source):
    """``Iname n+ n- [DC] i [AC mag [phase]] [waveform]``: pushes i [A] from n+ through itself to n-."""

    kind: ClassVar[str] = "isource"


IndependentSource = VoltageSource | CurrentSource


@dataclass(frozen=True, slots=True)
class VCVS(_TwoTerminal):
    """``Ename n+ n- nc+ nc- gain``: v(n+, n-) = gain * v(nc+, nc-)."""

    nc_pos: str
    nc_neg: str
    gain: float
    kind: ClassVar[str] = "vcvs"
    value_field: ClassVar[str] = "gain"

    @property
    def nodes(self) -> tuple[str, ...]:
        return (self.n_pos, self.n_neg, self.nc_pos, self.nc_neg)


@dataclass(frozen=True, slots=True)
class VCCS(_TwoTerminal):
    """``Gname n+ n- nc+ nc- gm``: current gm * v(nc+, nc-) [A] from n+ through G to n-."""

    nc_pos: str
    nc_neg: str
    transconductance: float
    kind: ClassVar[str] = "vccs"
    value_field: ClassVar[str] = "transconductance"

    @property
    def nodes(self) -> tuple[str, ...]:
        return (self.n_pos, self.n_neg, self.nc_pos, self.nc_neg)


@dataclass(frozen=True, slots=True)
class CCCS(_TwoTerminal):
    """``Fname n+ n- vcontrol gain``: current gain * i(vcontrol) from n+ through F to n-."""

    control: str
    gain: float
    kind: ClassVar[str] = "cccs"
    value_field: ClassVar[str] = "gain"


@dataclass(frozen=True, slots=True)
class CCVS(_TwoTerminal):
    """``Hname n+ n- vcontrol r``: v(n+, n-) = r * i(vcontrol) [V]; r in ohm."""

    control: str
    transresistance: float
    kind: ClassVar[str] = "ccvs"
    value_field: ClassVar[str] = "transresistance"


@dataclass(frozen=True, slots=True)
class OpAmp(_TwoTerminal):
    """``Ename out+ out- opamp in+ in- [A0]`` (netc extension).

    Ideal (a nullor: v(in+) = v(in-), no input current, any output current)
    when ``gain`` is None; otherwise v(out+, out-) = gain * v(in+, in-).
    ``gbw`` (GBW=, Hz) gives the gain a single pole, A0 / (1 + s A0 / (2 pi GBW)),
    and ``rout`` (ROUT=, ohm) an output resistance: such an op-amp is read as
    its macromodel (`netc.netlist.macromodels`).
    ``opamp`` is a keyword only here, on an E card: an X card's ``opamp``
    names a subcircuit, as in ngspice, and an E card beside a subcircuit
    called ``opamp`` stays this element, with a warning.
    """

    in_pos: str
    in_neg: str
    gain: float | None = None
    gbw: float | None = None
    rout: float | None = None
    kind: ClassVar[str] = "opamp"
    value_field: ClassVar[str] = "gain"

    @property
    def nodes(self) -> tuple[str, ...]:
        return (self.n_pos, self.n_neg, self.in_pos, self.in_neg)

    @property
    def ideal(self) -> bool:
        """Whether the op-amp is ideal (a nullor): no gain given."""
        return self.gain is None


@dataclass(frozen=True, slots=True)
class IdealTransformer(_TwoTerminal):
    """``Ename p+ p- transformer s+ s- N`` (netc extension): the ideal transformer of turns ratio N.

    v(p+, p-) = N v(s+, s-) and i_s = -N i_p, with each port's current
    flowing into its first node: no energy stored or lost at any frequency.
    Read as an E and an F source (`netc.netlist.macromodels`).
    """

    s_pos: str
    s_neg: str
    ratio: float
    kind: ClassVar[str] = "transformer"
    value_field: ClassVar[str] = "ratio"

    @property
    def nodes(self) -> tuple[str, ...]:
        return (self.n_pos, self.n_neg, self.s_pos, self.s_neg)


@dataclass(frozen=True, slots=True)
class Gyrator(_TwoTerminal):
    """``Gname 1+ 1- gyrator 2+ 2- R`` (netc extension): the ideal gyrator of gyration resistance R.

    i1 = v2 / R and i2 = -v1 / R (v1 = -R i2, v2 = R i1), each port's current
    flowing into its first node: a capacitor at port 2 is seen at port 1 as
    the inductance R^2 C. Read as two G sources (`netc.netlist.macromodels`).
    """

    p2_pos: str
    p2_neg: str
    resistance: float
    kind: ClassVar[str] = "gyrator"
    value_field: ClassVar[str] = "resistance"

    @property
    def nodes(self) -> tuple[str, ...]:
        return (self.n_pos, self.n_neg, self.p2_pos, self.p2_neg)


@dataclass(frozen=True, slots=True)
class SubcircuitCall(Element):
    """``Xname n1 n2 ... subckt [params: a=1 ...]``: an instance before flattening.

    ``params`` holds the instance's parameter expressions as (name, text)
    pairs; they are evaluated when the hierarchy is flattened.
    """

    pins: tuple[str, ...]
    subckt: str
    params: tuple[tuple[str, object], ...] = ()
    kind: ClassVar[str] = "subckt"

    @property
    def nodes(self) -> tuple[str, ...]:
        return self.pins


def two_terminal_builder(cls: type[Element]):
    """``build(name, n_pos, n_neg, value, where)``: ``cls(name, n_pos, n_neg, value, span=Span(*where))``, faster.

    For a class whose value field follows its two nodes, every other field at
    its default. It sets the slots directly rather than through the frozen
    dataclass's ``__init__`` (one ``object.__setattr__`` a field), which
    halves the cost of the million elements and spans of a big flat deck.
    """
    fixed = ("name", "n_pos", "n_neg", cls.value_field, "span")
    defaults = tuple((getattr(cls, f.name).__set__, f.default) for f in fields(cls) if f.name not in fixed)
    if [f.name for f in fields(cls) if not f.kw_only][:4] != list(fixed[:4]) or any(d is MISSING for _, d in defaults):
        raise TypeError(f"{cls.__name__} is not built from a name, two nodes and a value")
    set_name, set_pos, set_neg, set_value, set_span = (getattr(cls, name).__set__ for name in fixed)
    set_file, set_line, set_column = Span.file.__set__, Span.line.__set__, Span.column.__set__
    new = object.__new__

    def build(name: str, n_pos: str, n_neg: str, value: float, where: tuple[str, int, int]) -> Element:
        span = new(Span)
        set_file(span, where[0])
        set_line(span, where[1])
        set_column(span, where[2])
        element = new(cls)
        set_name(element, name)
        set_pos(element, n_pos)
        set_neg(element, n_neg)
        set_value(element, value)
        set_span(element, span)
        for setter, default in defaults:
            setter(element, default)
        return element

    return build
