"""Banded elimination vectorized over frequencies: (s E - A) x = b for the last unknowns only.

Gaussian elimination runs down the band pivot by pivot, every frequency at
once: a dense window of the w unknowns the current pivot couples to slides
along the diagonal, each step eliminating the window's first unknown and
bringing in the next row and column of the band. The targets of the
ordering (``netc.solvers.ordering.toward``) come last, so when the window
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

import math
from operator import getitem

import numpy as np

from .ordering import Banded

__all__ = ["eliminate"]

#: pivots checked for cancellation together (memory: chunk x frequencies)
_CHUNK = 64
#: the longest run of a chain between rescalings, and the decades of row sizes it may span
_RUN, _DECADES = 64, 150
#: a chain's rows share d_k when they have at most this many kinds
_SHARED = 256
#: a rescaled theta below this lost its digits to underflow
_TINY = 1e-280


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
        size = _moduli(self.buffer[: self.count])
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
    if band.half == 1 and w == 2:
        window, R, suspect = _chain(band, rhs, s, cancellation)
    else:
        pivots = _Pivots(band, s, cancellation)
        window, R = _window(band, rhs, s, w, pivots)
        suspect = pivots.suspect()
    try:
        x = np.linalg.solve(window.transpose(2, 0, 1), R.T[:, :, None])[:, :, 0].T
    except np.linalg.LinAlgError:
        return np.full((w, s.size), np.nan + 0j), np.ones(s.size, dtype=bool)
    suspect |= ~np.isfinite(x).all(axis=0)
    return x, suspect


def _moduli(v: np.ndarray) -> np.ndarray:
    """max(|re|, |im|) of each entry of complex ``v``: within sqrt 2 of |v|, and cheaper."""
    parts = v.view(np.float64)
    size = np.abs(parts[..., 0::2])
    return np.maximum(size, np.abs(parts[..., 1::2]), out=size)


def _coefficient(E: float, A: float, s: np.ndarray, out: np.ndarray) -> np.ndarray:
    """s E - A for one entry, written into ``out`` (length F)."""
    np.multiply(s, E, out=out)
    out.real -= A
    return out


def _chain(band: Banded, rhs: np.ndarray, s: np.ndarray, cancellation: float):
    """The tridiagonal case, by continuants: no division in the loop.

    With d_k, l_k = M[k, k-1] and u_k = M[k, k+1], the pivots of the
    elimination are p_k = theta_k / theta_(k-1), where theta_(-1) = 1,
    theta_0 = d_0 and theta_k = d_k theta_(k-1) - l_k u_(k-1) theta_(k-2),
    and the eliminated right-hand side is y_k = z_k / theta_(k-1), where
    z_0 = b_0 and z_k = b_k theta_(k-1) - l_k z_(k-1). The rows are run in
    runs (`_runs`); after each, its pivots are watched in one vectorized
    pass (|p_k| = |theta_k| / |theta_(k-1)|, exact moduli: numpy's complex
    modulus takes one pass where max(|re|, |im|) takes three, into arrays
    made once) and theta and z are rescaled together (their ratios stay exact).
    Rows alike (the same diagonal entries and row sizes: the sections of a
    uniform ladder) share their d_k and row sizes. A run whose c_k = l_k
    u_(k-1) are numbers, none 0, and whose right-hand side is zero takes two
    vector operations a row instead of three (`_ratios`). Returns the final
    2 x 2 window, its right-hand side and the suspect frequencies.
    """
    n, F = band.size, s.size
    (sub_E, diag_E, sup_E), (sub_A, diag_A, sup_A) = band.E, band.A
    sizes = np.stack([np.abs(band.E).sum(axis=0), np.abs(band.A).sum(axis=0)])
    # a row's kind: its d_k's E and A and its sizes, compared as bytes (one sort, not a dictionary look-up a row)
    keys = np.ascontiguousarray(np.stack([diag_E, diag_A, *sizes], axis=1))
    as_bytes = keys.view(np.dtype((np.void, keys.itemsize * 4))).ravel()
    _, first, kind = np.unique(as_bytes, return_index=True, return_inverse=True)
    kinds = keys[first].T
    shared = first.size <= _SHARED
    if shared:
        d_all, limit_all = _entries(kinds[0], kinds[1], s), _limits(kinds[2], kinds[3], s, cancellation)
    real = not (sub_E[1:].any() or sup_E[:-1].any())
    theta = np.empty((_RUN + 2, F), dtype=complex)
    theta[0], theta[1] = 1.0, _coefficient(diag_E[0], diag_A[0], s, np.empty(F, dtype=complex))
    z = np.full(F, rhs[0], dtype=complex)
    terms = rhs.tolist()
    suspect = np.zeros(F, dtype=bool)
    product = np.empty(F, dtype=complex)
    moduli, below = np.empty((_RUN + 1, F)), np.empty((_RUN, F), dtype=bool)  # the pivot check's, a run's worth
    multiply, subtract = np.multiply, np.subtract
    t = list(theta)  # its rows as views: a list index is cheaper than theta[j]
    if shared:
        d_rows = list(d_all)
        signed = (d_rows, list(-d_all))  # d_j / r for r = 1 and r = -1
    for k0, k1 in _runs(sizes, s, 1, n - 1):
        rows = np.arange(k0, k1)
        if shared:
            which = kind[rows].tolist()
            limit = limit_all[kind[rows - 1]]
        else:
            d_run = _entries(diag_E[rows], diag_A[rows], s)
            d_rows, which = list(d_run), range(rows.size)
            limit = _limits(sizes[0][rows - 1], sizes[1][rows - 1], s, cancellation)
        if real:  # l_k u_(k-1) and -l_k are numbers
            lu, minus_l = (sub_A[rows] * sup_A[rows - 1]).tolist(), sub_A[rows].tolist()
        else:
            low = _entries(sub_E[rows], sub_A[rows], s)
            lu, minus_l = low * _entries(sup_E[rows - 1], sup_A[rows - 1], s), -low
        gain = math.prod(minus_l) if real and not any(terms[k0:k1]) else 0.0
        once = 1e-250 < abs(gain) < 1e250  # z's factors -l_k are numbers: their product, applied once
        m = rows.size
        r = _ratios(lu) if once else None
        if r is None:
            for j, k in enumerate(rows.tolist()):
                new = t[j + 2]
                multiply(d_rows[which[j]], t[j + 1], out=new)
                multiply(t[j], lu[j], out=product)
                subtract(new, product, out=new)
                if not once:
                    z *= minus_l[j]
                    if terms[k] != 0:
                        z += terms[k] * t[j + 1]
        else:  # phi_(j+2) = (d_j / r_(j+2)) phi_(j+1) - phi_j, where theta_i = G_i phi_i
            ratios = r[2:]
            if shared and (np.abs(ratios) == 1.0).all():
                e_rows = list(map(getitem, map(signed.__getitem__, (ratios < 0).tolist()), which))
            else:
                e_rows = list((d_all[which] if shared else d_run) / ratios[:, None])
            for j in range(m):
                new = t[j + 2]
                multiply(e_rows[j], t[j + 1], out=new)
                subtract(new, t[j], out=new)
        largest = np.abs(theta[: m + 1], out=moduli[: m + 1])
        top = largest[1 : m + 1]  # |p_i| = |r_(i+1)| |phi_(i+1)| / |phi_i|: the numerator scaled, not the denominator
        if r is not None and (np.abs(r[1 : m + 1]) != 1.0).any():
            top = top * np.abs(r[1 : m + 1])[:, None]
        # pivots k0-1 .. k1-2 (p_k = theta_k / theta_(k-1)) against cancellation times their row sizes
        np.multiply(limit, largest[:m], out=limit)
        suspect |= np.less_equal(top, limit, out=below[:m]).any(axis=0)
        last = _moduli(theta[m + 1])
        suspect |= ~(last > _TINY)
        if r is None:
            theta[:2] = theta[m : m + 2] / last
            z *= (gain if once else 1.0) / last
        else:  # theta_m = G_m phi_m and theta_(m+1) = G_(m+1) phi_(m+1), both over G_(m+1) |phi_(m+1)|
            theta[0] = theta[m] / (r[m + 1] * last)
            theta[1] = theta[m + 1] / last
            z *= gain / (math.prod(r) * last)
    window = np.empty((2, 2, F), dtype=complex)
    with np.errstate(divide="ignore", invalid="ignore"):
        window[0, 0] = theta[1] / theta[0]
        y = z / theta[0]
    _coefficient(sup_E[n - 2], sup_A[n - 2], s, window[0, 1])
    _coefficient(sub_E[n - 1], sub_A[n - 1], s, window[1, 0])
    _coefficient(diag_E[n - 1], diag_A[n - 1], s, window[1, 1])
    R = np.array([y, np.full(F, rhs[n - 1])])
    return window, R, suspect


def _ratios(lu: list[float]) -> np.ndarray | None:
    """r_i = G_i / G_(i-1), i = 0 .. m+1, that scale a run's continuants to theta_i = G_i phi_i; None out of range.

    With G_0 = G_1 = 1 and G_(j+2) = c_j G_j (c_j = l u, a number), the
    recurrence theta_(j+2) = d_j theta_(j+1) - c_j theta_j reads
    phi_(j+2) = (d_j / r_(j+2)) phi_(j+1) - phi_j: one product and one
    difference a row. r_1 = 1 and r_(j+2) = c_j / r_(j+1); on an MNA chain
    the c_j are mostly -1 (incidence entries), so the r_i are +-1 and the
    d_j / r_i are the shared d_j or their negatives. None when a c_j is 0
    (the chain is cut there) or a G_i leaves [1e-100, 1e100], where phi
    could overflow or underflow before theta would.
    """
    r = [1.0, 1.0]  # r_0 (unused) and r_1
    G = 1.0
    for c in lu:
        if c == 0.0:
            return None
        r.append(c / r[-1])
        G *= r[-1]
        if not 1e-100 < abs(G) < 1e100:
            return None
    return np.array(r)


def _runs(sizes: np.ndarray, s: np.ndarray, start: int, stop: int):
    """Rows start .. stop-1 in runs of at most `_RUN`, each spanning at most `_DECADES` of row sizes.

    A pivot is at most about its row size, so theta changes by at most about
    the product of the run's row sizes: bounded, it neither overflows nor
    underflows before the run ends.
    """
    ends = np.abs(s).min(initial=np.inf), np.abs(s).max(initial=0.0)
    with np.errstate(divide="ignore"):
        spread = np.max([np.abs(np.log10(sizes[0] * w + sizes[1])) for w in ends], axis=0)
    total = np.cumsum(np.minimum(spread[start:stop], _DECADES) + 1.0)
    cuts = np.searchsorted(total, np.arange(_DECADES, total[-1] if total.size else 0, _DECADES)) + start
    cuts = np.union1d(cuts, np.arange(start, stop, _RUN))
    bounds = np.append(np.union1d(cuts, [start]), stop)
    return [(int(a), int(b)) for a, b in zip(bounds[:-1], bounds[1:]) if b > a]


def _entries(E: np.ndarray, A: np.ndarray, s: np.ndarray) -> np.ndarray:
    """s E - A for entries E, A (k of each): (k, F) complex."""
    out = E[:, None] * s[None, :]
    out.real -= A[:, None]
    return out


def _limits(size_E: np.ndarray, size_A: np.ndarray, s: np.ndarray, cancellation: float) -> np.ndarray:
    """cancellation * (|s| size_E + size_A): the smallest pivot allowed in rows of these sizes, (k, F)."""
    return cancellation * (np.abs(s)[None, :] * size_E[:, None] + size_A[:, None])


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
