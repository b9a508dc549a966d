"""CSR arrays from COO triplets, without scipy's fixed cost on small ones.

``scipy.sparse.csr_array((values, (rows, cols)))`` goes through a COO array
and checks both, about 100 us a matrix whatever its size: for a course
circuit, whose reduction builds a few dozen small matrices, that was most
of the compile time. Up to ``small`` entries the triplets are sorted and
summed here, and only the CSR constructor runs; beyond, scipy's linear-time
conversion does it.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

__all__ = ["csr"]


def csr(values, rows, cols, shape: tuple[int, int], *, small: int = 4096) -> sp.csr_array:
    """The ``shape`` CSR array holding ``values`` at ``(rows, cols)``, duplicates summed (as scipy does)."""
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
