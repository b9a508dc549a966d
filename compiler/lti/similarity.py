"""Similarity transforms between two realizations of one system, found without powers of A.

``similarity(a, b)`` is the T with x_a = T x_b (seed 000, 6.6 f; seed 001,
property 7), from the orthogonal staircase of one model replayed on the
other, then checked equation by equation.
"""

from __future__ import annotations

import numpy as np

from netc.netlist.diagnostics import CircuitError

from .minimal import staircase
from .model import StateSpace

__all__ = ["NotSimilarError", "similarity"]


class NotSimilarError(CircuitError):
    """Two models are not similar (or no unique similarity transform relates them)."""


def _dense(model: StateSpace):
    return tuple(np.asarray(M, dtype=float) for M in model.dense())


def _replay(Aa, Ba, Ab, Bb, stair) -> np.ndarray:
    """T with T Q = V, V grown from (Aa, Ba) with the staircase coefficients of (Ab, Bb)."""
    Q = stair.basis
    H = Q.T @ Ab @ Q
    edges = np.cumsum((0,) + stair.blocks)
    first = Q[:, : edges[1]].T @ Bb
    V = [Ba @ np.linalg.pinv(first)]
    for j in range(len(stair.blocks) - 1):
        cols = slice(edges[j], edges[j + 1])
        W = Aa @ V[j]
        for i in range(j + 1):
            W = W - V[i] @ H[edges[i] : edges[i + 1], cols]
        V.append(W @ np.linalg.pinv(H[edges[j + 1] : edges[j + 2], cols]))
    return np.hstack(V) @ Q.T


def similarity(model_a: StateSpace, model_b: StateSpace, *, rtol: float = 1e-8) -> np.ndarray:
    """The similarity transform T between two realizations: T^-1 A T = A', T^-1 B = B', C T = C', D = D'.

    ``model_a`` is (A, B, C, D) and ``model_b`` is (A', B', C', D'); the
    states are related by x_a = T x_b (seed 000, 6.6 f; seed 001, property 7).
    T is unique when ``model_b`` is controllable or observable. It is found
    without powers of A: the orthogonal staircase of (A', B') gives
    block-Hessenberg coefficients, and the same recurrence run on (A, B)
    gives T Q = V column block by column block (the observability dual when
    (A', B') is not controllable). Then T is checked: each equation must hold
    to ``rtol`` relative to the sizes of its terms.

    Raises
    ------
    NotSimilarError
        When the models are not similar (different sizes, D, controllability
        ranks, or a T that fails the checks, with the failing equation and by
        how much), or when neither controllability nor observability makes T unique.

    Examples
    --------
    Seed 000, exercise 6.4: the observable and the Jordan forms of (s^2 - 2)/(s^2 + 2s + 1).

    >>> from netc.compiler.lti.realization import jordan_form, observable_form
    >>> a, b = observable_form([1, 0, -2], [1, 2, 1]), jordan_form([1, 0, -2], [1, 2, 1])
    >>> T = similarity(a, b)
    >>> np.allclose(np.linalg.solve(T, a.A @ T), b.A), np.allclose(a.C @ T, b.C)
    (True, True)
    """
    Aa, Ba, Ca, Da = _dense(model_a)
    Ab, Bb, Cb, Db = _dense(model_b)
    if model_a.shape != model_b.shape:
        raise NotSimilarError.at(
            None, f"the models have different sizes (states, inputs, outputs): {model_a.shape} and {model_b.shape}"
        )
    if not np.allclose(Da, Db, rtol=rtol, atol=rtol * max(np.abs(Da).max(initial=0.0), 1e-300)):
        raise NotSimilarError.at(None, "the models have different direct terms D: no change of state changes D")
    n = Aa.shape[0]
    if n == 0:
        return np.zeros((0, 0))
    sa, sb = staircase(Aa, Ba), staircase(Ab, Bb)
    if sa.rank != sb.rank:
        raise NotSimilarError.at(
            None, f"the controllable subspaces have different dimensions ({sa.rank} and {sb.rank}): not similar"
        )
    oa, ob = staircase(Aa.T, Ca.T), staircase(Ab.T, Cb.T)
    if oa.rank != ob.rank:
        raise NotSimilarError.at(
            None, f"the observable parts have different dimensions ({oa.rank} and {ob.rank}): not similar"
        )
    if sb.rank == n:
        T = _replay(Aa, Ba, Ab, Bb, sb)
    elif ob.rank == n:
        S = _replay(Aa.T, Ca.T, Ab.T, Cb.T, ob)  # S = T^-T maps the duals
        T = _inverse(S).T
    else:
        raise NotSimilarError.at(
            None,
            f"the models are neither controllable nor observable (ranks {sb.rank} and {ob.rank} of {n}): "
            "a similarity transform, if there is one, is not unique",
            "compare their minimal realizations: model.minimal()",
        )
    _check(T, Aa, Ba, Ca, Ab, Bb, Cb, rtol)
    return T


def _inverse(S: np.ndarray) -> np.ndarray:
    if not np.all(np.isfinite(S)) or np.linalg.cond(S) > 1e12:
        raise NotSimilarError.at(None, "no invertible T maps one model onto the other: not similar")
    return np.linalg.inv(S)


def _check(T, Aa, Ba, Ca, Ab, Bb, Cb, rtol) -> None:
    norm = np.linalg.norm
    if not np.all(np.isfinite(T)) or np.linalg.cond(T) > 1e12:
        raise NotSimilarError.at(None, "no invertible T maps one model onto the other: not similar")
    t = norm(T)
    checks = (
        ("T^-1 A T = A'", norm(Aa @ T - T @ Ab), (norm(Aa) + norm(Ab)) * t),
        ("T^-1 B = B'", norm(T @ Bb - Ba), norm(Ba) + t * norm(Bb)),
        ("C T = C'", norm(Ca @ T - Cb), norm(Ca) * t + norm(Cb)),
    )
    for name, residual, size in checks:
        if residual > rtol * max(size, 1e-300):
            raise NotSimilarError.at(
                None,
                f"the models are not similar: the best T leaves {name} wrong by {residual / max(size, 1e-300):.3g} "
                f"(relative; tolerance {rtol:g})",
            )
