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
_CHUNK = 128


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
    scale = np.abs(band.E).sum(axis=0), np.abs(band.A).sum(axis=0)
    if band.half == 1 and w == 2:
        window, R, pivots = _chain(band, rhs, s)
    else:
        window, R, pivots = _window(band, rhs, s, w)
    worst = np.full(s.size, np.inf)
    magnitude = np.abs(s)
    for k0 in range(0, pivots.shape[0], _CHUNK):
        block = pivots[k0 : k0 + _CHUNK]
        k1 = k0 + block.shape[0]
        size = magnitude[None, :] * scale[0][k0:k1, None] + scale[1][k0:k1, None]
        ratio = np.abs(block) / np.where(size > 0, size, 1.0)
        np.minimum(worst, ratio.min(axis=0), out=worst)
    suspect = worst < cancellation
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


def _chain(band: Banded, rhs: np.ndarray, s: np.ndarray):
    """The tridiagonal case: p_k = d_k - (a_k / p_{k-1}) c_{k-1}, y_k = r_k - (a_k / p_{k-1}) y_{k-1}.

    Returns the final 2 x 2 window, its right-hand side and every eliminated pivot.
    """
    n, F = band.size, s.size
    (sub_E, diag_E, sup_E), (sub_A, diag_A, sup_A) = (m.tolist() for m in band.E), (m.tolist() for m in band.A)
    terms = rhs.tolist()
    p = _coefficient(diag_E[0], diag_A[0], s, np.empty(F, dtype=complex))
    y = np.full(F, rhs[0])
    pivots = np.empty((n - 2, F), dtype=complex)
    minus_a, c, factor = (np.empty(F, dtype=complex) for _ in range(3))
    for k in range(1, n - 1):
        pivots[k - 1] = p
        _coefficient(-sub_E[k], -sub_A[k], s, minus_a)  # -M[k, k-1]
        _coefficient(sup_E[k - 1], sup_A[k - 1], s, c)  # M[k-1, k]
        np.divide(minus_a, p, out=factor)
        _coefficient(diag_E[k], diag_A[k], s, p)
        c *= factor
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
    return window, R, pivots


def _window(band: Banded, rhs: np.ndarray, s: np.ndarray, w: int):
    """Any band: a dense w x w window slides down the diagonal (see the module docstring)."""
    n, F, half = band.size, s.size, band.half
    window = np.zeros((w, w, F), dtype=complex)
    for i in range(w):
        for j in range(w):
            if abs(j - i) <= half:
                _coefficient(band.E[half + j - i, i], band.A[half + j - i, i], s, window[i, j])
    R = np.repeat(rhs[:w, None], F, axis=1)
    pivots = np.empty((max(n - w, 0), F), dtype=complex)
    factor = np.empty((w - 1, F), dtype=complex)
    update = np.empty((w - 1, w - 1, F), dtype=complex)
    for k in range(n - w):
        pivots[k] = window[0, 0]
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
    return window, R, pivots
