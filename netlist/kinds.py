"""What each element kind is, written once: its card, its fields, its branches and its names.

As ngspice keeps each device in one folder (``src/spicelib/devices/res/``),
netc keeps what a kind *is* in one `ElementKind` entry of `KINDS`, and every
stage reads it: the Transformer (`netc.netlist.transformer`) and the fast path
(`netc.netlist.fastpath`) build records from its fields, parse errors
(`netc.netlist.lark_errors`) say what its card expects, the checks
(`netc.netlist.references`, `netc.netlist.plausibility`) and ``netc check``
name it, topology (`netc.netlist.topology`) and the normal tree
(``netc.compiler.states.normal_tree``) read its branches, the MNA numbering
reads whether it adds a branch current, and the stamps
(``netc.compiler.mna.stamps.STAMPS``) and the SPICE exporter are keyed by
its name. Adding a kind is its element class, one entry here, one
alternative in ``spice.lark`` whose alias is the kind's name, and its stamp.

Branch roles
------------
Every element is zero, one or two branches, each with a role:

============  ============================================================
``passive``   R, C, L; a voltage source behind a port impedance
``voltage``   V, the outputs of E and H, the output of a finite-gain op-amp
``current``   I, the outputs of F and G
``sense``     the control ports of E and G and the inputs of a finite-gain
              op-amp: they read a voltage and carry no current
``nullator``  the inputs of an ideal op-amp: no voltage and no current
``norator``   the output of an ideal op-amp: any voltage, any current
============  ============================================================

A branch *fixes a voltage* (`VOLTAGE_DEFINED`), *fixes a current*
(`CURRENT_DEFINED`, a zero current included) or neither. Bryant's normal
tree ranks branches V < C < R < L < I: voltage-defined branches first,
current-defined ones last, and passive branches by their kind's ``tree``
class (a norator counts as R: it is neither).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import MISSING, dataclass
from dataclasses import fields as dataclass_fields

from .behavioural import BehaviouralCurrent, BehaviouralVoltage
from .elements import (
    CCCS,
    CCVS,
    VCCS,
    VCVS,
    Capacitor,
    CurrentSource,
    Element,
    Gyrator,
    IdealTransformer,
    Inductor,
    MutualInductance,
    OpAmp,
    Resistor,
    SubcircuitCall,
    VoltageSource,
)
from .laplace import LaplaceCurrent, LaplaceVoltage
from .lines import TransmissionLine, line_values
from .resistors import resistor_values
from .semiconductors import Bjt, Diode, Jfet, Mosfet

__all__ = [
    "Field",
    "Param",
    "Branch",
    "ElementKind",
    "KINDS",
    "KIND_NAMED",
    "KIND_OF_CLASS",
    "LETTERS",
    "REFUSED_LETTERS",
    "ROLES",
    "VOLTAGE_DEFINED",
    "CURRENT_DEFINED",
    "CONDUCTING",
    "kind_of",
]

#: the branch roles (see the module docstring)
ROLES = frozenset({"passive", "voltage", "current", "sense", "nullator", "norator"})
#: roles whose branch fixes the voltage across it
VOLTAGE_DEFINED = frozenset({"voltage", "nullator"})
#: roles whose branch fixes the current through it (zero included)
CURRENT_DEFINED = frozenset({"current", "sense", "nullator"})
#: roles whose branch joins its nodes for DC (a path for current that does not fix it)
CONDUCTING = frozenset({"passive", "voltage", "norator"})
#: the places on a card after the element's name
_FIELD_ROLES = frozenset({"node", "ref", "value", "keyword", "model", "expression"})


@dataclass(frozen=True)
class Field:
    """One place on a card after the element's name, in card order.

    ``role`` is ``node``, ``ref`` (the name of another element), ``value``,
    ``keyword`` (a fixed word such as ``opamp``, which fills no attribute),
    ``model`` (the name of a ``.model`` card) or ``expression`` (a behavioural
    source's ``V={...}``).
    ``what`` names the place in messages (``"controlling voltage source"``).
    A value has the ``quantity`` `netc.netlist.values` warns by and may be
    ``optional``; a reference names the ``target`` kind it must be.
    """

    attribute: str | None
    what: str
    role: str = "node"
    quantity: str | None = None
    optional: bool = False
    target: str | None = None

    def __post_init__(self):
        if self.role not in _FIELD_ROLES:
            raise ValueError(f"unknown field role {self.role!r}")


@dataclass(frozen=True)
class Param:
    """A ``name=value`` parameter a card takes, filling ``attribute`` of its record (``IC=`` on C and L).

    A parameter that changes nothing netc computes names why in ``ignored``
    and is dropped with that warning at its place on the card; one netc
    cannot represent names why in ``refused``, an error there. A source's
    keyword parameters (``portnum 1``, `netc.netlist.source_params`) take
    ``count`` values, fewest and most.
    """

    name: str
    attribute: str | None
    quantity: str | None = None
    ignored: str | None = None
    refused: str | None = None
    count: tuple[int, int] = (1, 1)


@dataclass(frozen=True)
class Branch:
    """A branch between the nodes in attributes ``pos`` and ``neg``, with its ``role``.

    ``unless`` is ``(flag, role)``: the role the branch has instead when the
    element's boolean attribute ``flag`` is true (an ideal op-amp's norator
    and nullator). ``control`` marks a controlled source's control port.
    """

    pos: str
    neg: str
    role: str
    unless: tuple[str, str] | None = None
    control: bool = False

    def __post_init__(self):
        if self.role not in ROLES or (self.unless is not None and self.unless[1] not in ROLES):
            raise ValueError(f"unknown branch role in {self}")

    def role_of(self, element: Element) -> str:
        """This branch's role in ``element``."""
        if self.unless is not None and getattr(element, self.unless[0]):
            return self.unless[1]
        return self.role


