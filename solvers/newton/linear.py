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
"""

from __future__ import annotations

import numpy as np

from netc.compiler.nonlinear.pattern import Pattern

__all__ = ["LinearSolver", "Singular"]

_PIVREL = 1e-3  # ngspice's relative pivot threshold


class Singular(ArithmeticError):
    """The Newton matrix is singular (or gave no finite solution)."""


class LinearSolver:
    """Solves ``A x = b`` for matrices given as data on one `Pattern`."""

    def __init__(self, pattern: Pattern):
        self.pattern = pattern

    def solve(self, data: np.ndarray, rhs: np.ndarray) -> np.ndarray:
        """The solution of the matrix with ``data`` on the pattern times x = ``rhs``."""
        if not np.all(np.isfinite(data)) or not np.all(np.isfinite(rhs)):
            raise Singular("the Newton matrix is not finite")
        if self.pattern.size == 0:
            return np.zeros(0)
        matrix = self.pattern.matrix(data)
        if self.pattern.dense:
            try:
                x = np.linalg.solve(matrix, rhs)
            except np.linalg.LinAlgError:
                raise Singular("the Newton matrix is singular") from None
        else:
            import scipy.sparse.linalg as spla

            try:
                x = spla.splu(matrix, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=_PIVREL).solve(rhs)
            except RuntimeError:
                raise Singular("the Newton matrix is singular") from None
        if not np.all(np.isfinite(x)):
            raise Singular("the Newton solution is not finite")
        return x
