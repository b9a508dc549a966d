"""Symbolic transfer and impedance functions H(s) of a circuit, checked against the numeric ones.

H = c (G + s C)^-1 b + d for every (input, output) pair comes from one
elimination of the bordered MNA matrix (``elimination``); when the expanded
polynomials would pass ``budget`` terms, from the nested elimination
instead (``nested``). Each result is evaluated at the circuit's values and
random complex s around its own poles and zeros, and compared with a direct
solve of the numeric MNA equations there (``check``), before it is returned.

A circuit the symbolic path cannot answer is first given to the numeric
compiler (``netc.compiler.transfer_functions``, ``transfer_impedance``), so
a circuit it refuses gets its error, as when it ran first; a circuit both
accept never loads it (nor SciPy).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from functools import cached_property

import numpy as np

from netc.compiler.lti.signals import CIRCUIT_NOUNS, NamedSignals
from netc.compiler.mna.assemble import dense_mna
from netc.compiler.probes import node_of, probe_name, voltage, zeroed
from netc.netlist import elements as el
from netc.netlist.circuit import GROUND, Circuit
from netc.netlist.diagnostics import CircuitError
from netc.netlist.resistors import for_ac

from .check import check_points, disagreement, element_values, first_mismatch, mna_reference, variable_values
from .elimination import Singular, TooLarge, bareiss, clear_rows
from .meanings import named_values
from .printing import expression_text
from .rational import Coefficients, to_coefficients
from .ring import cleared
from .stamps import SparseRows, add, symbolic_mna
from .symbols import SymbolTable, poly_expression, symbol_table

__all__ = ["SymbolicValue", "SymbolicTransfer", "solve", "symbolic_transfer_functions", "symbolic_impedance", "BUDGET"]

#: the most terms an expanded polynomial may reach before the nested form is used
BUDGET = 20_000


def _power_text(k: int) -> str:
    return "" if k == 0 else ("s" if k == 1 else f"s**{k}")


def _polynomial_text(coefficients) -> str:
    """``C1*R1*s + 1``: a polynomial in s, descending, each coefficient as `Terms.text` writes it."""
    parts = []
    for k in range(len(coefficients) - 1, -1, -1):
        c = coefficients[k]
        if not c:
            continue
        text, power = c.text(), _power_text(k)
        monomial = c.monomial()
        if power:
            if text in ("1", "-1"):
                text = ("-" if text == "-1" else "") + power
            elif monomial is not None and "/" not in text:
                text = f"{text}*{power}"
            else:
                text = f"({text})*{power}"
        elif monomial is None and len(parts):
            text = text if not text.startswith("-") else text
        parts.append(text)
    if not parts:
        return "0"
    out = parts[0]
    for part in parts[1:]:
        out += f" - {part[1:]}" if part.startswith("-") and not part.startswith("-(") else f" + {part}"
    return out


class SymbolicValue:
    """A rational function of s in the element symbols: coefficients in powers of s, or a nested expression.

    Attributes
    ----------
    coefficients : N and D in ascending powers of s (`rational.Coefficients`), None for the nested form
    nested : the value as an unexpanded expression, None for the expanded form
    """

    def __init__(self, *, coefficients: Coefficients | None = None, nested=None):
        self.coefficients, self.nested = coefficients, nested

    @classmethod
    def solved(cls, kind: str, value, table: SymbolTable, direct=None) -> SymbolicValue:
        """The value of one entry `solve` gave (``direct``: a QQ-ring polynomial added to it)."""
        if kind == "nested":
            extra = poly_expression(direct, table) if direct else 0
            return cls(nested=value + extra)
        num, den = value
        if direct:
            num, scale = cleared(table.field(num) + direct * table.field(den), table.ring)
            den = den * scale
        if table.substitution is not None:  # values written in parameters: put them in
            num, den = table.substitution.apply(num, den)
            table = table.substitution.table
        return cls(coefficients=to_coefficients(num, den, table))

    def symbol_names(self) -> set[str]:
        """The names of the element and parameter symbols the value contains."""
        if self.nested is not None:
            return {x.name for x in self.nested.free_symbols} - {"s"}
        variables = self.coefficients.variables
        used = set()
        for part in (*self.coefficients.num, *self.coefficients.den):
            for term in [part.top, part.bottom] if hasattr(part, "top") else [part]:
                used |= term.used
        return set().union(*(variables.meanings[k].names for k in used))

    def free_symbols(self) -> set:
        """The SymPy symbols of the element and parameter symbols the value contains."""
        from .laplace import s

        if self.nested is not None:
            return self.nested.free_symbols - {s}
        return self.expr.free_symbols - {s}

    @property
    def is_nested(self) -> bool:
        return self.nested is not None

    @property
    def is_zero(self) -> bool:
        return self.nested is None and not any(self.coefficients.num)

    @cached_property
    def expression(self) -> str:
        """The value as a string ``sympy.parse_expr`` reads back (symbols by their names)."""
        if self.nested is not None:
            return expression_text(self.nested)
        num, den = (_polynomial_text(p) for p in (self.coefficients.num, self.coefficients.den))
        if den == "1" or num == "0":
            return num
        wrap = lambda text: text if text.replace("_", "").replace(".", "").isalnum() else f"({text})"  # noqa: E731
        return f"{wrap(num)}/{wrap(den)}"

    @cached_property
    def num(self) -> list:
        """Numerator coefficients in descending powers of s (empty for the nested form)."""
        return [] if self.coefficients is None else [c.expr for c in reversed(self.coefficients.num)]

    @cached_property
    def den(self) -> list:
        """Denominator coefficients in descending powers of s (empty for the nested form)."""
        return [] if self.coefficients is None else [c.expr for c in reversed(self.coefficients.den)]

    @cached_property
    def expr(self):
        """The value as a SymPy expression."""
        import sympy

        from .laplace import s

        if self.nested is not None:
            return self.nested
        polynomial = lambda cs: sympy.Add(*(c * s**k for k, c in enumerate(reversed(cs))))  # noqa: E731
        return polynomial(self.num) / polynomial(self.den)

    def evaluate(self, values: dict, points: np.ndarray) -> np.ndarray:
        """The value at the complex ``points`` (of s) with the symbols set to ``values`` (symbol -> number)."""
        points = np.asarray(points, dtype=complex)
        values = named_values(values)
        if self.nested is not None:
            import sympy

            from .laplace import s

            at = {
                x: sympy.Float(sympy.sympify(values[x.name]), 30) for x in self.nested.free_symbols if x.name in values
            }
            f = sympy.lambdify([s], self.nested.xreplace(at), "mpmath")
            return np.array([complex(f(complex(p))) for p in points])
        at = variable_values(self.coefficients.variables.meanings, values, points)
        powers = lambda cs: sum(c.evaluate(at[:, 1:]) * points**k for k, c in enumerate(cs) if c)  # noqa: E731
        return powers(self.coefficients.num) / powers(self.coefficients.den)

    def roots(self, values: dict) -> np.ndarray:
        """The poles and zeros at ``values`` (the expanded form's; empty for the nested form)."""
        if self.coefficients is None:
            return np.zeros(0, complex)
        at = variable_values(self.coefficients.variables.meanings, named_values(values), np.zeros(1))[:, 1:]
        found = []
        for part in (self.coefficients.num, self.coefficients.den):
            numbers = [complex(c.evaluate(at)[0]) if c else 0j for c in reversed(part)]
            found.append(np.roots(numbers) if len(numbers) > 1 and any(numbers) else np.zeros(0, complex))
        return np.concatenate(found)

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self.expression[:60]}>"