@dataclass(frozen=True)
class ElementKind:
    """Everything netc knows about one kind of element.

    Attributes
    ----------
    cls : the element class (`netc.netlist.elements`); its ``kind`` is this kind's name
    letter : the first letter of its cards
    card : the card, as the docs write it
    fields : the places after the name, in card order (node fields in the class's field order)
    params : the ``name=value`` parameters the card takes
    branches : its branches (see the module docstring)
    current_unknown : whether its current is an unknown of the MNA equations
    source : an independent source: an input of the model, with DC, AC and waveform parts
    instance : a subcircuit call, expanded away when the hierarchy is flattened
    expanded : read as primitive elements once the circuit is flat (`netc.netlist.macromodels`):
        it reaches no stamp
    behavioural : its letter also writes behavioural sources (POLY, VALUE=...), read as the
        `netc.netlist.behavioural` kinds
    nonlinear : a device or behavioural source: the operating point needs Newton's method, and the
        linear models refuse it until they linearize it
    models : the ``.model`` types its cards take (``NPN``, ``PNP``), upper case
    tree : the normal-tree class of its passive branch: ``C``, ``R`` or ``L``
    resolve : turns the card's evaluated values into the element's, and warnings, when they are not
        the same (the resistor's ``m=``, ``scale=`` and temperature coefficients): called with the
        values, the circuit's `netc.netlist.resistors.Conditions`, a message prefix and the card's span
    article, singular, plural : its names in messages (``a resistor``) and in reports
    negative : what a negative value does, for a warning at the card (None: no warning)
    unit : the unit of its value in messages
    """

    cls: type[Element]
    letter: str
    card: str
    fields: tuple[Field, ...]
    article: str
    singular: str
    plural: str
    params: tuple[Param, ...] = ()
    branches: tuple[Branch, ...] = ()
    current_unknown: bool = False
    source: bool = False
    instance: bool = False
    expanded: bool = False
    behavioural: bool = False
    nonlinear: bool = False
    models: tuple[str, ...] = ()
    tree: str = "R"
    resolve: Callable[..., tuple[dict, list]] | None = None
    negative: str | None = None
    unit: str = ""

    @property
    def name(self) -> str:
        """The kind's name: the ``kind`` of its elements and records (``"resistor"``)."""
        return self.cls.kind

    @property
    def value(self) -> str | None:
        """The attribute holding the element's defining number (``"resistance"``)."""
        return self.cls.value_field

    @property
    def nodes(self) -> tuple[str, ...]:
        """The attributes of its node fields, in card order."""
        return tuple(f.attribute for f in self.fields if f.role == "node")

    @property
    def refs(self) -> tuple[Field, ...]:
        """Its fields that name other elements."""
        return tuple(f for f in self.fields if f.role == "ref")

    @property
    def plain(self) -> bool:
        """Whether its whole card can be a fixed number of words: the name, then fields ending in the value."""
        return (
            not self.instance
            and self.fields[-1].role == "value"
            and all(f.role in ("node", "ref", "value") for f in self.fields)
        )

    @property
    def required(self) -> tuple[Field, ...]:
        """The fields every card of the kind has."""
        return tuple(f for f in self.fields if not f.optional)

    @property
    def two_terminal(self) -> bool:
        """Whether two nodes and the value, every other attribute at its default, make a whole element."""
        if self.nodes != ("n_pos", "n_neg") or self.refs or self.value is None:
            return False
        given = {"name", "span", "n_pos", "n_neg", self.value}
        return all(f.name in given or f.default is not MISSING for f in dataclass_fields(self.cls))

    @property
    def stored(self) -> tuple[Param, ...]:
        """The parameters the element keeps as attributes of its own (``IC=``; not ``m=``, folded into the value,
        nor a resistor's ``r=``, another spelling of the value)."""
        names = {f.name for f in dataclass_fields(self.cls)} - {self.value}
        return tuple(p for p in self.params if p.attribute in names)

    def branches_of(self, element: Element) -> list[tuple[str, str, str]]:
        """The branches of ``element`` as ``(node, node, role)``, in the kind's order."""
        return [(getattr(element, b.pos), getattr(element, b.neg), b.role_of(element)) for b in self.branches]


