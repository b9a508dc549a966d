"""Whether a reduced realization dropped only hidden modes: its transfer matrix held against the model's where each acts.

A staircase decides ranks against a tolerance relative to ||A||. On a model
whose time constants span decades, a slow mode's direction can be 1e-14 of
||A|| and yet truly coupled (1 ohm || 1 H behind 1 ohm || 100 nH), or one of
a multiple pole can go with its twin kept. So the decision is checked where
it matters: at j|p| (and j|Im p|) of every dropped mode p, the reduced
transfer matrix must equal the model's within the componentwise first-order
bound of the model's own rounding there (`response`).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as la

from .rounding import EPS, elimination_term

__all__ = ["near_on_axis", "matches", "response", "drops_only_hidden_modes"]

#: a reduced response may differ from the model's by this many roundings of its bound
ROUNDINGS = 50 * EPS
#: or by this fraction of the spread of its terms (`response`), whichever is smaller
SPREAD = 1e-12


def near_on_axis(pole: complex) -> list[complex]:
    """Where on the jw axis a mode acts most: j|p|, and its resonance j|Im p| for a complex pole.

    None for an undamped mode (on the axis itself), which acts without bound at s = p.
    """
    if pole.real == 0:
        return []
    points = [1j * abs(pole)]
    return points + [1j * abs(pole.imag)] if pole.imag != 0 else points


def matches(kept: np.ndarray, whole: np.ndarray, rtol: float = 1e-3) -> np.ndarray:
    """For each pole of a reduced realization, the index of its mode in the whole model (-1: none within ``rtol``).

    Both are eigenvalues of the same system, but the reduced realization's are
    of a matrix mixed by orthogonal transformations, where a multiple pole splits
    by e^(1/m) of its size: four R || L stages have -1e6 (x4) exactly on the
    diagonal of their A, and the third stage's minimal realization read it as
    -1000003.6 +- 6.3j and -999992.8. Pairs are taken nearest first and each
    mode once, so a multiple pole is matched as often as it is kept; a simple
    pole is accurate in both and finds itself.
    """
    match = np.full(kept.size, -1)
    if not kept.size or not whole.size:
        return match
    distance = np.abs(kept[:, None] - whole[None, :])
    free = np.ones(whole.size, bool)
    for flat in np.argsort(distance, axis=None, kind="stable"):
        i, j = divmod(int(flat), whole.size)
        if match[i] < 0 and free[j] and distance[i, j] <= rtol * abs(kept[i]):
            match[i], free[j] = j, False
    return match


def _feedthrough(D, s: complex) -> tuple[np.ndarray, np.ndarray]:
    """D(s) = D[0] + D[1] s + ... and the sum of its terms' magnitudes."""
    terms = [np.asarray(Dk, dtype=complex) * s**k for k, Dk in enumerate(D)]
    return sum(terms), sum(np.abs(term) for term in terms)


def response(A, B, C, D, s: complex) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """C (sI - A)^-1 B + D(s) (p, m) and, entry by entry, two sizes its rounding is relative to.

    ``D`` holds the coefficient matrices of D(s) = D[0] + D[1] s + ....
    For M = sI - A factored as P M = L U, X = M^-1 B and Y = M^-T C^T the
    bound is |Y|^T (P^T |L| |U| |X| + |B|) + |D(s)|: what the backward error of
    Gaussian elimination (|dM| <= eps P^T |L| |U|, growth included) leaves in
    each entry, at the entries' own scales. An entry that is
    zero by structure reads as noise of that size; a small response of a
    graded model (7e-10 at s = j behind a 1 nH stage) is not taken for noise,
    as the second size, |C| |X| + |C| times the largest |X| (2e4), took it.
    Neither always holds the rounding tight: the bound grows with the
    factors where a pivot is 1e13 times the slow modes' entries (a 2.2 nH coil
    beside 10 uF: 1e10 times |H|), and the second size with a graded X, so
    `drops_only_hidden_modes` takes the smaller.

    Raises
    ------
    numpy.linalg.LinAlgError
        When s is an eigenvalue of A.
    """
    D, magnitude = _feedthrough(D, s)
    if not A.shape[0]:
        return D, magnitude, magnitude
    M = s * np.eye(A.shape[0]) - A
    factors = la.lu_factor(M, check_finite=False)
    if np.any(np.diag(factors[0]) == 0):
        raise np.linalg.LinAlgError("s is an eigenvalue of A")
    X = la.lu_solve(factors, B.astype(complex), check_finite=False)
    Y = la.lu_solve(factors, C.T.astype(complex), trans=1, check_finite=False)
    X_size = np.abs(X)
    spread = np.abs(C) @ X_size + np.abs(C).sum(axis=1)[:, None] * X_size.max(axis=0)[None, :] + magnitude
    return C @ X + D, np.abs(Y).T @ (elimination_term(factors, X) + np.abs(B)) + magnitude, spread


