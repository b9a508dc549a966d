"""The last unknown of a tridiagonal (s E - A) x = b at many frequencies, segment by segment.

A chain of sections (a ladder) ordered toward its output is tridiagonal.
Eliminating it row by row costs one short vector operation per row and
frequency, which leaves numpy waiting on Python. Here the chain is cut into
S segments by single separator rows; the interiors of all segments are
eliminated at once, row by row, on (S x frequencies) arrays, each segment
carrying the fill it creates against its left separator (entries f, g),
and the S separators are left as a tridiagonal chain of their own, whose
last unknown is the chain's (the output). The work is the same
Gaussian elimination without pivoting as a single sweep, in an order that
keeps S rows in flight.

Every pivot is compared with the size of its original row; frequencies
where one lost more than ``cancellation`` of it are reported, for the
caller to solve with a pivoting factorization.
"""

from __future__ import annotations

import math

import numpy as np

from .ordering import Banded

__all__ = ["last_unknown", "segments_for"]

#: complex entries per vector operation the segment count aims at
_TARGET = 8_192
#: fewest interior rows a segment may have
_SHORTEST = 16
#: above this many frequencies one sweep's vectors are long enough already (segments only add work)
_MANY = 256


def segments_for(n: int, frequencies: int) -> int:
    """How many segments a chain of n rows solved at this many frequencies is cut into (1: do not cut)."""
    if frequencies > _MANY:
        return 1
    return max(1, min(math.ceil(_TARGET / max(frequencies, 1)), n // _SHORTEST))


def _padded(band: Banded, rhs: np.ndarray, total: int):
    """Band entries (sub, diag, sup of E and A) and rhs with decoupled identity rows prepended to length total."""
    pad = total - band.size
    E = np.zeros((3, total))
    A = np.zeros((3, total))
    E[:, pad:], A[:, pad:] = band.E, band.A
    A[1, :pad] = -1.0  # s 0 - (-1) = 1 on the diagonal of a padding row
    b = np.zeros(total, dtype=complex)
    b[pad:] = rhs
    return E, A, b


def _entry(e: np.ndarray, a: np.ndarray, s: np.ndarray):
    """s e - a for one entry of each segment: (S, F) complex, or (S, 1) real when e is 0 in every segment."""
    if not e.any():
        return -a[:, None]
    out = e[:, None] * s[None, :]
    out.real -= a[:, None]
    return out


def last_unknown(band: Banded, rhs: np.ndarray, s: np.ndarray, *, segments: int, cancellation: float = 1e-8):
    """x[n-1] of (s E - A) x = rhs at every s, for a tridiagonal band (half-bandwidth 1).

    Parameters
    ----------
    band : the pencil in diagonal storage
    rhs : complex right-hand side (the same at every frequency)
    s : complex frequencies [rad/s], length F
    segments : S, from :func:`segments_for`
    cancellation : flag a frequency when |pivot| < cancellation * (row size)

    Returns
    -------
    x : complex ndarray (F,)
    suspect : bool ndarray (F,)
    """
    n, F = band.size, s.size
    S = segments
    L = math.ceil((n - S) / S)  # interior rows per segment
    total = S * (L + 1)
    E, A, b = _padded(band, np.asarray(rhs, dtype=complex), total)
    scale_E, scale_A = np.abs(E).sum(axis=0), np.abs(A).sum(axis=0)
    magnitude = np.abs(s)
    worst = np.full(F, np.inf)

    parts, size = np.empty((S, 2 * F)), np.empty((S, F))

    def watch(p: np.ndarray, rows: np.ndarray) -> None:
        np.multiply(magnitude[None, :], scale_E[rows, None], out=size)
        np.add(size, scale_A[rows, None], out=size)
        np.abs(p.view(np.float64), out=parts)
        largest = np.maximum(parts[:, 0::2], parts[:, 1::2])
        np.minimum(worst, np.divide(largest, size, out=largest).min(axis=0), out=worst)

    (sub_E, diag_E, sup_E), (sub_A, diag_A, sup_A) = E, A
    first = np.arange(S) * (L + 1)  # each segment's first interior row
    rows = first.copy()
    p = np.broadcast_to(_entry(diag_E[rows], diag_A[rows], s), (S, F)).astype(complex)
    y = np.repeat(b[rows][:, None], F, axis=1)
    has_left = first > 0
    f = np.broadcast_to(_entry(sub_E[rows], sub_A[rows], s), (S, F)) * has_left[:, None]  # M[row, left separator]
    left = np.maximum(rows - 1, 0)
    g = np.broadcast_to(_entry(sup_E[left], sup_A[left], s), (S, F)) * has_left[:, None]
    f, g = f.astype(complex), g.astype(complex)  # M[left separator, row]
    d_left = np.zeros((S, F), dtype=complex)
    y_left = np.zeros((S, F), dtype=complex)
    inverse, minus_l, ratio, term = (np.empty((S, F), dtype=complex) for _ in range(4))
    # by interior row: [k] holds row k of every segment (sub, diag, sup of E, then of A, then b)
    sub_e, diag_e, sup_e, sub_a, diag_a, sup_a, sources = (m.reshape(S, L + 1).T for m in (*E, *A, b))
    for k in range(L):
        watch(p, rows)
        np.divide(1.0, p, out=inverse)
        np.multiply(inverse, _entry(-sub_e[k + 1], -sub_a[k + 1], s), out=minus_l)  # -M[r+1, r] / p
        c = _entry(sup_e[k], sup_a[k], s)  # M[r, r+1]
        np.multiply(g, inverse, out=ratio)  # M'[left, r] / p
        d_left -= np.multiply(ratio, f, out=term)
        y_left -= np.multiply(ratio, y, out=term)
        g = -ratio * c
        f *= minus_l
        y *= minus_l
        if sources[k + 1].any():
            y += sources[k + 1][:, None]
        p = _entry(diag_e[k + 1], diag_a[k + 1], s) + np.multiply(minus_l, c, out=term)
        rows = rows + 1
    watch(p, rows)
    # the separators: diagonal p (+ the next segment's correction), sub f, sup g of the next segment
    pivot, value = p[0], y[0]
    for j in range(1, S):
        pivot = pivot + d_left[j]
        value = value + y_left[j]
        minus_l = -f[j] / pivot
        np.minimum(worst, np.abs(pivot) / (magnitude * scale_E[first[j] - 1] + scale_A[first[j] - 1]), out=worst)
        pivot = p[j] + minus_l * g[j]
        value = y[j] + minus_l * value
    x = value / pivot
    suspect = (worst < cancellation) | ~np.isfinite(x)
    return x, suspect