_N_POS, _N_NEG = Field("n_pos", "node"), Field("n_neg", "node")
_DISTORTION = tuple(Param(name, None, count=(0, 2), ignored=f"{name.upper()} only feeds ngspice's distortion "
                          "analysis, which netc does not run") for name in ("distof1", "distof2"))  # fmt: skip
_POWER_WAVE = "an RF port's power wave (pwr, freq, phase) replaces its transient value; netc does not support it"
_MAIN = Branch("n_pos", "n_neg", "passive")
_MODEL = Field("model", "model name", "model")
_AREA = Field("area", "area", "value", "ratio", optional=True)
_M = Param("m", "m")
_OFF = Param("off", "off")
_TEMPS = (Param("temp", "temp"), Param("dtemp", "dtemp"))
_EXPRESSION = Field("behaviour", "V={expression} or I={expression}", "expression")
_LAPLACE = (_N_POS, _N_NEG, Field(None, "'LAPLACE'", "keyword"), Field("nc_pos", "node"), Field("nc_neg", "node"),
            Field("transfer", "{H(s)}", "expression"))  # fmt: skip

KINDS: tuple[ElementKind, ...] = (
    ElementKind(
        Resistor, "R", "Rname n+ n- [resistance] [model] [l=L] [w=W] [ac=r] [m=n] [scale=s] [tc1=a] [tc2=b] [tce=c] "
        "[temp=t|dtemp=d] [noisy=0|1]",
        (_N_POS, _N_NEG, Field("resistance", "value", "value", "resistance")),
        "a resistor", "resistor", "resistors",
        params=(Param("ac", "ac_resistance", "resistance"), Param("r", "resistance", "resistance"),
                Param("resistance", "resistance", "resistance"), Param("l", "length", "length"),
                Param("w", "width", "length"), Param("m", "m"), Param("scale", "scale"),
                Param("tc1", "tc1"), Param("tc", "tc1"), Param("tc2", "tc2"), Param("tce", "tce"),
                Param("temp", "temp"), Param("dtemp", "dtemp"),
                Param("noisy", "noisy")),
        branches=(_MAIN,), tree="R", resolve=resistor_values,
        negative="it supplies power instead of dissipating it", unit="ohm",
    ),
    ElementKind(
        Capacitor, "C", "Cname n+ n- capacitance [IC=v0]",
        (_N_POS, _N_NEG, Field("capacitance", "value", "value", "capacitance")),
        "a capacitor", "capacitor", "capacitors", params=(Param("ic", "ic", "voltage"),), branches=(_MAIN,),
        tree="C", negative="it usually makes the circuit unstable", unit="F",
    ),
    ElementKind(
        Inductor, "L", "Lname n+ n- inductance [IC=i0]",
        (_N_POS, _N_NEG, Field("inductance", "value", "value", "inductance")),
        "an inductor", "inductor", "inductors", params=(Param("ic", "ic", "current"),), branches=(_MAIN,),
        current_unknown=True, tree="L", negative="it usually makes the circuit unstable", unit="H",
    ),
    ElementKind(
        MutualInductance, "K", "Kname L1 L2 k",
        (Field("inductor1", "inductor name", "ref", target="inductor"),
         Field("inductor2", "inductor name", "ref", target="inductor"),
         Field("coupling", "coupling factor", "value", "ratio")),
        "a coupling", "coupling", "couplings",
    ),
    ElementKind(
        VoltageSource, "V", "Vname n+ n- [DC] v [AC mag [phase]] [PULSE|SIN|EXP|PWL(...)] [portnum n [z0 r]]",
        (_N_POS, _N_NEG, Field("dc", "value", "value", "voltage", optional=True)),
        "a voltage source", "voltage source", "voltage sources",
        params=(*_DISTORTION, Param("portnum", "port"), Param("z0", "z0", "resistance"),
                *(Param(name, None, refused=_POWER_WAVE) for name in ("pwr", "freq", "phase"))),
        branches=(Branch("n_pos", "n_neg", "voltage", unless=("is_port", "passive")),),
        current_unknown=True, source=True, unit="V",
    ),
    ElementKind(
        CurrentSource, "I", "Iname n+ n- [DC] i [AC mag [phase]] [PULSE|SIN|EXP|PWL(...)]",
        (_N_POS, _N_NEG, Field("dc", "value", "value", "current", optional=True)),
        "a current source", "current source", "current sources", params=_DISTORTION,
        branches=(Branch("n_pos", "n_neg", "current"),), source=True, unit="A",
    ),
    ElementKind(
        VCVS, "E", "Ename n+ n- nc+ nc- gain",
        (_N_POS, _N_NEG, Field("nc_pos", "node"), Field("nc_neg", "node"), Field("gain", "gain", "value", "ratio")),
        "an E source", "VCVS (E)", "VCVSs (E)",
        branches=(Branch("n_pos", "n_neg", "voltage"), Branch("nc_pos", "nc_neg", "sense", control=True)),
        current_unknown=True, behavioural=True,
    ),
    ElementKind(
        CCCS, "F", "Fname n+ n- vcontrol gain",
        (_N_POS, _N_NEG, Field("control", "controlling voltage source", "ref", target="vsource"),
         Field("gain", "gain", "value", "ratio")),
        "an F source", "CCCS (F)", "CCCSs (F)", branches=(Branch("n_pos", "n_neg", "current"),), behavioural=True,
    ),
    ElementKind(
        VCCS, "G", "Gname n+ n- nc+ nc- transconductance",
        (_N_POS, _N_NEG, Field("nc_pos", "node"), Field("nc_neg", "node"),
         Field("transconductance", "transconductance", "value", "conductance")),
        "a G source", "VCCS (G)", "VCCSs (G)",
        branches=(Branch("n_pos", "n_neg", "current"), Branch("nc_pos", "nc_neg", "sense", control=True)),
        behavioural=True, unit="S",
    ),
    ElementKind(
        CCVS, "H", "Hname n+ n- vcontrol transresistance",
        (_N_POS, _N_NEG, Field("control", "controlling voltage source", "ref", target="vsource"),
         Field("transresistance", "transresistance", "value", "resistance")),
        "an H source", "CCVS (H)", "CCVSs (H)", branches=(Branch("n_pos", "n_neg", "voltage"),),
        current_unknown=True, behavioural=True, unit="ohm",
    ),
    ElementKind(
        OpAmp, "E", "Ename out+ out- opamp in+ in- [A0 [GBW=F] [ROUT=R]]",
        (Field("n_pos", "output node"), Field("n_neg", "output node"), Field(None, "'opamp'", "keyword"),
         Field("in_pos", "non-inverting input node"), Field("in_neg", "inverting input node"),
         Field("gain", "gain", "value", "ratio", optional=True)),
        "an op-amp", "op-amp", "op-amps",
        params=(Param("gbw", "gbw", "frequency"), Param("rout", "rout", "resistance")),
        branches=(Branch("n_pos", "n_neg", "voltage", unless=("ideal", "norator")),
                  Branch("in_pos", "in_neg", "sense", unless=("ideal", "nullator"))),
        current_unknown=True,
    ),
    ElementKind(
        IdealTransformer, "E", "Ename p+ p- transformer s+ s- N",
        (Field("n_pos", "primary node"), Field("n_neg", "primary node"), Field(None, "'transformer'", "keyword"),
         Field("s_pos", "secondary node"), Field("s_neg", "secondary node"),
         Field("ratio", "turns ratio", "value", "ratio")),
        "an ideal transformer", "ideal transformer", "ideal transformers",
        branches=(Branch("n_pos", "n_neg", "voltage"), Branch("s_pos", "s_neg", "current")), current_unknown=True,
        expanded=True,
    ),
    ElementKind(
        Gyrator, "G", "Gname 1+ 1- gyrator 2+ 2- R",
        (Field("n_pos", "port 1 node"), Field("n_neg", "port 1 node"), Field(None, "'gyrator'", "keyword"),
         Field("p2_pos", "port 2 node"), Field("p2_neg", "port 2 node"),
         Field("resistance", "gyration resistance", "value", "resistance")),
        "a gyrator", "gyrator", "gyrators",
        branches=(Branch("n_pos", "n_neg", "current"), Branch("p2_pos", "p2_neg", "current")), unit="ohm",
        expanded=True,
    ),
    ElementKind(
        TransmissionLine, "T", "Tname n1 n2 n3 n4 Z0=z TD=t | F=f [NL=nl] [IC=v1,i1,v2,i2]",
        (Field("n_pos", "port 1 node"), Field("n_neg", "port 1 node"), Field("p2_pos", "port 2 node"),
         Field("p2_neg", "port 2 node")),
        "a transmission line", "transmission line", "transmission lines",
        params=(Param("z0", "z0", "resistance"), Param("zo", "z0", "resistance"), Param("td", "td", "time"),
                Param("f", "frequency", "frequency"), Param("nl", "nl"), Param("v1", "v1", "voltage"),
                Param("i1", "i1", "current"), Param("v2", "v2", "voltage"), Param("i2", "i2", "current")),
        branches=(Branch("n_pos", "n_neg", "passive"), Branch("p2_pos", "p2_neg", "passive")),
        current_unknown=True, resolve=line_values, unit="ohm",
    ),
    ElementKind(
        LaplaceVoltage, "E", "Ename n+ n- LAPLACE {v(nc+[, nc-])} [=] {H(s)}", _LAPLACE,
        "a LAPLACE voltage source", "LAPLACE source (E)", "LAPLACE sources (E)",
        branches=(Branch("n_pos", "n_neg", "voltage"), Branch("nc_pos", "nc_neg", "sense", control=True)),
        current_unknown=True, expanded=True,
    ),
    ElementKind(
        LaplaceCurrent, "G", "Gname n+ n- LAPLACE {v(nc+[, nc-])} [=] {H(s)}", _LAPLACE,
        "a LAPLACE current source", "LAPLACE source (G)", "LAPLACE sources (G)",
        branches=(Branch("n_pos", "n_neg", "current"), Branch("nc_pos", "nc_neg", "sense", control=True)),
        expanded=True,
    ),
    ElementKind(
        Diode, "D", "Dname n+ n- model [area] [m=M] [off] [ic=Vd] [temp=T|dtemp=D]",
        (_N_POS, _N_NEG, _MODEL, _AREA), "a diode", "diode", "diodes",
        params=(Param("area", "area"), _M, _OFF, Param("ic", "ic", "voltage"), *_TEMPS,
                Param("pj", None, ignored="the perimeter factor PJ scales the sidewall junction (JSW, CJSW), which netc "
                      "does not model")),
        branches=(_MAIN,), nonlinear=True, models=("D",),
    ),
    ElementKind(
        Bjt, "Q", "Qname c b e [s] model [area] [areab=A] [areac=A] [m=M] [off] [ic=Vbe,Vce] [temp=T|dtemp=D]",
        (Field("collector", "collector node"), Field("base", "base node"), Field("emitter", "emitter node"),
         Field("substrate", "substrate node", optional=True), _MODEL, _AREA),
        "a bipolar transistor", "BJT", "BJTs",
        params=(Param("area", "area"), Param("areab", "areab"), Param("areac", "areac"), _M, _OFF,
                Param("ic", "ic", "voltage", count=(1, 2)), *_TEMPS),
        branches=(Branch("base", "emitter", "passive"), Branch("base", "collector", "passive"),
                  Branch("collector", "substrate", "passive")),
        nonlinear=True, models=("NPN", "PNP"),
    ),
    ElementKind(
        Mosfet, "M", "Mname d g s b model [l=L] [w=W] [ad=A] [as=A] [pd=P] [ps=P] [nrd=N] [nrs=N] [m=M] [off] "
        "[ic=Vds,Vgs,Vbs] [temp=T|dtemp=D]",
        (Field("drain", "drain node"), Field("gate", "gate node"), Field("source", "source node"),
         Field("bulk", "bulk node"), _MODEL),
        "a MOSFET", "MOSFET", "MOSFETs",
        params=(Param("l", "length", "length"), Param("w", "width", "length"), Param("ad", "area_drain"),
                Param("as", "area_source"), Param("pd", "perimeter_drain"), Param("ps", "perimeter_source"),
                Param("nrd", "squares_drain"), Param("nrs", "squares_source"), _M, _OFF,
                Param("ic", "ic", "voltage", count=(1, 3)), *_TEMPS),
        branches=(Branch("drain", "source", "passive"), Branch("bulk", "drain", "passive"),
                  Branch("bulk", "source", "passive"), Branch("gate", "source", "sense")),
        nonlinear=True, models=("NMOS", "PMOS"),
    ),
    ElementKind(
        Jfet, "J", "Jname d g s model [area] [m=M] [off] [ic=Vds,Vgs] [temp=T|dtemp=D]",
        (Field("drain", "drain node"), Field("gate", "gate node"), Field("source", "source node"), _MODEL, _AREA),
        "a JFET", "JFET", "JFETs",
        params=(Param("area", "area"), _M, _OFF, Param("ic", "ic", "voltage", count=(1, 2)), *_TEMPS),
        branches=(Branch("gate", "source", "passive"), Branch("gate", "drain", "passive"),
                  Branch("drain", "source", "passive")),
        nonlinear=True, models=("NJF", "PJF"),
    ),
    ElementKind(
        BehaviouralVoltage, "B", "Bname n+ n- V={expression}  (Ename n+ n- VALUE={expression}, E/H POLY(n) ...)",
        (_N_POS, _N_NEG, _EXPRESSION), "a behavioural voltage source", "behavioural voltage source",
        "behavioural voltage sources", branches=(Branch("n_pos", "n_neg", "voltage"),), current_unknown=True,
        nonlinear=True,
    ),
    ElementKind(
        BehaviouralCurrent, "B", "Bname n+ n- I={expression}  (Gname n+ n- VALUE={expression}, G/F POLY(n) ...)",
        (_N_POS, _N_NEG, _EXPRESSION), "a behavioural current source", "behavioural current source",
        "behavioural current sources", branches=(Branch("n_pos", "n_neg", "current"),), nonlinear=True,
    ),
    ElementKind(
        SubcircuitCall, "X", "Xname n1 n2 ... subckt [params: a=1 ...]",
        (Field("pins", "node"), Field("subckt", "subcircuit name", "ref")),
        "a subcircuit instance", "subcircuit instance", "subcircuit instances", instance=True,
    ),
)  # fmt: skip

