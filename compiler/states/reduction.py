"""Reduce a descriptor  E x' = A x + B u  to state equations in chosen capacitor/inductor states.

The dense, general method: it handles every regular MNA pencil, whatever
the index (capacitor loops, inductor cutsets, controlled sources, nullors,
perfect coupling). ``netc.compiler.states.pencil`` separates the algebraic
rows of E by exact elimination, solves them, and restricts the unknowns to
their solution set, step by step; input derivatives that the algebraic rows
bring in are kept exactly as coefficients of u, u', u'', ... Once E is square and invertible
the remaining coordinates zeta obey an ODE; the physical states are then
picked greedily from the candidates that are independent over zeta, those
the normal tree keeps first (``normal_tree.topological_states``: the element
that comes first stays a state, but where compile grows another tree), the
rest in netlist order, and every candidate is written in them. The state
equations follow exactly from these states and relations
(``netc.compiler.states.refinement``); rewritten from zeta (``DenseReduction.realization``)
they are accurate in norm only, the change of coordinates not being orthogonal.

The pencil is equilibrated by powers of two first (exact), so that the
candidates' rows of P weigh alike in the choice of states whatever the units.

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

from .pencil import no_unique_solution, reduce_pencil
from .scaling import equilibrate

__all__ = ["DenseReduction", "Realization", "reduce_dense", "select_states", "trim_orders"]


@dataclass(frozen=True, eq=False)
class Realization:
    """State equations in the selected candidates z, with input derivatives kept.

        z' = A z + sum_k B[k] u^(k),    y = C z + sum_k D[k] u^(k),
        q  = K z + sum_k J[k] u^(k)     for every candidate q (states included).

    ``selected`` indexes the candidates that are states. ``margin`` is how
    close (relative) the parameters sat to a degeneracy that a rank decision
    took as exact (a coupling k just below 1); 0 where only exact
    cancellation was taken as zero, as ``netc.compiler.states.pencil`` does.
    """

    selected: tuple[int, ...]
    A: np.ndarray
    B: tuple[np.ndarray, ...]
    C: np.ndarray
    D: tuple[np.ndarray, ...]
    K: np.ndarray
    J: tuple[np.ndarray, ...]
    margin: float = 0.0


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


def reduce_dense(E, A, B, P, *, eligible=None, rank: int | None = None, select_rtol: float = 1e-8) -> DenseReduction:
    """The states and the relations of the candidates q = P x of a descriptor  E x' = A x + B u.

    Parameters
    ----------
    E, A : (N, N) arrays;  B : (N, m);  P : (q, N) candidates
    eligible : (q,) bool, the candidates topology allows as states (default all)
    rank : E's rank where the topology fixes it (``netc.compiler.states.normal_tree.dynamic_rank``)
    select_rtol : how independent a candidate must be to become a state
    """
    E, A, B, P = (np.asarray(M, dtype=float) for M in (E, A, B, P))
    rows, cols = equilibrate(E, A)
    Es, As, Bs = E * rows[:, None] * cols, A * rows[:, None] * cols, B * rows[:, None]
    Ps = P * cols
    V, X, Az, Bz = reduce_pencil(Es, As, Bs, rank=rank)
    n = Az.shape[0]
    T = Ps @ V
    eligible = np.ones(len(P), bool) if eligible is None else np.asarray(eligible, bool)
    selected = select_states(T, np.linalg.norm(Ps, axis=1), eligible, rtol=select_rtol)
    if len(selected) != n:
        raise no_unique_solution(
            f"{n} independent dynamic modes but {len(selected)} independent capacitor/inductor states"
        )
    Ts = T[list(selected)]
    Tinv = la.inv(Ts) if n else np.zeros((0, 0))
    Z = [_combine((Ps[list(selected)], Xk)) for Xk in X]  # z = Ts zeta + sum Z_k u^(k)
    Vz = _combine((V, Tinv))  # x = Vz z + sum Xz_k u^(k)
    Xz = [_combine((X[k],), (-Vz, Z[k])) for k in range(len(Bz))]
    K = _combine((Ps, Vz))
    J = trim_orders([_combine((Ps, Xk)) for Xk in Xz])
    return DenseReduction(selected, K, J, 0.0, cols, V, X, Az, Bz, Ts, Tinv, Z, Vz, Xz)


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
