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

Each is minimized by Newton's method on the graph
(`netc.compiler.lti.exponential_graph`; the Hessian of such a sum of
exponentials is a weighted graph Laplacian, with the fixed inputs and
outputs of the first stage on its diagonal); the first stage starts from
``gebal``'s answer. The scale is rounded to powers of two, which change no
digit of the model. A state coupled one way only (driven and not seen, or
seen and not driven) leaves f without a minimizer: f would scale the
coupling away until the staircase no longer sees it. Each strongly
connected part of the graph is then balanced on its own, and the parts are
shifted against each other so that each one-way coupling sits between
their levels (`_placed`). Where Newton's method does not settle,
``gebal``'s scale stands; where the second stage does not settle, the
first stage's does.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components

from .exponential_graph import DENSE_NODES, Graph, free, minimize, part_labels, solve

__all__ = ["balance_scale"]

#: an entry this many rounding units of its row or its column, or fewer, is a residue (`_without_residues`)
_RESIDUE = 100.0


def balance_scale(A: np.ndarray, B: np.ndarray, C: np.ndarray) -> np.ndarray:
    """The diagonal S (powers of two, shape (n,)) of the balanced model (S^-1 A S, S^-1 B, C S).

    Non-finite entries, or a stage that does not settle: ``gebal``'s
    scale of [[A, B], [C, 0]] (see the module docstring).
    """
    n = A.shape[0]
    if n == 0:
        return np.ones(0)
    start = _gebal_scale(A, B, C)
    if not (np.all(np.isfinite(A)) and np.all(np.isfinite(B)) and np.all(np.isfinite(C))):
        return start
    first = _first_stage(A, B, C)
    strong = connected_components(first.pattern(), directed=True, connection="strong")[1]
    one_way = strong[first.tail] != strong[first.head]
    if not np.any(one_way):
        x = _two_stages(A, B, C, np.log(start))
    else:  # each strongly connected part balanced on its own, then the parts placed against each other
        x = _two_stages(*_within(A, B, C, strong), np.log(start))
        x = None if x is None else _placed(first, np.diagonal(A), np.append(x, 0.0), strong, one_way)
    if x is None:
        return start
    return np.exp2(np.round(x / np.log(2.0)))


def _two_stages(A, B, C, start: np.ndarray) -> np.ndarray | None:
    """The log scales of the two stages (the module docstring) from ``start``, or None where f has no minimizer."""
    n = A.shape[0]
    first = _first_stage(A, B, C)
    pattern = first.pattern()
    parts, part = connected_components(pattern, directed=True, connection="weak")
    if not _has_minimizer(pattern, parts):
        return None
    x = minimize(first, np.append(start, 0.0), free(part, held=[n]))
    if x is None:
        return None
    x = x[:n]
    kept = _without_residues(A, B, C, x)
    if any(np.count_nonzero(M) < np.count_nonzero(K) for M, K in zip(kept, (A, B, C))):
        A, B, C = kept
        pattern = _first_stage(A, B, C).pattern()
        parts, part = connected_components(pattern, directed=True, connection="weak")
    second = _second_stage(A, B, C, part) if _has_minimizer(pattern, parts) else None
    if second is not None:
        u = minimize(second, _start_of_second(second, x), free(part_labels(second), held=[]))
        if u is not None:  # None: no minimizer of g (see the module docstring), the first stage's scale stands
            x = u[:n]
    return x


