"""A small descriptor model ``Er z' = Ar z + Br u, y = Cr z + Fr z' + D u`` as a state-space model."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["DenseStateSpace", "to_state_space", "NotStateSpace", "ALGEBRAIC"]

#: eigenvalues of Er below this fraction of the largest are algebraic directions (no dynamics)
ALGEBRAIC = 1e-12
#: derivative outputs smaller than this (relative) on the algebraic directions are their roundoff: sqrt(ALGEBRAIC) x 10
_NO_ENERGY = 1e-5


class NotStateSpace(ValueError):
    """The small descriptor has no state-space form: an impulsive part, or outputs of input derivatives."""


@dataclass(frozen=True, eq=False)
class DenseStateSpace:
    """x' = A x + B u, y = C x + D u (dense), with the port map of a passive form when it has one.

    ``port_C``/``port_D`` give the port outputs ``B^T z`` of the descriptor it
    came from, in the same coordinates (see ``netc.compiler.mor.passivity``).
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    port_C: np.ndarray | None = None
    port_D: np.ndarray | None = None

    @property
    def order(self) -> int:
        return self.A.shape[0]


def to_state_space(
    Er: np.ndarray, Ar: np.ndarray, Br: np.ndarray, Cr: np.ndarray, Fr: np.ndarray, D: np.ndarray
) -> DenseStateSpace:
    """The state-space form of a small descriptor model with a symmetric positive semidefinite ``Er``.

    ``Er = U diag(e) U^T`` splits the coordinates into dynamic (e > 0) and
    algebraic ones; the algebraic ones are eliminated (a Schur complement),
    and the dynamic ones are scaled to ``x = diag(e)^(1/2) U1^T z``. All of it
    is a congruence, so ``A + A^T`` keeps the sign of ``Ar + Ar^T``: the
    state-space model of a passive pencil is dissipative with storage
    ``|x|^2 / 2`` (the Schur complement of a matrix with negative semidefinite
    symmetric part has one too).

    Raises
    ------
    NotStateSpace
        When the algebraic part is singular (the model has an impulsive
        part) or an output would need the derivative of an input.
    """
    q = Er.shape[0]
    symmetric = 0.5 * (Er + Er.T)
    if q == 0:
        return DenseStateSpace(np.zeros((0, 0)), np.zeros((0, Br.shape[1])), np.zeros((Cr.shape[0], 0)), D, None, None)
    e, U = np.linalg.eigh(symmetric)
    top = max(float(e.max()), 0.0)
    dynamic = e > ALGEBRAIC * top if top > 0 else np.zeros(q, dtype=bool)
    U1, U2 = U[:, dynamic], U[:, ~dynamic]
    A11, B1, C1, F1 = U1.T @ Ar @ U1, U1.T @ Br, Cr @ U1, Fr @ U1
    port_C, port_D = Br.T @ U1, np.zeros((Br.shape[1], Br.shape[1]))
    if U2.shape[1]:
        A22 = U2.T @ Ar @ U2
        if np.linalg.cond(A22) > 1e14:
            raise NotStateSpace("the reduced pencil has an impulsive part (its algebraic block is singular)")
        # w2 = -A22^-1 (A21 w1 + B2 u): the algebraic coordinates follow the dynamic ones
        S1, Su = np.linalg.solve(A22, U2.T @ Ar @ U1), np.linalg.solve(A22, U2.T @ Br)
        A12 = U1.T @ Ar @ U2
        A11, B1 = A11 - A12 @ S1, B1 - A12 @ Su
        C2, F2, P2 = Cr @ U2, Fr @ U2, Br.T @ U2
        if np.abs(F2).max(initial=0.0) <= _NO_ENERGY * np.abs(Fr).max(initial=0.0):
            # a capacitor current F x' reads E x' (F's rows are in E's range), and E is ~0 on these directions
            F2 = np.zeros_like(F2)
        elif np.abs(F2 @ Su).max(initial=0.0) > 0:
            raise NotStateSpace("an output of the reduced model depends on the derivative of an input")
        C1, D, F1 = C1 - C2 @ S1, D - C2 @ Su, F1 - F2 @ S1
        port_C, port_D = port_C - P2 @ S1, -P2 @ Su
    # y = C1 w1 + F1 w1' + D u with diag(e) w1' = A11 w1 + B1 u; then x = diag(e)^(1/2) w1
    inverse = 1.0 / e[dynamic]
    C1, D = C1 + F1 @ (inverse[:, None] * A11), D + F1 @ (inverse[:, None] * B1)
    root = np.sqrt(inverse)
    A = root[:, None] * A11 * root[None, :]
    return DenseStateSpace(A, root[:, None] * B1, C1 * root[None, :], D, port_C * root[None, :], port_D)
