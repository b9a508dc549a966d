"""Balanced truncation of a stable dense state-space model, with its a-priori error bound."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la

from .gramians import gramian_factors
from .projection import DenseStateSpace

__all__ = ["BalancedTruncation", "balance", "pair_scales", "Unstable", "BALANCED_LIMIT"]

#: models with more states than this are not balanced densely (two Lyapunov solves cost O(n^3))
BALANCED_LIMIT = 500
#: Hankel singular values below this fraction of the largest are numerically zero
_NEGLIGIBLE = 1e-14


class Unstable(ValueError):
    """Balanced truncation needs an asymptotically stable model; ``pole`` is the one that is not."""

    def __init__(self, pole: complex):
        super().__init__(f"the model has a pole at {pole:.6g} rad/s, not in the open left half-plane")
        self.pole = pole


@dataclass(frozen=True, eq=False)
class BalancedTruncation:
    """The square-root balancing of (A, B, C, D): Hankel singular values and the projections.

    The system balanced is the scaled one, ``diag(1/r) C`` and ``B diag(1/s)``
    (``output_scale`` r, ``input_scale`` s), so that pairs of different units
    weigh alike. ``model(k)`` is the truncated model of order k (in the
    original units) and ``bound(k)`` its guaranteed error in scaled units: for
    every frequency, the largest singular value of the scaled H(jw) - Hr(jw)
    is at most 2 x the sum of the discarded Hankel singular values (counted
    with multiplicity, so the bound is safe even where they repeat); so
    |H_ij - Hr_ij| <= r_i s_j bound(k) (``pair_bounds``). States of the
    truncated model are balanced coordinates: the reachability and
    observability Gramians of the scaled model are both diag(sigma).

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
    input_scale: np.ndarray
    output_scale: np.ndarray

    @property
    def rank(self) -> int:
        """The numerical order of the model: its Hankel singular values that are not negligible."""
        top = self.hankel[0] if self.hankel.size else 0.0
        return int(np.count_nonzero(self.hankel > _NEGLIGIBLE * top)) if top > 0 else 0

    def bound(self, order: int) -> float:
        """2 x the sum of the Hankel singular values beyond ``order`` (beyond ``rank``, where ``model`` stops)."""
        return float(2.0 * self.hankel[min(order, self.rank) :].sum())

    def pair_bounds(self, order: int) -> np.ndarray:
        """(p, m): the bound on max |H_ij(jw) - Hr_ij(jw)| of each pair, in its own units."""
        return self.bound(order) * np.outer(self.output_scale, self.input_scale)

    def model(self, order: int) -> DenseStateSpace:
        """The balanced model truncated to ``order`` states (at most ``rank``)."""
        r = min(order, self.rank)
        root = 1.0 / np.sqrt(self.hankel[:r])
        W = self.left[:, :r] * root
        T = self.right[:, :r] * root
        s = self.system
        port_C = None if s.port_C is None else s.port_C @ T
        return DenseStateSpace(W.T @ s.A @ T, W.T @ s.B, s.C @ T, s.D, port_C, s.port_D)


def pair_scales(peaks: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Output and input scales r, s with r_i s_j close to ``peaks`` (p, m): a least-squares fit of the logarithms.

    Pairs with no response (a peak below 1e-12 of the largest: roundoff) do not
    count; an output or input without any gets 1.
    """
    p, m = peaks.shape
    rows, cols = np.nonzero(peaks > 1e-12 * peaks.max(initial=0.0))
    if rows.size == 0:
        return np.ones(p), np.ones(m)
    design = np.zeros((rows.size, p + m))
    design[np.arange(rows.size), rows] = 1.0
    design[np.arange(rows.size), p + cols] = 1.0
    logs = np.linalg.lstsq(design, np.log(peaks[rows, cols]), rcond=None)[0]
    return np.exp(logs[:p]), np.exp(logs[p:])


def balance(
    system: DenseStateSpace, *, input_scale: np.ndarray | None = None, output_scale: np.ndarray | None = None
) -> BalancedTruncation:
    """The balancing of a stable ``system`` (inputs and outputs scaled as given) by the square-root method.

    The Gramians' Cholesky factors come from Hammarling's method
    (`gramians.gramian_factors`), never from the Gramians themselves: a
    factor read off a solved Gramian is accurate only to sqrt(eps) of its
    largest direction, and a direction whose eigenvalue is below eps of the
    largest comes out at or below zero, its Hankel singular value lost to the
    model and to the error bound (BUGS.md #17). They are solved
    with A balanced (LAPACK's ``gebal``, a diagonal similarity): the solver's
    roundoff is relative to the norm of A, which states in different units
    (a capacitor's volts beside an inductor's amperes) can inflate by
    decades, until the smallest Hankel singular values, and so the error
    bound, lose digits.

    Raises
    ------
    Unstable
        When a pole is not in the open left half-plane (a pole at the origin
        or on the imaginary axis has infinite Gramians).
    """
    A, B, C = system.A, system.B, system.C
    n, m, p = A.shape[0], B.shape[1], C.shape[0]
    s = np.ones(m) if input_scale is None else np.asarray(input_scale, dtype=float)
    r = np.ones(p) if output_scale is None else np.asarray(output_scale, dtype=float)
    if n == 0:
        return BalancedTruncation(system, np.zeros(0), np.zeros((0, 0)), np.zeros((0, 0)), s, r)
    poles = np.linalg.eigvals(A)
    worst = poles[np.argmax(poles.real)]
    if worst.real >= -1e-12 * np.abs(poles).max():
        raise Unstable(complex(worst))
    Bs, Cs = B / s[None, :], C / r[:, None]
    _, (scale, _) = la.matrix_balance(A, permute=False, separate=True)  # A~ = S^-1 A S, B~ = S^-1 B, C~ = C S
    As, Bs, Cs = A * (scale[None, :] / scale[:, None]), Bs / scale[:, None], Cs * scale[None, :]
    Lp, Lq = gramian_factors(As, Bs, Cs)
    U, hankel, Vt = np.linalg.svd(Lq.T @ Lp, full_matrices=False)
    # back to the states' own units: W^T A~ T = (S^-1 W)^T A (S T)
    return BalancedTruncation(system, hankel, (Lq @ U) / scale[:, None], (Lp @ Vt.T) * scale[:, None], s, r)
