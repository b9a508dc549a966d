"""Which element values stay symbols, and the polynomial ring the symbolic MNA lives in.

Every value enters the equations as a polynomial: a resistor as its
conductance ``g = 1/R`` (a generator of its own, turned back into ``R`` when
the result is written), a coupled inductor as the square of ``l = sqrt(L)``
(so that ``M = k sqrt(L1 L2) = k l1 l2`` is a polynomial too), every other
symbolic value as itself, and numeric values as exact rationals read from
their shortest decimal form (``1e-06`` is 1/1000000, not the nearest binary
fraction). The ring is ``ZZ[s, generators]`` after each row is cleared of
denominators (``netc.compiler.symbolic.elimination``), so the elimination is
fraction-free. What each generator means is a `meanings.Power` of a symbol
(SymPy is not loaded for it) or, for a value written through functions of
parameters, a `meanings.Written` SymPy expression.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass, field
from fractions import Fraction

from netc.netlist import elements as el
from netc.netlist.circuit import Circuit
from netc.netlist.diagnostics import CircuitError, suggestion

from .meanings import Name, Power, Written, exact
from .parameters import NotRational, NotSymbolic, independent, reached, spellings, value_expression
from .quotients import Quotient
from .ring import Ring, cleared, integer_ring, number, rational_ring
from .substitution import Substitution

__all__ = [
    "SYMBOLIC_KINDS", "SymbolTable", "exact", "symbol_table", "default_symbols", "ideal_opamps", "poly_expression",
]  # fmt: skip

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


def _degenerate(element: el.Element) -> bool:
    """A value whose symbol would describe another circuit: zero (an open or a short), or perfect coupling."""
    return element.value == 0 or (isinstance(element, el.MutualInductance) and abs(element.coupling) == 1)


def _can_be_symbol(element: el.Element) -> bool:
    return type(element) in SYMBOLIC_KINDS and element.value is not None and not _degenerate(element)


def default_symbols(circuit: Circuit) -> tuple[str, ...]:
    """Every R, L, C, K, controlled-source gain and finite op-amp gain of ``circuit``, in netlist order."""
    return tuple(e.name for e in circuit.elements if _can_be_symbol(e))


def _element_symbol(element: el.Element) -> Name:
    """The symbol of an element's value: positive for R, L and C, real for couplings and gains."""
    return Name(element.name, isinstance(element, (el.Resistor, el.Capacitor, el.Inductor)) and element.value > 0)


@dataclass(frozen=True, eq=False)
class SymbolTable:
    """The ring ``ZZ[s, generators]`` of one circuit's symbolic equations and what each generator means.

    Attributes
    ----------
    ring : the polynomial ring over ZZ, where the elimination runs (`ring.Ring`)
    field : the same ring over QQ, where values are built (rows are cleared of denominators later)
    meanings : what each generator stands for (`meanings.Power` or `meanings.Written`), None for s (the first)
    symbols : element name (lower case) -> its symbol (`meanings.Name`), for the elements kept symbolic
    conductances : generator position -> the meaning of its resistance, for the generators that are
        ``1/R`` (written back as ``R`` by reversing degrees)
    parameters : parameter name (lower case) -> (its symbol, its value), for the parameters kept symbolic
    order : the names of the symbols, in the order the netlist first uses them
    substitution : the generators that are rational functions of the parameters, put in after the
        elimination (`Substitution`; its table is the ring the results are written in), or None
    """

    ring: Ring
    field: Ring
    meanings: tuple
    symbols: dict[str, Name]
    conductances: dict[int, object]
    _values: dict[str, object]
    parameters: dict[str, tuple[Name, float]] = field(default_factory=dict)
    order: tuple[str, ...] = ()
    substitution: Substitution | None = None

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
        return self.order


def _parameter_symbol(circuit: Circuit, name: str, spelling: dict[str, str]) -> Name:
    """The symbol of parameter ``name``: positive when its value is, real otherwise."""
    return Name(spelling.get(name, name), circuit.parameters.values[name] > 0)


def _parameters_used(circuit: Circuit) -> set[str]:
    """The parameters the values of the elements that can be symbols read (through definitions too)."""
    trees = circuit.parameters.elements
    used: set[str] = set()
    for element in circuit.elements:
        expression = trees.get(element.name.lower(), {}).get(element.value_field or "")
        if expression is not None and _can_be_symbol(element):
            used |= reached(circuit, expression)
    return used


def _check_element(element: el.Element) -> None:
    """The error for an element named in --symbolic whose value cannot be a symbol."""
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
        why = "couples perfectly (k = 1: one flux for two inductors)" if element.value else "is 0 (an open or a short)"
        raise CircuitError.at(
            element.span,
            f"{element.name} {why}: kept symbolic it would describe another circuit, with other states",
            f"leave {element.name} out of --symbolic; its value then stays a number",
        )


