"""Exact integration of x' = A x + B u for inputs that are polynomials between breakpoints.

On an interval of length h write t = t0 + h tau and the input as a
polynomial u(tau) = sum_k w_k tau^k / k! (degree q <= 3). The state and the
input's derivatives obey one linear system in tau, so

    expm(h [[A, B, 0, .., 0], [0, 0, I, .., 0], ..., [0, .., 0]] with the
    input blocks scaled 1/h)  =  [[Phi, Gamma_0, .., Gamma_q], ...]

gives x(t0 + h) = Phi x(t0) + sum_k Gamma_k w_k exactly (to rounding).
A first-order hold (q = 1, w_0 = u(a+), w_1 = u(b-) - u(a+)) is exact for
piecewise-linear inputs (DC, PULSE, PWL) when every breakpoint is an
interval end; smooth inputs (SIN, EXP) use a cubic Hermite hold (q = 3)
on sub-intervals short enough for the input to be within ``rtol`` of its
amplitude. One matrix exponential is computed per distinct interval
length and order, and kept.

References
----------
C. F. Van Loan, "Computing integrals involving the matrix exponential",
IEEE Trans. Automatic Control 23(3), 1978.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sl

from .waveforms import SourceSignals

__all__ = ["HoldMatrices", "propagate"]


class HoldMatrices:
    """Phi(h) and Gamma_k(h) of x' = A x + B u, by one augmented matrix exponential per (h, q)."""

    def __init__(self, A: np.ndarray, B: np.ndarray):
        self.A = np.asarray(A, dtype=float)
        self.B = np.asarray(B, dtype=float).reshape(self.A.shape[0], -1)
        self._cache: dict = {}

    def __call__(self, h: float, order: int) -> tuple[np.ndarray, list[np.ndarray]]:
        key = (float(f"{h:.9e}"), order)
        if key not in self._cache:
            self._cache[key] = self._compute(h, order)
        return self._cache[key]

    def _compute(self, h: float, order: int):
        n, m = self.B.shape
        size = n + (order + 1) * m
        M = np.zeros((size, size))
        M[:n, :n] = self.A * h
        M[:n, n : n + m] = self.B * h
        for k in range(order):
            start = n + k * m
            M[start : start + m, start + m : start + 2 * m] = np.eye(m)
        big = sl.expm(M)
        phi = big[:n, :n]
        gammas = [big[:n, n + k * m : n + (k + 1) * m] for k in range(order + 1)]
        return phi, gammas


def _coefficients(signals: SourceSignals, a: np.ndarray, b: np.ndarray, order: int) -> list[np.ndarray]:
    """The Taylor coefficients w_k (in tau units) of each interval's hold polynomial: (inputs, intervals) each."""
    p0, p1, m0, m1 = signals.hermite(a, b)
    if order == 1:
        return [p0, p1 - p0]
    return [p0, m0, 2.0 * (3.0 * (p1 - p0) - 2.0 * m0 - m1), 6.0 * (2.0 * (p0 - p1) + m0 + m1)]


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
    n = x0.size
    drive = np.zeros((n, lengths.size))
    keys = np.array([float(f"{h:.9e}") for h in lengths])
    phis = {}
    for key in np.unique(keys):
        idx = np.flatnonzero(keys == key)
        phi, gammas = hold(float(lengths[idx[0]]), order)
        phis[key] = phi
        for gamma, w in zip(gammas, W):
            drive[:, idx] += gamma @ w[:, idx]
    states = np.empty((n, times.size))
    states[:, 0] = x0
    x = np.asarray(x0, dtype=float).copy()
    ends = np.cumsum(pieces)  # sub-interval count at the end of each interval
    j = 0
    for i, end in enumerate(ends):
        while j < end:
            x = phis[keys[j]] @ x + drive[:, j]
            j += 1
        states[:, i + 1] = x
    return states
