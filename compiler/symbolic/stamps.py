"""The MNA equations  G x + C x' = b u  with polynomial entries: one stamp per element kind.

The unknowns, their numbering and every sign are those of the numeric
assembly (``netc.compiler.mna``): node voltages, then the currents of
inductors, voltage sources, E, H and op-amp outputs; KCL rows sum the
currents leaving a node; an inductor's row is ``-(v+ - v-) + L i' (+ M i2') = 0``.
Values come from the `SymbolTable`, so the same stamps serve any choice of
symbols. Matrices are sparse: row -> {column: entry}, zero entries absent.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from netc.compiler.mna.unknowns import GROUND_INDEX, Unknowns
from netc.netlist import elements as el
from netc.netlist.circuit import Circuit
from netc.netlist.signals import Signal

from .symbols import SymbolTable

__all__ = ["SparseRows", "SymbolicMNA", "symbolic_mna", "add"]

SparseRows = dict[int, dict[int, object]]


def add(rows: SparseRows, i: int, j: int, value) -> None:
    """rows[i][j] += value, ground (index -1) dropped and zeros removed."""
    if i == GROUND_INDEX or j == GROUND_INDEX or not value:
        return
    row = rows.setdefault(i, {})
    total = row.get(j, 0) + value
    if total:
        row[j] = total
    else:
        row.pop(j, None)


@dataclass
class SymbolicMNA:
    """``G x + C x' = b u`` of one circuit over the ring of its `SymbolTable`."""

    table: SymbolTable
    index: Unknowns
    G: SparseRows = field(default_factory=dict)
    C: SparseRows = field(default_factory=dict)
    b: SparseRows = field(default_factory=dict)

    @property
    def size(self) -> int:
        return self.index.size

    def pencil(self) -> SparseRows:
        """The rows of G + s C."""
        s = self.table.s
        rows: SparseRows = {i: dict(row) for i, row in self.G.items()}
        for i, row in self.C.items():
            for j, value in row.items():
                add(rows, i, j, s * value)
        return rows

    def output(self, signal: Signal) -> tuple[dict[int, object], dict[int, object], dict[int, object]]:
        """(c, f, d) of ``signal``: y = c x + f x' + d u, as {column: entry} (see ``mna.outputs``)."""
        index, value = self.index, self.table.value
        c: SparseRows = {}
        f: SparseRows = {}
        d: SparseRows = {}

        def voltage(rows, a, b, scale):
            for node, sign in ((a, 1), (b, -1)):
                if node is not None:
                    add(rows, 0, index.node(node), sign * scale)

        if signal.kind == "v":
            voltage(c, signal.a, signal.b, 1)
        else:
            element = index.circuit.element(signal.a)
            if isinstance(element, el.Resistor):
                voltage(c, element.n_pos, element.n_neg, value(element))
            elif isinstance(element, el.Capacitor):
                voltage(f, element.n_pos, element.n_neg, value(element))
            elif isinstance(element, el.CurrentSource):
                add(d, 0, index.input(element.name), 1)
            elif isinstance(element, el.VCCS):
                voltage(c, element.nc_pos, element.nc_neg, value(element))
            elif isinstance(element, el.CCCS):
                add(c, 0, index.branch(element.control), value(element))
            else:
                add(c, 0, index.branch(element.name), 1)
        lift = self.table.field
        return tuple({j: lift(v) for j, v in rows.get(0, {}).items()} for rows in (c, f, d))


def _conductance(rows: SparseRows, a: int, b: int, value) -> None:
    add(rows, a, a, value)
    add(rows, b, b, value)
    add(rows, a, b, -value)
    add(rows, b, a, -value)


def _incidence(mna: SymbolicMNA, a: int, b: int, k: int) -> None:
    add(mna.G, a, k, 1)
    add(mna.G, b, k, -1)


def _voltage_row(mna: SymbolicMNA, k: int, a: int, b: int, sign=1) -> None:
    add(mna.G, k, a, sign)
    add(mna.G, k, b, -sign)


def _nodes(mna: SymbolicMNA, element, *fields: str) -> list[int]:
    return [mna.index.node(getattr(element, f)) for f in fields]


def _resistor(mna: SymbolicMNA, e: el.Resistor) -> None:
    _conductance(mna.G, *_nodes(mna, e, "n_pos", "n_neg"), mna.table.value(e))


def _capacitor(mna: SymbolicMNA, e: el.Capacitor) -> None:
    _conductance(mna.C, *_nodes(mna, e, "n_pos", "n_neg"), mna.table.value(e))


