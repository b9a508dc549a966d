"""Band-reducing orderings of a pencil's unknowns, and its band in diagonal storage.

The ordering is Cuthill–McKee by breadth-first levels grown from a set of
target unknowns (the outputs), then reversed: the targets come last, every
unknown sits near the unknowns it couples to, and a chain of sections (a
ladder) becomes a tridiagonal matrix. Unknowns not connected to the
targets cannot influence them and are left out.

References
----------
E. Cuthill, J. McKee, "Reducing the bandwidth of sparse symmetric
matrices", Proc. 24th ACM National Conference, 1969.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import breadth_first_order

__all__ = ["Banded", "toward", "band_of"]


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
    pattern = _pattern(*matrices)
    n = pattern.shape[0]
    targets = np.unique(np.asarray(targets, dtype=np.int64))
    hub = sp.csr_array((np.ones(targets.size), (np.zeros(targets.size, dtype=np.int64), targets)), shape=(1, n))
    graph = sp.block_array([[None, hub], [hub.T, pattern]], format="csr")
    order = breadth_first_order(graph, 0, directed=False, return_predecessors=False)
    return order[1:][::-1] - 1


@dataclass(frozen=True, eq=False)
class Banded:
    """A matrix pair (E, A) in diagonal storage: ``E[b + d, i]`` is entry (i, i + d), |d| <= b."""

    E: np.ndarray
    A: np.ndarray
    half: int

    @property
    def size(self) -> int:
        return self.E.shape[1]


def band_of(order: np.ndarray, E, A) -> Banded:
    """The half-bandwidth b and diagonal storage of E and A permuted by ``order``."""
    E = sp.csr_array(E)[order][:, order].tocoo()
    A = sp.csr_array(A)[order][:, order].tocoo()
    offsets = np.concatenate([E.col - E.row, A.col - A.row])
    half = int(np.abs(offsets).max()) if offsets.size else 0
    n = order.size
    stores = []
    for m in (E, A):
        store = np.zeros((2 * half + 1, n))
        np.add.at(store, (half + m.col - m.row, m.row), m.data)
        stores.append(store)
    return Banded(stores[0], stores[1], half)
