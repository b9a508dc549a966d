"""Exact integration of x' = A x + B u for inputs that are polynomials between breakpoints.

On an interval of length h write t = t0 + h tau and the input as a
polynomial u(tau) = sum_k w_k tau^k / k! (degree q <= 3). The state and the
input's derivatives u^(k) = w_k / h^k obey one linear system in t, so

    E(h) = expm(h [[A, B, 0, .., 0], [0, 0, I, .., 0], ..., [0, .., 0]])
         = [[Phi, G_0, .., G_q], ...],   Gamma_k = G_k / h^k,

gives x(t0 + h) = Phi x(t0) + sum_k Gamma_k w_k exactly (to rounding).
A first-order hold (q = 1, w_0 = u(a+), w_1 = u(b-) - u(a+)) is exact for
piecewise-linear inputs (DC, PULSE, PWL) when every breakpoint is an
interval end; smooth inputs (SIN, EXP) use a cubic Hermite hold (q = 3)
on sub-intervals short enough for the input to be within ``rtol`` of its
amplitude. One matrix exponential is computed per distinct interval
length and order, and kept; since E(k h) = E(h)^k, a length that is a
small multiple of the shortest one is a few matrix products instead (a
pulse's edges and the output grid are often commensurate).

References
----------
C. F. Van Loan, "Computing integrals involving the matrix exponential",
IEEE Trans. Automatic Control 23(3), 1978.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sl

from .underflow import NEGLIGIBLE, flushed
from .waveforms import SourceSignals

__all__ = ["HoldMatrices", "propagate"]


#: lengths up to this multiple of the shortest may come from powers of its exponential
#: (their rounding grows about linearly with the multiple, as in expm's own squarings)
_LARGEST_MULTIPLE = 64
#: ... when this many matrix products or fewer build them (an expm costs about four to eight)
_PRODUCTS = 4


def _key(h: float) -> float:
    """Lengths equal to 9 digits share their matrices (breakpoint arithmetic leaves rounding dust)."""
    return float(f"{h:.9e}")


class HoldMatrices:
    """Phi(h) and Gamma_k(h) of x' = A x + B u, from one augmented exponential E(h) per (h, q).

    Entries of Phi and of the Gamma_k below `NEGLIGIBLE` (they multiply
    states and inputs) are set to zero, so that no product meets a subnormal
    float; a cascade's first stage couples to its last over a short step
    through a product of many small factors.
    """

    def __init__(self, A: np.ndarray, B: np.ndarray):
        self.A = np.asarray(A, dtype=float)
        self.B = np.asarray(B, dtype=float).reshape(self.A.shape[0], -1)
        self._cache: dict = {}
        self._powers: dict[int, tuple[float, dict[int, np.ndarray]]] = {}  # q -> (base length, {k: E(k base)})

    def __call__(self, h: float, order: int) -> tuple[np.ndarray, list[np.ndarray]]:
        key = (_key(h), order)
        if key not in self._cache:
            self._cache[key] = self._blocks(self._exponential(h, order), h, order) if h > 0 else self._still(order)
        return self._cache[key]

    def _still(self, order: int):
        """An interval of no length: x stays."""
        n, m = self.B.shape
        return np.eye(n), [np.zeros((n, m)) for _ in range(order + 1)]

    def _blocks(self, big: np.ndarray, h: float, order: int):
        n, m = self.B.shape
        phi = big[:n, :n]
        gammas = [big[:n, n + k * m : n + (k + 1) * m] / h**k for k in range(order + 1)]
        return phi, gammas

    def _flushed(self, big: np.ndarray, h: float, order: int) -> np.ndarray:
        """E(h) with the entries of Phi and of each Gamma_k = G_k / h^k below NEGLIGIBLE set to zero, in place."""
        n, m = self.B.shape
        flushed(big[:n, :n])
        for k in range(order + 1):
            flushed(big[:n, n + k * m : n + (k + 1) * m], NEGLIGIBLE * h**k)
        return big

    def _exponential(self, h: float, order: int) -> np.ndarray:
        """E(h): a product of kept powers of E(base) when h is a small multiple of the base, else expm."""
        if order not in self._powers:
            self._powers[order] = (h, {1: self._expm(h, order)})
            return self._powers[order][1][1]
        base, powers = self._powers[order]
        k = round(h / base)
        if not 1 <= k <= _LARGEST_MULTIPLE or _key(h) != _key(k * base) or _products(k, powers) > _PRODUCTS:
            return self._expm(h, order)
        return self._power(k, base, powers, order)

    def _expm(self, h: float, order: int) -> np.ndarray:
        n, m = self.B.shape
        size = n + (order + 1) * m
        M = np.zeros((size, size))
        M[:n, :n] = self.A * h
        M[:n, n : n + m] = self.B * h
        for k in range(order):
            start = n + k * m
            M[start : start + m, start + m : start + 2 * m] = np.eye(m) * h
        return self._flushed(sl.expm(M), h, order)

    def _power(self, k: int, base: float, powers: dict[int, np.ndarray], order: int) -> np.ndarray:
        """E(k base) = E(base)^k by binary powering from the kept powers (the new ones are kept too)."""
        for i in range(1, k.bit_length()):
            if 2**i not in powers:
                half = powers[2 ** (i - 1)]
                powers[2**i] = self._flushed(half @ half, 2**i * base, order)
        if k not in powers:
            bits = [2**i for i in range(k.bit_length()) if k >> i & 1]
            result = powers[bits[0]]
            for bit in bits[1:]:
                result = result @ powers[bit]
            powers[k] = self._flushed(result, k * base, order)
        return powers[k]


def _products(k: int, powers: dict[int, np.ndarray]) -> int:
    """How many matrix products `HoldMatrices._power` needs for E^k: the squarings not kept yet, then one per extra bit."""
    if k in powers:
        return 0
    squarings = sum(1 for i in range(1, k.bit_length()) if 2**i not in powers)
    return squarings + (0 if k & (k - 1) == 0 else k.bit_count() - 1)


def _coefficients(signals: SourceSignals, a: np.ndarray, b: np.ndarray, order: int) -> list[np.ndarray]:
    """The Taylor coefficients w_k (in tau units) of each interval's hold polynomial: (inputs, intervals) each."""
    p0, p1, m0, m1 = signals.hermite(a, b)
    if order == 1:
        return [p0, p1 - p0]
    return [p0, m0, 2.0 * (3.0 * (p1 - p0) - 2.0 * m0 - m1), 6.0 * (2.0 * (p0 - p1) + m0 + m1)]


