"""``.param`` parameters as symbols: element values written as expressions of them, as quotients or in SymPy.

``R1 1 2 {R}`` and ``C1 2 0 {tau/R}`` keep the trees of their values
(``netc.netlist.parameter_trees``); with ``R`` and ``tau`` symbols, R1's
value is ``R`` and C1's ``tau/R``. A parameter defined from others
(``.param C={tau/R}``) is read through its definition, so the chosen
symbols may be any parameters the values reach. The other names become
exact numbers: a number as its shortest decimal (``1u`` is 1/1000000), a
parameter or constant as its value. A part the symbols cannot enter (a
condition, ``floor``, ``min``...) is `NotSymbolic`, at its position. A
value that is a quotient of polynomials in the parameters (the four
operations and integer powers) is read as a `quotients.Quotient`, without
SymPy; one through ``sqrt()``, ``exp()``... or ``pi`` only in SymPy.

Only the top level's cards keep their trees, so only their values follow
the parameters; a value inside a subcircuit stays a number (its element can
still be named by its own name, ``X1.R1``).
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from functools import cache

from netc.netlist.circuit import Circuit
from netc.netlist.diagnostics import Span
from netc.netlist.elements import Element
from netc.netlist.expressions import CONSTANTS, Expression, evaluate

from .meanings import Name
from .quotients import NotRational, Quotient

__all__ = ["NotSymbolic", "NotRational", "FUNCTIONS", "spellings", "reached", "independent", "value_expression"]


#: the ngspice functions a symbol may pass through
FUNCTIONS = frozenset(
    ("sqrt", "exp", "log", "ln", "log10", "sin", "cos", "tan", "atan", "sinh", "cosh", "tanh", "abs", "pow")
)


@cache
def _functions() -> dict:
    """ngspice function -> its SymPy counterpart, for the `FUNCTIONS`."""
    import sympy

    return {
        "sqrt": sympy.sqrt,
        "exp": sympy.exp,
        "log": sympy.log,
        "ln": sympy.log,
        "log10": lambda x: sympy.log(x, 10),
        "sin": sympy.sin,
        "cos": sympy.cos,
        "tan": sympy.tan,
        "atan": sympy.atan,
        "sinh": sympy.sinh,
        "cosh": sympy.cosh,
        "tanh": sympy.tanh,
        "abs": sympy.Abs,
        "pow": lambda a, b: a**b,
    }


_ARITHMETIC = {
    "add": lambda a, b: a + b,
    "sub": lambda a, b: a - b,
    "mul": lambda a, b: a * b,
    "div": lambda a, b: a / b,
    "pow": lambda a, b: a**b,
}


class NotSymbolic(ValueError):
    """A part of a value the chosen symbols cannot enter; ``span`` is its position (None when unknown)."""

    def __init__(self, span: Span | None, message: str):
        super().__init__(message)
        self.span = span


def _tree_names(tree: tuple) -> set[str]:
    return Expression("", tree, lambda offset: None).names()


def spellings(circuit: Circuit) -> dict[str, str]:
    """Parameter name (lower case) -> its spelling where the netlist first writes it in an element value."""
    found: dict[str, str] = {}
    for fields in circuit.parameters.elements.values():
        for expression in fields.values():
            stack = [expression.tree]
            while stack:
                node = stack.pop()
                if node[0] == "name":
                    written = expression.text[node[2] : node[2] + len(node[1])]
                    found.setdefault(node[1], written if written.lower() == node[1] else node[1])
                elif node[0] == "call":
                    stack.extend(node[2])
                elif node[0] not in ("num", "probe"):
                    stack.extend(part for part in node[1:] if isinstance(part, tuple))
    return found


def reached(circuit: Circuit, expression: Expression) -> set[str]:
    """The top-level parameters ``expression`` reads, directly or through their definitions."""
    return _reached(circuit.parameters.definitions, expression.names())


def _reached(definitions, names: set[str]) -> set[str]:
    seen: set[str] = set()
    pending = [name for name in names if name in definitions]
    while pending:
        name = pending.pop()
        if name in seen:
            continue
        seen.add(name)
        definition = definitions[name]
        if isinstance(definition, Expression):
            pending.extend(n for n in definition.names() if n in definitions)
    return seen


def independent(circuit: Circuit, names: set[str]) -> set[str]:
    """Those of ``names`` whose definitions read no other parameter (``.param R=1k``, not ``.param C={tau/R}``)."""
    definitions = circuit.parameters.definitions
    return {
        name
        for name in names
        if not isinstance(definitions[name], Expression) or not (definitions[name].names() & set(definitions))
    }


def value_expression(circuit: Circuit, element: Element, chosen: Mapping[str, Name], *, rational: bool = False):
    """The value of ``element`` as an expression of the ``chosen`` parameters (lower case -> symbol).

    None when the element's value is a number on its card or reads none of
    them. The expression, evaluated at the parameters' values, is the
    element's value (a card that scales its value, ``m=`` or ``tc1=``, keeps
    it a number). ``rational``: as a `Quotient` in the chosen parameters, in
    their order (no SymPy), else as a SymPy expression.

    Raises
    ------
    NotSymbolic
        At the part of the value (or of a definition it reads) the symbols cannot enter.
    NotRational
        With ``rational``, for a value SymPy can write but no quotient of polynomials is.
    """
    expression = circuit.parameters.elements.get(element.name.lower(), {}).get(element.value_field)
    if expression is None or not (reached(circuit, expression) & set(chosen)):
        return None
    algebra = _Rational(chosen) if rational else _SymPy(chosen)
    value = _Converter(circuit, algebra).convert(expression)
    at = algebra.at(value, {name: Fraction(repr(circuit.parameters.values[name])) for name in chosen})
    if abs(at - element.value) > 1e-9 * abs(element.value):
        raise NotSymbolic(
            element.span,
            f"{element.name}: its card changes the value {{{expression.text}}} gives (m=, scale=, tc1=...)",
        )
    return value


class _SymPy:
    """Values as SymPy expressions: the parameters as SymPy symbols, functions and constants exact."""

    def __init__(self, chosen: Mapping[str, Name]):
        self.chosen = {name: symbol.sympy() for name, symbol in chosen.items()}

    def number(self, value: Fraction):
        import sympy

        return sympy.Rational(value.numerator, value.denominator)

    def constant(self, name: str):
        import sympy

        return sympy.pi if name == "pi" else sympy.E

    def call(self, name: str, arguments: list):
        return _functions()[name](*arguments)

    def at(self, value, numbers: Mapping[str, Fraction]) -> complex:
        import sympy

        at = {self.chosen[name]: sympy.Rational(v.numerator, v.denominator) for name, v in numbers.items()}
        return complex(value.xreplace(at).evalf(30))


class _Rational:
    """Values as `Quotient` of polynomials in the parameters (python-flint): no function, no constant."""

    def __init__(self, chosen: Mapping[str, Name]):
        symbols = tuple(chosen.values())
        self.symbols = symbols
        self.chosen = {name: Quotient.generator(k, symbols) for k, name in enumerate(chosen)}

    def number(self, value: Fraction) -> Quotient:
        return Quotient.constant(value, self.symbols)

    def constant(self, name: str):
        raise NotRational(f"the constant {name}")

    def call(self, name: str, arguments: list) -> Quotient:
        if name == "pow":
            return arguments[0] ** arguments[1]
        raise NotRational(f"the function {name}()")

    def at(self, value: Quotient, numbers: Mapping[str, Fraction]) -> complex:
        return complex(value.at([numbers[name] for name in self.chosen]))


class _Converter:
    """Trees to values of an algebra (`_SymPy` or `_Rational`), each parameter's definition converted once."""

    def __init__(self, circuit: Circuit, algebra):
        self.parameters = circuit.parameters
        self.algebra = algebra
        self.chosen = algebra.chosen
        self.done: dict[str, object] = {}

    def convert(self, expression: Expression):
        return self._node(expression.tree, expression)

    def _name(self, name: str, offset: int, expression: Expression):
        if name in self.chosen:
            return self.chosen[name]
        if name not in self.done:
            definition = self.parameters.definitions.get(name)
            if isinstance(definition, Expression):
                self.done[name] = self.convert(definition)
            elif definition is not None:
                self.done[name] = self.algebra.number(Fraction(repr(float(definition))))
            elif name in CONSTANTS:
                self.done[name] = self.algebra.constant(name)
            else:
                raise NotSymbolic(expression.locate(offset), f"{name!r} is no top-level parameter")
        return self.done[name]

    def _node(self, node: tuple, expression: Expression):
        kind = node[0]
        if kind == "num":
            return self.algebra.number(Fraction(repr(float(node[1]))))
        if kind == "name":
            return self._name(node[1], node[2], expression)
        if kind == "neg":
            return -self._node(node[1], expression)
        if kind in _ARITHMETIC:
            return _ARITHMETIC[kind](self._node(node[1], expression), self._node(node[2], expression))
        if kind == "call" and node[1] in FUNCTIONS:
            return self.algebra.call(node[1], [self._node(arg, expression) for arg in node[2]])
        if not (_reached(self.parameters.definitions, _tree_names(node)) & set(self.chosen)):
            number = evaluate(Expression(expression.text, node, expression.locate), self.parameters.values.get)
            return self.algebra.number(Fraction(repr(number)))
        offset = node[3] if kind == "call" else node[-1] if isinstance(node[-1], int) else 0
        what = f"{node[1]}()" if kind == "call" else "a condition" if kind in ("ternary", "not") else "a comparison"
        raise NotSymbolic(
            expression.locate(offset),
            f"{what} in {{{expression.text}}} reads {', '.join(sorted(_tree_names(node) & set(self.chosen)))} "
            "and cannot keep it a symbol",
        )
