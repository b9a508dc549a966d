"""The state scaling that rank decisions are made in: a balance of (A, B, C) that no diagonal scaling changes.

A diagonal similarity S (x -> S^-1 x) makes each state's row and column of
[[A, B], [C, 0]] comparable, so that the staircases of
`netc.compiler.lti.minimal` decide every direction at the scale of its own
states. For the decisions not to depend on the units the states came in,
the balance must be a function of the model only up to that similarity:
balancing D^-1 A D (with D^-1 B and C D) must give D^-1 S, the same
balanced model. LAPACK's balance (``gebal``) stops at the first point where
no power-of-two step shrinks a row and column pair by 5 %, which depends on
where it starts: a state coupled to the others by a small entry is left
wherever its units put it, and beyond three decades a direction of B or C
falls under a threshold it cleared before.

`balance_scale` finds instead the minimizer of the balanced model's
Frobenius norm, ``f(x) = sum a_ij^2 e^(2 (x_j - x_i)) + sum b_ik^2 e^(-2 x_i)
+ sum c_ji^2 e^(2 x_i)`` over the log scales ``x``, a convex function whose
minimizer moves exactly with a diagonal scaling (Newton's method, Jacobi
scaled, its line search stretched where f is exponential; started from
``gebal``'s answer). f is minimized first with B and C as they are, then
with each column of B and each row of C at the size
``sqrt(sum |a_ij a_ji|)``, which no similarity by a diagonal changes, in
the current scaling (repeated until it no longer moves): the units of the
inputs and the outputs then change nothing either. The first stage fixes
what the second leaves free, a state decoupled in A whose column of B and
row of C are its own (normalized, their terms no longer depend on its
scale), at a point that also moves with the scaling. The scale is
rounded to powers of two, which change no digit of the model. Where f has
no minimizer (a state coupled one way only, which f would scale away
until the staircase no longer sees the coupling: `_has_minimizer`, or
Newton's method does not settle), ``gebal``'s scale stands.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as la
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import connected_components

__all__ = ["balance_scale"]

#: above this many states ``gebal`` alone: each Newton step is a dense solve (some 0.3 s for 200 states)
_NEWTON_STATES = 100
_OUTER, _INNER = 6, 40
#: Newton stops when no log scale moves more than this (a factor of 1.001)
_STEP = 1e-3
#: the largest log scale change of one Newton step (a factor e^4), and how far a line search may stretch it
_MAX_STEP, _EXPAND = 4.0, 256.0


def balance_scale(A: np.ndarray, B: np.ndarray, C: np.ndarray) -> np.ndarray:
    """The diagonal S (powers of two, shape (n,)) of the balanced model (S^-1 A S, S^-1 B, C S).

    Non-finite entries or more than ``_NEWTON_STATES`` states: ``gebal``'s
    scale of [[A, B], [C, 0]] (see the module docstring).
    """
    n = A.shape[0]
    if n == 0:
        return np.ones(0)
    start = _gebal_scale(A, B, C)
    if n > _NEWTON_STATES or not (np.all(np.isfinite(A)) and np.all(np.isfinite(B)) and np.all(np.isfinite(C))):
        return start
    if not _has_minimizer(A, B, C):
        return start
    size = float(np.sqrt(np.sum(np.abs(A * A.T))))
    size = size if size > 0 else 1.0
    off = A * A
    np.fill_diagonal(off, 0.0)
    x = _minimize(off, np.sum(B * B, axis=1), np.sum(C * C, axis=0), np.log(start))
    if x is None:
        return start
    for _ in range(_OUTER):
        before = x.copy()
        into, out = _io_weights(B, C, x, size)
        x = _minimize(off, into, out, x)
        if x is None:  # no minimizer: a coupling one way only, which f would scale away (see the docstring)
            return start
        if np.max(np.abs(x - before)) < _STEP:
            break
    return np.exp2(np.round(x / np.log(2.0)))


def _has_minimizer(A, B, C) -> bool:
    """Whether f has a minimizer: each weakly connected part of its graph strongly connected.

    The graph has the states and one node for the inputs and outputs
    together (whose scale is fixed): an edge i -> j for each a_ij != 0
    (i != j), i -> io where row i of B is not zero, io -> i where column i
    of C is not zero. A term on an edge on no cycle can be scaled to zero
    (a state coupled one way only), so f has no minimizer. The pattern is
    what a diagonal scaling keeps, so the answer is the same for every
    scaling of the states.
    """
    n = A.shape[0]
    graph = np.zeros((n + 1, n + 1), dtype=bool)
    graph[:n, :n] = A != 0
    np.fill_diagonal(graph, False)
    graph[:n, n] = np.any(B != 0, axis=1)
    graph[n, :n] = np.any(C != 0, axis=0)
    weak = connected_components(csr_matrix(graph), directed=True, connection="weak")[0]
    strong = connected_components(csr_matrix(graph), directed=True, connection="strong")[0]
    return weak == strong


def _gebal_scale(A, B, C) -> np.ndarray:
    """LAPACK's scale of [[A, B], [C, 0]], each column of B and row of C at ||A|| (the starting point)."""
    n = A.shape[0]
    size_a = float(np.linalg.norm(A))
    augmented = A
    if np.isfinite(size_a) and np.all(np.isfinite(B)) and np.all(np.isfinite(C)):
        size_a = size_a if size_a > 0 else 1.0
        columns, rows = np.linalg.norm(B, axis=0), np.linalg.norm(C, axis=1)
        size = n + max(B.shape[1], C.shape[0])  # square: [[A, B], [C, 0]] padded with zeros
        augmented = np.zeros((size, size))
        augmented[:n, :n] = A
        augmented[:n, n : n + B.shape[1]] = B * (size_a / np.where(columns > 0, columns, 1.0))[None, :]
        augmented[n : n + C.shape[0], :n] = C * (size_a / np.where(rows > 0, rows, 1.0))[:, None]
    _, (scale, _) = la.matrix_balance(augmented, permute=False, separate=True)
    return scale[:n]