class SymbolicTransfer(SymbolicValue):
    """H(s) of one (input, output) pair in the element symbols.

    Attributes
    ----------
    input, output : the source and the signal (for an impedance, ``I(a,b)`` and ``V(a,b)``)
    symbol : ``H``, or ``Z`` for an impedance
    symbols : the names of the symbols H contains, in netlist order
    """

    def __init__(self, value: SymbolicValue, *, input: str, output: str, symbols: tuple[str, ...], symbol: str = "H"):
        super().__init__(coefficients=value.coefficients, nested=value.nested)
        self.input, self.output, self.symbol = input, output, symbol
        order = {name: k for k, name in enumerate(symbols)}
        used = self.symbol_names()
        self.symbols = tuple(sorted(used, key=lambda name: order.get(name, len(order))))

    def to_json(self) -> dict:
        """The keys ``--symbolic`` adds to a transfer function's JSON: ``"expression"`` and ``"symbols"``."""
        return {"expression": self.expression, "symbols": list(self.symbols)}


def solve(rows: SparseRows, size: int, table: SymbolTable, *, budget: int):
    """(O S^-1 R) entries: ("expanded", (num, den)) over ZZ or ("nested", expr), by (row, column)."""
    try:
        cleared, factors = clear_rows(rows, table.ring)
        results = bareiss(cleared, size, table.ring.one, budget=budget)
        return {key: ("expanded", (num, den * factors[key[0]])) for key, (num, den) in results.items()}
    except TooLarge:
        from .nested import nested_solve  # SymPy's expressions: loaded only past the budget

        return {key: ("nested", value) for key, value in nested_solve(rows, size, table).items()}


