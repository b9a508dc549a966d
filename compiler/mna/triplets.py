"""CSR arrays (and dense arrays) from COO triplets, without scipy's fixed cost on small ones.

``scipy.sparse.csr_array((values, (rows, cols)))`` goes through a COO array
and checks both, about 100 us a matrix whatever its size: for a course
circuit, whose reduction builds a few dozen small matrices, that was most
of the compile time. Up to ``small`` entries the triplets are sorted and
summed here, and only the CSR constructor runs; beyond, scipy's linear-time
conversion does it. ``dense`` sums the same triplets into a numpy array,
for callers that solve a small system directly and need no SciPy (it is
imported on the first sparse array).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    import scipy.sparse as sp

__all__ = ["csr", "dense"]


def dense(values, rows, cols, shape: tuple[int, int]) -> np.ndarray:
    """The ``shape`` float array holding ``values`` at ``(rows, cols)``, duplicates summed (as ``csr`` does)."""
    out = np.zeros(shape)
    np.add.at(out, (np.asarray(rows, dtype=np.int64), np.asarray(cols, dtype=np.int64)), np.asarray(values, float))
    return out


def csr(values, rows, cols, shape: tuple[int, int], *, small: int = 4096) -> sp.csr_array:
    """The ``shape`` CSR array holding ``values`` at ``(rows, cols)``, duplicates summed (as scipy does)."""
    import scipy.sparse as sp

    values = np.asarray(values, dtype=float)
    rows, cols = np.asarray(rows, dtype=np.int64), np.asarray(cols, dtype=np.int64)
    if values.size > small:
        return sp.csr_array((values, (rows, cols)), shape=shape)
    order = np.lexsort((cols, rows))
    rows, cols, values = rows[order], cols[order], values[order]
    first = np.ones(rows.size, dtype=bool)
    first[1:] = (rows[1:] != rows[:-1]) | (cols[1:] != cols[:-1])
    starts = np.flatnonzero(first)
    if values.size:
        values = np.add.reduceat(values, starts)
    indptr = np.zeros(shape[0] + 1, dtype=np.int64)
    np.cumsum(np.bincount(rows[starts], minlength=shape[0]), out=indptr[1:])
    return sp.csr_array((values, cols[starts], indptr), shape=shape)
