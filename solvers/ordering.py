"""Band-reducing orderings of a pencil's unknowns, and its band in diagonal storage.

The ordering is Cuthill–McKee by breadth-first levels grown from a set of
target unknowns (the outputs), then reversed: the targets come last, every
unknown sits near the unknowns it couples to, and a chain of sections (a
ladder) becomes a tridiagonal matrix. Unknowns not connected to the
targets cannot influence them and are left out. With many targets (every
node voltage of a deck that names no outputs) the targets all start at
level 0 and the unknowns they do not include (branch currents) end up far
from their nodes: `narrowest` then takes reverse Cuthill–McKee from a
peripheral unknown where its band is narrower (2000 line sections, all
4002 node voltages: a band of 2 instead of thousands).

References
----------
E. Cuthill, J. McKee, "Reducing the bandwidth of sparse symmetric
matrices", Proc. 24th ACM National Conference, 1969.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import breadth_first_order, reverse_cuthill_mckee

__all__ = ["Banded", "Ordered", "toward", "narrowest", "outward", "driven", "permuted", "lapack_band"]


def _pattern(*matrices) -> sp.csr_array:
    """The symmetric 0/1 pattern of the sum of the matrices' magnitudes, without the diagonal."""
    total = sum(abs(sp.csr_array(m)) for m in matrices)
    total = sp.csr_array(total + total.T)
    total.setdiag(0)
    total.eliminate_zeros()
    total.data[:] = 1.0
    return total


def toward(targets: np.ndarray, *matrices) -> np.ndarray:
    """An ordering of the unknowns connected to ``targets``, ending with the targets.

    Parameters
    ----------
    targets : indices of the unknowns wanted (at least one)
    matrices : the square sparse matrices whose union pattern couples the unknowns

    Returns
    -------
    ndarray
        Indices into the unknowns: breadth-first from the targets, reversed.
    """
    return _breadth_first(_pattern(*matrices), targets)[::-1]


def narrowest(order: np.ndarray, *matrices) -> np.ndarray:
    """``order``'s unknowns rearranged by reverse Cuthill–McKee when that makes the band narrower, else ``order``.

    For solves that want every unknown of ``order``, where it does not matter which come last.
    """
    pattern = sp.csr_array(_pattern(*matrices)[order][:, order])
    rcm = reverse_cuthill_mckee(pattern, symmetric_mode=True)
    return order[rcm] if _half(sp.csr_array(pattern[rcm][:, rcm])) < _half(pattern) else order


def _half(pattern: sp.csr_array) -> int:
    """The half-bandwidth of ``pattern`` (a sparse matrix's: the largest |column - row| of its entries)."""
    m = pattern.tocoo()
    return int(np.abs(m.col - m.row).max()) if m.nnz else 0


def _breadth_first(pattern: sp.csr_array, starts: np.ndarray) -> np.ndarray:
    """The vertices reached from ``starts`` (all at level 0), in breadth-first order.

    A hub vertex joined to every start makes one search serve a set of starts.
    """
    n = pattern.shape[0]
    starts = np.unique(np.asarray(starts, dtype=np.int64))
    hub = sp.csr_array((np.ones(starts.size), (np.zeros(starts.size, dtype=np.int64), starts)), shape=(1, n))
    graph = sp.block_array([[None, hub], [hub.T, pattern]], format="csr")
    return breadth_first_order(graph, 0, directed=False, return_predecessors=False)[1:] - 1


def driven(B) -> np.ndarray:
    """The rows of input matrix ``B`` with an entry: the unknowns the inputs drive directly."""
    return np.flatnonzero(np.diff(sp.csr_array(B).indptr))


def outward(sources: np.ndarray, order: np.ndarray, *matrices) -> np.ndarray:
    """The unknowns of ``order`` rearranged breadth-first from ``sources`` (Cuthill–McKee, not reversed).

    A transient stepper that leaves out what the inputs have not reached yet
    wants them first. Unknowns the sources do not reach follow, in ``order``'s order.
    """
    pattern = sp.csr_array(_pattern(*matrices)[order][:, order])
    position = np.full(matrices[0].shape[0], -1)
    position[order] = np.arange(order.size)
    starts = position[np.asarray(sources, dtype=np.int64)]
    starts = starts[starts >= 0]
    if starts.size == 0:
        return order
    reached = _breadth_first(pattern, starts)
    rest = np.setdiff1d(np.arange(order.size), reached, assume_unique=True)
    return order[np.concatenate([reached, rest])]


@dataclass(frozen=True, eq=False)
class Banded:
    """A matrix pair (E, A) in diagonal storage: ``E[b + d, i]`` is entry (i, i + d), |d| <= b."""

    E: np.ndarray
    A: np.ndarray
    half: int

    @property
    def size(self) -> int:
        return self.E.shape[1]


@dataclass(frozen=True, eq=False)
class Ordered:
    """E and A with rows and columns permuted by an ordering, and their half-bandwidth."""

    E: sp.csr_array
    A: sp.csr_array
    half: int

    @property
    def size(self) -> int:
        return self.A.shape[0]

    def banded(self) -> Banded:
        """The diagonal storage (2b + 1 rows): meant for narrow bands only."""
        n, half = self.size, self.half
        stores = []
        for m in (self.E, self.A):
            m = m.tocoo()
            store = np.zeros((2 * half + 1, n))
            np.add.at(store, (half + m.col - m.row, m.row), m.data)
            stores.append(store)
        return Banded(stores[0], stores[1], half)


def lapack_band(store: np.ndarray, half: int) -> np.ndarray:
    """Diagonal storage -> LAPACK's ?gbtrf layout (kl = ku = b, with b more rows for fill-in)."""
    b, n = half, store.shape[1]
    ab = np.zeros((3 * b + 1, n), dtype=store.dtype)
    for d in range(-b, b + 1):  # entry (i, i + d) goes to ab[2b - d, i + d]
        if d >= 0:
            ab[2 * b - d, d:] = store[b + d, : n - d]
        else:
            ab[2 * b - d, : n + d] = store[b + d, -d:]
    return ab


def permuted(order: np.ndarray, E, A) -> Ordered:
    """E and A restricted to and permuted by ``order``, with their half-bandwidth."""
    E = sp.csr_array(sp.csr_array(E)[order][:, order])
    A = sp.csr_array(sp.csr_array(A)[order][:, order])
    return Ordered(E, A, max(_half(E), _half(A)))
