"""The minimum of a sum of exponentials over a graph's edges, by Newton's method on its Laplacian.

``f(u) = sum_e exp(w_e + 2 (u[head_e] - u[tail_e])) + linear @ u`` is
convex; its Hessian is a weighted graph Laplacian, as sparse as the graph,
solved densely when small and by a sparse LU otherwise, with one node held
in each part the graph leaves free to shift. Each step is Jacobi scaled,
and its line search stretched where f is exponential. `netc.compiler.lti.
balancing` writes the balance of a model as such a minimum.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components
from scipy.sparse.linalg import spsolve

__all__ = ["DENSE_NODES", "Graph", "free", "minimize", "part_labels", "solve"]

#: the most Newton steps of one stage
_INNER = 60
#: Newton stops when no log scale moves more than this (a factor of 1.001)
_STEP = 1e-3
#: the largest log scale change of one Newton step (a factor e^4), and how far a line search may stretch it
_MAX_STEP, _EXPAND = 4.0, 256.0
#: the largest exponent of a term: e^700 is finite, and a sum of such terms that is not sends Newton away
_LARGEST = 700.0
#: up to this many free nodes (or a Hessian this dense) the Newton step is a dense solve
DENSE_NODES, _DENSE_FILL = 160, 0.25
#: on the unit diagonal of the scaled Hessian (see `_Laplacian`)
_RIDGE = 1e-12


@dataclass(frozen=True)
class Graph:
    """f as a sum of ``exp(logweight + 2 (u[head] - u[tail]))`` over edges, plus ``linear @ u``, on ``nodes`` nodes."""

    nodes: int
    tail: np.ndarray
    head: np.ndarray
    logweight: np.ndarray
    linear: np.ndarray

    def pattern(self) -> sp.csr_matrix:
        """The adjacency of the edges tail -> head (duplicates kept: only the pattern counts)."""
        order = np.argsort(self.tail, kind="stable")
        indptr = np.concatenate([[0], np.cumsum(np.bincount(self.tail, minlength=self.nodes))])
        return sp.csr_matrix((np.ones(order.size), self.head[order], indptr), shape=(self.nodes, self.nodes))


def part_labels(graph: Graph) -> np.ndarray:
    """The label of each node's weakly connected part."""
    return connected_components(graph.pattern(), directed=True, connection="weak")[1]


def free(part: np.ndarray, *, held: list[int]) -> np.ndarray:
    """Which nodes Newton moves: all but ``held`` and one node of each connected part (``part``) without them.

    f does not change when a part of its graph that no held node anchors
    shifts as a whole, so its Hessian is singular there: one node of each
    such part (its first, a state) keeps its value, and the Laplacian left
    is positive definite.
    """
    free = np.ones(part.size, bool)
    free[held] = False
    anchored = np.zeros(int(part.max()) + 1, bool)
    anchored[part[held]] = True
    _, first = np.unique(part, return_index=True)  # the states are the first nodes
    free[first[~anchored[part[first]]]] = False
    return free


