"""Which element values stay symbols, and the polynomial ring the symbolic MNA lives in.

Every value enters the equations as a polynomial: a resistor as its
conductance ``g = 1/R`` (a generator of its own, turned back into ``R`` when
the result is written), a coupled inductor as the square of ``l = sqrt(L)``
(so that ``M = k sqrt(L1 L2) = k l1 l2`` is a polynomial too), every other
symbolic value as itself, and numeric values as exact rationals read from
their shortest decimal form (``1e-06`` is 1/1000000, not the nearest binary
fraction). The ring is ``ZZ[s, generators]`` after each row is cleared of
denominators (``netc.compiler.symbolic.elimination``), so the elimination is
fraction-free.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import sympy
from sympy.polys.domains import QQ, ZZ
from sympy.polys.rings import PolyRing

from netc.netlist import elements as el
from netc.netlist.circuit import Circuit
from netc.netlist.diagnostics import CircuitError, suggestion

__all__ = ["SYMBOLIC_KINDS", "SymbolTable", "exact", "symbol_table", "default_symbols", "ideal_opamps"]

#: element class -> the field a symbol stands for
SYMBOLIC_KINDS: dict[type, str] = {
    el.Resistor: "resistance",
    el.Capacitor: "capacitance",
    el.Inductor: "inductance",
    el.MutualInductance: "coupling",
    el.VCVS: "gain",
    el.VCCS: "transconductance",
    el.CCCS: "gain",
    el.CCVS: "transresistance",
    el.OpAmp: "gain",
}

#: the Laplace variable and time, shared by every symbolic result
s = sympy.Symbol("s")
t = sympy.Symbol("t", nonnegative=True)


def exact(value: float) -> sympy.Rational:
    """The rational a float reads as in its shortest decimal form (``0.001`` is 1/1000)."""
    return sympy.Rational(repr(float(value)))


def _degenerate(element: el.Element) -> bool:
    """A value whose symbol would describe another circuit: zero (an open or a short), or perfect coupling."""
    return element.value == 0 or (isinstance(element, el.MutualInductance) and abs(element.coupling) == 1)


def _can_be_symbol(element: el.Element) -> bool:
    return type(element) in SYMBOLIC_KINDS and element.value is not None and not _degenerate(element)


def default_symbols(circuit: Circuit) -> tuple[str, ...]:
    """Every R, L, C, K, controlled-source gain and finite op-amp gain of ``circuit``, in netlist order."""
    return tuple(e.name for e in circuit.elements if _can_be_symbol(e))


def _element_symbol(element: el.Element) -> sympy.Symbol:
    """The symbol of an element's value: positive for R, L and C, real for couplings and gains."""
    if isinstance(element, (el.Resistor, el.Capacitor, el.Inductor)) and element.value > 0:
        return sympy.Symbol(element.name, positive=True)
    return sympy.Symbol(element.name, real=True)


@dataclass(frozen=True, eq=False)
class SymbolTable:
    """The ring ``ZZ[s, generators]`` of one circuit's symbolic equations and what each generator means.

    Attributes
    ----------
    ring : the polynomial ring over ZZ, where the elimination runs
    field : the same ring over QQ, where values are built (rows are cleared of denominators later)
    symbols : element name (lower case) -> its SymPy symbol, for the elements kept symbolic
    meaning : generator (SymPy symbol of the ring) -> the expression it stands for in the result
    conductances : the generators that are ``1/R`` (written back as ``R`` by reversing degrees)
    """

    ring: PolyRing
    field: PolyRing
    symbols: dict[str, sympy.Symbol]
    meaning: dict[sympy.Symbol, sympy.Expr]
    conductances: dict[sympy.Symbol, sympy.Symbol]
    _values: dict[str, object]

    @property
    def s(self):
        return self.field.gens[0]

    def value(self, element: el.Element):
        """The value of ``element`` (conductance for a resistor, inductance, gain...) in the QQ ring."""
        return self._values[element.name.lower()]

    def mutual(self, coupling: el.MutualInductance, l1: el.Inductor, l2: el.Inductor):
        """M = k sqrt(L1 L2) of a coupling, in the QQ ring."""
        return (
            self._values[coupling.name.lower()]
            * self._values["sqrt:" + l1.name.lower()]
            * self._values["sqrt:" + l2.name.lower()]
        )

    def names(self) -> tuple[str, ...]:
        """The symbol names, in netlist order."""
        return tuple(symbol.name for symbol in self.symbols.values())


