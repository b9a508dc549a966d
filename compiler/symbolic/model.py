"""The symbolic state-space model: the numeric model's states, eliminations and input shift, in letters.

With the states z chosen (the numeric compiler's: the normal tree's, in
netlist order) and the eliminated capacitors and inductors following them,
q_e = K_e z + sum_k J_e[k] u^(k), the MNA equations are linear in the
unknowns x and the candidates' derivatives w = q' (as in
``netc.compiler.states.state_solve``):

    G x + P^T M w = b u,   P_s x = z,   w_e - K_e w_s = sum_k J_e[k] u^(k+1)

and one exact elimination gives w_s = A z + sum_k B_k u^(k) and
y = C z + sum_k D_k u^(k). The relations themselves are what the MNA
equations fix once z and u are given, whatever the third block says: a
first solve with w_e = 0 reads them off P_e x, a second uses them (and
repeats while the relations read change, which only a current-controlled
source sensing a capacitor's current makes happen). An input derivative
B_1 u' is removed as the numeric model removes it, x~ = z - B_1 u.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from netc.compiler.compilation import compile_model
from netc.compiler.compile import reduce_circuit
from netc.compiler.mna.outputs import resolve_outputs
from netc.netlist import elements as el
from netc.netlist.circuit import Circuit
from netc.netlist.diagnostics import CircuitError
from netc.netlist.resistors import for_ac

from .check import disagreement, element_values
from .elimination import Singular
from .ring import cleared, lcm
from .stamps import SparseRows, add, symbolic_mna
from .symbols import symbol_table
from .transfer import BUDGET, SymbolicValue, solve

__all__ = ["SymbolicModel", "symbolic_model"]


@dataclass(frozen=True, eq=False)
class SymbolicModel:
    """x' = A x + B u, y = C x + D u in the element symbols, with the numeric model it was checked against.

    ``A`` .. ``D`` and ``input_shift`` (None when the numeric model has none) are
    lists of rows of `SymbolicValue`; ``numeric`` is the ``StateSpace`` (states,
    inputs, outputs, x0, eliminations); ``symbols`` the names in netlist order.
    """

    A: list[list[SymbolicValue]]
    B: list[list[SymbolicValue]]
    C: list[list[SymbolicValue]]
    D: list[list[SymbolicValue]]
    input_shift: list[list[SymbolicValue]] | None
    numeric: object
    symbols: tuple[str, ...]

    def matrices(self) -> dict[str, list[list[SymbolicValue]]]:
        """{"A": ..., "B": ..., "C": ..., "D": ...} (and "input_shift" when there is one)."""
        found = {"A": self.A, "B": self.B, "C": self.C, "D": self.D}
        if self.input_shift is not None:
            found["input_shift"] = self.input_shift
        return found

    def to_json(self) -> dict:
        """compile's JSON with the matrices as lists of lists of SymPy-parsable strings, plus ``"symbols"``."""
        data = self.numeric.to_json()
        for name, rows in self.matrices().items():
            data[name] = [[v.expression for v in row] for row in rows]
        data["symbols"] = list(self.symbols)
        return data


def _moments(circuit: Circuit, candidates, table) -> dict[int, dict[int, object]]:
    """The columns of P^T M: candidate -> {MNA row: entry} (a capacitor's C at its nodes, an inductor's
    self and mutual inductances in the inductor rows)."""
    from netc.compiler.mna.unknowns import Unknowns

    index = Unknowns(circuit)
    position = {e.name.lower(): k for k, e in enumerate(candidates.elements)}
    columns: dict[int, SparseRows] = {k: {} for k in range(len(candidates))}
    for k, e in enumerate(candidates.elements):
        value = table.value(e)
        if isinstance(e, el.Capacitor):
            add(columns[k], index.node(e.n_pos), 0, value)
            add(columns[k], index.node(e.n_neg), 0, -value)
        else:
            add(columns[k], index.branch(e.name), 0, value)
    for coupling in circuit.elements:
        if isinstance(coupling, el.MutualInductance):
            l1, l2 = circuit.element(coupling.inductor1), circuit.element(coupling.inductor2)
            m = table.mutual(coupling, l1, l2)
            if l1.name.lower() in position and l2.name.lower() in position:
                add(columns[position[l2.name.lower()]], index.branch(l1.name), 0, m)
                add(columns[position[l1.name.lower()]], index.branch(l2.name), 0, m)
    return {k: {i: row[0] for i, row in rows.items()} for k, rows in columns.items()}


