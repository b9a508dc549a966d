"""Controllable and observable subspaces (orthogonal staircase) and minimal realizations.

The controllable subspace is grown block by block from range(B) with
orthonormal bases (Varga's staircase), never from the powers A^k B of the
controllability matrix, whose columns lose rank information in floating
point. Observability is the dual.

Rank decisions: the first block keeps the directions of B whose singular
values exceed ``rtol * ||B||_F``; each later block keeps the directions of
A Q_k (orthogonalized against the basis so far) whose singular values exceed
``rtol * max(||A||_F, ||B||_F)``. ``Staircase`` records both thresholds and
the margin (smallest kept and largest dropped singular value), so a report
can say how clear each decision was.

References
----------
A. Varga, "Computation of irreducible generalized state-space
realizations", Kybernetika 26(2), 1990. P. Van Dooren, "The generalized
eigenstructure problem in linear system theory", IEEE TAC 26(1), 1981.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la

__all__ = [
    "Staircase",
    "staircase",
    "controllable_basis",
    "observable_basis",
    "minimal_realization",
    "minimal_projection",
    "balance",
]


@dataclass(frozen=True, eq=False)
class Staircase:
    """The orthogonal staircase of (A, B): an orthonormal basis of the controllable subspace.

    Attributes
    ----------
    basis : (n, r) orthonormal columns, block after block
    blocks : the size of each block (they sum to r)
    input_tolerance : the absolute threshold for the directions of B, ``rtol * ||B||_F``
    tolerance : the absolute threshold for the later blocks, ``rtol * max(||A||_F, ||B||_F)``
    smallest_kept : the smallest singular value that was kept (inf when none was)
    largest_dropped : the largest singular value that was dropped (0 when none was)
    """

    basis: np.ndarray
    blocks: tuple[int, ...]
    input_tolerance: float
    tolerance: float
    smallest_kept: float
    largest_dropped: float

    @property
    def rank(self) -> int:
        return self.basis.shape[1]


def _split(M: np.ndarray, threshold: float) -> tuple[np.ndarray, np.ndarray]:
    """(range basis, singular values) of M, keeping singular values above ``threshold``."""
    if M.size == 0:
        return np.zeros((M.shape[0], 0)), np.zeros(0)
    U, s, _ = la.svd(M, full_matrices=False)
    return U[:, : int(np.count_nonzero(s > threshold))], s


def staircase(
    A: np.ndarray, B: np.ndarray, *, rtol: float = 1e-10, scale: tuple[float, float] | None = None
) -> Staircase:
    """The controllable staircase of (A, B) with its rank decisions (see the module docstring).

    ``scale`` = (||A||, ||B||) of the model that (A, B) was projected from:
    the thresholds then use the larger of those and the norms of (A, B), so
    a direction that is rounding noise of the original model stays noise.
    """
    A, B = np.asarray(A, float), np.asarray(B, float)
    n = A.shape[0]
    scale_b = float(np.linalg.norm(B)) if B.size else 0.0
    scale_a = float(np.linalg.norm(A)) if A.size else 0.0
    if scale is not None and scale_b > 0:
        scale_a, scale_b = max(scale_a, scale[0]), max(scale_b, scale[1])
    first, later = rtol * scale_b, rtol * max(scale_a, scale_b)
    if n == 0 or scale_b == 0:
        return Staircase(np.zeros((n, 0)), (), first, later, np.inf, 0.0)
    kept, dropped = [], []

    def record(values: np.ndarray, threshold: float) -> None:
        kept.extend(values[values > threshold])
        dropped.extend(values[values <= threshold])

    block, values = _split(B, first)
    record(values, first)
    space = np.empty((n, n))  # the basis grows in place, block after block
    r = block.shape[1]
    space[:, :r] = block
    blocks = [r]
    while block.shape[1] and r < n:
        W = A @ block
        basis = space[:, :r]
        for _ in range(2):
            W = W - basis @ (basis.T @ W)
        block, values = _split(W, later)
        record(values, later)
        if block.shape[1]:
            space[:, r : r + block.shape[1]] = block
            r += block.shape[1]
            blocks.append(block.shape[1])
    basis = space[:, :r].copy()
    return Staircase(
        basis,
        tuple(b for b in blocks if b),
        first,
        later,
        float(min(kept)) if kept else np.inf,
        float(max(dropped)) if dropped else 0.0,
    )


def controllable_basis(A: np.ndarray, B: np.ndarray, *, rtol: float = 1e-10) -> np.ndarray:
    """An orthonormal basis (n, r) of the controllable subspace of (A, B).

    A direction counts when it is above ``rtol`` times the scale of A and B.
    """
    return staircase(A, B, rtol=rtol).basis


def observable_basis(A: np.ndarray, C: np.ndarray, *, rtol: float = 1e-10) -> np.ndarray:
    """An orthonormal basis (n, r) of the orthogonal complement of the unobservable subspace."""
    return controllable_basis(A.T, C.T, rtol=rtol)


def balance(A: np.ndarray, B: np.ndarray, C: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A diagonal similarity (powers of two) that balances [[A, B], [C, 0]], applied to (A, B, C)."""
    Ab, B, C, _ = _balance(A, B, C)
    return Ab, B, C