def _functions(table, mna, columns: list[tuple], outputs: list[tuple], *, budget: int, symbol: str = "H"):
    """A `SymbolicTransfer` per (column, output) pair, columns outermost.

    ``columns`` are (input name, {row: entry}, input index or None); ``outputs`` are
    (signal name, c, f, d) with y = c x + f x' + d u (``SymbolicMNA.output``).
    """
    rows = mna.pencil()
    size = mna.size
    for j, (_, column, _) in enumerate(columns):
        for i, value in column.items():
            add(rows, i, size + j, value)
    for k, (_, c, f, _) in enumerate(outputs):
        for j, v in c.items():
            add(rows, size + k, j, v)
        for j, v in f.items():
            add(rows, size + k, j, table.s * v)
    try:
        solved = solve(rows, size, table, budget=budget)
    except Singular:
        raise CircuitError.at(
            None, "the circuit equations have no unique solution (the MNA matrix is singular)"
        ) from None
    functions = []
    for j, (input_name, _, source) in enumerate(columns):
        for k, (output_name, _, _, d) in enumerate(outputs):
            direct = d.get(source, table.field.zero) if source is not None else table.field.zero
            kind, value = solved.get((size + k, size + j), ("expanded", (table.ring.zero, table.ring.one)))
            value = SymbolicValue.solved(kind, value, table, direct)
            functions.append(
                SymbolicTransfer(value, input=input_name, output=output_name, symbols=table.names(), symbol=symbol)
            )
    return functions


class _CircuitSignals(NamedSignals):
    """The inputs of a circuit, looked up (and refused) in the words the numeric compiler uses."""

    nouns = CIRCUIT_NOUNS
    owner = "the circuit"

    def __init__(self, inputs: tuple[str, ...]):
        self.inputs = inputs


@contextmanager
def _numeric_errors_first(numeric: Callable[[], object]) -> Iterator[None]:
    """When the symbolic path fails, ``numeric()`` runs first: a circuit the numeric compiler refuses gets its
    error (as when it ran before the symbolic path), any other the symbolic path's own."""
    try:
        yield
    except Exception:
        numeric()
        raise


def _check(functions, references, circuit, table, rates: Callable[[int], np.ndarray]) -> None:
    """Each function against its reference at points around its poles and zeros (``rates(k)`` for the nested
    form, which has none of its own)."""
    values = element_values(table, circuit)
    for k, (h, reference) in enumerate(zip(functions, references)):
        points = check_points(rates(k) if h.is_nested else h.roots(values))
        found = first_mismatch(lambda p: h.evaluate(values, p), reference, points)  # noqa: B023
        if found is not None:
            point, got, expected = found
            raise disagreement(f"{h.symbol}(s) of {h.output}/{h.input}", f" at s = {complex(point):.6g}", got, expected)


def _numeric_rates(functions: Callable[[], list]) -> Callable[[int], np.ndarray]:
    """The poles and zeros of the numeric compiler's k-th function, computed once when first asked."""
    cache = []

    def rates(k: int) -> np.ndarray:
        if not cache:
            cache.extend(functions())
        return np.concatenate([cache[k].poles, cache[k].zeros])

    return rates


