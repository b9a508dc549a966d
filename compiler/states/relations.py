"""The exact linear relations that tie eliminated capacitors and inductors to the states.

A capacitor that closes a loop of voltage sources and state capacitors has
v = (signed sum of those voltages) around its fundamental loop; an inductor
in a cutset of current sources and state inductors has i = (signed sum of
their currents) across its fundamental cutset. The coefficients are +-1,
read off the normal tree; an ideal op-amp's input (a nullator) adds nothing
to either, having neither voltage nor current. Loops and cutsets through
controlled sources have no such relation; ``Unsupported`` says so, and the
dense reduction takes over.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse as sp

from netc.compiler.mna.triplets import csr
from netc.compiler.mna.unknowns import Unknowns
from netc.netlist import elements as el
from netc.netlist.circuit import Circuit

from .candidates import Candidates
from .normal_tree import voltage_branches

if TYPE_CHECKING:
    import networkx as nx
    from networkx.utils import UnionFind

__all__ = ["Unsupported", "topological_relations"]


class Unsupported(ValueError):
    """The circuit needs the dense reduction (a loop or cutset through a controlled source, perfect coupling)."""


def _loop_terms(graph: nx.Graph, element: el.Capacitor):
    """(kind, index, sign) terms of v(n+) - v(n-) along the forest path from n+ to n-."""
    import networkx as nx

    a, b = element.n_pos.lower(), element.n_neg.lower()
    path = nx.shortest_path(graph, a, b)
    for u, v in zip(path, path[1:]):
        data = graph.edges[u, v]
        if data["kind"] is None:
            raise Unsupported(f"{element.name} is in a loop with {data['name']}, a controlled source or op-amp")
        if data["kind"] == "zero":  # an ideal op-amp's input: no voltage across it
            continue
        sign = 1.0 if data["plus"] == u else -1.0
        yield data["kind"], data["index"], sign


def _cutset_terms(eliminated_graph: nx.Graph, links, merged: UnionFind, element: el.Inductor):
    """(kind, index, sign) terms giving i(element) from the links across its fundamental cutset."""
    import networkx as nx

    a, b = merged[element.n_pos.lower()], merged[element.n_neg.lower()]
    forest = eliminated_graph.copy()
    forest.remove_edge(a, b)
    side = nx.node_connected_component(forest, a)
    own = 1.0  # the inductor's current leaves the side of its n+ end
    for kind, index, plus, minus in links:
        p, m = merged[plus], merged[minus]
        if (p in side) == (m in side):
            continue
        if kind is None:
            raise Unsupported(f"{element.name} is in a cutset with {index}, a controlled current source")
        leaving = 1.0 if p in side else -1.0
        yield kind, index, -own * leaving


def topological_relations(
    circuit: Circuit, candidates: Candidates, keep: np.ndarray, index: Unknowns
) -> tuple[sp.csr_array, sp.csr_array]:
    """(Kc, Jc): every candidate q = Kc z + Jc u, over the kept candidates z and the inputs u.

    Raises
    ------
    Unsupported
        When an elimination goes through a controlled source or an op-amp, or an
        inductor is perfectly coupled (its relation is not topological).
    """
    for k in circuit.elements:
        if isinstance(k, el.MutualInductance) and abs(k.coupling) >= 1.0:
            raise Unsupported(f"{k.name} couples perfectly (k = {k.coupling:g})")
    q, ns, m = len(candidates), int(keep.sum()), len(index.sources)
    if ns == q:  # every candidate is a state: no graph, so networkx is not even imported
        return csr(np.ones(q), np.arange(q), np.arange(q), (q, q)), csr([], [], [], (q, m))
    import networkx as nx
    from networkx.utils import UnionFind

    state_of = {i: s for s, i in enumerate(np.flatnonzero(keep))}
    graph = nx.Graph()
    for element in circuit.elements:
        for name, a, b in voltage_branches(element):
            kind = "u" if isinstance(element, el.VoltageSource) else None
            if isinstance(element, el.OpAmp) and element.gain is None:
                kind = "zero"
            graph.add_edge(
                a.lower(),
                b.lower(),
                kind=kind,
                name=name,
                plus=a.lower(),
                index=index.input(element.name) if kind == "u" else -1,
            )
    merged = UnionFind()
    for element in circuit.elements:
        if not isinstance(element, (el.Inductor, el.CurrentSource, el.CCCS, el.VCCS, el.MutualInductance)):
            merged.union(element.n_pos.lower(), element.n_neg.lower())
    eliminated_graph = nx.Graph()
    links = []
    for i, e in enumerate(candidates.elements):
        if isinstance(e, el.Capacitor) and keep[i]:
            graph.add_edge(
                e.n_pos.lower(), e.n_neg.lower(), kind="z", name=e.name, plus=e.n_pos.lower(), index=state_of[i]
            )
        elif isinstance(e, el.Inductor):
            if keep[i]:
                links.append(("z", state_of[i], e.n_pos.lower(), e.n_neg.lower()))
            else:
                eliminated_graph.add_edge(merged[e.n_pos.lower()], merged[e.n_neg.lower()])
    for element in circuit.elements:
        if isinstance(element, el.CurrentSource):
            links.append(("u", index.input(element.name), element.n_pos.lower(), element.n_neg.lower()))
        elif isinstance(element, (el.CCCS, el.VCCS)):  # an op-amp's input carries no current: no term
            links.append((None, element.name, element.n_pos.lower(), element.n_neg.lower()))
    rows = {"z": ([], [], []), "u": ([], [], [])}
    for i, e in enumerate(candidates.elements):
        if keep[i]:
            terms = [("z", state_of[i], 1.0)]
        elif isinstance(e, el.Capacitor):
            terms = list(_loop_terms(graph, e))
        else:
            terms = list(_cutset_terms(eliminated_graph, links, merged, e))
        for kind, column, sign in terms:
            r, c, v = rows[kind]
            r.append(i), c.append(column), v.append(sign)
    Kc = csr(rows["z"][2], rows["z"][0], rows["z"][1], (q, ns))
    Jc = csr(rows["u"][2], rows["u"][0], rows["u"][1], (q, m))
    return Kc, Jc
