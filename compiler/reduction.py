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
first stays a state), and the equations are rewritten in them.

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

from netlist.diagnostics import CircuitError

__all__ = ["Realization", "equilibrate", "reduce_dense", "select_states"]


@dataclass(frozen=True, eq=False)
class Realization:
    """State equations in the selected candidates z, with input derivatives kept.

        z' = A z + sum_k B[k] u^(k),    y = C z + sum_k D[k] u^(k),
        q  = K z + sum_k J[k] u^(k)     for every candidate q (states included).

    ``selected`` indexes the candidates that are states.
    """

    selected: tuple[int, ...]
    A: np.ndarray
    B: tuple[np.ndarray, ...]
    C: np.ndarray
    D: tuple[np.ndarray, ...]
    K: np.ndarray
    J: tuple[np.ndarray, ...]


def _pow2(values: np.ndarray) -> np.ndarray:
    values = np.where(values > 0, values, 1.0)
    return np.exp2(-np.round(np.log2(values)))


def equilibrate(E: np.ndarray, A: np.ndarray, *, passes: int = 4) -> tuple[np.ndarray, np.ndarray]:
    """Row and column scalings (powers of two) that bring the entries of [E, A] near 1."""
    n_rows, n_cols = A.shape
    rows, cols = np.ones(n_rows), np.ones(n_cols)
    magnitude = np.maximum(np.abs(E), np.abs(A))
    for _ in range(passes):
        scaled = magnitude * rows[:, None] * cols[None, :]
        rows *= _pow2(scaled.max(axis=1, initial=0.0))
        scaled = magnitude * rows[:, None] * cols[None, :]
        cols *= _pow2(scaled.max(axis=0, initial=0.0))
    return rows, cols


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


def reduce_pencil(E, A, B, *, rtol):
    """Restrict  E x' = A x + B u  to the coordinates zeta of its finite dynamics.

    Returns ``(V, X, Az, Bz)`` with  x = V zeta + sum_k X[k] u^(k)  and
    zeta' = Az zeta + sum_k Bz[k] u^(k).
    """
    size = A.shape[0]
    V = np.eye(size)
    X = [np.zeros_like(B)]
    H = [B]
    while E.shape[0]:
        U, s, _ = la.svd(E)
        rank = _rank(s, rtol)
        if rank == E.shape[1]:
            break
        U1, U2 = U[:, :rank], U[:, rank:]
        F1, G1, G2 = U1.T @ E, U1.T @ A, U2.T @ A
        H1, H2 = [U1.T @ h for h in H], [U2.T @ h for h in H]
        W, s2, Zt = la.svd(G2)
        if _rank(s2, rtol) < G2.shape[0]:
            raise _singular("the algebraic equations are dependent")
        null = Zt[G2.shape[0]:].T
        solve = _particular_solver(G2, W, s2, Zt, Zt_kernel=la.null_space(F1, rcond=rtol), rtol=rtol)
        particular = [solve(h) for h in H2]
        order = len(H) + 1
        H1, particular, Xp = _pad(H1, order), _pad(particular, order), _pad(X, order)
        H = [H1[k] - G1 @ particular[k] + (F1 @ particular[k - 1] if k else 0) for k in range(order)]
        X = [Xp[k] - V @ particular[k] for k in range(order)]
        E, A, V = F1 @ null, G1 @ null, V @ null
    if E.shape[0] == 0:
        return V, X, np.zeros((0, 0)), [h[:0] for h in H]
    lu = la.lu_factor(E)
    return V, X, la.lu_solve(lu, A), [la.lu_solve(lu, h) for h in H]


def _particular_solver(G2, W, s2, Zt, *, Zt_kernel, rtol):
    """A solver of G2 x = h that keeps x in ker(F1) wherever it can.

    A solution inside ker(F1) adds no derivative term; only the part of h that
    G2 cannot reach from ker(F1) needs one, and that part is a genuine input
    derivative (a capacitor loop or inductor cutset with a source). Parts below
    the rank tolerance are dropped so that structural zeros stay exact.
    """
    r = G2.shape[0]
    general = (Zt[:r].T / s2) @ W.T
    Y = G2 @ Zt_kernel
    if Y.size:
        Wy, sy, Zy = la.svd(Y, full_matrices=False)
        ry = _rank(sy, rtol)
        Wy, sy, Zy = Wy[:, :ry], sy[:ry], Zy[:ry]
    else:
        Wy, sy, Zy = np.zeros((r, 0)), np.zeros(0), np.zeros((0, 0))
    inside = Zt_kernel @ ((Zy.T / sy) @ Wy.T) if sy.size else np.zeros((G2.shape[1], r))

    def solve(h):
        reached = Wy @ (Wy.T @ h)
        rest = h - reached
        scale = np.linalg.norm(h, axis=0)
        rest[:, np.linalg.norm(rest, axis=0) <= rtol * scale] = 0.0
        return inside @ (h - rest) + general @ rest

    return solve


