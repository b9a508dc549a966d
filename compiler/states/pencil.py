"""Restrict a descriptor  E x' = A x + B u  to the coordinates of its finite dynamics, by exact elimination.

Each step brings E to row echelon form by elimination that tracks
cancellation (``netc.compiler.states.pivots``): the rows it leaves zero are
algebraic equations. Those of the circuit's own E are its structurally zero
rows (nodes without a capacitor, source branches), which a permutation
alone separates; later ones are sums of rows whose entries cancel exactly
(the KCL of a node pair joined only by a capacitor). A change of
coordinates that is the identity on E's pivot columns then makes the kernel
of E's dynamic rows a set of coordinate axes, and the algebraic equations
are solved for as many of those coordinates as they fix (pivots taken there
first): only what the kernel cannot reach needs a pivot in a dynamic
coordinate, and only that brings an input derivative (a capacitor loop or
an inductor cutset with a source). The unknowns are restricted to the
solution set, and the step repeats until E is square and regular.

No step is an orthogonal transformation that mixes rows by their size: a
conductance twelve decades above the others stays in the rows it was
stamped in, each decision is taken on an entry against the terms it was
made of (independent of the units and of every diagonal scaling), and the
solves are refined block triangular ones (``netc.compiler.states.btf``).

References
----------
P. Kunkel, V. Mehrmann, "Differential-Algebraic Equations", EMS, 2006, ch. 3.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as la

from netc.netlist.diagnostics import CircuitError

from .btf import StructurallySingular, clean, solve_block_triangular
from .pivots import echelon

__all__ = ["no_unique_solution", "reduce_pencil"]

#: an entry at or below this fraction of the terms it was made of is cancellation: one rounded factor
#: leaves about eps of them where exact arithmetic gives zero. Any more is the stamped equations' own
#: value, however small beside its terms: the KCL of a node pair joined by a 1e-10 ohm resistor keeps
#: the pair's other conductances at a few eps of the 1e10 S they were summed with, and they decide
#: which unknowns the pair's equation fixes
NOISE = 2.0**-51


def no_unique_solution(message: str) -> CircuitError:
    """The error of equations that fix no unique solution, ``message`` saying how."""
    return CircuitError.at(
        None,
        f"the circuit equations have no unique solution ({message})",
        "look for controlled sources whose gains cancel a loop exactly, or parts "
        "of the circuit fixed only through op-amp inputs",
    )


class _Tracked:
    """A matrix with the bound on the magnitudes of the terms each entry is made of; entries at or
    below ``NOISE`` of their bound are zero."""

    def __init__(self, value, bound):
        self.value = clean(value, bound, NOISE)
        self.bound = np.asarray(bound, dtype=float)

    @classmethod
    def exact(cls, value) -> _Tracked:
        value = np.asarray(value, dtype=float)
        return cls(value, np.abs(value))

    def __matmul__(self, other: _Tracked) -> _Tracked:
        return _Tracked(self.value @ other.value, self.bound @ other.bound)

    def __add__(self, other: _Tracked) -> _Tracked:
        return _Tracked(self.value + other.value, self.bound + other.bound)

    def __neg__(self) -> _Tracked:
        return _Tracked(-self.value, self.bound)

    def __getitem__(self, index) -> _Tracked:
        return _Tracked(self.value[index], self.bound[index])

    @property
    def shape(self) -> tuple[int, ...]:
        return self.value.shape


def _zeros(rows: int, cols: int) -> _Tracked:
    return _Tracked(np.zeros((rows, cols)), np.zeros((rows, cols)))


def _solve(K: _Tracked, R: _Tracked) -> _Tracked:
    """X with K X = R for a square K found regular by elimination: the refined block triangular
    solve, or (when its blocks' conditions exceed what it accepts) a plain one, with the bound
    |K^-1| |R|."""
    try:
        X, bound = solve_block_triangular(K.value, R.value, noise=NOISE)
        return _Tracked(X, bound)
    except StructurallySingular:
        X = la.solve(K.value, R.value)
        return _Tracked(X, np.abs(la.inv(K.value)) @ R.bound + np.abs(X))


def _stack_columns(*blocks: _Tracked) -> _Tracked:
    return _Tracked(np.hstack([b.value for b in blocks]), np.hstack([b.bound for b in blocks]))


def _pad(terms: list[_Tracked], count: int) -> list[_Tracked]:
    return terms + [_zeros(*terms[0].shape)] * (count - len(terms))


def reduce_pencil(E, A, B, *, rank: int | None = None):
    """Restrict  E x' = A x + B u  to the coordinates zeta of its finite dynamics.

    ``rank``, when the topology knows it (``netc.compiler.states.normal_tree.dynamic_rank``), is E's:
    the first step takes that many pivots and no threshold decides it. The later steps' E (the
    dynamic rows on the algebraic equations' solution set) have the ranks the algebra gives.

    Returns ``(V, X, Az, Bz)`` with  x = V zeta + sum_k X[k] u^(k) and
    zeta' = Az zeta + sum_k Bz[k] u^(k) (arrays).

    Raises
    ------
    CircuitError
        When the algebraic equations are dependent (the pencil is singular).
    """
    E, A = _Tracked.exact(E), _Tracked.exact(A)
    size = A.shape[0]
    V = _Tracked.exact(np.eye(size))
    X = [_zeros(size, B.shape[1])]
    H = [_Tracked.exact(B)]
    while E.shape[0]:
        if rank is None:
            rows = echelon(E.value, E.bound, noise=NOISE, grows=True)
        else:
            rows, rank = echelon(E.value, E.bound, noise=NOISE, rank=rank), None
        rank, n = rows.rank, E.shape[1]
        if rank == n:
            break
        T = _Tracked(rows.T, rows.T_bound)
        W = _kernel_axes(_Tracked(rows.R[:rank], rows.R_bound[:rank]), rows.cols)
        Ew = _Tracked(rows.R[:rank], rows.R_bound[:rank]) @ W
        Ew.value[:, rank:] = 0.0  # exactly: that is what W is for
        G, Hs, Vw = T @ A @ W, [T @ h for h in H], V @ W
        G1, G2 = G[:rank], G[rank:]
        null, particular = _solution_set(G2, [h[rank:] for h in Hs], kernel=np.arange(rank, n))
        order = len(H) + 1
        H1, particular, X = _pad([h[:rank] for h in Hs], order), _pad(particular, order), _pad(X, order)
        H = [H1[k] + -(G1 @ particular[k]) + (Ew @ particular[k - 1] if k else _zeros(*H1[k].shape))
             for k in range(order)]  # fmt: skip
        X = [X[k] + -(Vw @ particular[k]) for k in range(order)]
        E, A, V = Ew @ null, G1 @ null, Vw @ null
    if E.shape[0] == 0:
        return V.value, [x.value for x in X], np.zeros((0, 0)), [h.value[:0] for h in H]
    solved = _solve(E, _stack_columns(A, *H))
    n, m = A.shape[1], H[0].shape[1]
    Bz = [solved[:, n + k * m : n + (k + 1) * m].value for k in range(len(H))]
    return V.value, [x.value for x in X], solved[:, :n].value, Bz


def _kernel_axes(F1: _Tracked, pivots: np.ndarray) -> _Tracked:
    """W (n x n, columns: the pivot coordinates, then the others) with F1 W = [F1[:, pivots], 0]:
    zeta = W w makes the kernel of the full-row-rank F1 the span of the last n - rank axes of w."""
    rank, n = F1.shape
    others = np.setdiff1d(np.arange(n), pivots)
    W = _zeros(n, n)
    W.value[pivots, np.arange(rank)] = 1.0
    W.bound[pivots, np.arange(rank)] = 1.0
    W.value[others, rank + np.arange(n - rank)] = 1.0
    W.bound[others, rank + np.arange(n - rank)] = 1.0
    if others.size:
        Y = _solve(F1[:, pivots], F1[:, others])
        W.value[np.ix_(pivots, rank + np.arange(n - rank))] = -Y.value
        W.bound[np.ix_(pivots, rank + np.arange(n - rank))] = Y.bound
    return W


def _solution_set(G2: _Tracked, H2: list[_Tracked], *, kernel: np.ndarray) -> tuple[_Tracked, list[_Tracked]]:
    """A basis of the solutions of G2 x = 0 and, for each h of H2, a solution of G2 x = h.

    The pivots are taken in the ``kernel`` coordinates (those E does not see) first: a
    solution that stays there adds no derivative term, and only the part of h that the
    kernel cannot reach is solved through a dynamic coordinate. Both are exact on the
    structure: the basis is the identity on the coordinates left free.
    """
    r, n = G2.shape
    if r == 0:
        return _Tracked.exact(np.eye(n)), [_zeros(n, h.shape[1]) for h in H2]
    others = np.setdiff1d(np.arange(n), kernel)
    pivots = echelon(G2.value, G2.bound, groups=[kernel, others], noise=NOISE)
    if pivots.rank < r:
        raise no_unique_solution("the algebraic equations are dependent")
    fixed = pivots.cols
    free = np.setdiff1d(np.arange(n), fixed)
    solved = _solve(G2[:, fixed], _stack_columns(G2[:, free], *H2))
    null = _zeros(n, free.size)
    null.value[free, np.arange(free.size)] = 1.0
    null.bound[free, np.arange(free.size)] = 1.0
    null.value[fixed] = -solved.value[:, : free.size]
    null.bound[fixed] = solved.bound[:, : free.size]
    particular, start = [], free.size
    for h in H2:
        p = _zeros(n, h.shape[1])
        p.value[fixed] = solved.value[:, start : start + h.shape[1]]
        p.bound[fixed] = solved.bound[:, start : start + h.shape[1]]
        particular.append(p)
        start += h.shape[1]
    return null, particular
