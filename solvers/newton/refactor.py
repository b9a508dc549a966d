"""Refactoring in a fixed pivot order: ngspice's way of solving the thousands of Newton matrices of a transient.

Every Newton matrix of a circuit has the same pattern and, from one time
point to the next, much the same values. ngspice orders and pivots the
matrix once (Markowitz) and, after that, factors each new matrix in the same
order without searching for pivots, re-ordering only when a pivot fails.
`Refactor` does the same: SuperLU orders and pivots the first matrix
(`netc.solvers.newton.linear`'s options: minimum degree on A + A^T,
threshold pivoting at ngspice's PIVREL), which gives the row and column
permutations Pr and Pc with ``Pr A Pc = L U``; the pattern of L and U of
``Pr A Pc`` eliminated without pivoting is found once (`netc.solvers.fill.fill_pattern`), and
each later matrix is factored and solved on it by one compiled call
(`factor_solve`): per row, the row scattered into a dense work vector, the
earlier rows subtracted in ascending order (only the entries of the
pattern), the forward substitution's row made with the same multipliers,
the row gathered back; a row with nothing to eliminate (a leaf of the
elimination tree: half the rows of a ladder whose every stage has an
internal node) is left where it is. The work is the factors' entries, not
n^3 / 3: a circuit whose dense matrix fills completely (a supply node
touching every stage) costs what its sparse factors cost.

A pivot that comes out zero, not finite, or smaller than PIVREL times the
largest entry of its row of U (the growth that partial pivoting would
have avoided) makes `factor_solve` report failure; the caller then solves
that matrix by the pivoting solver.
"""

from __future__ import annotations

import numpy as np

from netc.compiler.devices.compiled import kernel
from netc.compiler.nonlinear.pattern import Pattern
from netc.solvers.fill import fill_pattern

__all__ = ["Refactor", "factor_solve"]

_PIVREL = 1e-3  # ngspice's relative pivot threshold, also SuperLU's ordering's
_SPARSE = {"diag_pivot_thresh": _PIVREL, "relax": 1, "panel_size": 1}


class Refactor:
    """The fixed pivot order of a pattern's matrices and the pattern of their factors in it.

    Attributes
    ----------
    arrays : tuple
        ``(positions, indptr, cols, diagonal, perm_r, perm_c, lu, work)``,
        what `factor_solve` reads: each slot's place in the factors' values,
        the factors' rows (CSR of L and U, each row's columns ascending),
        each row's diagonal place, both permutations, and scratch.
    """

    def __init__(self, pattern: Pattern, perm_r: np.ndarray, perm_c: np.ndarray):
        n = pattern.size
        perm_r, perm_c = np.asarray(perm_r, dtype=np.int64), np.asarray(perm_c, dtype=np.int64)
        rows, cols = perm_r[pattern.rows], perm_c[pattern.cols]  # each slot's place in Pr A Pc
        places = rows * n + cols  # row-major keys of the slots in Pr A Pc
        order = np.argsort(places, kind="stable")
        indptr = np.searchsorted(rows[order], np.arange(n + 1)).astype(np.int64)
        lu_indptr, lu_cols, diagonal = fill_pattern(n, indptr, np.ascontiguousarray(cols[order]))
        positions = np.empty(pattern.count, dtype=np.int64)
        keys = np.arange(n).repeat(np.diff(lu_indptr)) * n + lu_cols  # row-major keys of the factors' entries
        positions[order] = np.searchsorted(keys, places[order])  # the keys sought in order: a fifth of the time
        self.size = n
        self.arrays = (positions, lu_indptr, lu_cols, diagonal, perm_r, perm_c, np.zeros(len(lu_cols)), np.zeros(n))

    @classmethod
    def ordered(cls, pattern: Pattern, data: np.ndarray) -> Refactor | None:
        """The order SuperLU finds for the matrix with ``data`` on ``pattern``; None if it cannot factor it."""
        import scipy.sparse as sp
        import scipy.sparse.linalg as spla

        if not np.all(np.isfinite(data)):
            return None
        try:
            matrix = sp.csc_matrix((data, pattern.rows, pattern.indptr), shape=(pattern.size, pattern.size))
            factors = spla.splu(matrix, permc_spec="MMD_AT_PLUS_A", **_SPARSE)
        except RuntimeError:
            return None
        return cls(pattern, factors.perm_r, factors.perm_c)

    @property
    def fill(self) -> int:
        """The number of entries of L and U."""
        return len(self.arrays[2])

    def beats_dense(self) -> bool:
        """Whether `factor_solve` in this order costs less than `netc.solvers.newton.linear.dense_solve`.

        Both costs are counted in the inner loops' operations, from the
        factors' pattern: a refactorization scatters, gathers and solves on
        every entry of L and U and, for each entry (i, k) of L, subtracts
        row k of U right of its diagonal; dense elimination searches every
        column for its pivot and substitutes back on the full triangle
        (n^2 together) and, for each non-zero multiplier (taken as the
        entries of L), updates the n - k - 1 entries of its row right of
        column k. A banded or tree-like circuit (a chain of stages) refactors
        in a few times its entries, far below n^2; a matrix that fills in
        (a node touching every stage) stays dense.
        """
        positions, indptr, cols, diagonal = self.arrays[:4]
        n = self.size
        rows = np.repeat(np.arange(n), np.diff(indptr))
        pivots = cols[np.arange(cols.size) < diagonal[rows]]  # the column k of each entry of L
        refactor = 3 * cols.size + int(np.sum(indptr[pivots + 1] - diagonal[pivots] - 1))
        dense = n * n + int(np.sum(n - pivots - 1))
        return refactor < dense


