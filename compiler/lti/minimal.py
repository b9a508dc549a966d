"""Controllable and observable subspaces (orthogonal staircase) and minimal realizations.

The controllable subspace is grown block by block from range(B) with
orthonormal bases (Varga's staircase), never from the powers A^k B of the
controllability matrix, whose columns lose rank information in floating
point. Observability is the dual.

Rank decisions are made on the model balanced by a diagonal similarity of
powers of two (``balance``), each block at its own scale: the first block
keeps the directions of B whose singular values exceed ``rtol * ||B||_F``;
each later block keeps the directions of A Q_k (Q_k orthonormal,
orthogonalized against the basis so far) whose singular values exceed
``rtol * ||A||_F``, the size A Q_k has whatever B's units are. So scaling
states, inputs or outputs by any factor changes no decision. ``Staircase``
records both thresholds and the margin (smallest kept and largest dropped
singular value), so a report can say how clear each decision was.

A small kept singular value sigma divides the rounding of its block by
sigma, and the blocks after it carry that error into directions the input
does not reach: a mode hidden exactly can then look weakly reachable. When
a kept value is below ``sqrt(rtol)`` of its scale, the minimal realization
checks the hidden modes directly: the eigenvalues of the kept part whose
eigenvectors the input (or output) does not move are ordered to the end of
a real Schur form, and dropped when B (or C) is zero on their invariant
subspace to ``rtol`` (`_without_hidden_modes`), and the basis kept is
refined by Newton steps (``netc.compiler.lti.subspace_refinement``) so the
weak block's rounding does not reach the next decision.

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

from .balancing import balance_scale
from .hidden_modes import drops_only_hidden_modes, matches
from .subspace_refinement import refined_basis

__all__ = [
    "Staircase",
    "staircase",
    "reachable",
    "controllable_basis",
    "observable_basis",
    "minimal_realization",
    "minimal_projection",
    "checked_projection",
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
    tolerance : the absolute threshold for the later blocks, ``rtol * ||A||_F``
    smallest_kept : the smallest singular value that was kept (inf when none was)
    largest_dropped : the largest singular value that was dropped (0 when none was)
    weakest : the smallest kept singular value relative to its block's scale
        (``||B||_F`` for the first block, ``||A||_F`` after it); 1 when none was kept
    """

    basis: np.ndarray
    blocks: tuple[int, ...]
    input_tolerance: float
    tolerance: float
    smallest_kept: float
    largest_dropped: float
    weakest: float = 1.0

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
    first, later = rtol * scale_b, rtol * scale_a
    if n == 0 or scale_b == 0:
        return Staircase(np.zeros((n, 0)), (), first, later, np.inf, 0.0)
    kept, dropped, relative = [], [], [1.0]

    def record(values: np.ndarray, threshold: float, size: float) -> None:
        kept.extend(values[values > threshold])
        dropped.extend(values[values <= threshold])
        relative.extend(values[values > threshold] / size)

    block, values = _split(B, first)
    record(values, first, scale_b)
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
        record(values, later, scale_a)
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
        float(min(relative)),
    )


def controllable_basis(A: np.ndarray, B: np.ndarray, *, rtol: float = 1e-10) -> np.ndarray:
    """An orthonormal basis (n, r) of the controllable subspace of (A, B).

    A direction counts when it is above ``rtol`` times its own block's scale
    (``||B||`` for the first, ``||A||`` after it), hidden modes checked (``reachable``).
    """
    return reachable(A, B, rtol=rtol)[1]


def observable_basis(A: np.ndarray, C: np.ndarray, *, rtol: float = 1e-10) -> np.ndarray:
    """An orthonormal basis (n, r) of the orthogonal complement of the unobservable subspace."""
    return controllable_basis(A.T, C.T, rtol=rtol)


