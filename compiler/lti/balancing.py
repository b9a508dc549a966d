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
minimizer moves exactly with a diagonal scaling. f is minimized first with
B and C as they are, then with each column of B and each row of C
normalized in the balanced model, which makes the units of the inputs and
the outputs change nothing either: at the second minimizer column k of B
has the norm ``r sqrt(w_k)`` and row j of C ``r sqrt(v_j)``, and each
state's row and column are balanced. ``r = size / n`` is the root mean
square of the n^2 entries of a balanced A (``size = sqrt(sum |a_ij
a_ji|)``, which no similarity by a diagonal changes): a larger r makes the
inputs and outputs a flow that every state between them must carry, and
tilts a chain of n states end to end by a factor near (2n)^(n/2) at
``r = size``. The shares w
and v (each summing to 1) are those of the flow through the inputs and
outputs when every entry of the pattern weighs 1 (`_io_shares`): equal
shares can leave the second stage without a minimizer. That point is the
minimizer of the convex ``g(x) = f_A(x) + r^2 (sum_k w_k log ||S^-1
b_k||^2 + sum_j v_j log ||c_j S||^2)``: each log is the minimum over a
scale y of ``||S^-1 b_k||^2 e^(2 y) - 2 y - 1``, so g is f on the graph of
the model with a node for each input and each output, and a linear term on
those nodes. The first stage fixes what the second leaves free, a state
decoupled in A whose column of B and row of C are its own (normalized,
their terms no longer depend on its scale), at a point that also moves
with the scaling; and in its balance, the residues of rounding (an entry
exact arithmetic makes zero, at the rounding of its row or column) are
left out of the second (`_without_residues`).

