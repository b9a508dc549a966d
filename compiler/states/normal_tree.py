"""Which capacitors and inductors topology allows as states: Bryant's normal tree, by union-find.

The normal tree takes voltage-defined branches first, then capacitors in
netlist order; a capacitor that closes a loop of those is not a state. Given
each capacitor's DC voltage per unit input (`dc_spread`) it takes the smallest
first instead: a minimum spanning tree of those voltages, whose path to each
node has no branch voltage larger than some path of the circuit needs (the
minimax property), so that no node voltage is the small difference of large
state voltages. Compile grows that tree only where the netlist-order one
loses DC digits to rounding (`netc.compiler.compile`). Dually,
with every branch but inductors and current-defined ones contracted, an
inductor that the tree needs (inductors are tried latest first, so the first
in the netlist stays a link) lies in a cutset of inductors and current
sources and is not a state. Every branch counts by its role in
`netc.netlist.kinds`: E, H and finite-gain op-amp outputs fix a voltage; an
ideal op-amp's input (a nullator) fixes both a zero voltage and a zero
current; F and G outputs and control ports fix a current.

References
----------
P. R. Bryant, "The order of complexity of electrical networks", Proc. IEE
106C, 1959; E. S. Kuh, R. A. Rohrer, "The state-variable approach to network
analysis", Proc. IEEE 53(7), 1965.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.sparse.csgraph import connected_components

from netc.compiler.mna.descriptor import Descriptor
from netc.compiler.mna.triplets import csr
from netc.compiler.mna.unknowns import Unknowns
from netc.netlist import elements as el
from netc.netlist.kinds import CURRENT_DEFINED, KIND_NAMED, KIND_OF_CLASS, KINDS, VOLTAGE_DEFINED, Branch

from .candidates import Candidates

__all__ = ["voltage_branches", "current_branches", "dc_spread", "topological_states", "dynamic_rank"]


def _label(element: el.Element, branch: Branch) -> str:
    """A branch's name in explanations: the element's own for its main branch, ``the input of E1`` for another."""
    return element.name if (branch.pos, branch.neg) == ("n_pos", "n_neg") else f"the input of {element.name}"


def voltage_branches(element: el.Element):
    """The (name, a, b) branches of ``element`` that fix a voltage."""
    for branch in KIND_NAMED[element.kind].branches:
        if branch.role_of(element) in VOLTAGE_DEFINED:
            yield _label(element, branch), getattr(element, branch.pos), getattr(element, branch.neg)


def current_branches(element: el.Element):
    """The (name, a, b) branches of ``element`` that fix a current (zero included), control ports aside."""
    for branch in KIND_NAMED[element.kind].branches:
        if not branch.control and branch.role_of(element) in CURRENT_DEFINED:
            yield _label(element, branch), getattr(element, branch.pos), getattr(element, branch.neg)


#: the classes that may have a branch fixing a voltage (see `voltage_branches`)
_VOLTAGE_KINDS = tuple(
    kind.cls
    for kind in KINDS
    if any(b.role in VOLTAGE_DEFINED or (b.unless and b.unless[1] in VOLTAGE_DEFINED) for b in kind.branches)
)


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


def _contracted(index: Unknowns) -> tuple[np.ndarray, np.ndarray]:
    """Node indices of the branches contracted in the search for inductor cutsets: all but inductors
    and the branches that fix a current."""
    plus, minus = [np.zeros(0, dtype=np.int64)], [np.zeros(0, dtype=np.int64)]
    for cls in index.kinds:
        kind = KIND_OF_CLASS[cls]
        if kind.tree == "L":
            continue
        elements = index.of(cls)
        for branch in kind.branches:
            if branch.unless is not None:
                chosen = [e for e in elements if branch.role_of(e) not in CURRENT_DEFINED]
            else:
                chosen = elements if branch.role not in CURRENT_DEFINED else []
            plus.append(index.nodes(chosen, branch.pos))
            minus.append(index.nodes(chosen, branch.neg))
    return _ends(index, np.concatenate(plus), np.concatenate(minus))


def dc_spread(descriptor: Descriptor, candidates: Candidates, index: Unknowns) -> np.ndarray | None:
    """(q,) each candidate's DC voltage from each input, as a fraction of the largest node voltage that input
    makes, the largest over the inputs (unchanged when impedances or time constants are scaled); None where
    the DC equations are singular (a node reached through capacitors only) or there is no input."""
    if descriptor.B.shape[1] == 0 or len(candidates) == 0:
        return None
    try:
        with np.errstate(all="ignore"):
            solution = spla.splu(sp.csc_array(descriptor.A)).solve(-descriptor.B.toarray())
    except RuntimeError:  # exactly singular
        return None
    nodes = np.vstack([solution[: index.node_count], np.zeros((1, solution.shape[1]))])  # ground last
    if not np.all(np.isfinite(nodes)):
        return None
    largest = np.abs(nodes).max(axis=0)
    nodes = nodes[:, largest > 0] / largest[largest > 0]
    a, b = _ends(index, index.nodes(candidates.elements, "n_pos"), index.nodes(candidates.elements, "n_neg"))
    # to nine digits: spreads equal but for rounding (zero, or parallel paths) keep netlist order
    return np.round(np.abs(nodes[a] - nodes[b]).max(axis=1, initial=0.0), 9)


def topological_states(candidates: Candidates, index: Unknowns, spread: np.ndarray | None = None) -> np.ndarray:
    """(q,) bool: the candidates the normal tree keeps as states, capacitors taken in ascending ``spread``
    (`dc_spread`) where it is given, in netlist order otherwise."""
    size = index.node_count + 1
    fixed = [(a, b) for e in index.of(*_VOLTAGE_KINDS) for _, a, b in voltage_branches(e)]
    voltage = _Forest(
        size, *_ends(index, index.node_array([a for a, _ in fixed]), index.node_array([b for _, b in fixed]))
    )
    merged = _Forest(size, *_contracted(index))
    a, b = (ends.tolist() for ends in _ends(index, index.nodes(candidates.elements, "n_pos"),
                                            index.nodes(candidates.elements, "n_neg")))  # fmt: skip
    is_capacitor = np.fromiter((KIND_OF_CLASS[type(e)].tree == "C" for e in candidates.elements), bool, len(candidates))
    caps, coils = np.flatnonzero(is_capacitor), np.flatnonzero(~is_capacitor)[::-1]
    if spread is not None:
        caps = caps[np.argsort(spread[caps], kind="stable")]
    keep = np.ones(len(candidates), dtype=bool)
    keep[caps] = [voltage.join(a[i], b[i]) for i in caps.tolist()]
    keep[coils] = [not merged.join(a[i], b[i]) for i in coils.tolist()]
    return keep


def dynamic_rank(candidates: Candidates, index: Unknowns) -> int | None:
    """The rank of the MNA pencil's E = P^T M P as the topology fixes it exactly, or None where the values do.

    For capacitances of one sign the capacitor block's rank is that of the capacitors' incidence
    matrix: the capacitors that join two components of a forest grown over capacitors alone (a
    loop of capacitors over seven decades closes with rank one short, however its stamped sums
    round). An inductor's own block has rank 1; a coupled pair's 2 x 2 block is singular exactly
    when |k| = 1 with inductances of one sign (M = k sqrt|L1 L2|). Other values decide the rank
    themselves: capacitances of both signs (a loop whose sum is zero), a group of three or more
    coupled coils (k = -1/2 around a ring of three is singular), two couplings of one pair or a
    coil coupled to itself.
    """
    capacitors = [e for e in candidates.elements if KIND_OF_CLASS[type(e)].tree == "C"]
    if len({np.sign(e.value) for e in capacitors}) > 1:
        return None
    none = np.zeros(0, dtype=np.int64)
    forest = _Forest(index.node_count + 1, none, none)
    a, b = _ends(index, index.nodes(capacitors, "n_pos"), index.nodes(capacitors, "n_neg"))
    rank = sum(forest.join(i, j) for i, j in zip(a.tolist(), b.tolist()))
    coils = {e.name.lower(): e for e in candidates.elements if KIND_OF_CLASS[type(e)].tree != "C"}
    position = {name: c for c, name in enumerate(coils)}
    pairs = [(k, coils[k.inductor1.lower()], coils[k.inductor2.lower()]) for k in index.of(el.MutualInductance)
             if k.coupling != 0 and k.inductor1.lower() in coils and k.inductor2.lower() in coils]  # fmt: skip
    groups = _Forest(len(coils), none, none)
    if not all(groups.join(position[l1.name.lower()], position[l2.name.lower()]) for _, l1, l2 in pairs):
        return None  # a coil coupled to itself, or a pair coupled twice (a loop of couplings)
    if len({groups.find(position[l1.name.lower()]) for _, l1, _ in pairs}) < len(pairs):
        return None  # a group of more than two coils
    perfect = sum(abs(k.coupling) == 1 and l1.value * l2.value > 0 for k, l1, l2 in pairs)
    return rank + len(coils) - perfect