def balance(A: np.ndarray, B: np.ndarray, C: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A diagonal similarity (powers of two) that balances [[A, B], [C, 0]], applied to (A, B, C)."""
    Ab, B, C, _ = _balance(A, B, C)
    return Ab, B, C


def _balance(A, B, C):
    """(S^-1 A S, S^-1 B, C S, diag S) with S a diagonal of powers of two (`netc.compiler.lti.balancing`).

    S balances A together with B and C: a model whose entries span decades (a
    chain of transconductance stages: 1e7 in A, 1e32 in B and C) then has each
    state's row and column of one size, so rank decisions are made at each
    state's own scale. S moves with any diagonal scaling of the states, and
    the units of the inputs and the outputs (a factor on a column of B or a
    row of C) do not change it, so no decision made after it depends on
    either. Powers of two change no digit, and H(s) stays as it is.
    """
    scale = balance_scale(A, B, C)
    return A * (1.0 / scale)[:, None] * scale[None, :], B / scale[:, None], C * scale[None, :], scale


def _without_hidden_modes(A: np.ndarray, B: np.ndarray, rtol: float) -> np.ndarray | None:
    """An orthonormal basis of the invariant subspace of A without the modes B does not reach, or None.

    The candidates are the eigenvalues whose left eigenvector w has
    |w^H B| <= rtol |w| ||B||; a real Schur form ordered with the others
    first gives A = [[T11, T12], [0, T22]], and the candidates go when the
    trailing rows of B are zero to ``rtol * ||B||``, checked on the Schur
    vectors themselves (an eigenvector of a cluster may be inexact, the
    invariant subspace is not). None when nothing is hidden or the check fails.
    """
    n, size = A.shape[0], float(np.linalg.norm(B))
    if n == 0 or size == 0 or not np.all(np.isfinite(A)):
        return None
    values, left = la.eig(A, left=True, right=False)
    reach = np.linalg.norm(left.conj().T @ B, axis=1) / np.maximum(np.linalg.norm(left, axis=0), 1e-300)
    hidden = values[reach <= rtol * size]
    if hidden.size == 0 or hidden.size == n:
        return None
    near = 1e-8 * max(float(np.abs(values).max()), 1e-300)
    try:
        _, Z, kept = la.schur(
            A, output="real", sort=lambda re, im: bool(np.min(np.abs(hidden - complex(re, im))) > near)
        )
    except (la.LinAlgError, ValueError):
        return None
    if kept != n - hidden.size or np.linalg.norm(Z[:, kept:].T @ B) > rtol * size:
        return None
    return Z[:, :kept]


def reachable(
    A: np.ndarray, B: np.ndarray, *, rtol: float = 1e-10, scale: tuple[float, float] | None = None
) -> tuple[Staircase, np.ndarray]:
    """The staircase of (A, B) and an orthonormal basis of the controllable subspace.

    The basis is the staircase's, and when one of its decisions was close (a
    kept value below ``sqrt(rtol)`` of its scale) without the modes that B
    does not reach (`_without_hidden_modes`, see the module docstring), then
    refined to the rounding of A (``refined_basis``): the weak block's error
    would otherwise reach the next decision (the observable part of the
    controllable part) as a direction that is not there.
    """
    stair = staircase(A, B, rtol=rtol, scale=scale)
    Q = stair.basis
    if stair.weakest < np.sqrt(rtol) and Q.shape[1] > 0:
        inner = _without_hidden_modes(Q.T @ A @ Q, Q.T @ B, rtol)
        if inner is not None:
            Q = Q @ inner
        Q = refined_basis(A, B, Q)
    return stair, Q


def _minimal(A, B, C, rtol, *, balanced=False):
    A, B, C = np.asarray(A, float), np.asarray(B, float), np.asarray(C, float)
    if balanced:
        Ab, Bb, Cb, scale = A, B, C, np.ones(A.shape[0])
    else:
        Ab, Bb, Cb, scale = _balance(A, B, C)
    _, Qc = reachable(Ab, Bb, rtol=rtol)
    A1, B1, C1 = Qc.T @ Ab @ Qc, Qc.T @ Bb, Cb @ Qc
    norms = (float(np.linalg.norm(Ab)) if Ab.size else 0.0, float(np.linalg.norm(Cb)) if Cb.size else 0.0)
    _, Qo = reachable(A1.T, C1.T, rtol=rtol, scale=norms)  # C's noise in the controllable part stays noise
    Q = Qc @ Qo
    V, W = scale[:, None] * Q, Q / scale[:, None]
    return Qo.T @ A1 @ Qo, Qo.T @ B1, C1 @ Qo, V, W


def minimal_realization(A, B, C, *, rtol: float = 1e-10, balanced: bool = False):
    """(A, B, C) restricted to its controllable and observable part.

    Returns ``(Am, Bm, Cm)``; the transfer function C (sI - A)^-1 B is unchanged.
    ``balanced=True`` says (A, B, C) is already ``balance``'s output, which is
    then not balanced again.
    """
    Am, Bm, Cm, _, _ = _minimal(A, B, C, rtol, balanced=balanced)
    return Am, Bm, Cm


def minimal_projection(A, B, C, *, rtol: float = 1e-10):
    """The minimal realization with the maps to and from the original states.

    Returns ``(Am, Bm, Cm, V, W)`` with ``W.T @ V = I``: the minimal state is
    ``q = W.T @ x``, and ``Am = W.T A V``, ``Bm = W.T B``, ``Cm = C V``
    (V and W are orthonormal up to the diagonal balancing of A).
    """
    return _minimal(A, B, C, rtol)


def checked_projection(A, B, C, D, *, rtol: float = 1e-10):
    """`minimal_projection` whose dropped modes are checked to be hidden, its tolerance tightened until they are.

    On a model whose time constants span decades a truly coupled slow mode
    can fall below ``rtol`` of ||A|| (`netc.compiler.lti.hidden_modes`); the
    staircase is then run again at 1e-13 and 1e-16. Returns None when the
    model is minimal, or when a dropped mode still acts at 1e-16 (no
    reduction can be trusted then, and the model stays whole).
    """
    n, whole, balanced = A.shape[0], None, None
    for tolerance in dict.fromkeys((rtol, min(rtol, 1e-13), 1e-16)):
        projection = minimal_projection(A, B, C, rtol=tolerance)
        Am = projection[0]
        if Am.shape[0] == n:
            return None
        if whole is None:  # computed once a reduction is found: a minimal model costs only its staircases
            whole = la.eigvals(A)
            balanced = _balance(A, B, C)[:3]  # the same H, its solves accurate where A's entries span decades
        match = matches(la.eigvals(Am) if Am.size else np.zeros(0, complex), whole)
        removed = np.delete(whole, match[match >= 0])
        if drops_only_hidden_modes(*balanced, [D], *projection[:3], removed, 1e-9, source=(A, B, C)):
            return projection
    return None
