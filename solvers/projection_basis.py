"""The growing basis of a projection sweep: V orthonormal, E V and A V, and residual norms in its own space.

For the Galerkin solution x = V y of (s E - A) x = b the residual is

    r = b - s (E V) y + (A V) y = W c,   W = [b, E v1, A v1, E v2, A v2, ...],
    c = [1, -s y1, y1, -s y2, y2, ...],

so with a thin QR factorization W = Q R, kept up to date as V grows,
|r| = |R c| costs O(k^2) a frequency instead of O(n k), and is as accurate
as the explicit residual (no normal equations, no squaring of the
condition number).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

__all__ = ["ProjectionBasis"]

#: a new vector is kept only if this much of it (relative) lies outside the span so far
_INDEPENDENT = 1e-10
#: a column of W whose part outside Q is below this (relative) adds no column to Q
_NEGLIGIBLE = 1e-14


class _Columns:
    """A growing n x k complex matrix, stored with room to grow (no copy per new column)."""

    def __init__(self, n: int):
        self._store = np.empty((n, 8), dtype=complex, order="F")
        self.count = 0

    @property
    def matrix(self) -> np.ndarray:
        return self._store[:, : self.count]

    def append(self, column: np.ndarray) -> None:
        if self.count == self._store.shape[1]:
            grown = np.empty((self._store.shape[0], 2 * self.count), dtype=complex, order="F")
            grown[:, : self.count] = self._store
            self._store = grown
        self._store[:, self.count] = column
        self.count += 1


class _Orthonormal(_Columns):
    """Columns orthonormalized by classical Gram-Schmidt applied twice."""

    def split(self, w: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
        """h, the unit vector q and rho with w = Q h + rho q, q orthogonal to Q (rho = 0: none)."""
        h = np.zeros(self.count, dtype=complex)
        if self.count:
            Q = self.matrix
            for _ in range(2):
                step = (w.conj() @ Q).conj()
                w = w - Q @ step
                h += step
        rho = float(np.linalg.norm(w))
        return h, (w / rho if rho > 0 else w), rho


class ProjectionBasis:
    """An orthonormal basis V of solutions of (s E - A) x = b, grown one vector at a time.

    Parameters
    ----------
    E, A : the pencil (n x n sparse)
    rhs : the right-hand side b (complex, length n)
    """

    def __init__(self, E, A, rhs: np.ndarray):
        self.E, self.A = sp.csr_array(E), sp.csr_array(A)
        self.rhs = np.asarray(rhs, dtype=complex)
        n = self.rhs.size
        self._V = _Orthonormal(n)
        self._EV, self._AV = _Columns(n), _Columns(n)
        self._Er = np.zeros((0, 0), dtype=complex)  # V^H E V
        self._Ar = np.zeros((0, 0), dtype=complex)  # V^H A V
        self._br = np.zeros(0, dtype=complex)  # V^H b
        self._Q = _Orthonormal(n)
        self._R: list[np.ndarray] = []  # the columns of R, each as long as Q was when it came
        self._append_w(self.rhs)

    @property
    def size(self) -> int:
        return self._V.count

    @property
    def V(self) -> np.ndarray:
        return self._V.matrix

    def add(self, vector: np.ndarray) -> bool:
        """Add the part of ``vector`` outside V; False when there is too little of it (nothing added)."""
        size = float(np.linalg.norm(vector))
        if not np.isfinite(size) or size == 0:
            return False
        _, v, rest = self._V.split(vector / size)
        if rest <= _INDEPENDENT:
            return False
        ev, av = self.E @ v, self.A @ v
        self._Er = _bordered(self._Er, self.V, self._EV.matrix, v, ev)
        self._Ar = _bordered(self._Ar, self.V, self._AV.matrix, v, av)
        self._br = np.append(self._br, np.vdot(v, self.rhs))
        self._V.append(v)
        self._EV.append(ev)
        self._AV.append(av)
        self._append_w(ev)
        self._append_w(av)
        return True

    def _append_w(self, w: np.ndarray) -> None:
        h, q, rho = self._Q.split(w)
        if rho > _NEGLIGIBLE * max(float(np.linalg.norm(w)), np.finfo(float).tiny):
            self._Q.append(q)
            h = np.append(h, rho)
        self._R.append(h)

    def _r_matrix(self) -> np.ndarray:
        R = np.zeros((self._Q.count, len(self._R)), dtype=complex)
        for j, column in enumerate(self._R):
            R[: column.size, j] = column
        return R

    def coefficients(self, s: np.ndarray) -> np.ndarray:
        """The Galerkin coefficients y (points x k) at the points ``s``; NaN rows where V^H M(s) V is singular."""
        Er, Ar, br = self._Er, self._Ar, self._br
        M = s[:, None, None] * Er[None] - Ar[None]
        try:
            return np.linalg.solve(M, np.broadcast_to(br, (s.size, br.size))[:, :, None])[:, :, 0]
        except np.linalg.LinAlgError:
            y = np.full((s.size, br.size), np.nan, dtype=complex)
            for i, m in enumerate(M):
                try:
                    y[i] = np.linalg.solve(m, br)
                except np.linalg.LinAlgError:
                    pass
            return y

    def backward_errors(self, s: np.ndarray, y: np.ndarray) -> np.ndarray:
        """|b - M(s) V y| / (|b| + |s| |E V y| + |A V y|) at each point (2-norms): the normwise backward error.

        The relative change of the data that makes V y exact, up to the
        equivalence of the norms; infinite where y is not finite.
        """
        R = self._r_matrix()
        k = self.size
        c = np.empty((s.size, 1 + 2 * k), dtype=complex)
        c[:, 0] = 1.0
        c[:, 1::2] = -s[:, None] * y
        c[:, 2::2] = y
        residual = np.linalg.norm(c @ R.T, axis=1)
        ey = np.linalg.norm(y @ R[:, 1::2].T, axis=1)
        ay = np.linalg.norm(y @ R[:, 2::2].T, axis=1)
        scale = np.linalg.norm(self.rhs) + np.abs(s) * ey + ay
        errors = residual / np.where(scale > 0, scale, 1.0)
        errors[~np.isfinite(errors)] = np.inf
        return errors


def _bordered(reduced: np.ndarray, V: np.ndarray, MV: np.ndarray, v: np.ndarray, mv: np.ndarray) -> np.ndarray:
    """V^H M V grown by the new column v of V (mv = M v): [[V^H M V, V^H mv], [v^H M V, v^H mv]]."""
    k = reduced.shape[0]
    grown = np.empty((k + 1, k + 1), dtype=complex)
    grown[:k, :k] = reduced
    grown[:k, k] = (mv.conj() @ V).conj()
    grown[k, :k] = v.conj() @ MV
    grown[k, k] = np.vdot(v, mv)
    return grown
