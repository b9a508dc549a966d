"""Narrow-band MNA pencils: ``s E - A`` reordered by reverse Cuthill-McKee and solved by LAPACK's banded LU."""

from __future__ import annotations

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
from scipy.sparse.csgraph import reverse_cuthill_mckee

__all__ = ["BandedPencil", "banded_pencil", "WIDEST"]

#: the widest half-band solved as a band; wider pencils are left to sparse LU
WIDEST = 16


class BandedPencil:
    """``s E - A`` in LAPACK band storage after a symmetric reordering, for any complex s.

    A ladder or a chain of sections is a band a few entries wide once its
    unknowns are in Cuthill-McKee order: each frequency then costs O(N w^2)
    with partial pivoting (``gbsv``), against a sparse LU's per-column overhead.
    """

    def __init__(self, E: sp.csr_array, A: sp.csr_array, order: np.ndarray, lower: int, upper: int):
        self.order, self.lower, self.upper = order, lower, upper
        self._E, self._A = self._storage(E), self._storage(A)

    def _storage(self, matrix: sp.csr_array) -> np.ndarray:
        coo = sp.coo_array(matrix[self.order][:, self.order])
        band = np.zeros((self.lower + self.upper + 1, matrix.shape[0]))
        np.add.at(band, (self.upper + coo.row - coo.col, coo.col), coo.data)
        return band

    def solve(self, s: complex, rhs: np.ndarray) -> np.ndarray:
        """``(s E - A)^-1 rhs``; LinAlgError when the pencil is singular at s."""
        band = s * self._E - self._A
        x = la.solve_banded((self.lower, self.upper), band, rhs[self.order], check_finite=False)
        out = np.empty_like(x)
        out[self.order] = x
        return out


def banded_pencil(E: sp.csr_array, A: sp.csr_array, *, widest: int = WIDEST) -> BandedPencil | None:
    """The banded form of the pencil, or None when its half-band exceeds ``widest``."""
    pattern = sp.csr_array((abs(E) + abs(A)).astype(bool).astype(np.int8))
    pattern = sp.csr_array(pattern + pattern.T)
    order = reverse_cuthill_mckee(pattern, symmetric_mode=True).astype(np.int64)
    coo = sp.coo_array(pattern[order][:, order])
    if coo.nnz == 0:
        return BandedPencil(E, A, order, 0, 0)
    offsets = coo.row - coo.col
    lower, upper = int(max(offsets.max(), 0)), int(max(-offsets.min(), 0))
    if max(lower, upper) > widest:
        return None
    return BandedPencil(E, A, order, lower, upper)
