"""The shifted pencil ``sigma E - A`` factored once (sparse LU) and solved many times."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

__all__ = ["ShiftedPencil", "factor", "SINGULAR_CONDITION"]

#: a pencil whose estimated 1-norm condition number exceeds this is treated as singular
SINGULAR_CONDITION = 1e15
#: pencils up to this size have their condition number computed exactly
_EXACT = 8


class ShiftedPencil:
    """The LU factors of ``sigma E - A`` for a real or complex shift ``sigma`` [rad/s].

    SuperLU with a minimum-degree ordering of ``A^T + A`` (circuit matrices are
    structurally nearly symmetric, so it fills in less than the default
    column ordering). Real right-hand sides of a complex pencil and complex
    ones of a real pencil are both accepted.
    """

    def __init__(self, E: sp.csc_array, A: sp.csc_array, sigma: complex):
        self.sigma = sigma
        matrix = sp.csc_array(sigma * E - A) if sigma != 0 else sp.csc_array(-A)
        self.matrix = matrix
        self._lu = spla.splu(matrix, permc_spec="MMD_AT_PLUS_A")
        self._complex = np.iscomplexobj(matrix.data)

    @property
    def fill(self) -> int:
        """Nonzeros of the L and U factors."""
        return int(self._lu.L.nnz + self._lu.U.nnz)

    def solve(self, rhs: np.ndarray, trans: str = "N") -> np.ndarray:
        """``(sigma E - A)^-1 rhs`` (``trans="T"``: the transposed pencil's)."""
        rhs = np.asarray(rhs)
        if np.iscomplexobj(rhs) and not self._complex:
            return self._lu.solve(np.ascontiguousarray(rhs.real), trans=trans) + 1j * self._lu.solve(
                np.ascontiguousarray(rhs.imag), trans=trans
            )
        return self._lu.solve(rhs.astype(self.matrix.dtype, copy=False), trans=trans)

    def condition(self) -> float:
        """An estimate of the 1-norm condition number (Higham's estimator: a few solves)."""
        n = self.matrix.shape[0]
        norm = spla.norm(self.matrix, 1) if n else 0.0
        if n <= _EXACT:
            inverse = self.solve(np.eye(n, dtype=self.matrix.dtype))
            return float(norm * np.abs(inverse).sum(axis=0).max()) if n else 1.0
        inverse = spla.LinearOperator(
            (n, n),
            matvec=lambda x: self.solve(x),
            rmatvec=lambda x: self.solve(x, trans="T"),
            dtype=self.matrix.dtype,
        )
        return float(norm * spla.onenormest(inverse))


def factor(E: sp.csc_array, A: sp.csc_array, sigma: complex) -> ShiftedPencil | None:
    """The factored pencil at ``sigma``, or None when it is singular there (a pole at ``sigma``)."""
    try:
        pencil = ShiftedPencil(E, A, sigma)
    except RuntimeError:  # SuperLU: "Factor is exactly singular"
        return None
    with np.errstate(all="ignore"):
        condition = pencil.condition()
    if not np.isfinite(condition) or condition > SINGULAR_CONDITION:
        return None
    return pencil