def _balance(A, B, C):
    """(S^-1 A S, S^-1 B, C S, diag S) with S a diagonal of powers of two.

    S balances A together with B and C: a model whose entries span decades (a
    chain of transconductance stages: 1e7 in A, 1e32 in B and C) then has each
    state's row and column of one size, so rank decisions are made at each
    state's own scale. Powers of two change no digit, and H(s) stays as it is.
    """
    n = A.shape[0]
    if n == 0:
        return A, B, C, np.ones(0)
    size = n + max(B.shape[1], C.shape[0])  # square: [[A, B], [C, 0]] padded with zeros
    augmented = np.zeros((size, size))
    augmented[:n, :n], augmented[:n, n : n + B.shape[1]], augmented[n : n + C.shape[0], :n] = A, B, C
    if not np.all(np.isfinite(augmented)):
        augmented = A
    _, (scale, _) = la.matrix_balance(augmented, permute=False, separate=True)
    scale = scale[:n]
    return A * (1.0 / scale)[:, None] * scale[None, :], B / scale[:, None], C * scale[None, :], scale


def _minimal(A, B, C, rtol):
    A, B, C = np.asarray(A, float), np.asarray(B, float), np.asarray(C, float)
    Ab, Bb, Cb, scale = _balance(A, B, C)
    Qc = controllable_basis(Ab, Bb, rtol=rtol)
    A1, B1, C1 = Qc.T @ Ab @ Qc, Qc.T @ Bb, Cb @ Qc
    norms = (float(np.linalg.norm(Ab)) if Ab.size else 0.0, float(np.linalg.norm(Cb)) if Cb.size else 0.0)
    Qo = staircase(A1.T, C1.T, rtol=rtol, scale=norms).basis  # C's noise in the controllable part stays noise
    Q = Qc @ Qo
    V, W = scale[:, None] * Q, Q / scale[:, None]
    return Qo.T @ A1 @ Qo, Qo.T @ B1, C1 @ Qo, V, W


def minimal_realization(A, B, C, *, rtol: float = 1e-10):
    """(A, B, C) restricted to its controllable and observable part.

    Returns ``(Am, Bm, Cm)``; the transfer function C (sI - A)^-1 B is unchanged.
    """
    Am, Bm, Cm, _, _ = _minimal(A, B, C, rtol)
    return Am, Bm, Cm


def minimal_projection(A, B, C, *, rtol: float = 1e-10):
    """The minimal realization with the maps to and from the original states.

    Returns ``(Am, Bm, Cm, V, W)`` with ``W.T @ V = I``: the minimal state is
    ``q = W.T @ x``, and ``Am = W.T A V``, ``Bm = W.T B``, ``Cm = C V``
    (V and W are orthonormal up to the diagonal balancing of A).
    """
    return _minimal(A, B, C, rtol)