def _requested(circuit: Circuit, names: Sequence[str] | None) -> dict[str, el.Element]:
    """Element name (lower case) -> element for the values kept symbolic; errors name what cannot be."""
    if names is None:
        return {e.name.lower(): e for e in circuit.elements if _can_be_symbol(e)}
    chosen = {}
    for name in names:
        if not circuit.has_element(name):
            raise CircuitError.at(
                None, f"--symbolic {name}: there is no element {name!r}", suggestion(name, default_symbols(circuit))
            )
        element = circuit.element(name)
        if type(element) not in SYMBOLIC_KINDS:
            raise CircuitError.at(
                element.span,
                f"{element.name} is an independent source: it is an input of the model, not a value to keep symbolic",
                "name resistors, capacitors, inductors, couplings, controlled sources or finite op-amps",
            )
        if element.value is None:
            raise CircuitError.at(
                element.span,
                f"{element.name} is an ideal op-amp: it has no gain to keep symbolic",
                f"give it a finite gain (E... opamp in+ in- A0) to study A0, or leave {element.name} out",
            )
        if _degenerate(element):
            why = (
                "couples perfectly (k = 1: one flux for two inductors)"
                if element.value
                else "is 0 (an open or a short)"
            )
            raise CircuitError.at(
                element.span,
                f"{element.name} {why}: kept symbolic it would describe another circuit, with other states",
                f"leave {element.name} out of --symbolic; its value then stays a number",
            )
        chosen[element.name.lower()] = element
    return chosen


def symbol_table(circuit: Circuit, names: Sequence[str] | None = None) -> SymbolTable:
    """The ring and values of ``circuit`` with the elements ``names`` symbolic (default: `default_symbols`).

    Raises
    ------
    CircuitError
        For a name that is no element, or an element that has no value to keep
        symbolic (a source, an ideal op-amp, a zero value).
    """
    chosen = _requested(circuit, names)
    coupled = {
        name.lower()
        for k in circuit.elements
        if isinstance(k, el.MutualInductance)
        for name in (k.inductor1, k.inductor2)
    }
    generators: list[sympy.Symbol] = [s]
    meaning: dict[sympy.Symbol, sympy.Expr] = {s: s}
    conductances: dict[sympy.Symbol, sympy.Symbol] = {}
    symbols: dict[str, sympy.Symbol] = {}
    plan: list[tuple[str, str, object]] = []  # (key, how, what): how is "gen" (a generator) or "number"
    for element in circuit.elements:
        key = element.name.lower()
        if type(element) not in SYMBOLIC_KINDS or element.value is None:
            continue
        symbolic = key in chosen
        if symbolic:
            symbols[key] = _element_symbol(element)
        if isinstance(element, el.Resistor):
            if symbolic:
                g = sympy.Dummy(f"g_{element.name}")
                generators.append(g)
                meaning[g] = 1 / symbols[key]
                conductances[g] = symbols[key]
                plan.append((key, "gen", g))
            else:
                plan.append((key, "number", 1 / exact(element.resistance)))
        elif isinstance(element, el.Inductor) and key in coupled:
            root = sympy.Dummy(f"l_{element.name}")
            generators.append(root)
            meaning[root] = sympy.sqrt(symbols[key]) if symbolic else sympy.sqrt(exact(abs(element.inductance)))
            plan.append(("sqrt:" + key, "gen", root))
            sign = 1 if symbolic or element.inductance > 0 else -1
            plan.append((key, "square", (root, sign)))
        elif symbolic:
            generators.append(symbols[key])
            meaning[symbols[key]] = symbols[key]
            plan.append((key, "gen", symbols[key]))
        else:
            plan.append((key, "number", exact(element.value)))
    ring = PolyRing(generators, ZZ)
    field = ring.clone(domain=QQ)
    position = {g: i for i, g in enumerate(generators)}
    values: dict[str, object] = {}
    for key, how, what in plan:
        if how == "gen":
            values[key] = field.gens[position[what]]
        elif how == "square":
            root, sign = what
            values[key] = sign * field.gens[position[root]] ** 2
        else:
            values[key] = field(QQ(int(what.p), int(what.q)))
    return SymbolTable(ring, field, symbols, meaning, conductances, values)


def ideal_opamps(circuit: Circuit, names: Sequence[str] | None = None) -> Circuit:
    """``circuit`` with every finite-gain op-amp made ideal: its gain taken to infinity, a nullor.

    Raises
    ------
    CircuitError
        When ``names`` lists one of those op-amps (its gain is no longer a value to keep).
    """
    import dataclasses

    finite = {e.name.lower(): e for e in circuit.elements if isinstance(e, el.OpAmp) and e.gain is not None}
    for name in names or ():
        if name.lower() in finite:
            raise CircuitError.at(
                finite[name.lower()].span,
                f"--ideal-limit takes the gain of {finite[name.lower()].name} to infinity, so it cannot stay a symbol",
                "drop --ideal-limit to study the finite gain, or leave the op-amp out of --symbolic",
            )
    if not finite:
        return circuit
    elements = tuple(dataclasses.replace(e, gain=None) if e.name.lower() in finite else e for e in circuit.elements)
    return dataclasses.replace(circuit, elements=elements)