def _state_rows(circuit, table, mna, candidates, selected, relations, signals, orders):
    """The bordered system in [x, w] with right-hand sides [z, u, u', ...] and outputs [w_s, y, q_e].

    ``relations`` maps each eliminated candidate to (L, {column: P}) over ZZ: q_e is the sum of
    P / L times column (z, then u, u', ...); None feeds w_e = 0.
    """
    N, q, m = mna.size, len(candidates), len(mna.index.inputs)
    ns, size = len(selected), N + q
    lift = table.field
    rows: SparseRows = {i: dict(row) for i, row in mna.G.items()}
    for k, column in _moments(circuit, candidates, table).items():
        for i, v in column.items():
            add(rows, i, N + k, v)
    for i, row in mna.b.items():
        for j, v in row.items():
            add(rows, i, size + ns + j, v)
    P = candidates.P.tocsr()

    def incidence(row: int, k: int) -> None:
        for j, v in zip(P.indices[P.indptr[k] : P.indptr[k + 1]], P.data[P.indptr[k] : P.indptr[k + 1]]):
            add(rows, row, int(j), table.field(int(v)))

    for r, k in enumerate(selected):
        incidence(N + k, k)
        add(rows, N + k, size + r, table.field.one)
    chosen = set(selected)
    eliminated = [k for k in range(q) if k not in chosen]
    for k in eliminated:
        scale, terms = (relations or {}).get(k, (table.ring.one, {}))
        add(rows, N + k, N + k, lift(scale))
        for column, poly in terms.items():
            if column < ns:
                add(rows, N + k, N + selected[column], -lift(poly))  # w_e - K_e w_s
            elif column + m < ns + m * orders:
                add(rows, N + k, size + column + m, lift(poly))  # a u^(k) term enters w_e as u^(k+1)
            else:
                raise CircuitError.at(None, "the eliminated capacitors and inductors follow input derivatives "
                                      "of too high an order for the symbolic state equations")  # fmt: skip
    out = size
    for k in selected:
        add(rows, out, N + k, table.field.one)
        out += 1
    position = {e.name.lower(): k for k, e in enumerate(candidates.elements)}
    for signal in signals:
        c, f, _ = mna.output(signal)
        element = circuit.element(signal.a) if signal.kind == "i" else None
        if f and isinstance(element, el.Capacitor) and element.name.lower() in position:
            add(rows, out, N + position[element.name.lower()], table.value(element))  # i(C) = C q'
        for j, v in c.items():
            add(rows, out, j, v)
        out += 1
    for k in eliminated:
        incidence(out, k)
        out += 1
    return rows, size, eliminated


def _relation(entries: dict[int, tuple]):
    """(L, {column: P}) with entry = P / L: the entries (num, den) over their lcm L."""
    scale = None
    for _num, den in entries.values():
        scale = den if scale is None else lcm(scale, den)
    if scale is None:
        return None
    return scale, {column: num * (scale / den) for column, (num, den) in entries.items()}


def _same(a, b) -> bool:
    """Whether two relations (see `_relation`) are the same rational functions."""
    if (a is None) != (b is None):
        return False
    if a is None:
        return True
    (la, pa), (lb, pb) = a, b
    return set(pa) == set(pb) and all(pa[c] * lb == pb[c] * la for c in pa)


class _Pair:
    """A rational function num/den over the ZZ ring, for the few products the input shift needs."""

    def __init__(self, num, den):
        self.num, self.den = num, den

    def __add__(self, other):
        return _Pair(self.num * other.den + other.num * self.den, self.den * other.den)

    def __mul__(self, other):
        return _Pair(self.num * other.num, self.den * other.den)

    def __bool__(self) -> bool:
        return bool(self.num)


def _matrix(solved, row0: int, rows: int, col0: int, cols: int, ring) -> list[list[_Pair]]:
    zero = ("expanded", (ring.zero, ring.one))
    return [[_Pair(*solved.get((row0 + i, col0 + j), zero)[1]) for j in range(cols)] for i in range(rows)]


def _product(X, Y, ring):
    return [
        [sum((X[i][k] * Y[k][j] for k in range(len(Y))), _Pair(ring.zero, ring.one)) for j in range(len(Y[0]))]
        for i in range(len(X))
    ]


def _plus(X, Y):
    return [[a + b for a, b in zip(rx, ry)] for rx, ry in zip(X, Y)]


def _values(matrix, table) -> list[list[SymbolicValue]]:
    return [[SymbolicValue.solved("expanded", (v.num, v.den), table) for v in row] for row in matrix]