def _requested(circuit: Circuit, names: Sequence[str] | None) -> tuple[dict[str, el.Element], list[str]]:
    """(element name (lower case) -> element kept as its own symbol, the parameters kept symbols).

    A name is a parameter when some element value reads it (a parameter and an
    element may share a name), else an element. By default every value that
    can be a symbol is one: written as an expression of parameters, in the
    independent parameters it reads (``.param R=1k``, not ``.param C={tau/R}``);
    written as a number, as its element's name.
    """
    used = _parameters_used(circuit)
    if names is None:
        elements = {e.name.lower(): e for e in circuit.elements if _can_be_symbol(e)}
        return elements, sorted(independent(circuit, used))
    chosen, parameters = {}, []
    for name in names:
        if name.lower() in used:
            parameters.append(name.lower())
            continue
        if not circuit.has_element(name):
            known = default_symbols(circuit) + tuple(spellings(circuit).get(p, p) for p in sorted(used))
            unused = name.lower() in circuit.parameters.definitions
            raise CircuitError.at(
                None,
                f"--symbolic {name}: "
                + (f"no element value reads the parameter {name!r}" if unused else f"there is no element {name!r}"),
                "symbols are element names and the parameters element values are written with"
                if unused
                else suggestion(name, known),
            )
        element = circuit.element(name)
        _check_element(element)
        chosen[element.name.lower()] = element
    return chosen, parameters


def _parameter_values(circuit: Circuit, chosen: dict[str, el.Element], parameters: dict[str, Name], *,
                      explicit: bool, rational: bool) -> dict:  # fmt: skip
    """Element name (lower case) -> its value as an expression of ``parameters``, for the values that read them.

    An element kept as its own symbol keeps it; by default, a value the
    parameters cannot enter keeps its element's symbol (named, it is an error).
    ``rational``: every value as a `Quotient` (`NotRational` when one is none), else in SymPy.
    """
    found = {}
    for element in circuit.elements:
        key = element.name.lower()
        if not _can_be_symbol(element) or (explicit and key in chosen):
            continue
        try:
            value = value_expression(circuit, element, parameters, rational=rational)
        except NotSymbolic as exc:
            if explicit:
                raise CircuitError.at(
                    exc.span, str(exc), f"name {element.name} in --symbolic to keep its value one symbol"
                ) from None
            continue
        if value is not None:
            found[key] = value
    return found


def symbol_table(circuit: Circuit, names: Sequence[str] | None = None) -> SymbolTable:
    """The ring and values of ``circuit`` with ``names`` (elements and parameters) symbolic (default: `_requested`).

    Raises
    ------
    CircuitError
        For a name that is no element or parameter, or an element that has no
        value to keep symbolic (a source, an ideal op-amp, a zero value).
    """
    chosen, parameter_names = _requested(circuit, names)
    spelling = spellings(circuit)
    parameters = {name: _parameter_symbol(circuit, name, spelling) for name in parameter_names}
    expressions = _written_values(circuit, chosen, parameters, explicit=names is not None) if parameters else {}
    coupled = {
        name.lower()
        for k in circuit.elements
        if isinstance(k, el.MutualInductance)
        for name in (k.inductor1, k.inductor2)
    }
    meanings: list = [None]  # s
    conductances: dict[int, object] = {}
    symbols: dict[str, Name] = {}
    substituted: dict[int, object] = {}  # generator position -> the rational function of parameters it is
    order: list[str] = []
    plan: list[tuple[str, str, object]] = []  # (key, how, what): how is "gen" (a generator) or "number"

    def rational(written) -> bool:
        if written is None or isinstance(written, Quotient):
            return written is not None
        return written.is_rational_function(*(p.sympy() for p in parameters.values()))

    for element in circuit.elements:
        key = element.name.lower()
        if type(element) not in SYMBOLIC_KINDS or element.value is None:
            continue
        written = expressions.get(key)
        symbolic = key in chosen or written is not None
        if written is not None:
            value_of = written if isinstance(written, Quotient) else Written(written)
            order.extend(name for name in sorted(value_of.names) if name not in order)
        elif symbolic:
            symbols[key] = _element_symbol(element)
            order.append(symbols[key].name)
            value_of = Power(symbols[key])
        if isinstance(element, el.Resistor):
            if symbolic:
                meanings.append(_inverse(value_of))
                if rational(written):
                    substituted[len(meanings) - 1] = 1 / written
                else:
                    conductances[len(meanings) - 1] = value_of
                plan.append((key, "gen", len(meanings) - 1))
            else:
                plan.append((key, "number", 1 / exact(element.resistance)))
        elif isinstance(element, el.Inductor) and key in coupled:
            meanings.append(_root(value_of) if symbolic else _number_root(exact(abs(element.inductance))))
            plan.append(("sqrt:" + key, "gen", len(meanings) - 1))
            sign = 1 if symbolic or element.inductance > 0 else -1
            plan.append((key, "square", (len(meanings) - 1, sign)))
        elif symbolic:
            meanings.append(value_of)
            if rational(written):
                substituted[len(meanings) - 1] = written
            plan.append((key, "gen", len(meanings) - 1))
        else:
            plan.append((key, "number", exact(element.value)))
    ring, field = integer_ring(len(meanings)), rational_ring(len(meanings))
    values: dict[str, object] = {}
    for key, how, what in plan:
        if how == "gen":
            values[key] = field.gens[what]
        elif how == "square":
            root, sign = what
            values[key] = sign * field.gens[root] ** 2
        else:
            values[key] = field(what)
    numbers = {name: (symbol, circuit.parameters.values[name]) for name, symbol in parameters.items()}
    table = SymbolTable(ring, field, tuple(meanings), symbols, conductances, values, numbers, tuple(order))
    if not substituted:
        return table
    substitution = _substitution(table, substituted, list(parameters.values()))
    return dataclasses.replace(table, substitution=substitution)