def _groups(labels: np.ndarray) -> list[np.ndarray]:
    """The indices holding each of the labels 0, 1, .., k-1: one array a label, in label order."""
    order = np.argsort(labels, kind="stable")
    return np.split(order, np.cumsum(np.bincount(labels))[:-1]) if labels.size else []


def propagate(
    hold: HoldMatrices, signals: SourceSignals, x0: np.ndarray, times: np.ndarray, *, rtol: float = 1e-9
) -> np.ndarray:
    """The state at each of ``times`` (sorted; ``times[0]`` is where x0 holds) [state units].

    ``times`` must include every input corner; intervals with smooth inputs
    are split further (see :meth:`SourceSignals.substeps`).

    Returns
    -------
    ndarray
        (states, len(times)).
    """
    a, b = times[:-1], times[1:]
    order = 1 if signals.linear else 3
    pieces = signals.substeps(a, b, rtol=rtol) if order == 3 else np.ones(a.size, dtype=np.int64)
    # sub-intervals: interval j split into pieces[j] equal parts
    owner = np.repeat(np.arange(a.size), pieces)
    first = np.concatenate([[0], np.cumsum(pieces)[:-1]])
    part = np.arange(owner.size) - first[owner]
    width = (b - a)[owner] / pieces[owner]
    left = a[owner] + part * width
    right = np.where(part == pieces[owner] - 1, b[owner], left + width)
    lengths = right - left
    W = _coefficients(signals, left, right, order) if signals.size else []
    # row j: the inputs' part of the state after sub-interval j (rows, so that each step reads contiguous memory)
    drive = np.zeros((lengths.size, x0.size))
    _, which = np.unique([_key(h) for h in lengths.tolist()], return_inverse=True)  # groups, shortest first
    phis = []
    for idx in _groups(which):
        phi, gammas = hold(float(lengths[idx[0]]), order)
        phis.append(phi)
        for gamma, w in zip(gammas, W):
            drive[idx] += (gamma @ w[:, idx]).T
    steps = [phis[u] for u in which.tolist()]
    states = np.empty((times.size, x0.size))
    states[0] = x0
    x = states[0].copy()
    j = 0
    for i, end in enumerate(np.cumsum(pieces).tolist()):  # the sub-interval count at the end of interval i
        while j < end:
            x = steps[j] @ x
            x += drive[j]
            flushed(x, NEGLIGIBLE * np.abs(x).max(initial=0.0))  # relative: a linear response scales with its input
            j += 1
        states[i + 1] = x
    return states.T