def symbolic_model(
    circuit: Circuit,
    outputs: Sequence[str] | None = None,
    *,
    symbols: Sequence[str] | None = None,
    budget: int = BUDGET,
) -> SymbolicModel:
    """The state-space model of ``circuit`` with the elements ``symbols`` kept symbolic (default: all).

    The states, inputs, outputs, eliminations and input shift are those of
    ``netc.compiler.compile_model``; every entry is checked against its matrices.

    Raises
    ------
    CircuitError
        As ``compile_model`` does, or when a symbolic entry disagrees with the numeric one.
    """
    circuit = for_ac(circuit)  # the small-signal model, as compile_model's: each resistor at its ac= value
    numeric = compile_model(circuit, outputs)
    reduced = reduce_circuit(circuit, outputs)
    candidates, selected = reduced.candidates, list(reduced.realization.selected)
    table = symbol_table(circuit, symbols)
    mna = symbolic_mna(circuit, table)
    signals = resolve_outputs(circuit, outputs)
    ns, m, p = len(selected), len(mna.index.inputs), len(signals)
    orders = 3  # u, u', u'': enough for every model the numeric compiler accepts
    relations = None
    for _ in range(len(candidates) + 1):
        rows, size, eliminated = _state_rows(circuit, table, mna, candidates, selected, relations, signals, orders)
        try:
            solved = solve(rows, size, table, budget=budget * 4)
        except Singular:
            raise CircuitError.at(
                None, "the symbolic state equations have no unique solution in these states"
            ) from None
        if any(kind == "nested" for kind, _ in solved.values()):
            raise CircuitError.at(
                None,
                "the symbolic state equations of this circuit are too large to expand",
                "keep fewer values symbolic (--symbolic R1 C1 ...), or ask for the transfer functions (netc tf --symbolic)",
            )
        base = size + ns + p
        read = {
            k: _relation({c - size: v for (i, c), (_, v) in solved.items() if i == base + r})
            for r, k in enumerate(eliminated)
        }
        if not eliminated or (relations is not None and all(_same(read[k], relations.get(k)) for k in eliminated)):
            break
        relations = {k: v for k, v in read.items() if v is not None}
    ring = table.ring
    A = _matrix(solved, size, ns, size, ns, ring)
    B = [_matrix(solved, size, ns, size + ns + k * m, m, ring) for k in range(orders)]
    C = _matrix(solved, size + ns, p, size, ns, ring)
    D = [_matrix(solved, size + ns, p, size + ns + k * m, m, ring) for k in range(orders)]
    for i, signal in enumerate(signals):
        for j, v in mna.output(signal)[2].items():  # a current source's own current, i(I1) = u
            D[0][i][j] = D[0][i][j] + _Pair(*_integral(v, table))
    if any(x for M in (*B[2:], *D[1:]) for row in M for x in row):
        raise CircuitError.at(
            None, "the symbolic state equations need input derivatives the numeric model does not have"
        )
    shift = B[1] if any(x for row in B[1] for x in row) else None
    B0, D0 = B[0], D[0]
    if shift is not None:
        B0, D0 = _plus(B0, _product(A, shift, ring)), _plus(D0, _product(C, shift, ring))
    matrices = [_values(M, table) for M in (A, B0, C, D0)]
    shifted = _values(shift, table) if shift is not None else None
    names = table.names()
    used = set().union(*(v.symbol_names() for M in matrices for row in M for v in row))
    result = SymbolicModel(*matrices, shifted, numeric, tuple(n for n in names if n in used))
    _check(result, numeric, circuit, table)
    return result


def _integral(value, table) -> tuple:
    """A QQ-ring polynomial as (num, den) over ZZ."""
    num, denominator = cleared(value, table.ring)
    return num, table.ring(denominator)


def _check(model: SymbolicModel, numeric, circuit, table) -> None:
    """Each symbolic entry at the circuit's values against the numeric model's."""
    values = element_values(table, circuit)
    expected = dict(zip("ABCD", numeric.dense()))
    if numeric.input_shift is not None:
        shift = numeric.input_shift
        expected["input_shift"] = shift.toarray() if hasattr(shift, "toarray") else np.asarray(shift)
    found = model.matrices()
    if ("input_shift" in found) != ("input_shift" in expected):
        raise CircuitError.at(None, "the symbolic model's input shift disagrees with the numeric model's")
    for name, rows in found.items():
        reference = expected[name]
        scale = float(np.abs(reference).max(initial=0.0))
        for i, row in enumerate(rows):
            for j, v in enumerate(row):
                got = v.evaluate(values, np.array([1.0]))[0] if not v.is_zero else 0.0
                want = reference[i, j]
                if abs(got - want) > 1e-6 * max(abs(want), 1e-6 * scale) + 1e-300:
                    raise disagreement(f"{name}[{i}, {j}]", "", got, want)
