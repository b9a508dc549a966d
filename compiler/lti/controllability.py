"""Controllability and observability of a model: ranks, and the hidden modes with the states that carry them.

Rank decisions come from the orthogonal staircase of ``netc.compiler.lti.minimal``
on the model balanced by a diagonal similarity (powers of two) of A with B
and C together, the one ``StateSpace.minimal`` decides on, never from
the rank of [B AB ... A^(n-1) B], whose columns lose small directions in
floating point; that matrix is kept for display. The modes the input cannot
reach are the eigenvalues of A on the complement of the controllable
subspace; those the output cannot see, on the unobservable subspace.

A hidden mode is located by its Popov-Belevitch-Hautus vector: the left
null vector w of [A - pI, B] for an uncontrollable mode (the combination of
states the input cannot move), the right null vector v of [A - pI; C] for
an unobservable one (the motion the output does not show). Its weights are
the shares of |w_k|^2 (or |v_k|^2) per state, measured in energy
coordinates when the capacitances and inductances are known (sqrt(C) v_C,
sqrt(L) i_L), so that a capacitor and an inductor holding the same energy
weigh the same.

References
----------
R. E. Kalman, "Mathematical description of linear dynamical systems",
SIAM J. Control 1(2), 1963. M. L. J. Hautus, "Controllability and
observability conditions of linear autonomous systems", 1969. A. Varga,
"Computation of irreducible generalized state-space realizations", 1990.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import scipy.linalg as la

from .minimal import _balance, reachable
from .model import StateSpace
from .roots import group_roots

__all__ = ["HiddenMode", "Controllability", "Observability", "controllability", "observability", "state_element"]

#: the share of a mode below which a state is not said to carry it
SIGNIFICANT = 0.05


def state_element(state: str) -> str | None:
    """The capacitor or inductor behind a state name (``v_C1`` -> ``C1``), or None."""
    if state.startswith(("v_", "i_")) and len(state) > 2:
        return state[2:]
    return None


@dataclass(frozen=True)
class HiddenMode:
    """A natural frequency of the model that the transfer function does not show.

    Attributes
    ----------
    value : the eigenvalue of A [rad/s] (for a complex pair, the one with Im > 0)
    multiplicity : how many times it is hidden
    uncontrollable, unobservable : which way it is hidden
    weights : (state, share) pairs, largest first, the shares summing to 1
        (see the module docstring); empty when not located
    """

    value: complex
    multiplicity: int
    uncontrollable: bool
    unobservable: bool
    weights: tuple[tuple[str, float], ...] = ()

    @property
    def kind(self) -> str:
        if self.uncontrollable and self.unobservable:
            return "uncontrollable and unobservable"
        return "uncontrollable" if self.uncontrollable else "unobservable"

    @property
    def states(self) -> tuple[str, ...]:
        """The states that carry the mode: share at least ``SIGNIFICANT`` (at least the largest)."""
        chosen = [s for s, w in self.weights if w >= SIGNIFICANT]
        return tuple(chosen or [s for s, _ in self.weights[:1]])

    @property
    def elements(self) -> tuple[str, ...]:
        """The capacitors and inductors behind ``states`` (states of other models are skipped)."""
        return tuple(e for e in (state_element(s) for s in self.states) if e)

    def to_json(self) -> dict:
        return {
            "value": [float(self.value.real) + 0.0, float(self.value.imag) + 0.0],
            "multiplicity": self.multiplicity,
            "kind": self.kind,
            "weights": {s: w for s, w in self.weights},
            "elements": list(self.elements),
        }


@dataclass(frozen=True, eq=False)
class _Subspace:
    """What controllability and observability share."""

    A: np.ndarray = field(repr=False)  # A, or A^T for observability
    M: np.ndarray = field(repr=False)  # B, or C^T for observability
    rank: int
    rtol: float
    tolerance: float
    margin: tuple[float, float]
    basis: np.ndarray = field(repr=False)
    modes: tuple[HiddenMode, ...]
    balanced: np.ndarray = field(repr=False)  # the basis in the coordinates of the balanced model

    @property
    def size(self) -> int:
        return self.A.shape[0]

    @property
    def complete(self) -> bool:
        """True when the rank is the number of states."""
        return self.rank == self.size

    def _krylov(self) -> np.ndarray:
        blocks, block = [], self.M
        for _ in range(self.size):
            blocks.append(block)
            block = self.A @ block
        return np.hstack(blocks) if blocks else np.zeros((self.size, 0))


class Controllability(_Subspace):
    """The controllability of (A, B).

    Attributes
    ----------
    rank : the dimension of the controllable subspace (orthogonal staircase, hidden modes checked)
    rtol, tolerance : the relative tolerance and the absolute threshold it
        gave on the balanced model's singular values (``netc.compiler.lti.minimal``)
    margin : (smallest kept, largest dropped) singular value of the staircase
    basis : (n, rank) orthonormal basis of the controllable subspace
    modes : the uncontrollable modes, located (``HiddenMode``)
    balanced : the basis in the coordinates of the model balanced with its B and C
        (``netc.compiler.lti.minimal.balance``), where the Kalman decomposition compares subspaces
    matrix : [B AB ... A^(n-1) B], for display (its computed rank may disagree
        with ``rank`` when the model is badly scaled)
    """

    @cached_property
    def matrix(self) -> np.ndarray:
        return self._krylov()


class Observability(_Subspace):
    """The observability of (A, C); as ``Controllability`` with

    Attributes
    ----------
    basis : (n, rank) orthonormal basis of the orthogonal complement of the unobservable subspace
    modes : the unobservable modes, located
    matrix : [C; CA; ...; CA^(n-1)], for display
    """

    @cached_property
    def matrix(self) -> np.ndarray:
        return self._krylov().T


def _dense(model: StateSpace):
    return tuple(np.asarray(M, dtype=float) for M in model.dense())


def _complement(Q: np.ndarray) -> np.ndarray:
    n, r = Q.shape
    if r == 0:
        return np.eye(n)
    full = la.qr(Q, mode="full")[0]
    return full[:, r:]


def _hidden_values(Ab: np.ndarray, basis: np.ndarray) -> np.ndarray:
    P = _complement(basis)
    return la.eigvals(P.T @ Ab @ P) if P.shape[1] else np.zeros(0, complex)


def _weights(vectors: np.ndarray, names: Sequence[str]) -> tuple[tuple[str, float], ...]:
    power = np.sum(np.abs(vectors) ** 2, axis=1)
    total = power.sum()
    if not total > 0:
        return ()
    shares = power / total
    order = np.argsort(-shares, kind="stable")
    return tuple((names[k], float(shares[k])) for k in order if shares[k] > 1e-12)


def _null_vectors(M: np.ndarray, multiplicity: int, side: str) -> np.ndarray:
    """Left (side="left") or right null vectors of M: those of its smallest singular values."""
    U, s, Vh = la.svd(M)
    scale = s[0] if s.size and s[0] > 0 else 1.0
    small = int(np.count_nonzero(s <= 1e-6 * scale))
    count = max(1, min(multiplicity, small))
    if side == "left":
        return U[:, M.shape[0] - count :] if s.size >= M.shape[0] else U[:, s.size - count :]
    rows = Vh[Vh.shape[0] - count :] if s.size >= M.shape[1] else Vh[s.size - count : s.size]
    return rows.conj().T


def _locate(A, M, value, multiplicity, names, scales, side) -> tuple[tuple[str, float], ...]:
    """The PBH vector of ``value`` in energy coordinates: left for (A, B) (side "left"), right for (A, C)."""
    n = A.shape[0]
    if side == "left":
        vectors = _null_vectors(np.hstack([A - value * np.eye(n), M]), multiplicity, "left")
        vectors = vectors / scales[:, None]  # a covector: w_energy = w / sqrt(C)
    else:
        vectors = _null_vectors(np.vstack([A - value * np.eye(n), M]), multiplicity, "right")
        vectors = vectors * scales[:, None]  # a vector: v_energy = sqrt(C) v
    return _weights(vectors, names)


def grouped_modes(values: np.ndarray) -> list[tuple[complex, int]]:
    """Eigenvalues with their multiplicities, real ones exactly real, each complex pair once (Im > 0)."""
    groups = []
    for value, k in group_roots(values):
        if abs(value.imag) <= 1e-9 * max(abs(value), 1e-300):
            value = complex(value.real, 0.0)
        if value.imag >= 0:
            groups.append((value, k))
    return groups


def state_scales(model: StateSpace, scales) -> np.ndarray:
    """The given scales (ones where a scale is not positive), or ones: the states weighed as they are."""
    n = model.shape[0]
    if scales is None:
        return np.ones(n)
    scales = np.asarray(scales, dtype=float).reshape(n)
    return np.where(scales > 0, scales, 1.0)


def _analyse(A, B, C, names, scales, rtol, side, cls):
    """side "left": the controllable subspace of (A, B); side "right": that of the dual (A^T, C^T).

    Both sides are decided on the same balanced model, (A, B, C) balanced
    together as ``StateSpace.minimal`` balances it: a balance of (A^T, C^T)
    alone may shrink a state's row of C^T below the first block's threshold
    when no column of B holds that state up (a state the output reads
    directly, 1 beside 1e5, scaled by 2^-18), and a mode the output plainly
    sees is then declared unobservable.
    """
    Ab, Bb, Cb, s = _balance(A, B, C)
    G, M, Gb, Mb, to_original = (A, B, Ab, Bb, s) if side == "left" else (A.T, C.T, Ab.T, Cb.T, 1.0 / s)
    stair, reached = reachable(Gb, Mb, rtol=rtol)
    modes = tuple(
        HiddenMode(
            value,
            k,
            uncontrollable=side == "left",
            unobservable=side == "right",
            weights=_locate(A, M.T if side == "right" else M, value, k, names, scales, side),
        )
        for value, k in grouped_modes(_hidden_values(Gb, reached))
    )
    basis = la.orth(to_original[:, None] * reached) if reached.shape[1] else np.zeros((A.shape[0], 0))
    return cls(
        A=G,
        M=M,
        rank=reached.shape[1],
        rtol=rtol,
        tolerance=stair.tolerance,
        margin=(stair.smallest_kept, stair.largest_dropped),
        basis=basis,
        modes=modes,
        balanced=reached,
    )


def controllability(model: StateSpace, *, rtol: float = 1e-10, scales=None) -> Controllability:
    """The controllability of ``model``'s (A, B): rank, tolerance, uncontrollable modes and their states.

    Parameters
    ----------
    model : a state-space model (sparse matrices are made dense)
    rtol : the staircase's relative rank tolerance
    scales : sqrt of the capacitance or inductance of each state, for
        energy-weighted locations (a circuit's model has them as
        ``energy_scales``; ``netc.controllability`` passes them); None weighs
        the states as they are

    Examples
    --------
    The RRLC circuit with R1 C = L/R2 (seed 001, example 1.11 with a cancellation):
    the mode at -2 cannot be excited from V1.

    >>> import netc
    >>> model = netc.compile(netc.load("samples/s1_ex1_11_rrlc_cancellation.cir"))
    >>> c = controllability(model, scales=model.energy_scales)
    >>> from netc.compiler.report import hidden_mode_text
    >>> c.rank, [hidden_mode_text(m) for m in c.modes]
    (1, ['-2 (uncontrollable; carried by v_C1 67%, i_L1 33%)'])
    """
    A, B, C, _ = _dense(model)
    return _analyse(A, B, C, model.states, state_scales(model, scales), rtol, "left", Controllability)


def observability(model: StateSpace, *, rtol: float = 1e-10, scales=None) -> Observability:
    """The observability of ``model``'s (A, C) (see ``controllability``).

    Examples
    --------
    Seed 001, example 1.13: the companion form with c = [-1, -1] hides the mode -1 from y.

    >>> from netc.compiler.lti.realization import controllable_form
    >>> o = observability(controllable_form([1, 1, 0], [1, 2, 1]))
    >>> from netc.compiler.report import hidden_mode_text
    >>> o.rank, o.matrix.tolist(), [hidden_mode_text(m) for m in o.modes]
    (1, [[-1.0, -1.0], [1.0, 1.0]], ['-1 (unobservable; carried by q1 50%, q2 50%)'])
    """
    A, B, C, _ = _dense(model)
    return _analyse(A, B, C, model.states, state_scales(model, scales), rtol, "right", Observability)
