"""Remove input derivatives from the state equations by a change of state.

A voltage source in a capacitor loop (or a current source in an inductor
cutset) gives  z' = A z + B0 u + B1 u' + ...  The state
x~ = z - G1 u - G2 u' - ...  with  G_k = B_k + A G_{k+1}  obeys
x~' = A x~ + (B0 + A G1) u, and every output becomes
y = C x~ + sum_k (D_k + C G_{k+1}) u^(k). Outputs left with a u' term
cannot be written as C x + D u; they are reported, never dropped silently.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .reduction import Realization

__all__ = ["ShiftedModel", "remove_input_derivatives"]


@dataclass(frozen=True, eq=False)
class ShiftedModel:
    """x~' = A x~ + B u,  y = C x~ + sum_k D[k] u^(k),  x~ = z - shift u - sum_k higher[k-1] u^(k).

    ``D[k]`` for k >= 1 are the derivative feedthroughs left in the outputs;
    ``shift`` is None when zero, ``higher`` is empty unless the physical state
    itself depends on input derivatives (perfectly coupled inductors carrying
    a capacitor's current, for instance): then x~ is no physical state, and
    only the transfer functions are meaningful.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: tuple[np.ndarray, ...]
    shift: np.ndarray | None
    higher: tuple[np.ndarray, ...] = ()

    def derivative_outputs(self) -> dict[int, list[tuple[int, int]]]:
        """Output row -> [(input column, derivative order)] of the nonzero u^(k) terms, k >= 1."""
        found: dict[int, list[tuple[int, int]]] = {}
        for k, Dk in enumerate(self.D[1:], start=1):
            for i, j in zip(*np.nonzero(Dk)):
                found.setdefault(int(i), []).append((int(j), k))
        return found


def _clean(terms, scale: np.ndarray, rate: float, *, rtol: float) -> list[np.ndarray]:
    """Zero the entries of the k-th derivative terms that are rounding noise.

    A u^(k) coefficient is compared with what an exact one would weigh:
    ``scale`` (the entry's size for u itself) times rate^-k.
    """
    rate = rate if rate > 0 else 1.0
    cleaned = [np.array(terms[0], dtype=float)]
    for k, term in enumerate(terms[1:], start=1):
        term = np.array(term, dtype=float)
        term[np.abs(term) <= rtol * scale * rate ** (-k)] = 0.0
        cleaned.append(term)
    return cleaned


def _pad(terms: list[np.ndarray], count: int) -> list[np.ndarray]:
    return terms + [np.zeros_like(terms[0])] * (count - len(terms))


def remove_input_derivatives(realization: Realization, rate: float, *, rtol: float = 1e-9) -> ShiftedModel:
    """The model in x~ = z - G1 u (G1 = 0 when the equations have no input derivatives).

    Parameters
    ----------
    realization : state equations with input-derivative terms
    rate : a typical rate of the circuit [1/s], the scale of d/dt
    rtol : entries of derivative terms below ``rtol`` times their natural
        scale are rounding noise and are set to zero
    """
    A, C = realization.A, realization.C
    # each state's equation at its own size: the rounding of a row comes from that row's terms, and a slow
    # state's derivative terms judged by the fastest row's were zeroed (BUGS.md #16: 2e-5 of an output's scale)
    B_scale = np.abs(realization.B[0]).max(axis=1, initial=0.0) + np.abs(A).max(axis=1, initial=0.0)
    B_scale = np.broadcast_to(np.maximum(B_scale, 1e-300)[:, None], realization.B[0].shape)
    B_terms = _clean(list(realization.B), B_scale, rate, rtol=rtol)
    order = max(len(B_terms), len(realization.D))
    B_terms = _pad(B_terms, order)
    shifts = [np.zeros_like(B_terms[0]) for _ in range(order + 1)]  # shifts[k] = G_k, G_0 unused
    for k in range(order - 1, 0, -1):
        shifts[k] = B_terms[k] + A @ shifts[k + 1]
    B = B_terms[0] + A @ shifts[1]
    D_terms = _pad(list(realization.D), order)
    D = [D_terms[k] + C @ shifts[k + 1] for k in range(order)]
    size = np.abs(D[0]) + np.abs(C).max(axis=1, initial=0.0)[:, None] * (
        np.abs(B).max(axis=0, initial=0.0)[None, :] / rate + np.abs(shifts[1]).max(axis=0, initial=0.0)[None, :]
    )
    D = _clean(D, size, rate, rtol=rtol)
    while len(D) > 1 and not D[-1].any():
        D.pop()
    higher = list(shifts[2 : order + 1])
    while higher and not higher[-1].any():
        higher.pop()
    shift = shifts[1] if shifts[1].any() else None
    return ShiftedModel(A, B, C, tuple(D), shift, tuple(higher))