def _written_values(circuit: Circuit, chosen: dict[str, el.Element], parameters: dict[str, Name], *,
                    explicit: bool) -> dict:  # fmt: skip
    """`_parameter_values` as quotients when every value is one (no SymPy), else as SymPy expressions."""
    try:
        return _parameter_values(circuit, chosen, parameters, explicit=explicit, rational=True)
    except NotRational:
        return _parameter_values(circuit, chosen, parameters, explicit=explicit, rational=False)


def _inverse(meaning):
    """1/meaning."""
    if isinstance(meaning, Power):
        return Power(meaning.symbol, -meaning.exponent)
    if isinstance(meaning, Quotient):
        return 1 / meaning
    return Written(1 / meaning.expression)


def _root(meaning):
    """sqrt(meaning)."""
    if isinstance(meaning, Power):
        return Power(meaning.symbol, meaning.exponent / 2)
    import sympy

    return Written(sympy.sqrt(meaning.expr()))


def _number_root(value: Fraction) -> Written:
    """The square root of a positive rational, as SymPy writes it (``sqrt(10)/100``)."""
    import sympy

    return Written(sympy.sqrt(sympy.Rational(value.numerator, value.denominator)))


def _substitution(table: SymbolTable, substituted: dict[int, object], parameters: list[Name]) -> Substitution:
    """The result ring (s, the generators not substituted, the parameters) and each substituted one's image."""
    kept = [k for k in range(len(table.meanings)) if k not in substituted]
    meanings = (*(table.meanings[k] for k in kept), *(Power(p) for p in parameters))
    ring, field = integer_ring(len(meanings)), rational_ring(len(meanings))
    conductances = {kept.index(k): r for k, r in table.conductances.items() if k in kept}
    result = SymbolTable(ring, field, meanings, table.symbols, conductances, {}, table.parameters, table.order)
    images = {}
    for i, expression in substituted.items():
        top, bottom = _fraction(expression, parameters, field, len(kept))
        n, a = cleared(top, ring)
        d, b = cleared(bottom, ring)
        images[i] = (n * b, d * a)
    keep = {k: j for j, k in enumerate(kept)}
    return Substitution(result, keep, images)


def _fraction(value, parameters: list[Name], field: Ring, offset: int) -> tuple:
    """A rational function of the ``parameters`` (a `Quotient` or a SymPy expression) as (top, bottom) in
    ``field``, whose generators from ``offset`` on are those parameters."""
    zeros = (0,) * offset
    if isinstance(value, Quotient):
        return tuple(
            field.from_dict({zeros + tuple(int(e) for e in m): number(c) for m, c in poly.terms()})
            for poly in (value.num, value.den)
        )
    import sympy

    symbols = [p.sympy() for p in parameters]
    parts = sympy.fraction(sympy.cancel(value))
    return tuple(
        field.from_dict({zeros + m: Fraction(int(c.p), int(c.q)) for m, c in sympy.Poly(part, *symbols).terms()})
        for part in parts
    )


def poly_expression(poly, table: SymbolTable):
    """A polynomial of ``table``'s rings as a SymPy expression in s and the element and parameter symbols."""
    import sympy

    from .laplace import s

    generators = [s, *(m.expr() for m in table.meanings[1:])]
    return sympy.Add(
        *(sympy.Rational(number(c)) * sympy.Mul(*(g**e for g, e in zip(generators, m) if e)) for m, c in poly.terms())
    )


def ideal_opamps(circuit: Circuit, names: Sequence[str] | None = None) -> Circuit:
    """``circuit`` with every finite-gain op-amp made ideal: its gain taken to infinity, a nullor.

    Raises
    ------
    CircuitError
        When ``names`` lists one of those op-amps (its gain is no longer a value to keep).
    """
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
