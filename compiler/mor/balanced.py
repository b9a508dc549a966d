"""Balanced truncation of a stable dense state-space model, with its a-priori error bound."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la

from .projection import DenseStateSpace

__all__ = ["BalancedTruncation", "balance", "Unstable", "BALANCED_LIMIT"]

#: models with more states than this are not balanced densely (two Lyapunov solves cost O(n^3))
BALANCED_LIMIT = 500
#: Hankel singular values below this fraction of the largest are numerically zero
_NEGLIGIBLE = 1e-14


class Unstable(ValueError):
    """Balanced truncation needs an asymptotically stable model; ``pole`` is the one that is not."""

    def __init__(self, pole: complex):
        super().__init__(f"the model has a pole at {pole:.6g} rad/s, not in the open left half-plane")
        self.pole = pole


def _factor(gramian: np.ndarray) -> np.ndarray:
    """L with L L^T = the symmetric positive semidefinite part of ``gramian`` (eigenvalues below 0 dropped)."""
    values, vectors = np.linalg.eigh(0.5 * (gramian + gramian.T))
    keep = values > 0
    return vectors[:, keep] * np.sqrt(values[keep])


@dataclass(frozen=True, eq=False)
class BalancedTruncation:
    """The square-root balancing of (A, B, C, D): Hankel singular values and the projections.

    ``model(r)`` is the truncated model of order r and ``bound(r)`` its
    guaranteed error: for every frequency, the largest singular value of
    H(jw) - Hr(jw) is at most 2 x the sum of the discarded Hankel singular
    values (counted with multiplicity, so the bound is safe even where they
    repeat). States of the truncated model are balanced coordinates: the
    reachability and observability Gramians are both diag(sigma).

    References
    ----------
    B. C. Moore, "Principal component analysis in linear systems", IEEE TAC 26(1), 1981;
    K. Glover, "All optimal Hankel-norm approximations of linear multivariable
    systems and their L-infinity error bounds", Int. J. Control 39(6), 1984;
    M. S. Tombs and I. Postlethwaite, "Truncated balanced realization of a stable
    non-minimal state-space system", Int. J. Control 46(4), 1987 (the square-root method).
    """

    system: DenseStateSpace
    hankel: np.ndarray
    left: np.ndarray
    right: np.ndarray

    @property
    def rank(self) -> int:
        """The numerical order of the model: its Hankel singular values that are not negligible."""
        top = self.hankel[0] if self.hankel.size else 0.0
        return int(np.count_nonzero(self.hankel > _NEGLIGIBLE * top)) if top > 0 else 0

    def bound(self, order: int) -> float:
        """2 x the sum of the Hankel singular values beyond ``order``."""
        return float(2.0 * self.hankel[order:].sum())

    def model(self, order: int) -> DenseStateSpace:
        """The balanced model truncated to ``order`` states (at most ``rank``)."""
        r = min(order, self.rank)
        root = 1.0 / np.sqrt(self.hankel[:r])
        W = self.left[:, :r] * root
        T = self.right[:, :r] * root
        s = self.system
        port_C = None if s.port_C is None else s.port_C @ T
        return DenseStateSpace(W.T @ s.A @ T, W.T @ s.B, s.C @ T, s.D, port_C, s.port_D)


def balance(system: DenseStateSpace) -> BalancedTruncation:
    """The balancing of a stable ``system`` by the square-root method.

    Raises
    ------
    Unstable
        When a pole is not in the open left half-plane (a pole at the origin
        or on the imaginary axis has infinite Gramians).
    """
    A, B, C = system.A, system.B, system.C
    n = A.shape[0]
    if n == 0:
        return BalancedTruncation(system, np.zeros(0), np.zeros((0, 0)), np.zeros((0, 0)))
    poles = np.linalg.eigvals(A)
    worst = poles[np.argmax(poles.real)]
    if worst.real >= -1e-12 * np.abs(poles).max():
        raise Unstable(complex(worst))
    P = la.solve_continuous_lyapunov(A, -B @ B.T)
    Q = la.solve_continuous_lyapunov(A.T, -C.T @ C)
    Lp, Lq = _factor(P), _factor(Q)
    U, hankel, Vt = np.linalg.svd(Lq.T @ Lp, full_matrices=False)
    return BalancedTruncation(system, hankel, Lq @ U, Lp @ Vt.T)
