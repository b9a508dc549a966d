"""Power-of-two equilibration: row and column scalings that bring a matrix's entries near 1.

Powers of two scale without rounding, so the scaled problem has exactly the
solution of the original one; rank decisions on the scaled matrix no longer
depend on units (a 100 pF capacitor's row weighs as much as a 1 H inductor's).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

__all__ = ["pow2", "equilibrate", "equilibrate_matrix", "scale"]


def pow2(values: np.ndarray) -> np.ndarray:
    """The power of two nearest 1/values (1 where a value is zero)."""
    values = np.where(values > 0, values, 1.0)
    return np.exp2(-np.round(np.log2(values)))


def equilibrate(E: np.ndarray, A: np.ndarray, *, passes: int = 4) -> tuple[np.ndarray, np.ndarray]:
    """Row and column scalings (powers of two) that bring the entries of [E, A] near 1."""
    n_rows, n_cols = A.shape
    rows, cols = np.ones(n_rows), np.ones(n_cols)
    magnitude = np.maximum(np.abs(E), np.abs(A))
    for _ in range(passes):
        scaled = magnitude * rows[:, None] * cols[None, :]
        rows *= pow2(scaled.max(axis=1, initial=0.0))
        scaled = magnitude * rows[:, None] * cols[None, :]
        cols *= pow2(scaled.max(axis=0, initial=0.0))
    return rows, cols


def scale(matrix, rows, cols):
    """diag(rows) @ matrix @ diag(cols) (cols None: rows only), for dense or sparse matrices."""
    if sp.issparse(matrix):
        scaled = sp.diags_array(rows) @ matrix
        return sp.csr_array(scaled @ sp.diags_array(cols) if cols is not None else scaled)
    scaled = matrix * rows[:, None]
    return scaled * cols[None, :] if cols is not None else scaled


def equilibrate_matrix(K, passes: int = 3) -> tuple[np.ndarray, np.ndarray]:
    """Row and column scalings (powers of two) for one matrix, dense or sparse.

    A sparse matrix is scaled on its entries alone (scalings by powers of two
    are exact, so this is the same as scaling the matrix, without a sparse
    product per pass).
    """
    if not sp.issparse(K):
        return equilibrate(K, K, passes=passes)
    coo = sp.coo_array(K)
    r, c, magnitude = coo.row, coo.col, np.abs(coo.data)
    rows, cols = np.ones(K.shape[0]), np.ones(K.shape[1])
    for _ in range(passes):
        rows *= pow2(_largest(r, magnitude * rows[r] * cols[c], K.shape[0]))
        cols *= pow2(_largest(c, magnitude * rows[r] * cols[c], K.shape[1]))
    return rows, cols


def _largest(index: np.ndarray, values: np.ndarray, size: int) -> np.ndarray:
    """The largest of the (non-negative) values at each index, 0 where there is none."""
    largest = np.zeros(size)
    np.maximum.at(largest, index, values)
    return largest
