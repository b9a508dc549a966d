"""Power-of-two equilibration: row and column scalings that bring a matrix's entries near 1.

Powers of two scale without rounding, so the scaled problem has exactly the
solution of the original one; rank decisions on the scaled matrix no longer
depend on units (a 100 pF capacitor's row weighs as much as a 1 H inductor's).

The scalings start from a geometric balance (each row, then each column,
scaled so that its largest and smallest nonzero magnitudes are reciprocal),
which converges towards the same scaled matrix whatever diagonal scaling the
matrix came with, and end with passes that bring each row's and column's
largest entry to 1. Largest-entry passes alone stop at the first balance they
meet: a KCL row that holds a voltage source's incidence (1) beside
conductances of 1e-16 S (every admittance written 1e12 times smaller) keeps
them at 1e-16, and the voltage source's current column, all +-1, never moves;
the geometric balance scales that current down and those rows up.
``equilibrate`` (the dense pencil's) takes largest-entry passes only: the dense
reduction's rank decisions do not depend on any scaling
(``netc.compiler.states.pencil``), and its state selection weighs the
candidates' rows of P in the scaled unknowns.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

__all__ = ["pow2", "balance", "equilibrate", "equilibrate_matrix", "scale"]

#: geometric passes before the largest-entry ones: each roughly halves the imbalance left (in decades)
GEOMETRIC_PASSES = 8


def pow2(values: np.ndarray) -> np.ndarray:
    """The power of two nearest 1/values (1 where a value is zero)."""
    values = np.where(values > 0, values, 1.0)
    return np.exp2(-np.round(np.log2(values)))


def balance(
    r: np.ndarray, c: np.ndarray, magnitude: np.ndarray, shape: tuple[int, int], *, passes: int = GEOMETRIC_PASSES
) -> tuple[np.ndarray, np.ndarray]:
    """Row and column scalings (powers of two) that balance the entries ``magnitude`` at (r, c) geometrically.

    Each pass scales every row, then every column, so that the largest and the smallest of its
    nonzero magnitudes become reciprocal. A scaling that a change of units applies to the matrix
    is undone by the balance (up to the rounding to powers of two), so the balanced matrix, and
    every rank or singularity decision taken on it, does not depend on the units.
    """
    keep = magnitude > 0
    r, c, logs = r[keep], c[keep], np.log2(magnitude[keep])
    row_log, col_log = np.zeros(shape[0]), np.zeros(shape[1])
    for _ in range(passes):
        row_log = _centre(r, logs + col_log[c], shape[0])
        col_log = _centre(c, logs + row_log[r], shape[1])
    return np.exp2(np.round(row_log)), np.exp2(np.round(col_log))


def _centre(index: np.ndarray, values: np.ndarray, size: int) -> np.ndarray:
    """Minus the midpoint of the largest and smallest of the values at each index (0 where there is none)."""
    high, low = np.full(size, -np.inf), np.full(size, np.inf)
    np.maximum.at(high, index, values)
    np.minimum.at(low, index, values)
    centre = np.zeros(size)
    seen = np.isfinite(high)
    centre[seen] = -(high[seen] + low[seen]) / 2
    return centre


def equilibrate(E: np.ndarray, A: np.ndarray, *, passes: int = 4) -> tuple[np.ndarray, np.ndarray]:
    """Row and column scalings (powers of two) that bring the largest entries of [E, A] to about 1."""
    magnitude = np.maximum(np.abs(E), np.abs(A))
    rows, cols = np.ones(A.shape[0]), np.ones(A.shape[1])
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

    The matrix is scaled on its nonzero entries alone (scalings by powers of
    two are exact, so this is the same as scaling the matrix, without a
    product per pass), balanced geometrically first (``balance``).
    """
    coo = sp.coo_array(K)
    r, c, magnitude = coo.row, coo.col, np.abs(coo.data)
    rows, cols = balance(r, c, magnitude, K.shape)
    for _ in range(passes):
        rows *= pow2(_largest(r, magnitude * rows[r] * cols[c], K.shape[0]))
        cols *= pow2(_largest(c, magnitude * rows[r] * cols[c], K.shape[1]))
    return rows, cols


def _largest(index: np.ndarray, values: np.ndarray, size: int) -> np.ndarray:
    """The largest of the (non-negative) values at each index, 0 where there is none."""
    largest = np.zeros(size)
    np.maximum.at(largest, index, values)
    return largest