@kernel
def factor_solve(arrays, data, rhs):
    """x with A x = ``rhs`` for A holding ``data`` on the pattern, factored in `Refactor`'s fixed order;
    and whether it could be (False: a pivot failed, or the solution is not finite)."""
    positions, indptr, cols, diagonal, perm_r, perm_c, lu, work = arrays
    n = rhs.shape[0]
    lu[:] = 0.0
    for slot in range(positions.shape[0]):
        lu[positions[slot]] = data[slot]
    z = np.empty(n)
    for i in range(n):
        z[perm_r[i]] = rhs[i]
    for i in range(n):
        start, end, d = indptr[i], indptr[i + 1], diagonal[i]
        largest = 0.0
        if start == d:  # nothing to eliminate (a leaf of the elimination tree): the row is its own U
            for p in range(d + 1, end):
                largest = max(largest, abs(lu[p]))
        else:
            for p in range(start, end):
                work[cols[p]] = lu[p]
            total = z[i]  # the forward substitution's row i, made with the multipliers as they are found
            for p in range(start, d):
                k = cols[p]
                factor = work[k] / lu[diagonal[k]]
                work[k] = factor
                total -= factor * z[k]
                if factor != 0.0:
                    for q in range(diagonal[k] + 1, indptr[k + 1]):
                        work[cols[q]] -= factor * lu[q]
            z[i] = total
            for p in range(start, end):
                lu[p] = work[cols[p]]
                work[cols[p]] = 0.0
                if p > d:
                    largest = max(largest, abs(lu[p]))
        pivot = lu[d]
        if not (np.isfinite(pivot) and abs(pivot) > _PIVREL * largest and pivot != 0.0):
            return rhs.copy(), False
    for i in range(n - 1, -1, -1):
        total = z[i]
        for p in range(diagonal[i] + 1, indptr[i + 1]):
            total -= lu[p] * z[cols[p]]
        z[i] = total / lu[diagonal[i]]
    x = np.empty(n)
    for i in range(n):
        x[i] = z[perm_c[i]]
        if not np.isfinite(x[i]):
            return x, False
    return x, True
