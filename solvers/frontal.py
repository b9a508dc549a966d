"""Banded elimination vectorized over frequencies: (s E - A) x = b for the last unknowns only.

Gaussian elimination runs down the band pivot by pivot, every frequency at
once: a dense window of the w unknowns the current pivot couples to slides
along the diagonal, each step eliminating the window's first unknown and
bringing in the next row and column of the band. The targets of the
ordering (``solvers.ordering.toward``) come last, so when the window
reaches the end it holds them and a w x w solve per frequency finishes:
no back substitution and no storage of the factors, O(n w^2) work per
frequency and O(w^2) memory. A tridiagonal band (a chain of sections) takes
a leaner loop of the same recurrence.

The pivots are not exchanged. Each pivot is compared with the size of its
original row; a frequency where some pivot lost more than ``cancellation``
of it (or whose result is not finite) is reported, for the caller to solve
with a pivoting factorization.
"""

from __future__ import annotations

import numpy as np

from .ordering import Banded

__all__ = ["eliminate"]

#: pivots checked for cancellation together (memory: chunk x frequencies)
_CHUNK = 64


class _Pivots:
    """Watches the pivots for cancellation, a chunk at a time: |pivot| against the size of its row.

    |pivot| is taken as max(|re|, |im|) (within sqrt 2 of the modulus, and cheap).
    """

    def __init__(self, band: Banded, s: np.ndarray, cancellation: float):
        self.rows_E, self.rows_A = np.abs(band.E).sum(axis=0), np.abs(band.A).sum(axis=0)
        self.magnitude = np.abs(s)
        self.cancellation = cancellation
        self.buffer = np.empty((_CHUNK, s.size), dtype=complex)
        self.worst = np.full(s.size, np.inf)
        self.start, self.count = 0, 0

    def add(self, pivot: np.ndarray) -> None:
        self.buffer[self.count] = pivot
        self.count += 1
        if self.count == _CHUNK:
            self.flush()

    def flush(self) -> None:
        if self.count == 0:
            return
        k0, k1 = self.start, self.start + self.count
        parts = np.abs(self.buffer[: self.count].view(np.float64))
        size = np.maximum(parts[:, 0::2], parts[:, 1::2])
        row = self.magnitude[None, :] * self.rows_E[k0:k1, None] + self.rows_A[k0:k1, None]
        np.minimum(self.worst, (size / np.where(row > 0, row, 1.0)).min(axis=0), out=self.worst)
        self.start, self.count = k1, 0

    def suspect(self) -> np.ndarray:
        self.flush()
        return self.worst < self.cancellation


def eliminate(band: Banded, rhs: np.ndarray, s: np.ndarray, *, width: int, cancellation: float = 1e-8):
    """Solve (s E - A) x = rhs at each s for the last ``width`` unknowns.

    Parameters
    ----------
    band : the pencil in diagonal storage, half-bandwidth b <= width - 1
    rhs : complex right-hand side, length n (the same at every frequency)
    s : complex frequencies j 2 pi f [rad/s], length F
    width : the window w, at least b + 1; the unknowns wanted are the last w
    cancellation : flag a frequency when |pivot| < cancellation * (row size)

    Returns
    -------
    x : complex ndarray (w, F)
        The last w unknowns at each frequency (w = min(width, n)).
    suspect : bool ndarray (F,)
        Frequencies to recompute with pivoting.
    """
    n = band.size
    w = min(width, n)
    s = np.asarray(s, dtype=complex)
    rhs = np.asarray(rhs, dtype=complex)
    pivots = _Pivots(band, s, cancellation)
    if band.half == 1 and w == 2:
        window, R = _chain(band, rhs, s, pivots)
    else:
        window, R = _window(band, rhs, s, w, pivots)
    suspect = pivots.suspect()
    try:
        x = np.linalg.solve(window.transpose(2, 0, 1), R.T[:, :, None])[:, :, 0].T
    except np.linalg.LinAlgError:
        return np.full((w, s.size), np.nan + 0j), np.ones(s.size, dtype=bool)
    suspect |= ~np.isfinite(x).all(axis=0)
    return x, suspect


