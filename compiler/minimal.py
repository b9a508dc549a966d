"""Controllable and observable subspaces (orthogonal staircase) and minimal realizations.

The controllable subspace is grown block by block from range(B) with
orthonormal bases (Varga's staircase), never from the powers A^k B of the
controllability matrix, whose columns lose rank information in floating
point. Observability is the dual.

References
----------
A. Varga, "Computation of irreducible generalized state-space
realizations", Kybernetika 26(2), 1990. P. Van Dooren, "The generalized
eigenstructure problem in linear system theory", IEEE TAC 26(1), 1981.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as la

__all__ = ["controllable_basis", "observable_basis", "minimal_realization", "balance"]


def _range_basis(M: np.ndarray, threshold: float) -> np.ndarray:
    if M.size == 0:
        return np.zeros((M.shape[0], 0))
    U, s, _ = la.svd(M, full_matrices=False)
    return U[:, : int(np.count_nonzero(s > threshold))]


def controllable_basis(A: np.ndarray, B: np.ndarray, *, rtol: float = 1e-10) -> np.ndarray:
    """An orthonormal basis (n, r) of the controllable subspace of (A, B).

    A direction counts when it is above ``rtol`` times the scale of A and B.
    """
    n = A.shape[0]
    scale_b = np.linalg.norm(B) if B.size else 0.0
    scale_a = np.linalg.norm(A) if A.size else 0.0
    if n == 0 or scale_b == 0:
        return np.zeros((n, 0))
    basis = _range_basis(B, rtol * scale_b)
    block = basis
    while block.shape[1] and basis.shape[1] < n:
        W = A @ block
        for _ in range(2):
            W = W - basis @ (basis.T @ W)
        block = _range_basis(W, rtol * max(scale_a, scale_b))
        basis = np.hstack([basis, block])
    return basis


def observable_basis(A: np.ndarray, C: np.ndarray, *, rtol: float = 1e-10) -> np.ndarray:
    """An orthonormal basis (n, r) of the orthogonal complement of the unobservable subspace."""
    return controllable_basis(A.T, C.T, rtol=rtol)


def balance(A: np.ndarray, B: np.ndarray, C: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A diagonal similarity (powers of two) that balances A, applied to (A, B, C)."""
    if A.shape[0] == 0:
        return A, B, C
    Ab, (scale, _) = la.matrix_balance(A, permute=False, separate=True)
    return Ab, B / scale[:, None], C * scale[None, :]


def minimal_realization(A, B, C, *, rtol: float = 1e-10):
    """(A, B, C) restricted to its controllable and observable part.

    Returns ``(Am, Bm, Cm)``; the transfer function C (sI - A)^-1 B is unchanged.
    """
    A, B, C = balance(np.asarray(A, float), np.asarray(B, float), np.asarray(C, float))
    Qc = controllable_basis(A, B, rtol=rtol)
    A, B, C = Qc.T @ A @ Qc, Qc.T @ B, C @ Qc
    Qo = observable_basis(A, C, rtol=rtol)
    return Qo.T @ A @ Qo, Qo.T @ B, C @ Qo
