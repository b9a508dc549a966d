"""First-order sensitivities of a pencil's eigenvalues, of transmission zeros and of the DC gain.

For a regular pencil (A, E) with a simple finite eigenvalue lambda, right
eigenvector v (A v = lambda E v) and left eigenvector w (w^H A = lambda w^H E),
a perturbation dA, dE moves lambda by

    d lambda = w^H (dA - lambda dE) v / (w^H E v).

The poles of a descriptor model E x' = A x + B u are the finite
eigenvalues of (A, E); the transmission zeros of one input-output pair
(y = C x + F x' + D u) are the finite eigenvalues of the Rosenbrock pencil

    ( [A  B]     [E  0] )
    ( [-C -D] ,  [F  0] ),

so the same formula gives the zeros' sensitivities with the derivatives of
the bordered matrices. The DC gain H(0) = D - C A^-1 B moves by
dD + (dC - lambda^T dA) x - lambda^T dB, with A x = -B and A^T lambda = C^T.

References
----------
J. H. Wilkinson, The Algebraic Eigenvalue Problem, Oxford, 1965 (ch. 2);
A. Emami-Naeini and P. Van Dooren, "Computation of zeros of linear
multivariable systems", Automatica 18(4), 1982.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import scipy.linalg as la

__all__ = ["eigen_triplets", "eigenvalue_derivative", "rosenbrock", "matched", "dc_gain_derivative"]


def eigen_triplets(A: np.ndarray, E: np.ndarray):
    """The eigenvalues of (A, E) with their left and right eigenvectors: (values, W, V), columns paired.

    Infinite eigenvalues (beta = 0 in scipy's homogeneous form) are left
    out; those that rounding made finite are huge, and `matched` never pairs
    them with a model's pole or zero.
    """
    if A.shape[0] == 0:
        return np.zeros(0, dtype=complex), np.zeros((0, 0)), np.zeros((0, 0))
    (alpha, beta), W, V = la.eig(A, E, left=True, right=True, homogeneous_eigvals=True)
    finite = np.abs(beta) > 0
    values = alpha[finite] / beta[finite]
    return values, W[:, finite], V[:, finite]


def eigenvalue_derivative(value: complex, w: np.ndarray, v: np.ndarray, E: np.ndarray, dA: np.ndarray, dE: np.ndarray):
    """d(value) for the perturbation (dA, dE) of a pencil (A, E) with eigen-triplet (value, w, v)."""
    scale = np.conj(w) @ E @ v
    return complex(np.conj(w) @ (dA - value * dE) @ v / scale)


def rosenbrock(A, B, C, D, E, F, input: int, output: int) -> tuple[np.ndarray, np.ndarray]:
    """The Rosenbrock pencil (Az, Ez) of one input column and one output row; its finite eigenvalues are the zeros."""
    n = A.shape[0]
    Az = np.block([[A, B[:, [input]]], [-C[[output], :], -D[[output]][:, [input]]]])
    Ez = np.block([[E, np.zeros((n, 1))], [F[[output], :], np.zeros((1, 1))]])
    return Az, Ez


def matched(targets: Sequence[complex], values: np.ndarray, *, tolerance: float = 1e-5) -> list[int | None]:
    """For each target, the index of the nearest of ``values`` (each used once), None when none is within
    ``tolerance`` (relative, and absolute below 1)."""
    free = list(range(len(values)))
    found = []
    for target in targets:
        if not free:
            found.append(None)
            continue
        distances = [abs(values[k] - target) for k in free]
        best = int(np.argmin(distances))
        near = distances[best] <= tolerance * max(abs(target), 1.0)
        found.append(free.pop(best) if near else None)
    return found


def dc_gain_derivative(A, B, C, D, dA, dB, dC, dD, input: int, output: int) -> float | None:
    """d H(0) of the pair (input, output) of E x' = A x + B u, y = C x + D u (+ F x'); None when A is singular."""
    try:
        lu = la.lu_factor(A, check_finite=False)
    except (ValueError, la.LinAlgError):
        return None
    if np.min(np.abs(np.diag(lu[0])), initial=np.inf) <= 1e-13 * max(np.abs(A).max(initial=0.0), 1.0):
        return None
    x = -la.lu_solve(lu, B[:, input])
    adjoint = la.lu_solve(lu, C[output], trans=1)
    return float(dD[output, input] + dC[output] @ x - adjoint @ (dA @ x) - adjoint @ dB[:, input])
