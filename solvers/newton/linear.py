"""The linear solve of each Newton iteration: dense LAPACK for a small system, SuperLU for a large one.

Up to `netc.compiler.nonlinear.pattern.DENSE_SIZE` unknowns numpy's dense
solve is fastest and needs no sparse machinery. Beyond, SuperLU factors the
matrix in the minimum-degree order of A + A^T (MNA matrices are nearly
symmetric in structure), computed from the pattern alone at a small
fraction of the factorization's cost, and pivots on the diagonal unless an
entry of its column is a thousand times larger: ngspice's PIVREL of 1e-3.
SuperLU's default (partial pivoting) leaves the diagonal for the largest
entry and, on the matrices of a circuit with junctions far off, fills the
factors thirtyfold. A matrix that is singular, or whose solution is not
finite, raises `Singular`.

The order depends on the pattern alone, so it is found once, at the first
factorization; every later matrix is gathered straight into that order
(rows and columns permuted alike, so its diagonal stays the diagonal) and
factored in it, which gives the same factors as ordering it afresh.
Supernodes are not relaxed (``relax=1``, ``panel_size=1``): a circuit's
factors are too sparse for dense blocks to pay, and SuperLU's default
padding made each factorization several times slower.
"""

from __future__ import annotations

import numpy as np

from netc.compiler.nonlinear.pattern import Pattern

__all__ = ["LinearSolver", "Singular"]

_PIVREL = 1e-3  # ngspice's relative pivot threshold
_SPARSE = {"diag_pivot_thresh": _PIVREL, "relax": 1, "panel_size": 1}  # SuperLU's options for circuit matrices


class Singular(ArithmeticError):
    """The Newton matrix is singular (or gave no finite solution)."""


class LinearSolver:
    """Solves ``A x = b`` for matrices given as data on one `Pattern`."""

    def __init__(self, pattern: Pattern):
        self.pattern = pattern
        self._order: _Order | None = None

    def solve(self, data: np.ndarray, rhs: np.ndarray) -> np.ndarray:
        """The solution of the matrix with ``data`` on the pattern times x = ``rhs``."""
        if not np.all(np.isfinite(data)) or not np.all(np.isfinite(rhs)):
            raise Singular("the Newton matrix is not finite")
        if self.pattern.size == 0:
            return np.zeros(0)
        if self.pattern.dense:
            try:
                x = np.linalg.solve(self.pattern.matrix(data), rhs)
            except np.linalg.LinAlgError:
                raise Singular("the Newton matrix is singular") from None
        else:
            try:
                x = self._sparse(data, rhs)
            except RuntimeError:
                raise Singular("the Newton matrix is singular") from None
        if not np.all(np.isfinite(x)):
            raise Singular("the Newton solution is not finite")
        return x

    def _sparse(self, data: np.ndarray, rhs: np.ndarray) -> np.ndarray:
        import scipy.sparse.linalg as spla

        if self._order is None:
            factors = spla.splu(self.pattern.matrix(data), permc_spec="MMD_AT_PLUS_A", **_SPARSE)
            self._order = _Order(self.pattern, factors.perm_c)
            return factors.solve(rhs)
        order = self._order
        factors = spla.splu(order.matrix(data), permc_spec="NATURAL", **_SPARSE)
        x = np.empty_like(rhs)
        x[order.inverse] = factors.solve(rhs[order.inverse])
        return x


class _Order:
    """A pattern renumbered by a fill-reducing order: where each slot's entry goes in the permuted CSC matrix."""

    def __init__(self, pattern: Pattern, perm: np.ndarray):
        import scipy.sparse as sp

        n = pattern.size
        rows, cols = perm[pattern.rows], perm[pattern.cols]  # unknown k becomes number perm[k]
        self.gather = np.argsort(cols * n + rows, kind="stable")
        self.indices = rows[self.gather].astype(np.int32)
        self.indptr = np.searchsorted(cols[self.gather], np.arange(n + 1)).astype(np.int32)
        self.inverse = np.argsort(perm)  # the unknown of each new number
        self._csc = sp.csc_matrix
        self.size = n

    def matrix(self, data: np.ndarray):
        """The permuted matrix P A P^T of the pattern's ``data``."""
        return self._csc((data[self.gather], self.indices, self.indptr), shape=(self.size, self.size))
