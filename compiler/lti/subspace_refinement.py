"""Newton refinement of a computed controllable subspace: the accuracy a weak staircase block lost, won back.

A staircase block kept with a small singular value sigma divides the
rounding of its step by sigma, so the computed basis Q of the controllable
subspace of (A, B) can be off by eps ||A|| / sigma in angle, far more than
the backward error eps ||A|| of the data. The exact subspace is the one
that is A-invariant and contains range(B). In the coordinates [Q, P]
(P an orthonormal complement),

    [Q P]^T A [Q P] = [[A11, A12], [E, A22]],   [Q P]^T B = [B1; B2],

the subspace spanned by Q + P X is invariant and holds B to first order
when X solves

    A22 X - X A11 = -E,   X B1 = B2.

Both equations together have a unique least-squares solution whenever
(A11, B1) is controllable: a homogeneous solution would satisfy
X A11^k B1 = A22^k X B1 = 0 for every k, so X = 0; this holds even when A11
and A22 share eigenvalues (a hidden mode equal to a kept one), where the
Sylvester equation alone is singular. The second equation is weighted by
||A|| / ||B|| so both are in the units of A and the solution does not
depend on B's units. A Newton step squares the error, so one or two steps
bring the residual to the rounding of A.

References
----------
G. W. Stewart, "Error and perturbation bounds for subspaces associated with
certain eigenvalue problems", SIAM Review 15(4), 1973. J. J. Dongarra,
C. B. Moler and J. H. Wilkinson, "Improving the accuracy of computed
eigenvalues and eigenvectors", SIAM J. Numer. Anal. 20(1), 1983.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as la

__all__ = ["refined_basis"]


def _complement(Q: np.ndarray) -> np.ndarray:
    """An orthonormal basis of the orthogonal complement of span(Q)."""
    return la.qr(Q, mode="full")[0][:, Q.shape[1] :]


def _residual(A: np.ndarray, B: np.ndarray, Q: np.ndarray, P: np.ndarray, weight: float) -> float:
    return float(np.hypot(np.linalg.norm(P.T @ A @ Q), weight * np.linalg.norm(P.T @ B)))


def _newton_step(A: np.ndarray, B: np.ndarray, Q: np.ndarray, P: np.ndarray, weight: float) -> np.ndarray:
    """The basis of span(Q + P X), X the least-squares solution of the linearized conditions above."""
    r, k = Q.shape[1], P.shape[1]
    A11, E, A22 = Q.T @ A @ Q, P.T @ A @ Q, P.T @ A @ P
    B1, B2 = Q.T @ B, P.T @ B
    # column-major vec: vec(A22 X - X A11) = (I kron A22 - A11^T kron I) vec X, vec(X B1) = (B1^T kron I) vec X
    system = np.vstack([np.kron(np.eye(r), A22) - np.kron(A11.T, np.eye(k)), weight * np.kron(B1.T, np.eye(k))])
    rhs = np.concatenate([-E.ravel(order="F"), weight * B2.ravel(order="F")])
    X = np.linalg.lstsq(system, rhs, rcond=None)[0].reshape((k, r), order="F")
    return la.qr(Q + P @ X, mode="economic")[0]


def refined_basis(A: np.ndarray, B: np.ndarray, Q: np.ndarray, *, steps: int = 2, max_unknowns: int = 1024):
    """An orthonormal basis of the subspace Q approximates, made invariant and holding B to rounding.

    Parameters
    ----------
    A, B : the model's (n, n) and (n, m) matrices (balanced)
    Q : (n, r) orthonormal basis of the computed controllable subspace
    steps : at most this many Newton steps (each is kept only when it lowers the residual)
    max_unknowns : refinement is skipped when (n - r) r exceeds it (the least-squares
        system is dense, of (n - r) r unknowns)

    Returns
    -------
    The refined (n, r) basis, or Q itself when refinement is not possible or does not help.
    """
    n, r = Q.shape
    size_a, size_b = float(np.linalg.norm(A)), float(np.linalg.norm(B))
    if r in (0, n) or (n - r) * r > max_unknowns or size_a == 0 or size_b == 0:
        return Q
    if not (np.all(np.isfinite(A)) and np.all(np.isfinite(B))):
        return Q
    weight = size_a / size_b
    best, P = Q, _complement(Q)
    best_residual = _residual(A, B, best, P, weight)
    for _ in range(steps):
        try:
            candidate = _newton_step(A, B, best, P, weight)
        except (np.linalg.LinAlgError, ValueError):
            break
        P_candidate = _complement(candidate)
        residual = _residual(A, B, candidate, P_candidate, weight)
        if not residual < best_residual:
            break
        best, P, best_residual = candidate, P_candidate, residual
    return best
