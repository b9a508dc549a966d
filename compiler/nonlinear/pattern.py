"""The fixed sparsity pattern of a non-linear system's Jacobian, and the matrix of given entries on it.

Every entry any stamp can write is known when the system is built: the
linear elements', each device's node blocks, each behavioural source's row
and control columns, and the diagonal of every node row (where GMIN
stepping and ``.nodeset`` write). `Pattern` numbers those positions once
(``slots``), so each Newton iteration adds its values into one flat array
with ``np.bincount`` and turns it into a matrix without sorting anything:
a dense array for a small system, a CSC matrix for a large one.
"""

from __future__ import annotations

import numpy as np

__all__ = ["Pattern", "DENSE_SIZE"]

#: systems up to this many unknowns are solved dense (numpy's LAPACK), larger ones sparse (SuperLU)
DENSE_SIZE = 150


class Pattern:
    """The positions of an n x n matrix's entries, in column-major (CSC) order.

    Parameters
    ----------
    size : int
        n.
    rows, cols : ndarray of int
        Every position that may hold an entry (repeats and negative, i.e. ground, indices allowed).
    """

    def __init__(self, size: int, rows: np.ndarray, cols: np.ndarray):
        rows, cols = np.asarray(rows, dtype=np.int64).ravel(), np.asarray(cols, dtype=np.int64).ravel()
        keep = (rows >= 0) & (cols >= 0)
        keys = np.sort(cols[keep] * size + rows[keep])
        keys = keys[np.concatenate(([True], keys[1:] != keys[:-1]))]  # (np.unique's hashing is many times slower)
        self.size = size
        self.keys = keys  # col * n + row of each slot, sorted: the CSC order
        self.rows = keys % size
        self.cols = keys // size
        self.indptr = np.searchsorted(self.cols, np.arange(size + 1)).astype(np.int64)
        self.dense = size <= DENSE_SIZE

    @property
    def count(self) -> int:
        """The number of slots."""
        return len(self.keys)

    def slots(self, rows, cols) -> np.ndarray:
        """The slot of each (row, col) position; -1 where either is ground (negative)."""
        rows, cols = np.asarray(rows, dtype=np.int64), np.asarray(cols, dtype=np.int64)
        inside = (rows >= 0) & (cols >= 0)
        keys = np.where(inside, cols * self.size + rows, 0)
        found = np.minimum(np.searchsorted(self.keys, keys), max(self.count - 1, 0))
        if self.count and np.any(inside & (self.keys[found] != keys)):
            raise ValueError("a position outside the pattern")
        return np.where(inside, found, -1)

    def add(self, data: np.ndarray, slots: np.ndarray, values: np.ndarray) -> None:
        """Add ``values`` into ``data`` at ``slots`` (entries at slot -1 dropped), in place."""
        slots, values = slots.ravel(), np.asarray(values, dtype=float).ravel()
        keep = slots >= 0
        data += np.bincount(slots[keep], weights=values[keep], minlength=self.count)

    def matrix(self, data: np.ndarray):
        """The matrix holding ``data`` on the pattern: a dense ndarray for a small system, else a CSC matrix."""
        if self.dense:
            full = np.zeros(self.size * self.size)
            full[self.rows * self.size + self.cols] = data
            return full.reshape(self.size, self.size)
        import scipy.sparse as sp

        return sp.csc_matrix((data, self.rows, self.indptr), shape=(self.size, self.size))