def _io_weights(B, C, x, size) -> tuple[np.ndarray, np.ndarray]:
    """(sum_k b_ik^2, sum_j c_ji^2) by state, each column of B and row of C at ``size`` in the scaling ``x``."""
    Bs, Cs = B * np.exp(-x)[:, None], C * np.exp(x)[None, :]
    columns, rows = np.linalg.norm(Bs, axis=0), np.linalg.norm(Cs, axis=1)
    Bn = B * (size / np.where(columns > 0, columns, 1.0))[None, :]
    Cn = C * (size / np.where(rows > 0, rows, 1.0))[:, None]
    return np.sum(Bn * Bn, axis=1), np.sum(Cn * Cn, axis=0)


def _minimize(off, into, out, x) -> np.ndarray | None:
    """Newton's method with backtracking on f (the module docstring), from ``x``; ``off`` holds a_ij^2, i != j.

    None when it does not settle: f has no minimizer where a state is
    coupled one way only (x_2 driven by x_1 and nothing back, no output),
    and decreases as that coupling is scaled to zero.
    """

    def parts(x):
        grow = np.exp(np.clip(2.0 * (x[None, :] - x[:, None]), -1400.0, 1400.0))
        W = off * grow
        b, c = into * np.exp(np.clip(-2.0 * x, -1400.0, 1400.0)), out * np.exp(np.clip(2.0 * x, -1400.0, 1400.0))
        return W, b, c, float(W.sum() + b.sum() + c.sum())

    W, b, c, f = parts(x)
    for _ in range(_INNER):
        rows, columns = W.sum(axis=1) + b, W.sum(axis=0) + c
        gradient = 2.0 * (columns - rows)
        hessian = 4.0 * (np.diag(rows + columns) - W - W.T)
        if not np.all(np.isfinite(hessian)):
            return None
        # Jacobi-scaled: the terms span decades, and so do the Hessian's rows
        d = np.sqrt(np.maximum(np.diag(hessian), 1e-300))
        step = -_solve(hessian / d[:, None] / d[None, :], gradient / d) / d
        if not -float(gradient @ step) > 1e-12 * f:  # Newton's decrement: f is at its minimum to rounding
            return x
        largest = float(np.max(np.abs(step)))
        if not np.isfinite(largest):
            return None
        if largest > _MAX_STEP:
            step *= _MAX_STEP / largest
        t = 1.0
        while t > 1e-6:
            trial = x + t * step
            W2, b2, c2, f2 = parts(trial)
            if f2 <= f:
                break
            t *= 0.5
        else:
            return x  # no descent left: the minimizer, to rounding
        while t < _EXPAND:  # far out f is exponential, where Newton's step is a constant 1/2: on while f falls
            W3, b3, c3, f3 = parts(x + 2.0 * t * step)
            if not f3 < f2:
                break
            t, trial, W2, b2, c2, f2 = 2.0 * t, x + 2.0 * t * step, W3, b3, c3, f3
        x, W, b, c, f = trial, W2, b2, c2, f2
        if t * float(np.max(np.abs(step))) < _STEP:
            return x
    return None


def _solve(matrix: np.ndarray, right: np.ndarray) -> np.ndarray:
    """``matrix^-1 right`` for the Jacobi-scaled Hessian (unit diagonal, positive semidefinite), with a ridge of
    1e-12 (a part of the graph no io term anchors is singular; Newton's decrement then stops it)."""
    ridged = matrix + 1e-12 * np.eye(matrix.shape[0])
    try:
        return np.linalg.solve(ridged, right)
    except np.linalg.LinAlgError:
        return la.lstsq(matrix, right, cond=1e-14)[0]