def select_states(T: np.ndarray, *, rtol: float) -> tuple[int, ...]:
    """Greedily pick, in order, the rows of T that are independent of the rows picked before."""
    basis: list[np.ndarray] = []
    chosen = []
    for i, row in enumerate(T):
        norm = np.linalg.norm(row)
        if norm == 0 or len(basis) == T.shape[1]:
            continue
        residual = row / norm
        for _ in range(2):  # twice is enough (Kahan's re-orthogonalization)
            for b in basis:
                residual = residual - (b @ residual) * b
        if np.linalg.norm(residual) > rtol:
            basis.append(residual / np.linalg.norm(residual))
            chosen.append(i)
    return tuple(chosen)


def reduce_dense(E, A, B, P, C, F, D, *, rtol: float = 1e-10, select_rtol: float = 1e-8) -> Realization:
    """State equations of a descriptor in the candidate states q = P x.

    Parameters
    ----------
    E, A : (N, N) arrays;  B : (N, m);  P : (q, N) candidates;
    C, F : (p, N), D : (p, m) outputs  y = C x + F x' + D u
    rtol : relative tolerance of the rank decisions (after equilibration)
    select_rtol : how independent a candidate must be to become a state
    """
    E, A, B, P, C, F, D = (np.asarray(M, dtype=float) for M in (E, A, B, P, C, F, D))
    rows, cols = equilibrate(E, A)
    Es, As, Bs = E * rows[:, None] * cols, A * rows[:, None] * cols, B * rows[:, None]
    Ps, Cs, Fs = P * cols, C * cols, F * cols
    V, X, Az, Bz = reduce_pencil(Es, As, Bs, rtol=rtol)
    n = Az.shape[0]
    T = Ps @ V
    selected = select_states(T, rtol=select_rtol)
    if len(selected) != n:
        raise _singular(f"{n} independent dynamic modes but {len(selected)} independent capacitor/inductor states")
    Ts = T[list(selected)]
    lu = la.lu_factor(Ts) if n else None

    def right_solve(M):  # M Ts^-1
        return la.lu_solve(lu, M.T, trans=1).T if n else np.zeros((M.shape[0], 0))

    order = len(Bz)
    Z = [Ps[list(selected)] @ Xk for Xk in X]  # z = Ts zeta + sum Z_k u^(k)
    Ar = right_solve(Ts @ Az)
    B_out = [Ts @ Bz[k] - Ar @ Z[k] + (Z[k - 1] if k else 0) for k in range(order)]
    B_out.append(Z[order - 1])
    Vz = right_solve(V)  # x = Vz z + sum Xz_k u^(k)
    Xz = [X[k] - Vz @ Z[k] for k in range(order)]
    # x' = V Az Ts^-1 z + sum_k (V Bz_k - V Az Ts^-1 Z_k) u^(k) + sum_k X_k u^(k+1)
    VAz = V @ right_solve(Az) if n else np.zeros((V.shape[0], 0))
    Cr = Cs @ Vz + Fs @ VAz
    D_out = [
        Cs @ Xz[k] + Fs @ (V @ Bz[k] - VAz @ Z[k]) + (Fs @ X[k - 1] if k else 0) + (D if k == 0 else 0)
        for k in range(order)
    ]
    D_out.append(Fs @ X[order - 1])
    K = Ps @ Vz
    J = [Ps @ Xz[k] for k in range(order)]
    return Realization(selected, Ar, _trim(B_out), Cr, _trim(D_out), K, _trim(J))


def _trim(terms: list[np.ndarray]) -> tuple[np.ndarray, ...]:
    """Drop trailing derivative orders that are exactly zero (keep at least the u term)."""
    terms = [np.asarray(t, dtype=float) for t in terms]
    while len(terms) > 1 and not np.any(terms[-1]):
        terms.pop()
    return tuple(terms)
