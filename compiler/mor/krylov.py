"""Block Krylov bases of ``(sigma E - A)^-1 E`` from ``(sigma E - A)^-1 B``, orthonormal, with deflation."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from .pencil import ShiftedPencil

__all__ = ["KrylovBasis", "BlockArnoldi", "arnoldi", "merge", "real_parts", "DEFLATION"]

#: a new direction shorter than this fraction of the vector it came from is dependent and dropped
DEFLATION = 1e-12


@dataclass(frozen=True, eq=False)
class KrylovBasis:
    """An orthonormal basis of the block Krylov space K(T, X0), T = (sigma E - A)^-1 E, X0 = (sigma E - A)^-1 B.

    Attributes
    ----------
    V : (N, k) orthonormal columns, in the order they were found (each prefix
        of ``m`` j columns spans the first j block moments, less deflated directions)
    R : (k, m) X0 = V R
    H : (k, applied) T V[:, :applied] = V H  (block Arnoldi, banded upper Hessenberg)
    exhausted : True when the space is invariant under T: it holds the solution
        ``(s E - A)^-1 B`` for every s, and a projection on it is exact
    sigma : the shift [rad/s]; V, R and H are complex for a complex one
    """

    V: np.ndarray
    R: np.ndarray
    H: np.ndarray
    exhausted: bool
    sigma: complex

    @property
    def size(self) -> int:
        return self.V.shape[1]

    @property
    def applied(self) -> int:
        """How many columns T has been applied to."""
        return self.H.shape[1]


def _orthogonalize(w: np.ndarray, V: np.ndarray, *, deflation: float) -> tuple[np.ndarray, float, bool]:
    """Classical Gram-Schmidt, twice (CGS2): coefficients, the new direction's norm, and whether it is kept."""
    start = np.linalg.norm(w)
    adjoint = V.T.conj() if np.iscomplexobj(V) else V.T
    if V.shape[1]:
        coefficients = adjoint @ w
        w -= V @ coefficients
        again = adjoint @ w
        w -= V @ again
        coefficients += again
    else:
        coefficients = np.zeros(0, dtype=w.dtype)
    norm = float(np.linalg.norm(w))
    return coefficients, norm, norm > deflation * start and norm > 0


class BlockArnoldi:
    """The block Arnoldi process on T = (sigma E - A)^-1 E from X0 = (sigma E - A)^-1 B, column by column.

    Ruhe's variant: once the start block is in, column j feeds ``T v_j`` to
    the basis, so any prefix of the basis is a block Krylov space of its own.
    Dependent directions are deflated (``DEFLATION``), and the process stops
    when the space is invariant. ``extend`` resumes where it stopped.
    """

    def __init__(self, pencil: ShiftedPencil, E: sp.csc_array, B: np.ndarray, *, deflation: float = DEFLATION):
        self.pencil, self.E, self.deflation = pencil, E, deflation
        N, m = B.shape
        self._start = pencil.solve(np.asarray(B, dtype=float))
        self._dtype = self._start.dtype  # complex for a complex shift
        self._V = np.zeros((N, 0), dtype=self._dtype, order="F")
        self._R = np.zeros((0, m), dtype=self._dtype)
        self._H = np.zeros((0, 0), dtype=self._dtype)
        self.size = 0
        self.applied = 0
        self._started = 0

    def _grow(self, columns: int) -> None:
        N, m = self._V.shape[0], self._R.shape[1]
        V = np.zeros((N, columns), dtype=self._dtype, order="F")
        V[:, : self.size] = self._V[:, : self.size]
        R = np.zeros((columns, m), dtype=self._dtype)
        R[: self._R.shape[0]] = self._R
        H = np.zeros((columns, columns), dtype=self._dtype)
        H[: self._H.shape[0], : self._H.shape[1]] = self._H
        self._V, self._R, self._H = V, R, H

    def _add(self, w: np.ndarray) -> tuple[np.ndarray, float, bool]:
        k = self.size
        coefficients, norm, kept = _orthogonalize(w, self._V[:, :k], deflation=self.deflation)
        if kept:
            self._V[:, k] = w / norm
            self.size += 1
        return coefficients, norm, kept

    @property
    def exhausted(self) -> bool:
        """True when every basis vector has been multiplied by T and nothing new came."""
        return self._started == self._start.shape[1] and self.applied == self.size

    def extend(self, columns: int) -> BlockArnoldi:
        """Grow the basis to ``columns`` vectors (fewer if the space is exhausted first)."""
        columns = min(columns, self._V.shape[0])
        if columns > self._V.shape[1]:
            self._grow(columns)
        while self._started < self._start.shape[1] and self.size < columns:
            j = self._started
            coefficients, norm, kept = self._add(np.array(self._start[:, j]))
            self._R[: coefficients.size, j] = coefficients
            if kept:
                self._R[self.size - 1, j] = norm
            self._started += 1
        while self._started == self._start.shape[1] and self.applied < self.size < columns:
            j = self.applied
            coefficients, norm, kept = self._add(self.pencil.solve(self.E @ self._V[:, j]))
            self._H[: coefficients.size, j] = coefficients
            if kept:
                self._H[self.size - 1, j] = norm
            self.applied += 1
        return self

    def basis(self) -> KrylovBasis:
        k, a = self.size, self.applied
        return KrylovBasis(self._V[:, :k], self._R[:k], self._H[:k, :a], self.exhausted, complex(self.pencil.sigma))


def arnoldi(
    pencil: ShiftedPencil, E: sp.csc_array, B: np.ndarray, columns: int, *, deflation: float = DEFLATION
) -> KrylovBasis:
    """Up to ``columns`` orthonormal columns of K((sigma E - A)^-1 E, (sigma E - A)^-1 B), one sparse solve each."""
    return BlockArnoldi(pencil, E, B, deflation=deflation).extend(columns).basis()


def real_parts(basis: KrylovBasis) -> np.ndarray:
    """The columns Re v_1, Im v_1, Re v_2, ... of a complex basis (its real span, for a real projection)."""
    if not np.iscomplexobj(basis.V):
        return basis.V
    parts = np.empty((basis.V.shape[0], 2 * basis.size), order="F")
    parts[:, 0::2], parts[:, 1::2] = basis.V.real, basis.V.imag
    return parts


def merge(bases: Sequence[KrylovBasis], block: int, *, deflation: float = DEFLATION) -> np.ndarray:
    """One real orthonormal basis of the union of several, taking ``block`` directions from each in turn.

    Every prefix then holds about as many moments at each expansion point (the
    multipoint rational Krylov space of PRIMA over a band). A complex basis
    gives its real and imaginary parts, so that the projection stays real and
    matches the moments at the point and at its conjugate.
    """
    columns = [real_parts(b) for b in bases]
    if len(columns) == 1 and not np.iscomplexobj(bases[0].V):
        return columns[0]
    N = columns[0].shape[0]
    merged = np.zeros((N, min(sum(c.shape[1] for c in columns), N)), order="F")
    k = 0
    steps = [block * (2 if np.iscomplexobj(b.V) else 1) for b in bases]
    for turn in range(max(-(-c.shape[1] // step) for c, step in zip(columns, steps))):
        for candidates, step in zip(columns, steps):
            for j in range(turn * step, min((turn + 1) * step, candidates.shape[1])):
                if k == merged.shape[1]:
                    return merged
                w = np.array(candidates[:, j])
                _, norm, kept = _orthogonalize(w, merged[:, :k], deflation=deflation)
                if kept:
                    merged[:, k] = w / norm
                    k += 1
    return merged[:, :k]
