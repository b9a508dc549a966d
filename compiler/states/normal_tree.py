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
from scipy.sparse.csgraph import connected_components

from netc.compiler.mna.triplets import csr
from netc.compiler.mna.unknowns import Unknowns
from netc.netlist import elements as el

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


#: the classes whose branches fix a voltage (see `voltage_branches`)
_VOLTAGE_KINDS = (el.VoltageSource, el.VCVS, el.CCVS, el.OpAmp)
#: the classes not contracted when looking for inductor cutsets: inductors and current-defined branches
_OPEN_KINDS = (el.Inductor, el.CurrentSource, el.CCCS, el.VCCS, el.MutualInductance)


class _Forest:
    """Union-find over node indices, seeded with the connected components of fixed branches
    (joined one by one when there are at most ``few``, where scipy's checks would cost more)."""

    def __init__(self, size: int, a: np.ndarray, b: np.ndarray, *, few: int = 256):
        if a.size <= few:
            self.parent = list(range(size))
            for i, j in zip(a.tolist(), b.tolist()):
                self.join(i, j)
            return
        labels = connected_components(csr(np.ones(a.size), a, b, (size, size)), directed=False)[1]
        first = np.unique(labels, return_index=True)[1]  # one node per component is its root
        self.parent = first[labels].tolist()

    def find(self, i: int) -> int:
        parent = self.parent
        while parent[i] != i:
            parent[i] = parent[parent[i]]  # path halving
            i = parent[i]
        return i

    def join(self, a: int, b: int) -> bool:
        """Join the sets of a and b; False when they were joined already (a loop)."""
        ra, rb = self.find(a), self.find(b)
        if ra == rb:
            return False
        self.parent[ra] = rb
        return True


def _ends(index: Unknowns, plus: np.ndarray, minus: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Node indices of branch ends, ground mapped to the last index."""
    ground = index.node_count
    return np.where(plus < 0, ground, plus), np.where(minus < 0, ground, minus)


def _terminals(index: Unknowns, elements) -> tuple[np.ndarray, np.ndarray]:
    return _ends(index, index.nodes(elements, "n_pos"), index.nodes(elements, "n_neg"))


def topological_states(candidates: Candidates, index: Unknowns) -> np.ndarray:
    """(q,) bool: the candidates the normal tree keeps as states."""
    size = index.node_count + 1
    fixed = [(a, b) for e in index.of(*_VOLTAGE_KINDS) for _, a, b in voltage_branches(e)]
    voltage = _Forest(
        size, *_ends(index, index.node_array([a for a, _ in fixed]), index.node_array([b for _, b in fixed]))
    )
    merged = _Forest(size, *_terminals(index, index.of(*(k for k in index.kinds if k not in _OPEN_KINDS))))
    a, b = (ends.tolist() for ends in _terminals(index, candidates.elements))
    is_capacitor = np.fromiter((type(e) is el.Capacitor for e in candidates.elements), bool, len(candidates))
    caps, coils = np.flatnonzero(is_capacitor), np.flatnonzero(~is_capacitor)[::-1]
    keep = np.ones(len(candidates), dtype=bool)
    keep[caps] = [voltage.join(a[i], b[i]) for i in caps.tolist()]
    keep[coils] = [not merged.join(a[i], b[i]) for i in coils.tolist()]
    return keep