def _linear(subject) -> Circuit:
    """The circuit of ``subject``: a circuit, or the small-signal circuit of a compilation (``netc.located``
    gives one for a circuit with devices: their linear equivalents at the operating point are elements)."""
    return subject if isinstance(subject, Circuit) else subject.circuit


def symbolic_transfer_functions(
    circuit: Circuit,
    inputs: Sequence[str] | None = None,
    outputs: Sequence[str] | None = None,
    *,
    symbols: Sequence[str] | None = None,
    budget: int = BUDGET,
) -> list[SymbolicTransfer]:
    """H(s) from each input to each output in the element symbols, inputs outermost (as ``transfer_functions``).

    Parameters
    ----------
    circuit : a flattened circuit (or a compilation: its small-signal circuit)
    inputs, outputs : as ``netc.compiler.transfer_functions``
    symbols : the element names kept symbolic (default: every R, L, C, K, controlled-source
        gain and finite op-amp gain); the other values stay exact numbers
    budget : the most terms an expanded polynomial may have; beyond, H is given in nested form

    Raises
    ------
    CircuitError
        As ``transfer_functions`` does, for a name that cannot be a symbol, or when
        the symbolic result disagrees with the numeric one (a bug, reported as such).
    """
    circuit = _linear(circuit)

    def numeric():
        from netc.compiler.functions import transfer_functions

        return transfer_functions(circuit, inputs=inputs, outputs=outputs)

    with _numeric_errors_first(numeric):
        reference = dense_mna(for_ac(circuit), outputs)
        if not reference.index.inputs:
            numeric()  # its refusal: no independent sources, no transfer functions
        signals = _CircuitSignals(reference.index.inputs)
        chosen = range(len(signals.inputs)) if inputs is None else [signals.pick("input", name) for name in inputs]
        table = symbol_table(circuit, symbols)
        mna = symbolic_mna(circuit, table)
        columns = [(signals.inputs[j], {i: row[j] for i, row in mna.b.items() if j in row}, j) for j in chosen]
        outputs_ = [(str(signal), *mna.output(signal)) for signal in reference.signals]
        functions = _functions(table, mna, columns, outputs_, budget=budget)
    references = [mna_reference(reference, i, j) for j in chosen for i in range(len(outputs_))]
    _check(functions, references, circuit, table, _numeric_rates(numeric))
    return functions


def symbolic_impedance(
    circuit: Circuit, node: str, node2: str = GROUND, *, sense: tuple[str, str] | None = None,
    symbols: Sequence[str] | None = None, budget: int = BUDGET,
) -> SymbolicTransfer:  # fmt: skip
    """Z(s) between ``node`` and ``node2`` (or the transfer impedance to ``sense``), every source zeroed.

    The test current enters at ``node`` and leaves at ``node2``, as in ``netc.compiler.impedance``.
    """
    circuit = _linear(circuit)
    a, b = node_of(circuit, node), node_of(circuit, node2)
    c, d = (a, b) if sense is None else tuple(node_of(circuit, n) for n in sense)

    def numeric():
        from netc.compiler.functions import transfer_impedance

        return [transfer_impedance(circuit, (a, b), (c, d))]

    with _numeric_errors_first(numeric):
        if a == b:
            numeric()  # its refusal: a port of one node
        name = probe_name(circuit, "Itest")
        probed = dense_mna(for_ac(zeroed(circuit, el.CurrentSource(name, b, a, ac_magnitude=1.0))), [voltage(c, d)])
        table = symbol_table(circuit, symbols)
        mna = symbolic_mna(circuit, table)
        column, out = {}, {}
        for rows, (p, m) in ((column, (a, b)), (out, (c, d))):
            for n, sign in ((p, 1), (m, -1)):
                if n != GROUND:
                    j = mna.index.node(n)
                    rows[j] = rows.get(j, 0) + table.field(sign)
        columns = [(f"I({a},{b})", {i: v for i, v in column.items() if v}, None)]
        (z,) = _functions(table, mna, columns, [(f"V({c},{d})", {j: v for j, v in out.items() if v}, {}, {})],
                          budget=budget, symbol="Z")  # fmt: skip
    reference = mna_reference(probed, 0, probed.index.inputs.index(name))
    _check([z], [reference], circuit, table, _numeric_rates(numeric))
    return z
