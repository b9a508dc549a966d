"""What Gaussian elimination's rounding leaves in a solution: the componentwise backward-error term of an LU solve."""

from __future__ import annotations

import numpy as np

__all__ = ["EPS", "elimination_term"]

EPS = float(np.finfo(float).eps)


def elimination_term(factors, X: np.ndarray) -> np.ndarray:
    """P^T |L| |U| |X| for ``factors = scipy.linalg.lu_factor(M)`` (P M = L U) and a solution X of M X = R.

    A solve by those factors is exact for some M + dM with |dM| <= n eps P^T |L| |U|
    (growth included), so the rounding of X is at most |M^-1| times this term
    times eps, to first order; where pivoting grew the factors, |M| would
    understate it (the gm chain's A, one state scaled by 1e-4: a 25 % error
    inside a bound of |M| |X| 500 times smaller).
    """
    lu, pivots = factors
    n = lu.shape[0]
    order = np.arange(n)
    for i, p in enumerate(pivots):  # LAPACK's row interchanges, in turn, as one permutation: P M = M[order]
        order[i], order[p] = order[p], order[i]
    term = np.empty(np.shape(X), dtype=float)
    term[order] = np.abs(np.tril(lu, -1) + np.eye(n)) @ (np.abs(np.triu(lu)) @ np.abs(X))
    return term