#: kind name -> its entry
KIND_NAMED: dict[str, ElementKind] = {kind.name: kind for kind in KINDS}
#: element class -> its entry
KIND_OF_CLASS: dict[type, ElementKind] = {kind.cls: kind for kind in KINDS}
#: the card letters of the kinds, in the order of `KINDS`
LETTERS: tuple[str, ...] = tuple(dict.fromkeys(kind.letter for kind in KINDS))
#: the letters (lower case) of devices netc does not read, and why (a new kind takes its letter from here)
REFUSED_LETTERS = {
    "a": "XSPICE code models are not supported",
    "n": "numerical (OSDI/GSS) devices are not supported",
    "o": "lossy transmission lines are distributed; netc compiles lumped linear circuits",
    "p": "coupled transmission lines are distributed; netc compiles lumped linear circuits",
    "s": "voltage-controlled switches are non-linear; netc compiles linear circuits",
    "u": "uniform RC lines are distributed; netc compiles lumped linear circuits",
    "w": "current-controlled switches are non-linear; netc compiles linear circuits",
    "y": "lossy transmission lines are distributed; netc compiles lumped linear circuits",
    "z": "MESFETs are non-linear; netc compiles linear circuits",
}


def kind_of(element: Element) -> ElementKind:
    """The entry of ``element``'s kind."""
    return KIND_NAMED[element.kind]
