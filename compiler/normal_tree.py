"""Which capacitors and inductors topology allows as states: Bryant's normal tree, by union-find.

The normal tree takes voltage-defined branches first, then capacitors in
netlist order; a capacitor that closes a loop of those is not a state. Dually,
with every branch but inductors and current-defined ones contracted, an
inductor that the tree needs (inductors are tried latest first, so the first
in the netlist stays a link) lies in a cutset of inductors and current
sources and is not a state. Controlled sources and op-amps count by the
kind of branch they make: E, H and finite-gain op-amp outputs fix a
voltage; an ideal op-amp's input (a nullator) fixes both a zero voltage and
a zero current; F and G outputs fix a current.

References
----------
P. R. Bryant, "The order of complexity of electrical networks", Proc. IEE
106C, 1959; E. S. Kuh, R. A. Rohrer, "The state-variable approach to network
analysis", Proc. IEEE 53(7), 1965.
"""

from __future__ import annotations

import numpy as np
from networkx.utils import UnionFind

from netlist import elements as el
from netlist.circuit import Circuit

from .candidates import Candidates

__all__ = ["voltage_branches", "current_branches", "topological_states"]


def voltage_branches(element: el.Element):
    """The (name, a, b) branches of ``element`` that fix a voltage."""
    if isinstance(element, (el.VoltageSource, el.VCVS, el.CCVS)):
        yield element.name, element.n_pos, element.n_neg
    elif isinstance(element, el.OpAmp):
        if element.gain is None:
            yield f"the input of {element.name}", element.in_pos, element.in_neg
        else:
            yield element.name, element.n_pos, element.n_neg


def current_branches(element: el.Element):
    """The (name, a, b) branches of ``element`` that fix a current (zero included)."""
    if isinstance(element, (el.CurrentSource, el.CCCS, el.VCCS)):
        yield element.name, element.n_pos, element.n_neg
    if isinstance(element, el.OpAmp):
        yield f"the input of {element.name}", element.in_pos, element.in_neg


def _conducting(element: el.Element):
    """The branches contracted when looking for inductor cutsets: all but inductors and current-defined ones."""
    if isinstance(element, (el.Inductor, el.CurrentSource, el.CCCS, el.VCCS, el.MutualInductance)):
        return
    yield element.n_pos.lower(), element.n_neg.lower()


def topological_states(circuit: Circuit, candidates: Candidates) -> np.ndarray:
    """(q,) bool: the candidates the normal tree keeps as states."""
    keep = np.ones(len(candidates), dtype=bool)
    voltage = UnionFind()
    for element in circuit.elements:
        for _, a, b in voltage_branches(element):
            voltage.union(a.lower(), b.lower())
    merged = UnionFind()
    for element in circuit.elements:
        for a, b in _conducting(element):
            merged.union(a, b)
    inductors = []
    for i, e in enumerate(candidates.elements):
        a, b = e.n_pos.lower(), e.n_neg.lower()
        if isinstance(e, el.Capacitor):
            keep[i] = voltage[a] != voltage[b]
            voltage.union(a, b)
        else:
            inductors.append(i)
    for i in reversed(inductors):
        e = candidates.elements[i]
        a, b = merged[e.n_pos.lower()], merged[e.n_neg.lower()]
        keep[i] = a == b
        merged.union(a, b)
    return keep