def _points(removed: np.ndarray) -> list[complex]:
    """The points where the removed modes act, one for modes within 1 % of each other."""
    points: list[complex] = []
    for pole in removed:
        for s in near_on_axis(complex(pole)):
            if all(abs(s - t) > 1e-2 * abs(s) for t in points):
                points.append(s)
    return points


def drops_only_hidden_modes(A, B, C, D, Am, Bm, Cm, removed: np.ndarray, rtol: float, *, source=None) -> bool:
    """Whether (Am, Bm, Cm, D) answers as (A, B, C, D) where each ``removed`` mode of A acts.

    ``D`` holds the coefficient matrices of D(s), as `response` takes them.
    Equal means within ``rtol`` of the model's response, or within the
    smaller of ``ROUNDINGS`` of its rounding bound and ``SPREAD`` of its terms'
    spread (`response`). An entry that is zero by structure (its bound is
    0: no path from the input to the output) must stay zero to ``ROUNDINGS``
    of the reduction's own rounding (`_reduction_rounding`; ``source``: the
    (A, B, C) the reduction was computed from, the given model by default):
    the orthogonal steps that made the reduced model mix the inputs, and an
    input the kept states cannot see reads 7e-17 through them. Elsewhere the
    reduction's normwise rounding is no test: on a graded model it exceeds
    the weak but real responses the check is for.
    """
    source = (A, B, C) if source is None else source
    for s in _points(removed):
        try:
            want, bound, spread = response(A, B, C, D, s)
            got = _feedthrough(D, s)[0]
            structural = bound == 0  # zero by structure: no path from u_j to y_i
            reduction = np.zeros(got.shape)
            if Am.size:
                M = s * np.eye(Am.shape[0]) - Am
                X = np.linalg.solve(M, Bm.astype(complex))
                got = got + Cm @ X
                if structural.any():
                    reduction = _reduction_rounding(source, M, X, Cm)
        except np.linalg.LinAlgError:
            continue
        allowed = rtol * np.abs(want) + np.minimum(ROUNDINGS * bound, SPREAD * spread)
        allowed = np.where(structural, ROUNDINGS * reduction, allowed)
        if np.any(np.abs(got - want) > allowed):
            return False
    return True


def _reduction_rounding(source, M, X, Cm) -> np.ndarray:
    """The first-order size (p, m) of Cm X's change under the orthogonal reduction's rounding, X = M^-1 Bm.

    An orthogonal reduction of (A, B, C) is exact for data perturbed by
    about eps ||A||, eps ||B[:, j]|| in column j and eps ||C[i]|| in row i
    (its backward error, normwise); entry (i, j) of the reduced response
    then moves by up to ||C[i]|| ||X[:, j]|| + ||Y[:, i]|| ||B[:, j]|| +
    ||Y[:, i]|| ||A|| ||X[:, j]|| times eps, X = M^-1 Bm, Y = M^-T Cm^T.
    """
    A, B, C = (np.asarray(a, dtype=float) for a in source)
    Y = np.linalg.solve(M.T, Cm.T.astype(complex))
    x, y = np.linalg.norm(X, axis=0), np.linalg.norm(Y, axis=0)
    b, c = np.linalg.norm(B, axis=0), np.linalg.norm(C, axis=1)
    return np.outer(c, x) + np.outer(y, b) + np.linalg.norm(A, 2) * np.outer(y, x)
