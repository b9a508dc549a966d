"""Reduce a descriptor  E x' = A x + B u  to state equations in chosen capacitor/inductor states.

The dense, general method: it handles every regular MNA pencil, whatever
the index (capacitor loops, inductor cutsets, controlled sources, nullors,
perfect coupling). Each step compresses the rows of E by an SVD, solves
the algebraic rows that appear, and restricts the unknowns to their
solution set; input derivatives that the algebraic rows bring in are kept
exactly as coefficients of u, u', u'', ... Once E is square and invertible
the remaining coordinates zeta obey an ODE; the physical states are then
picked greedily, in netlist order, from the candidates that are
independent over zeta (Bryant's normal-tree order: the element that comes
first stays a state), and every candidate is written in them. The state
equations follow exactly from these states and relations
(``netc.compiler.states.refinement``); rewritten from zeta (``DenseReduction.realization``)
they are accurate in norm only, the change of coordinates not being orthogonal.

All rank decisions are made after power-of-two row and column
equilibration of the pencil, so circuits that mix pF and MOhm keep their
accuracy.

References
----------
P. R. Bryant, "The order of complexity of electrical networks", Proc. IEE
106C, 1959. D. Estévez Schwarz, C. Tischendorf, "Structural analysis of
electric circuits and consequences for MNA", Int. J. Circuit Theory Appl.
28, 2000.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la

from netc.netlist.diagnostics import CircuitError

from .scaling import equilibrate

__all__ = ["DenseReduction", "Realization", "reduce_dense", "select_states", "trim_orders"]


@dataclass(frozen=True, eq=False)
class Realization:
    """State equations in the selected candidates z, with input derivatives kept.

        z' = A z + sum_k B[k] u^(k),    y = C z + sum_k D[k] u^(k),
        q  = K z + sum_k J[k] u^(k)     for every candidate q (states included).

    ``selected`` indexes the candidates that are states. ``margin`` is the
    largest singular value a rank decision treated as zero, relative to the
    largest kept: near the rank tolerance it means parameters sit close to a
    degeneracy (a coupling k just below 1) and were taken as degenerate.
    """

    selected: tuple[int, ...]
    A: np.ndarray
    B: tuple[np.ndarray, ...]
    C: np.ndarray
    D: tuple[np.ndarray, ...]
    K: np.ndarray
    J: tuple[np.ndarray, ...]
    margin: float = 0.0


def _rank(singular_values: np.ndarray, rtol: float) -> int:
    if singular_values.size == 0 or singular_values[0] == 0:
        return 0
    return int(np.count_nonzero(singular_values > rtol * singular_values[0]))


def _pad(terms: list[np.ndarray], count: int) -> list[np.ndarray]:
    zero = np.zeros_like(terms[0])
    return terms + [zero] * (count - len(terms))


def _singular(message: str) -> CircuitError:
    return CircuitError.at(
        None,
        f"the circuit equations have no unique solution ({message})",
        "look for controlled sources whose gains cancel a loop exactly, or parts "
        "of the circuit fixed only through op-amp inputs",
    )


@dataclass(frozen=True, eq=False)
class _Split:
    """The rank of M, an orthogonal row compression, a generalized inverse and a null basis.

    For the circuit's own E the rank is decided on diag(r) E diag(c), scaled so
    that its rows and columns have entries near 1, which makes the decision
    independent of units (a 100 pF capacitor's row counts as much as a 1 H
    inductor's). The bases always come from the SVD of M itself, so every
    transformation applied to the equations stays orthogonal.
    """

    rank: int
    margin: float
    compress: np.ndarray  # (m, m) orthogonal: compress @ M has its last m - rank rows negligible
    inverse: np.ndarray  # (n, m): M @ inverse @ M = M
    null: np.ndarray  # (n, n - rank), orthonormal, M @ null = 0


def _split(M: np.ndarray, rtol: float, *, equilibrated: bool = False) -> _Split:
    """``equilibrated`` decides the rank on the scaled matrix: right for exact data (the
    circuit's own E), wrong for computed matrices, whose rounding noise scaling would
    promote to a direction."""
    U, s, Vt = la.svd(M)
    if equilibrated:
        r, c = equilibrate(M, M)
        decided = la.svdvals(M * r[:, None] * c)
    else:
        decided = s
    k = _rank(decided, rtol)
    margin = decided[k] / decided[0] if 0 < k < decided.size else 0.0
    inverse = (Vt[:k].T / s[:k]) @ U[:, :k].T
    return _Split(k, margin, U.T, _denoise(inverse), _denoise(Vt[k:].T))


def reduce_pencil(E, A, B, *, rtol):
    """Restrict  E x' = A x + B u  to the coordinates zeta of its finite dynamics.

    Returns ``(V, X, Az, Bz, margin)`` with  x = V zeta + sum_k X[k] u^(k),
    zeta' = Az zeta + sum_k Bz[k] u^(k), and the relative size of the largest
    singular value treated as zero.
    """
    margin = 0.0
    size = A.shape[0]
    V = np.eye(size)
    X = [np.zeros_like(B)]
    H = [B]
    first = True
    while E.shape[0]:
        rows = _split(E, rtol, equilibrated=first)
        first = False
        rank = rows.rank
        if rank == E.shape[1]:
            break
        margin = max(margin, rows.margin)
        T1, T2 = rows.compress[:rank], rows.compress[rank:]
        F1, G1, G2 = _combine((T1, E)), _combine((T1, A)), _combine((T2, A))
        H1, H2 = [_combine((T1, h)) for h in H], [_combine((T2, h)) for h in H]
        algebraic = _split(G2, rtol)
        if algebraic.rank < G2.shape[0]:
            raise _singular("the algebraic equations are dependent")
        solve = _particular_solver(G2, algebraic.inverse, kernel=_split(F1, rtol).null, rtol=rtol)
        particular = [solve(h) for h in H2]
        null = algebraic.null
        order = len(H) + 1
        H1, particular, Xp = _pad(H1, order), _pad(particular, order), _pad(X, order)
        H = [_combine((H1[k],), (-G1, particular[k]), *([(F1, particular[k - 1])] if k else [])) for k in range(order)]
        X = [_combine((Xp[k],), (-V, particular[k])) for k in range(order)]
        E, A, V = _combine((F1, null)), _combine((G1, null)), _combine((V, null))
    if E.shape[0] == 0:
        return V, X, np.zeros((0, 0)), [h[:0] for h in H], margin
    inverse = la.inv(E)
    return V, X, _combine((inverse, A)), [_combine((inverse, h)) for h in H], margin


def _denoise(matrix: np.ndarray, *, rtol: float = 1e-14) -> np.ndarray:
    """``matrix`` (a basis or a generalized inverse from an SVD) with its rounding-level entries,
    relative to the largest in their column, set to zero: structural zeros (a current fixed by
    a source, a node the constraint does not touch) then stay exactly zero downstream."""
    matrix = matrix.copy()
    matrix[np.abs(matrix) <= rtol * np.abs(matrix).max(axis=0, initial=0.0)] = 0.0
    return matrix


def _particular_solver(G2, general, *, kernel, rtol):
    """A solver of G2 x = h that keeps x in ker(F1) (spanned by ``kernel``) wherever it can.

    A solution inside ker(F1) adds no derivative term; only the part of h that
    G2 cannot reach from ker(F1) needs one, and that part is a genuine input
    derivative (a capacitor loop or inductor cutset with a source). Parts below
    the rank tolerance are dropped so that structural zeros stay exact.
    ``general`` is a generalized inverse of G2.
    """
    r = G2.shape[0]
    if kernel.shape[1]:
        reach = _split(G2 @ kernel, rtol)
        inside = _denoise(kernel @ reach.inverse)
        reached = G2 @ inside  # the projector onto what ker(F1) reaches
    else:
        inside = np.zeros((G2.shape[1], r))
        reached = np.zeros((r, r))

    def solve(h):
        rest = h - reached @ h
        scale = np.linalg.norm(h, axis=0)
        rest[:, np.linalg.norm(rest, axis=0) <= rtol * np.maximum(scale, 1e-300)] = 0.0
        return _combine((inside, h - rest), (general, rest))

    return solve


def select_states(T: np.ndarray, scale: np.ndarray, eligible: np.ndarray, *, rtol: float) -> tuple[int, ...]:
    """Greedily pick, in order, the eligible rows of T independent of the rows picked before,
    then, while the dynamic modes are not all covered, the other rows (in netlist order).

    A row counts as independent when its component outside the span of the
    picked rows exceeds ``rtol`` times ``scale`` (the size of the candidate's
    own row in P): rounding noise in a row that is really zero never passes.
    The topological eligibility is a preference, not a veto: the normal tree
    counts a controlled source's output as fixing a voltage (or a current),
    which holds only when its controlling quantity is fixed too. A capacitor
    across an E source driven by a node that itself moves (the secondary of
    an ideal transformer built from E and F) closes a loop of such branches
    yet carries an independent mode, which only the algebra can see.
    """
    basis: list[np.ndarray] = []
    chosen: list[int] = []
    for preferred in (True, False):
        _extend_basis(T, scale, np.flatnonzero(np.asarray(eligible, bool) == preferred), basis, chosen, rtol=rtol)
    return tuple(sorted(chosen))


def _extend_basis(T, scale, rows, basis: list[np.ndarray], chosen: list[int], *, rtol: float) -> None:
    """Add to ``basis`` (orthonormal) and ``chosen`` each of ``rows`` of T independent of the basis."""
    for i in rows.tolist():
        if len(basis) == T.shape[1]:
            return
        row = T[i]
        residual = row.copy()
        for _ in range(2):  # twice is enough (Kahan's re-orthogonalization)
            for b in basis:
                residual = residual - (b @ residual) * b
        norm = np.linalg.norm(residual)
        if norm > rtol * scale[i]:
            basis.append(residual / norm)
            chosen.append(i)


@dataclass(frozen=True, eq=False)
class DenseReduction:
    """The states the dense reduction chose, the relations q = K z + sum_k J[k] u^(k) of every
    candidate, and the coordinates zeta they came from, which give its own state equations
    (``realization``): x = V zeta + sum_k X[k] u^(k) in the equilibrated unknowns (x scaled by
    ``cols``), zeta' = Az zeta + sum_k Bz[k] u^(k), z = Ts zeta + sum_k Z[k] u^(k), and
    x = Vz z + sum_k Xz[k] u^(k)."""

    selected: tuple[int, ...]
    K: np.ndarray
    J: tuple[np.ndarray, ...]
    margin: float
    cols: np.ndarray
    V: np.ndarray
    X: list[np.ndarray]
    Az: np.ndarray
    Bz: list[np.ndarray]
    Ts: np.ndarray
    Tinv: np.ndarray
    Z: list[np.ndarray]
    Vz: np.ndarray
    Xz: list[np.ndarray]

    def realization(self, C, F, D) -> Realization:
        """The state equations in the selected candidates, with outputs y = C x + F x' + D u
        (C, F: (p, N), D: (p, m))."""
        Cs, Fs = (np.asarray(M, dtype=float) * self.cols for M in (C, F))
        D = np.asarray(D, dtype=float)
        V, X, Az, Bz, Ts, Tinv, Z = self.V, self.X, self.Az, self.Bz, self.Ts, self.Tinv, self.Z
        Vz, Xz, order = self.Vz, self.Xz, len(Bz)
        VAz = _combine((V, Az, Tinv))  # x' = VAz z + sum_k (V Bz_k - VAz Z_k) u^(k) + sum_k X_k u^(k+1)
        Ar = _combine((Ts, Az, Tinv))
        B_out = [_combine((Ts, Bz[k]), (-Ar, Z[k]), *([(Z[k - 1],)] if k else [])) for k in range(order)]
        B_out.append(Z[order - 1])
        Cr = _combine((Cs, Vz), (Fs, VAz))
        D_out = [
            _combine((Cs, Xz[k]), (Fs, V, Bz[k]), (-Fs, VAz, Z[k]), *([(Fs, X[k - 1])] if k else [(D,)]))
            for k in range(order)
        ]
        D_out.append(_combine((Fs, X[order - 1])))
        return Realization(self.selected, Ar, trim_orders(B_out), Cr, trim_orders(D_out), self.K, self.J, self.margin)


def reduce_dense(E, A, B, P, *, eligible=None, rtol: float = 1e-10, select_rtol: float = 1e-8) -> DenseReduction:
    """The states and the relations of the candidates q = P x of a descriptor  E x' = A x + B u.

    Parameters
    ----------
    E, A : (N, N) arrays;  B : (N, m);  P : (q, N) candidates
    eligible : (q,) bool, the candidates topology allows as states (default all)
    rtol : relative tolerance of the rank decisions (after equilibration)
    select_rtol : how independent a candidate must be to become a state
    """
    E, A, B, P = (np.asarray(M, dtype=float) for M in (E, A, B, P))
    rows, cols = equilibrate(E, A)
    Es, As, Bs = E * rows[:, None] * cols, A * rows[:, None] * cols, B * rows[:, None]
    Ps = P * cols
    V, X, Az, Bz, margin = reduce_pencil(Es, As, Bs, rtol=rtol)
    n = Az.shape[0]
    T = Ps @ V
    eligible = np.ones(len(P), bool) if eligible is None else np.asarray(eligible, bool)
    selected = select_states(T, np.linalg.norm(Ps, axis=1), eligible, rtol=select_rtol)
    if len(selected) != n:
        raise _singular(f"{n} independent dynamic modes but {len(selected)} independent capacitor/inductor states")
    Ts = T[list(selected)]
    Tinv = la.inv(Ts) if n else np.zeros((0, 0))
    Z = [_combine((Ps[list(selected)], Xk)) for Xk in X]  # z = Ts zeta + sum Z_k u^(k)
    Vz = _combine((V, Tinv))  # x = Vz z + sum Xz_k u^(k)
    Xz = [_combine((X[k],), (-Vz, Z[k])) for k in range(len(Bz))]
    K = _combine((Ps, Vz))
    J = trim_orders([_combine((Ps, Xk)) for Xk in Xz])
    return DenseReduction(selected, K, J, margin, cols, V, X, Az, Bz, Ts, Tinv, Z, Vz, Xz)


def _combine(*terms: tuple[np.ndarray, ...], rtol: float = 1e-12) -> np.ndarray:
    """The sum of the matrix products in ``terms``, with cancellation noise set to zero.

    An entry is kept only when it exceeds ``rtol`` times the same sum taken
    over absolute values: what exact cancellation (a balanced bridge, a
    state the input cannot reach) leaves behind is rounding, not signal.
    """
    value = sum(np.linalg.multi_dot(t) if len(t) > 2 else (t[0] @ t[1] if len(t) == 2 else t[0]) for t in terms)
    bound = sum(
        np.linalg.multi_dot([np.abs(f) for f in t])
        if len(t) > 2
        else (np.abs(t[0]) @ np.abs(t[1]) if len(t) == 2 else np.abs(t[0]))
        for t in terms
    )
    value = np.array(value, dtype=float)
    value[np.abs(value) <= rtol * bound] = 0.0
    return value


def trim_orders(terms: list[np.ndarray]) -> tuple[np.ndarray, ...]:
    """Drop trailing derivative orders that are exactly zero (keep at least the u term)."""
    terms = [np.asarray(t, dtype=float) for t in terms]
    while len(terms) > 1 and not np.any(terms[-1]):
        terms.pop()
    return tuple(terms)