def _coefficient(E: float, A: float, s: np.ndarray, out: np.ndarray) -> np.ndarray:
    """s E - A for one entry, written into ``out`` (length F)."""
    np.multiply(s, E, out=out)
    out.real -= A
    return out


def _chain(band: Banded, rhs: np.ndarray, s: np.ndarray, pivots: _Pivots):
    """The tridiagonal case: p_k = d_k - (a_k / p_{k-1}) c_{k-1}, y_k = r_k - (a_k / p_{k-1}) y_{k-1}.

    An off-diagonal entry with no E part (the usual case: capacitors to
    ground and inductors make E diagonal) is a real number at every
    frequency, and enters as a scalar. Returns the final 2 x 2 window and
    its right-hand side.
    """
    n, F = band.size, s.size
    (sub_E, diag_E, sup_E), (sub_A, diag_A, sup_A) = (m.tolist() for m in band.E), (m.tolist() for m in band.A)
    terms = rhs.tolist()
    p = _coefficient(diag_E[0], diag_A[0], s, np.empty(F, dtype=complex))
    y = np.full(F, rhs[0])
    minus_a, c, factor = (np.empty(F, dtype=complex) for _ in range(3))
    divide, multiply = np.divide, np.multiply
    for k in range(1, n - 1):
        pivots.add(p)
        if sub_E[k] == 0:  # factor = -M[k, k-1] / p
            divide(sub_A[k], p, out=factor)
        else:
            divide(_coefficient(-sub_E[k], -sub_A[k], s, minus_a), p, out=factor)
        if sup_E[k - 1] == 0:  # c = M[k-1, k] factor
            multiply(factor, -sup_A[k - 1], out=c)
        else:
            _coefficient(sup_E[k - 1], sup_A[k - 1], s, c)
            c *= factor
        _coefficient(diag_E[k], diag_A[k], s, p)
        p += c
        y *= factor
        if terms[k] != 0:
            y += terms[k]
    window = np.empty((2, 2, F), dtype=complex)
    window[0, 0] = p
    _coefficient(sup_E[n - 2], sup_A[n - 2], s, window[0, 1])
    _coefficient(sub_E[n - 1], sub_A[n - 1], s, window[1, 0])
    _coefficient(diag_E[n - 1], diag_A[n - 1], s, window[1, 1])
    R = np.array([y, np.full(F, rhs[n - 1])])
    return window, R


def _window(band: Banded, rhs: np.ndarray, s: np.ndarray, w: int, pivots: _Pivots):
    """Any band: a dense w x w window slides down the diagonal (see the module docstring)."""
    n, F, half = band.size, s.size, band.half
    window = np.zeros((w, w, F), dtype=complex)
    for i in range(w):
        for j in range(w):
            if abs(j - i) <= half:
                _coefficient(band.E[half + j - i, i], band.A[half + j - i, i], s, window[i, j])
    R = np.repeat(rhs[:w, None], F, axis=1)
    factor = np.empty((w - 1, F), dtype=complex)
    update = np.empty((w - 1, w - 1, F), dtype=complex)
    for k in range(n - w):
        pivots.add(window[0, 0])
        np.divide(window[1:, 0], window[0, 0], out=factor)
        np.multiply(factor[:, None, :], window[0, None, 1:, :], out=update)
        window[1:, 1:] -= update
        R[1:] -= factor * R[0]
        window[:-1, :-1] = window[1:, 1:]
        R[:-1] = R[1:]
        j = k + w  # the unknown entering, over the window's columns k+1 .. k+w
        window[-1, :] = 0.0
        window[:-1, -1] = 0.0
        for t in range(max(0, w - 1 - half), w):
            _coefficient(band.E[half + t - w + 1, j], band.A[half + t - w + 1, j], s, window[-1, t])
        for t in range(max(0, w - 1 - half), w - 1):
            i = j - w + 1 + t
            _coefficient(band.E[half + w - 1 - t, i], band.A[half + w - 1 - t, i], s, window[t, -1])
        R[-1] = rhs[j]
    return window, R