Each is minimized by Newton's method on the graph: the Hessian of such a
sum of exponentials is a weighted graph Laplacian (with the fixed inputs
and outputs of the first stage on its diagonal), as sparse as A, solved
densely when small and by a sparse LU otherwise, with one node held in each
part the graph leaves free to shift. Each step is Jacobi scaled, its line
search stretched where f is exponential, and the first stage starts from
``gebal``'s answer. The scale is rounded to powers of two, which change no
digit of the model. Where f has no minimizer (a state coupled one way
only, which f would scale away until the staircase no longer sees the
coupling: `_has_minimizer`, or Newton's method does not settle),
``gebal``'s scale stands; where the second stage does not settle, the
first stage's does.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components
from scipy.sparse.linalg import spsolve

__all__ = ["balance_scale"]

#: the most Newton steps of one stage
_INNER = 60
#: Newton stops when no log scale moves more than this (a factor of 1.001)
_STEP = 1e-3
#: the largest log scale change of one Newton step (a factor e^4), and how far a line search may stretch it
_MAX_STEP, _EXPAND = 4.0, 256.0
#: the largest exponent of a term: e^700 is finite, and a sum of such terms that is not sends Newton away
_LARGEST = 700.0
#: up to this many free nodes (or a Hessian this dense) the Newton step is a dense solve
_DENSE_NODES, _DENSE_FILL = 160, 0.25
#: an entry this many rounding units of its row or its column, or fewer, is a residue (`_without_residues`)
_RESIDUE = 100.0
#: on the unit diagonal of the scaled Hessian (see `_Laplacian`)
_RIDGE = 1e-12


@dataclass(frozen=True)
class _Graph:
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


def balance_scale(A: np.ndarray, B: np.ndarray, C: np.ndarray) -> np.ndarray:
    """The diagonal S (powers of two, shape (n,)) of the balanced model (S^-1 A S, S^-1 B, C S).

    Non-finite entries, or no minimizer of f: ``gebal``'s scale of
    [[A, B], [C, 0]] (see the module docstring).
    """
    n = A.shape[0]
    if n == 0:
        return np.ones(0)
    start = _gebal_scale(A, B, C)
    if not (np.all(np.isfinite(A)) and np.all(np.isfinite(B)) and np.all(np.isfinite(C))):
        return start
    first = _first_stage(A, B, C)
    pattern = first.pattern()
    parts, part = connected_components(pattern, directed=True, connection="weak")
    if not _has_minimizer(pattern, parts):
        return start
    x = _minimize(first, np.append(np.log(start), 0.0), _free(part, held=[n]))
    if x is None:
        return start
    x = x[:n]
    kept = _without_residues(A, B, C, x)
    if any(np.count_nonzero(M) < np.count_nonzero(K) for M, K in zip(kept, (A, B, C))):
        A, B, C = kept
        pattern = _first_stage(A, B, C).pattern()
        parts, part = connected_components(pattern, directed=True, connection="weak")
    second = _second_stage(A, B, C, part) if _has_minimizer(pattern, parts) else None
    if second is not None:
        u = _minimize(second, _start_of_second(second, x), _free(_parts(second), held=[]))
        if u is not None:  # None: no minimizer of g (see the module docstring), the first stage's scale stands
            x = u[:n]
    return np.exp2(np.round(x / np.log(2.0)))


def _parts(graph: _Graph) -> np.ndarray:
    """The label of each node's weakly connected part."""
    return connected_components(graph.pattern(), directed=True, connection="weak")[1]


def _has_minimizer(pattern: sp.csr_matrix, parts: int) -> bool:
    """Whether f has a minimizer: each of the ``parts`` weakly connected parts of its graph strongly connected.

    The graph (``_first_stage``) has the states and one node for the
    inputs and outputs together (whose scale is fixed): an edge i -> j for
    each a_ij != 0 (i != j), i -> io where row i of B is not zero, io -> i
    where column i of C is not zero. A term on an edge on no cycle can be
    scaled to zero (a state coupled one way only), so f has no minimizer.
    The pattern is what a diagonal scaling keeps, so the answer is the same
    for every scaling of the states.
    """
    return connected_components(pattern, directed=True, connection="strong")[0] == parts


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


def _off_diagonal(A) -> tuple[np.ndarray, np.ndarray]:
    """(i, j) of the nonzero a_ij with i != j: the edges i -> j of A, whose terms are a_ij^2 e^(2 (x_j - x_i))."""
    tail, head = np.nonzero(A)
    keep = tail != head
    return tail[keep], head[keep]


def _log_square(values) -> np.ndarray:
    """log(v^2) of nonzero entries, without squaring (1e200^2 overflows, its log does not)."""
    return 2.0 * np.log(np.abs(values))


def _without_residues(A, B, C, x) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(A, B, C) without the off-diagonal entries at the rounding of their row or column, balanced by ``x``.

    An entry that exact arithmetic makes zero comes out of the reduction
    as a residue of the others' rounding (1e-17 beside 1, 1e-13 beside
    1e3). The second stage must carry each input's and output's share of
    the flow along the couplings there are, and through such a residue
    only at scales 2^40 apart. Entry, row and column are measured in the
    first stage's balance, so the choice moves with any scaling of the
    states.
    """
    s = np.exp(x)
    Ab, Bb, Cb = A * (1 / s)[:, None] * s[None, :], B / s[:, None], C * s[None, :]
    rows = np.sqrt(np.sum(Ab * Ab, axis=1) + np.sum(Bb * Bb, axis=1))
    columns = np.sqrt(np.sum(Ab * Ab, axis=0) + np.sum(Cb * Cb, axis=0))
    inputs, outputs = np.linalg.norm(Bb, axis=0), np.linalg.norm(Cb, axis=1)
    residue = _RESIDUE * np.finfo(float).eps
    kept = np.abs(Ab) > residue * np.maximum(rows[:, None], columns[None, :])
    np.fill_diagonal(kept, True)  # the diagonal is no coupling: it stays for ``size``
    A = np.where(kept, A, 0.0)
    B = np.where(np.abs(Bb) > residue * np.maximum(rows[:, None], inputs[None, :]), B, 0.0)
    C = np.where(np.abs(Cb) > residue * np.maximum(outputs[:, None], columns[None, :]), C, 0.0)
    return A, B, C


def _first_stage(A, B, C) -> _Graph:
    """f with B and C as they are: the states, and node n for the inputs and outputs (held at scale 1)."""
    n = A.shape[0]
    tail, head = _off_diagonal(A)
    into, out = np.sum(B * B, axis=1), np.sum(C * C, axis=0)
    rows, columns = np.flatnonzero(into), np.flatnonzero(out)
    return _Graph(
        n + 1,
        np.concatenate([tail, rows, np.full(columns.size, n)]),
        np.concatenate([head, np.full(rows.size, n), columns]),
        np.concatenate([_log_square(A[tail, head]), np.log(into[rows]), np.log(out[columns])]),
        np.zeros(n + 1),
    )


def _second_stage(A, B, C, part: np.ndarray) -> _Graph | None:
    """g (the module docstring): the states, a node per nonzero column of B, then per nonzero row of C.

    Each input k is an edge l -> k for each b_lk != 0 and the linear term
    ``-2 r^2 w_k``, each output j an edge j -> l for each c_jl != 0 and
    ``+2 r^2 v_j`` (``r = size / n``), with the shares w and v of
    `_io_shares`. ``part`` labels the weakly connected parts of f's graph.
    None when the shares cannot be found.
    """
    n = A.shape[0]
    size = float(np.sqrt(np.sum(np.abs(A * A.T))))
    size = size if size > 0 else 1.0
    inputs, outputs = np.flatnonzero(np.any(B != 0, axis=0)), np.flatnonzero(np.any(C != 0, axis=1))
    m = inputs.size
    tail, head = _off_diagonal(A)
    b_state, b_input = np.nonzero(B[:, inputs])
    c_output, c_state = np.nonzero(C[outputs])
    nodes = n + m + outputs.size
    tails = np.concatenate([tail, b_state, n + m + c_output])
    heads = np.concatenate([head, n + b_input, c_state])
    logweight = np.concatenate(
        [
            _log_square(A[tail, head]),
            _log_square(B[:, inputs][b_state, b_input]),
            _log_square(C[outputs][c_output, c_state]),
        ]
    )
    shares = _io_shares(n, tails, heads, part)
    if shares is None:
        return None
    linear = np.zeros(nodes)
    linear[n:] = 2.0 * (size / n) ** 2 * shares
    linear[n : n + m] *= -1.0
    return _Graph(nodes, tails, heads, logweight, linear)


def _io_shares(n: int, tails: np.ndarray, heads: np.ndarray, part: np.ndarray) -> np.ndarray | None:
    """Each input's and each output's share of the flow through the inputs and outputs, from the pattern alone.

    g has a minimizer exactly when its stationarity, a flow ``e^(...)`` on
    every edge of positive size with ``r^2 w_k`` into each input node and
    ``r^2 v_j`` out of each output node, can be met. Equal shares need not
    be (a state that is the only one of an input while another input is
    shared: that shared coupling is scaled away). f on the edges of g with
    unit weights and the input and output nodes joined into one, held,
    node has a minimizer whenever f has (the same graph, `_has_minimizer`),
    and its flows meet the stationarity of g for the shares they carry.
    They depend on the pattern only, which no scaling of the states, the
    inputs or the outputs changes. Returns the shares (the inputs', then
    the outputs', each summing to 1), or None when Newton does not settle.
    """
    inputs = np.unique(heads[heads >= n])
    if inputs.size == 1 and np.unique(tails[tails >= n]).size == 1:
        return np.ones(2)  # one input and one output: all the flow goes through both
    joined = np.minimum(np.arange(max(tails.max(initial=0), heads.max(initial=0)) + 1), n)
    unit = _Graph(n + 1, joined[tails], joined[heads], np.zeros(tails.size), np.zeros(n + 1))
    u = _minimize(unit, np.zeros(n + 1), _free(part, held=[n]))
    if u is None:
        return None
    flow = np.exp(2.0 * (u[unit.head] - u[unit.tail]))
    nodes = joined.size
    into, out = np.bincount(heads, flow, nodes)[n:], np.bincount(tails, flow, nodes)[n:]
    total = float(into.sum())
    return (into + out) / (total if total > 0 else 1.0)


def _start_of_second(graph: _Graph, x) -> np.ndarray:
    """The states at ``x``, each input and output node at g's minimizer given them.

    An input node y (edges l -> y, linear term -2 r^2) is at its minimum
    where ``sum_l b_l^2 e^(2 (y - x_l)) = r^2``, an output node z (edges
    z -> l, +2 r^2) where ``sum_l c_l^2 e^(2 (x_l - z)) = r^2``.
    """
    n, u = x.size, np.zeros(graph.nodes)
    u[:n] = x
    to_io = graph.head >= n  # the edges of B: state -> input
    from_io = graph.tail >= n  # the edges of C: output -> state
    reach = np.full(graph.nodes, -np.inf)
    np.logaddexp.at(reach, graph.head[to_io], graph.logweight[to_io] - 2.0 * x[graph.tail[to_io]])
    np.logaddexp.at(reach, graph.tail[from_io], graph.logweight[from_io] + 2.0 * x[graph.head[from_io]])
    r2 = np.log(np.abs(graph.linear[n:]) / 2.0)
    sign = np.where(graph.linear[n:] < 0, 1.0, -1.0)
    u[n:] = 0.5 * sign * (r2 - reach[n:])
    return u


def _free(part: np.ndarray, *, held: list[int]) -> np.ndarray:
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


def _minimize(graph: _Graph, u: np.ndarray, free: np.ndarray) -> np.ndarray | None:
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
        step = -_solve(hessian.scaled(e, d), gradient / d) / d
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

    def __init__(self, graph: _Graph, index: np.ndarray):
        size = index.size
        position = np.full(graph.nodes, -1)
        position[index] = np.arange(size)
        t, h = position[graph.tail], position[graph.head]
        self.keep = (t >= 0) & (h >= 0)
        self.t, self.h, self.size = t[self.keep], h[self.keep], size
        self.dense = size <= _DENSE_NODES or self.t.size > _DENSE_FILL * size * size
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


def _solve(matrix, right: np.ndarray) -> np.ndarray:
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
