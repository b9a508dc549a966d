"""The Kalman decomposition: the four parts of a model, its hidden modes classified and located, its minimal part.

The ranks and the located modes come from ``netc.compiler.lti.controllability``
(orthogonal staircases on the balanced model, PBH vectors in energy
coordinates); the minimal part is ``StateSpace.minimal``. A natural
frequency of A is hidden as often as its multiplicity in A exceeds its
multiplicity in the minimal realization, and each hidden occurrence is
uncontrollable, unobservable or both (``hidden_modes``).

References
----------
R. E. Kalman, "Mathematical description of linear dynamical systems",
SIAM J. Control 1(2), 1963.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la

from .controllability import (
    Controllability,
    HiddenMode,
    Observability,
    _complement,
    controllability,
    grouped_modes,
    observability,
    state_scales,
)
from .model import StateSpace

__all__ = ["KalmanDecomposition", "kalman", "hidden_modes", "minimal_model"]


def _dimensions(ctrb: Controllability, obsv: Observability, order: int, rtol: float) -> dict[str, int]:
    """The four parts' sizes from one set of rank decisions, each a size of its own block.

    With Rc the controllable and N the unobservable subspace (both bases on
    the same balanced model): the controllable-observable part is the
    minimal realization's ``order`` (the observable part of Rc, found inside
    Rc), the controllable-unobservable part the rest of Rc; the
    uncontrollable-unobservable part is the rank of N projected on the
    orthogonal complement of Rc (the directions of N outside Rc; sines of
    principal angles counted above ``sqrt(rtol)``, the staircase's bound for
    a clear decision), and the uncontrollable-observable part the rest of
    that complement. No size is then negative and the four sum to n, whatever
    the two staircases decided.
    """
    n, nc = ctrb.size, ctrb.rank
    outside = _complement(ctrb.balanced)
    unobservable = _complement(obsv.balanced)
    both = 0
    if outside.shape[1] and unobservable.shape[1]:
        both = int(np.count_nonzero(la.svdvals(outside.T @ unobservable) > np.sqrt(rtol)))
    return {
        "controllable_observable": order,
        "controllable_unobservable": nc - order,
        "uncontrollable_observable": n - nc - both,
        "uncontrollable_unobservable": both,
    }


def hidden_modes(model: StateSpace, *, rtol: float = 1e-10, scales=None) -> tuple[HiddenMode, ...]:
    """The natural frequencies of ``model`` not in its transfer matrix, each classified and located.

    The count of a frequency p in each of Kalman's four parts follows from
    its multiplicities in A (total), in the uncontrollable part (u), in the
    unobservable part (o) and in the minimal realization (m): both ways
    u + o + m - total, uncontrollable only u - both, unobservable only o - both.
    """
    return kalman(model, rtol=rtol, scales=scales).hidden


@dataclass(frozen=True, eq=False)
class KalmanDecomposition:
    """Controllability, observability, the four parts' sizes, the hidden modes and the minimal model.

    Attributes
    ----------
    controllability, observability : ``Controllability`` and ``Observability``
    dimensions : sizes of the controllable-observable, controllable-unobservable,
        uncontrollable-observable and uncontrollable-unobservable parts
    hidden : every hidden mode, classified and located
    minimal : the controllable and observable part (``minimal_model``)
    """

    controllability: Controllability
    observability: Observability
    dimensions: dict[str, int]
    hidden: tuple[HiddenMode, ...]
    minimal: StateSpace

    def to_json(self) -> dict:
        def part(p, label):
            return {
                "rank": p.rank,
                "states": p.size,
                "rtol": p.rtol,
                "tolerance": p.tolerance,
                "margin": {"smallest_kept": p.margin[0], "largest_dropped": p.margin[1]},
                "matrix": p.matrix.tolist(),
                label: [m.to_json() for m in p.modes],
            }

        return {
            "controllability": part(self.controllability, "uncontrollable_modes"),
            "observability": part(self.observability, "unobservable_modes"),
            "dimensions": self.dimensions,
            "hidden_modes": [m.to_json() for m in self.hidden],
            "minimal": self.minimal.to_json(),
        }


def _count_near(value: complex, values: np.ndarray, tol: float) -> int:
    return int(np.count_nonzero(np.abs(values - value) <= tol)) if values.size else 0


def kalman(model: StateSpace, *, rtol: float = 1e-10, scales=None) -> KalmanDecomposition:
    """The Kalman decomposition of ``model``: which modes are hidden, how, where; and the minimal part.

    Examples
    --------
    >>> import netc
    >>> k = kalman(netc.compile(netc.load("samples/s1_ex1_11_rrlc_cancellation.cir")))
    >>> k.dimensions["controllable_observable"], [m.kind for m in k.hidden], k.minimal.shape
    (1, ['uncontrollable'], (1, 1, 1))
    """
    A, B, C, _ = (np.asarray(M, dtype=float) for M in model.dense())
    n = A.shape[0]
    weights = state_scales(model, scales)
    ctrb = controllability(model, rtol=rtol, scales=weights)
    obsv = observability(model, rtol=rtol, scales=weights)
    minimal = minimal_model(model, rtol=rtol)
    Am = np.asarray(minimal.dense()[0])
    total = la.eigvals(A) if n else np.zeros(0, complex)
    kept = la.eigvals(Am) if Am.size else np.zeros(0, complex)
    unc = np.array([m.value for m in ctrb.modes for _ in range(m.multiplicity)], dtype=complex)
    uno = np.array([m.value for m in obsv.modes for _ in range(m.multiplicity)], dtype=complex)
    unc, uno = np.concatenate([unc, np.conj(unc[unc.imag > 0])]), np.concatenate([uno, np.conj(uno[uno.imag > 0])])
    scale = max(np.abs(total).max(initial=0.0), 1e-300)
    hidden = []
    for value, count in grouped_modes(total):
        tol = 1e-6 * max(abs(value), scale * 1e-6) + (1e-4 * abs(value) if count > 1 else 0.0)
        u, o, m = (_count_near(value, v, tol) for v in (unc, uno, kept))
        both = max(0, min(u, o, u + o + m - count))
        if count - m <= 0:
            continue
        left = next((md.weights for md in ctrb.modes if abs(md.value - value) <= tol), ())
        right = next((md.weights for md in obsv.modes if abs(md.value - value) <= tol), ())
        for k, uncontrollable, unobservable, located in (
            (u - both, True, False, left),
            (o - both, False, True, right),
            (both, True, True, right or left),
        ):
            if k > 0:
                hidden.append(HiddenMode(value, k, uncontrollable, unobservable, located))
    dimensions = _dimensions(ctrb, obsv, Am.shape[0], rtol)
    return KalmanDecomposition(ctrb, obsv, dimensions, tuple(hidden), minimal)


def minimal_model(model: StateSpace, *, rtol: float = 1e-10) -> StateSpace:
    """The controllable and observable part of ``model``, with the same transfer matrix (``StateSpace.minimal``)."""
    return model.minimal(rtol=rtol)
