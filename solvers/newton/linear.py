"""The linear solve of each Newton iteration: dense LAPACK for a small system, SuperLU with a reused ordering for a large one.

The Jacobian's sparsity pattern never changes (`netc.compiler.nonlinear.pattern`),
so the fill-reducing column ordering of a large system is computed once, on
the first matrix (SuperLU's COLAMD), and every later matrix is factored in
that order (``permc_spec="NATURAL"`` on the permuted columns); SuperLU still
pivots rows for stability. A matrix that is singular, or whose solution is
not finite, raises `Singular`.
"""

from __future__ import annotations

import numpy as np

from netc.compiler.nonlinear.pattern import Pattern

__all__ = ["LinearSolver", "Singular"]


class Singular(ArithmeticError):
    """The Newton matrix is singular (or gave no finite solution)."""


class LinearSolver:
    """Solves ``A x = b`` for matrices given as data on one `Pattern`."""

    def __init__(self, pattern: Pattern):
        self.pattern = pattern
        self._order: np.ndarray | None = None  # column permutation, found on the first sparse matrix
        self._permuted = None  # (slots in permuted order, indices, indptr)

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
            x = self._sparse(data, rhs)
        if not np.all(np.isfinite(x)):
            raise Singular("the Newton solution is not finite")
        return x

    def _sparse(self, data: np.ndarray, rhs: np.ndarray) -> np.ndarray:
        import scipy.sparse as sp
        import scipy.sparse.linalg as spla

        size = self.pattern.size
        if self._order is None:
            matrix = self.pattern.matrix(data)
            try:
                lu = spla.splu(matrix, permc_spec="COLAMD")
            except RuntimeError:
                raise Singular("the Newton matrix is singular") from None
            self._order = np.argsort(lu.perm_c)  # A Pc = A[:, order]
            self._prepare(size)
            return lu.solve(rhs)
        slots, indices, indptr = self._permuted
        matrix = sp.csc_matrix((data[slots], indices, indptr), shape=(size, size))
        try:
            lu = spla.splu(matrix, permc_spec="NATURAL")
        except RuntimeError:
            raise Singular("the Newton matrix is singular") from None
        solution = lu.solve(rhs)
        x = np.empty(size)
        x[self._order] = solution  # column k of the permuted matrix is unknown order[k]
        return x

    def _prepare(self, size: int) -> None:
        """The slots of the pattern in the permuted column order, once."""
        pattern, order = self.pattern, self._order
        starts, stops = pattern.indptr[order], pattern.indptr[order + 1]
        slots = np.concatenate([np.arange(a, b) for a, b in zip(starts, stops)]) if size else np.zeros(0, int)
        counts = stops - starts
        indptr = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
        self._permuted = (slots, pattern.rows[slots], indptr)
