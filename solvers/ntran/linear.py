"""The linear solve of a transient's Newton iterations: LAPACK's ``dgesv`` straight on a small system.

A transient solves thousands of small systems, so the fixed costs of one
solve count: a system up to `netc.compiler.nonlinear.pattern.DENSE_SIZE`
unknowns is scattered into a preallocated dense matrix and handed to
``dgesv`` (an LU with partial pivoting and its solve in one call), its
finiteness judged once, on the solution (a non-finite matrix or
right-hand side cannot give a finite one). A larger system goes to the
operating point's sparse solver (`netc.solvers.newton.linear`).
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import lapack

from netc.compiler.nonlinear.pattern import Pattern
from netc.solvers.newton.linear import LinearSolver, Singular

__all__ = ["StepSolver"]


class StepSolver(LinearSolver):
    """`LinearSolver` with the dense case by one LAPACK call into a matrix kept between solves."""

    def __init__(self, pattern: Pattern):
        super().__init__(pattern)
        n = pattern.size
        self._flat = pattern.cols * n + pattern.rows  # Fortran order: column-major positions of the slots
        self._full = np.zeros(n * n)

    def solve(self, data: np.ndarray, rhs: np.ndarray) -> np.ndarray:
        if not self.pattern.dense or self.pattern.size == 0:
            return super().solve(data, rhs)
        n = self.pattern.size
        self._full[self._flat] = data
        matrix = self._full.reshape(n, n, order="F")
        _, _, x, info = lapack.dgesv(matrix, rhs, overwrite_a=False, overwrite_b=False)
        if info > 0:
            raise Singular("the Newton matrix is singular")
        if not np.all(np.isfinite(x)):
            raise Singular("the Newton matrix or its solution is not finite")
        return x