def _inductor(mna: SymbolicMNA, e: el.Inductor) -> None:
    a, b = _nodes(mna, e, "n_pos", "n_neg")
    k = mna.index.branch(e.name)
    _incidence(mna, a, b, k)
    _voltage_row(mna, k, a, b, -1)
    add(mna.C, k, k, mna.table.value(e))


def _mutual(mna: SymbolicMNA, e: el.MutualInductance) -> None:
    circuit = mna.index.circuit
    l1, l2 = circuit.element(e.inductor1), circuit.element(e.inductor2)
    k1, k2 = mna.index.branch(l1.name), mna.index.branch(l2.name)
    m = mna.table.mutual(e, l1, l2)
    add(mna.C, k1, k2, m)
    add(mna.C, k2, k1, m)


def _voltage_source(mna: SymbolicMNA, e: el.VoltageSource) -> None:
    a, b = _nodes(mna, e, "n_pos", "n_neg")
    k = mna.index.branch(e.name)
    _incidence(mna, a, b, k)
    _voltage_row(mna, k, a, b)
    add(mna.b, k, mna.index.input(e.name), 1)


def _current_source(mna: SymbolicMNA, e: el.CurrentSource) -> None:
    a, b = _nodes(mna, e, "n_pos", "n_neg")
    j = mna.index.input(e.name)
    add(mna.b, a, j, -1)
    add(mna.b, b, j, 1)


def _vcvs(mna: SymbolicMNA, e: el.VCVS) -> None:
    a, b, c, d = _nodes(mna, e, "n_pos", "n_neg", "nc_pos", "nc_neg")
    k = mna.index.branch(e.name)
    _incidence(mna, a, b, k)
    _voltage_row(mna, k, a, b)
    _voltage_row(mna, k, c, d, -mna.table.value(e))


def _vccs(mna: SymbolicMNA, e: el.VCCS) -> None:
    a, b, c, d = _nodes(mna, e, "n_pos", "n_neg", "nc_pos", "nc_neg")
    gm = mna.table.value(e)
    add(mna.G, a, c, gm)
    add(mna.G, a, d, -gm)
    add(mna.G, b, c, -gm)
    add(mna.G, b, d, gm)


def _cccs(mna: SymbolicMNA, e: el.CCCS) -> None:
    a, b = _nodes(mna, e, "n_pos", "n_neg")
    control = mna.index.branch(e.control)
    gain = mna.table.value(e)
    add(mna.G, a, control, gain)
    add(mna.G, b, control, -gain)


def _ccvs(mna: SymbolicMNA, e: el.CCVS) -> None:
    a, b = _nodes(mna, e, "n_pos", "n_neg")
    k = mna.index.branch(e.name)
    _incidence(mna, a, b, k)
    _voltage_row(mna, k, a, b)
    add(mna.G, k, mna.index.branch(e.control), -mna.table.value(e))


def _opamp(mna: SymbolicMNA, e: el.OpAmp) -> None:
    """Ideal: the nullator row ``vin+ - vin- = 0``; finite A0: ``vout+ - vout- - A0 (vin+ - vin-) = 0``."""
    a, b, c, d = _nodes(mna, e, "n_pos", "n_neg", "in_pos", "in_neg")
    k = mna.index.branch(e.name)
    _incidence(mna, a, b, k)
    if e.gain is None:
        _voltage_row(mna, k, c, d)
    else:
        _voltage_row(mna, k, a, b)
        _voltage_row(mna, k, c, d, -mna.table.value(e))


#: element class -> its stamp
STAMPS: dict[type, Callable[[SymbolicMNA, el.Element], None]] = {
    el.Resistor: _resistor,
    el.Capacitor: _capacitor,
    el.Inductor: _inductor,
    el.MutualInductance: _mutual,
    el.VoltageSource: _voltage_source,
    el.CurrentSource: _current_source,
    el.VCVS: _vcvs,
    el.VCCS: _vccs,
    el.CCCS: _cccs,
    el.CCVS: _ccvs,
    el.OpAmp: _opamp,
}


def symbolic_mna(circuit: Circuit, table: SymbolTable) -> SymbolicMNA:
    """The symbolic MNA equations of ``circuit``, numbered as the numeric ones."""
    mna = SymbolicMNA(table, Unknowns(circuit))
    for element in circuit.elements:
        STAMPS[type(element)](mna, element)
    for rows in (mna.G, mna.C, mna.b):  # the +-1 of incidences are plain integers until here
        for row in rows.values():
            for j, value in row.items():
                row[j] = table.field(value)
    return mna