def _within(A, B, C, strong: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(A, B, C) without the couplings between different strongly connected parts (``strong``: f's graph)."""
    n = A.shape[0]
    state = strong[:n]
    io = strong[n]
    A = np.where(state[:, None] == state[None, :], A, 0.0)
    B = np.where((state == io)[:, None], B, 0.0)
    C = np.where((state == io)[None, :], C, 0.0)
    return A, B, C


def _placed(graph: Graph, diagonal: np.ndarray, x: np.ndarray, strong: np.ndarray, one_way: np.ndarray):
    """The log scales ``x`` (node n, the inputs and outputs, at 0) with each strongly connected part shifted.

    A part coupled to another one way only has no place that f prefers
    (it would scale the coupling away). The shifts make each one-way
    coupling's log square, in the least-squares sense, the level of what
    it joins: a coupling in A the mean of its two parts' levels (the log
    of the mean square of a part's balanced entries of A, its couplings
    within and its diagonal), a row of B or a column of C that of the rows
    of B or the columns of C of the part of node n, so that a state driven
    and not seen is driven at the size the seen ones are. Neither scaled
    away nor over the others, at levels and couplings that move with any
    scaling of the states, and with a common scaling of the inputs or of
    the outputs. The part of node n stays, and one part of each weakly
    connected piece without it.
    """
    n = diagonal.size
    tail, head = graph.tail, graph.head
    parts = int(strong.max()) + 1
    term = graph.logweight + 2.0 * (x[head] - x[tail])
    inner = ~one_way & (tail < n) & (head < n)
    level = _log_mean(
        np.concatenate([term[inner], 2.0 * np.log(np.abs(diagonal[diagonal != 0]))]),
        np.concatenate([strong[tail[inner]], strong[:n][diagonal != 0]]),
        parts,
    )
    level[~np.isfinite(level)] = np.mean(level[np.isfinite(level)]) if np.any(np.isfinite(level)) else 0.0
    rows, columns = (head == n) & ~one_way, (tail == n) & ~one_way  # B's and C's couplings of node n's part
    of_b, of_c = (_log_mean(term[k], np.zeros(np.count_nonzero(k), int), 1)[0] for k in (rows, columns))
    t, h = strong[tail[one_way]], strong[head[one_way]]
    target = 0.5 * (level[t] + level[h])
    into, out = head[one_way] == n, tail[one_way] == n
    target[into] = of_b if np.isfinite(of_b) else level[t[into]]
    target[out] = of_c if np.isfinite(of_c) else level[h[out]]
    residual = term[one_way] - target  # the coupling's log square is residual + 2 (o_h - o_t)
    held = np.zeros(parts, bool)
    held[strong[n]] = True
    piece = connected_components(graph.pattern(), directed=True, connection="weak")[1]
    _, first = np.unique(piece, return_index=True)  # the nodes are numbered states first, then node n
    held[strong[first[piece[first] != piece[n]]]] = True
    free = np.flatnonzero(~held)
    if free.size == 0:
        return x[:n]
    edges = np.arange(t.size)
    incidence = sp.csr_matrix(
        (
            np.concatenate([np.full(t.size, 2.0), np.full(t.size, -2.0)]),
            (np.concatenate([edges, edges]), np.concatenate([h, t])),
        ),
        shape=(t.size, parts),
    )[:, free]
    normal = (incidence.T @ incidence).tocsc()
    shift = np.zeros(parts)
    shift[free] = solve(normal.toarray() if free.size <= DENSE_NODES else normal, -(incidence.T @ residual))
    return (x + shift[strong])[:n]


def _log_mean(logs: np.ndarray, owner: np.ndarray, size: int) -> np.ndarray:
    """The log of the mean of ``exp(logs)`` over each owner (0 to size - 1), without overflow; nan where none."""
    top = np.full(size, -np.inf)
    np.maximum.at(top, owner, logs)
    count = np.bincount(owner, minlength=size)
    with np.errstate(invalid="ignore", divide="ignore"):
        return top + np.log(np.bincount(owner, np.exp(logs - top[owner]), size) / count)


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


def _first_stage(A, B, C) -> Graph:
    """f with B and C as they are: the states, and node n for the inputs and outputs (held at scale 1)."""
    n = A.shape[0]
    tail, head = _off_diagonal(A)
    into, out = np.sum(B * B, axis=1), np.sum(C * C, axis=0)
    rows, columns = np.flatnonzero(into), np.flatnonzero(out)
    return Graph(
        n + 1,
        np.concatenate([tail, rows, np.full(columns.size, n)]),
        np.concatenate([head, np.full(rows.size, n), columns]),
        np.concatenate([_log_square(A[tail, head]), np.log(into[rows]), np.log(out[columns])]),
        np.zeros(n + 1),
    )


def _second_stage(A, B, C, part: np.ndarray) -> Graph | None:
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
    return Graph(nodes, tails, heads, logweight, linear)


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
    unit = Graph(n + 1, joined[tails], joined[heads], np.zeros(tails.size), np.zeros(n + 1))
    u = minimize(unit, np.zeros(n + 1), free(part, held=[n]))
    if u is None:
        return None
    flow = np.exp(2.0 * (u[unit.head] - u[unit.tail]))
    nodes = joined.size
    into, out = np.bincount(heads, flow, nodes)[n:], np.bincount(tails, flow, nodes)[n:]
    total = float(into.sum())
    return (into + out) / (total if total > 0 else 1.0)


def _start_of_second(graph: Graph, x) -> np.ndarray:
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