def minimize(graph: Graph, u: np.ndarray, free: np.ndarray) -> np.ndarray | None:
    """Newton's method with backtracking on the graph's function, from ``u``, moving the ``free`` nodes.

    None when it does not settle: f has no minimizer where a state is
    coupled one way only (x_2 driven by x_1 and nothing back, no output),
    and decreases as that coupling is scaled to zero.
    """
    tail, head, linear = graph.tail, graph.head, graph.linear

    def terms(u):
        e = np.exp(np.minimum(graph.logweight + 2.0 * (u[head] - u[tail]), _LARGEST))
        return e, float(e.sum() + linear @ u)

    e, f = terms(u)
    index = np.flatnonzero(free)
    if index.size == 0:
        return u
    hessian = _Laplacian(graph, index)
    for _ in range(_INNER):
        out, into = np.bincount(tail, e, graph.nodes), np.bincount(head, e, graph.nodes)
        gradient = (2.0 * (into - out) + linear)[index]
        diagonal = 4.0 * (out + into)[index]
        mass = float(e.sum())
        if not (np.isfinite(mass) and np.all(diagonal > 0)):
            return None
        # Jacobi-scaled: the terms span decades, and so do the Hessian's rows
        d = np.sqrt(diagonal)
        step = -solve(hessian.scaled(e, d), gradient / d) / d
        if not -float(gradient @ step) > 1e-12 * mass:  # Newton's decrement: f is at its minimum to rounding
            return u
        largest = float(np.max(np.abs(step)))
        if not np.isfinite(largest):
            return None
        if largest > _MAX_STEP:
            step *= _MAX_STEP / largest
        direction = np.zeros(graph.nodes)
        direction[index] = step
        t = 1.0
        while t > 1e-6:
            e2, f2 = terms(u + t * direction)
            if f2 <= f:
                break
            t *= 0.5
        else:
            return u  # no descent left: the minimizer, to rounding
        while t < _EXPAND:  # far out f is exponential, where Newton's step is a constant 1/2: on while f falls
            e3, f3 = terms(u + 2.0 * t * direction)
            if not f3 < f2:
                break
            t, e2, f2 = 2.0 * t, e3, f3
        u, e, f = u + t * direction, e2, f2
        if t * float(np.max(np.abs(step))) < _STEP:
            return u
    return None


class _Laplacian:
    """The Hessian on the free nodes ``index``, Jacobi-scaled: unit diagonal, minus 4 e / (d_t d_h) off it.

    Dense when small or dense, else sparse (CSC); the positions of its
    entries are found once for all of Newton's steps. A ridge of
    ``_RIDGE`` on the diagonal keeps it regular where terms underflow and
    leave a part of the graph no held node anchors (Newton's decrement
    then stops it).
    """

    def __init__(self, graph: Graph, index: np.ndarray):
        size = index.size
        position = np.full(graph.nodes, -1)
        position[index] = np.arange(size)
        t, h = position[graph.tail], position[graph.head]
        self.keep = (t >= 0) & (h >= 0)
        self.t, self.h, self.size = t[self.keep], h[self.keep], size
        self.dense = size <= DENSE_NODES or self.t.size > _DENSE_FILL * size * size
        if self.dense:
            self.flat = np.concatenate([self.t * size + self.h, self.h * size + self.t])
        else:
            diagonal = np.arange(size)
            self.rows = np.concatenate([self.t, self.h, diagonal])
            self.columns = np.concatenate([self.h, self.t, diagonal])

    def scaled(self, e: np.ndarray, d: np.ndarray):
        """The matrix at the terms ``e``, scaled by ``d`` (the square roots of its diagonal)."""
        size = self.size
        w = -4.0 * e[self.keep] / (d[self.t] * d[self.h])
        if self.dense:
            flat = np.bincount(self.flat, np.concatenate([w, w]), size * size)
            matrix = flat.astype(float).reshape(size, size)  # float: a bincount of no edges counts integers
            matrix[np.diag_indices(size)] += 1.0 + _RIDGE
            return matrix
        values = np.concatenate([w, w, np.full(size, 1.0 + _RIDGE)])
        return sp.csc_matrix((values, (self.rows, self.columns)), shape=(size, size))


def solve(matrix, right: np.ndarray) -> np.ndarray:
    """``matrix^-1 right`` for the scaled Laplacian (symmetric positive definite): dense or sparse LU."""
    if isinstance(matrix, np.ndarray):
        try:
            return np.linalg.solve(matrix, right)
        except np.linalg.LinAlgError:
            return la.lstsq(matrix, right, cond=1e-14)[0]
    solution = spsolve(matrix, right)
    if not np.all(np.isfinite(solution)):
        return la.lstsq(matrix.toarray(), right, cond=1e-14)[0]
    return solution
