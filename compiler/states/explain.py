"""Why a capacitor or inductor is not a state: the loop or cutset that removed it.

A capacitor is dependent when it closes a loop of capacitors and
voltage-defined branches (V, E, H, op-amp outputs and ideal op-amp inputs);
an inductor when it lies in a cutset of inductors and current-defined
branches (I, F, G and the zero-current op-amp inputs). Both are read off
networkx multigraphs keyed by element name. Where no such loop or cutset
exists the dependence comes from parameters (perfect coupling, controlled
sources, op-amps), and the reason names the states and inputs it follows.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse as sp

from netc.compiler.lti.model import Elimination
from netc.netlist import elements as el
from netc.netlist.circuit import Circuit

from .candidates import Candidates
from .normal_tree import current_branches, voltage_branches

if TYPE_CHECKING:
    import networkx as nx

__all__ = ["explain_eliminations"]


def _key(node: str) -> str:
    return node.lower()


def _loop(graph: nx.MultiGraph, a: str, b: str) -> list[str] | None:
    """Element names on a path from a to b, or None when there is none."""
    import networkx as nx

    a, b = _key(a), _key(b)
    if a == b:
        return []
    if a not in graph or b not in graph or not nx.has_path(graph, a, b):
        return None
    path = nx.shortest_path(graph, a, b)
    return [next(iter(graph[u][v])) for u, v in zip(path, path[1:])]


def _cutset_finder(circuit: Circuit):
    """A function giving, for an inductor, the inductors and current-defined
    branches that form a cutset with it (None when there is none).

    Every other branch is contracted: what is left joins supernodes, and the
    branches at the inductor's smaller supernode end are a cutset.
    """
    import networkx as nx

    current = {}
    merged = nx.Graph()
    for element in circuit.elements:
        branches = list(current_branches(element))
        if isinstance(element, el.Inductor):
            branches = [(element.name, element.n_pos, element.n_neg)]
        for name, a, b in branches:
            current[name] = (_key(a), _key(b))
        if not branches and len(element.nodes) >= 2:
            merged.add_edge(_key(element.nodes[0]), _key(element.nodes[1]))
    group = {}
    for i, component in enumerate(nx.connected_components(merged)):
        group.update({node: i for node in component})
    ends = {name: tuple(group.get(n, n) for n in nodes) for name, nodes in current.items()}
    at = {}
    for name, (a, b) in ends.items():
        if a != b:
            at.setdefault(a, []).append(name)
            at.setdefault(b, []).append(name)

    def cutset(inductor: el.Inductor) -> list[str] | None:
        a, b = ends[inductor.name]
        if a == b:
            return None
        star = min((at[a], at[b]), key=len)
        return [name for name in star if name != inductor.name]

    return cutset


def _perfect_coupling(circuit: Circuit, element: el.Inductor) -> list[str]:
    return [
        f"{k.name}, k = {k.coupling:g}"
        for k in circuit.elements
        if isinstance(k, el.MutualInductance)
        and abs(abs(k.coupling) - 1.0) < 1e-12
        and element.name.lower() in (k.inductor1.lower(), k.inductor2.lower())
    ]


def _dense_row(matrix, i: int) -> np.ndarray:
    return matrix[[i]].toarray().ravel() if sp.issparse(matrix) else np.asarray(matrix[i])


def _numeric_reason(
    element,
    row: np.ndarray,
    inputs: Sequence[np.ndarray],
    states: Sequence[str],
    input_names: Sequence[str],
    circuit: Circuit,
) -> str:
    quantity = "voltage" if isinstance(element, el.Capacitor) else "current"
    scale = max(np.abs(row).max(initial=0.0), 1e-300)
    follows = [states[i] for i in np.flatnonzero(np.abs(row) > 1e-9 * scale)]
    for terms in inputs:
        follows += [input_names[j] for j in np.flatnonzero(np.abs(terms) > 1e-12) if input_names[j] not in follows]
    coupling = _perfect_coupling(circuit, element) if isinstance(element, el.Inductor) else []
    if coupling:
        return f"perfectly coupled ({'; '.join(coupling)}): its {quantity} follows {', '.join(follows) or 'nothing'}"
    if not follows:
        return f"its {quantity} is always zero (fixed by controlled sources or op-amps)"
    return f"its {quantity} is fixed by {', '.join(follows)} (through controlled sources or op-amps)"


def explain_eliminations(
    circuit: Circuit,
    candidates: Candidates,
    selected: Sequence[int],
    K: np.ndarray,
    J: Sequence[np.ndarray],
    input_names: Sequence[str],
) -> tuple[Elimination, ...]:
    """One ``Elimination`` for every capacitor or inductor that is not a state, in netlist order.

    networkx is imported only when something was eliminated: most circuits,
    and large ladders, keep every candidate and need no graph.
    """
    chosen = set(selected)
    if len(chosen) == len(candidates) and not candidates.zero_valued:
        return ()
    import networkx as nx

    states = [candidates.names[i] for i in selected]
    voltage_graph = nx.MultiGraph()
    for i in selected:
        e = candidates.elements[i]
        if isinstance(e, el.Capacitor):
            voltage_graph.add_edge(_key(e.n_pos), _key(e.n_neg), key=e.name)
    for element in circuit.elements:
        for name, a, b in voltage_branches(element):
            voltage_graph.add_edge(_key(a), _key(b), key=name)
    cutset = _cutset_finder(circuit)
    reasons = {}
    for e in candidates.zero_valued:
        reasons[e.name] = (
            "zero capacitance: an open circuit" if isinstance(e, el.Capacitor) else "zero inductance: a short circuit"
        )
    for i, e in enumerate(candidates.elements):
        if i in chosen:
            continue
        if isinstance(e, el.Capacitor):
            names = _loop(voltage_graph, e.n_pos, e.n_neg)
            structural = f"in a loop with {', '.join(names)}" if names else None
        else:
            names = cutset(e)
            structural = f"in a cutset with {', '.join(names)}" if names else None
        reasons[e.name] = structural or _numeric_reason(
            e, _dense_row(K, i), [_dense_row(Jk, i) for Jk in J], states, input_names, circuit
        )
    order = [e.name for e in circuit.elements if e.name in reasons]
    return tuple(Elimination(name, reasons[name]) for name in order)
