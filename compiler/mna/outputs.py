"""Output signals as rows of  y = C x + F x' + D u  over the MNA unknowns."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

from netc.netlist import elements as el
from netc.netlist.circuit import GROUND, Circuit
from netc.netlist.diagnostics import CircuitError, NetlistError, suggestion
from netc.netlist.signals import Signal, parse_signal

from .triplets import csr
from .unknowns import GROUND_INDEX, Unknowns

if TYPE_CHECKING:
    import scipy.sparse as sp

__all__ = ["resolve_outputs", "all_signals", "output_matrices"]


def _canonical(signal: Signal, circuit: Circuit) -> Signal:
    """The signal with the circuit's spelling of its nodes or element; errors name what is missing."""
    if signal.kind == "i":
        if not circuit.has_element(signal.a):
            names = [e.name for e in circuit.elements if not isinstance(e, el.MutualInductance)]
            raise CircuitError.at(
                signal.span, f"{signal}: there is no element {signal.a!r}", suggestion(signal.a, names)
            )
        element = circuit.element(signal.a)
        if isinstance(element, el.MutualInductance):
            raise CircuitError.at(
                signal.span,
                f"{signal}: {element.name} is a coupling, it has no current",
                f"ask for i({element.inductor1}) or i({element.inductor2})",
            )
        return Signal("i", element.name, None, signal.span)
    nodes = []
    for node in (signal.a, signal.b):
        if node is None:
            continue
        try:
            nodes.append(circuit.node(node))
        except KeyError:
            port = circuit.port_source(node)
            if port is not None:
                nodes.append(f"{port.name}#res")
                continue
            raise CircuitError.at(
                signal.span, f"{signal}: there is no node {node!r}", suggestion(node, circuit.nodes)
            ) from None
    if len(nodes) == 2 and nodes[1] == GROUND:
        nodes = nodes[:1]
    return Signal("v", nodes[0], nodes[1] if len(nodes) == 2 else None, signal.span)


def resolve_outputs(circuit: Circuit, outputs: Sequence[str | Signal] | None) -> tuple[Signal, ...]:
    """The signals a model reports: ``outputs``, else the netlist's ``.print``/``.probe``/``.save``
    signals, else every node voltage; in the circuit's spelling, duplicates dropped."""
    if outputs is None:
        requested = circuit.outputs or tuple(Signal("v", node) for node in circuit.nodes)
    else:
        requested = []
        for output in outputs:
            try:
                requested.append(output if isinstance(output, Signal) else parse_signal(output))
            except NetlistError as exc:
                raise CircuitError(*exc.diagnostics) from None
    seen, result = set(), []
    for signal in requested:
        signal = _canonical(signal, circuit)
        if str(signal) not in seen:
            seen.add(str(signal))
            result.append(signal)
    return tuple(result)


def all_signals(circuit: Circuit) -> tuple[Signal, ...]:
    """Every node voltage (an RF port's internal node among them, as ngspice lists it), then the current of
    every two-terminal element, in netlist order."""
    ports = [f"{e.name}#res" for e in circuit.elements if isinstance(e, el.VoltageSource) and e.is_port]
    voltages = tuple(Signal("v", node) for node in (*circuit.nodes, *ports))
    currents = tuple(Signal("i", e.name) for e in circuit.elements if not isinstance(e, el.MutualInductance))
    return voltages + currents


def _voltage(entries: list, index: Unknowns, a: str, b: str | None, scale: float) -> None:
    for node, sign in ((a, 1.0), (b, -1.0)):
        if node is not None and (column := index.node(node)) != GROUND_INDEX:
            entries.append((column, sign * scale))


def _row(signal: Signal, index: Unknowns) -> tuple[list, list, list]:
    """(C entries, F entries, D entries) of one signal, as (column, value) pairs."""
    c, f, d = [], [], []
    if signal.kind == "v":
        for node, sign in ((signal.a, 1.0), (signal.b, -1.0)):
            port = None if node is None or "#" not in node else index.circuit.port_source(node)
            if port is not None:  # v(V1#res) = v(n-) + the source's value (ngspice's internal node)
                node = port.n_neg
                d.append((index.input(port.name), sign))
            if node is not None:
                _voltage(c, index, node, None, sign)
        return c, f, d
    element = index.circuit.element(signal.a)
    if isinstance(element, el.Resistor):
        _voltage(c, index, element.n_pos, element.n_neg, 1.0 / element.resistance)
    elif isinstance(element, el.Capacitor):
        _voltage(f, index, element.n_pos, element.n_neg, element.capacitance)
    elif isinstance(element, el.CurrentSource):
        d.append((index.input(element.name), 1.0))
    elif isinstance(element, el.VCCS):
        _voltage(c, index, element.nc_pos, element.nc_neg, element.transconductance)
    elif isinstance(element, el.CCCS):
        c.append((index.branch(element.control), element.gain))
    else:
        c.append((index.branch(element.name), 1.0))
    return c, f, d


def output_matrices(
    signals: Sequence[Signal], index: Unknowns, *, build: Callable = csr
) -> tuple[sp.csr_array, sp.csr_array, sp.csr_array]:
    """The sparse (C, F, D) of ``signals``: y = C x + F x' + D u (``build``: ``triplets.dense`` for arrays)."""
    triplets = {"C": ([], [], []), "F": ([], [], []), "D": ([], [], [])}
    for row, signal in enumerate(signals):
        for key, entries in zip("CFD", _row(signal, index)):
            rows, cols, vals = triplets[key]
            for column, value in entries:
                rows.append(row)
                cols.append(column)
                vals.append(value)
    p, n, m = len(signals), index.size, len(index.sources)
    shapes = {"C": (p, n), "F": (p, n), "D": (p, m)}
    return tuple(build(triplets[k][2], triplets[k][0], triplets[k][1], shapes[k]) for k in "CFD")
