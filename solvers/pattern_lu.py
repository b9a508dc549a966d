"""Sparse LU of s E - A at many frequencies at once, on one fill pattern found once, compiled.

The matrices s E - A of an AC sweep share one sparsity pattern, so
everything a sparse LU does besides arithmetic (ordering, finding the fill,
walking the structure) can be done once: the unknowns are put in a
fill-reducing order, the pattern of L + U in that order is found by a
symbolic elimination (`symbolic`), and each block of frequencies is then
factored by one pass of row-by-row Gaussian elimination over that fixed
pattern, the innermost loop running over the frequencies of the block
(`solve`). Per frequency that is the arithmetic of the factorization alone,
without SuperLU's per-matrix work of ordering, symbolic analysis and
supernode bookkeeping, which on the circuits of ``bench/bench_shapes.py``
(a mesh, a random network: factors of a few hundred thousand entries) took
most of each factorization's time.

The pivots are not exchanged (the fill pattern is fixed), which is stable
for the matrices of RLC networks (sums of a positive real and an imaginary
part); for anything else, each frequency's pivots are watched: one that
lost more than ``cancellation`` of its row's size flags the frequency, and
every solution is refined once with the same factors, its correction
returned, so that the caller can check each output's error and solve the
frequencies it does not trust with a pivoting LU.
"""

from __future__ import annotations

from typing import NamedTuple

import numba
import numpy as np
import scipy.sparse as sp

from .threads import thread_count, threaded_map

__all__ = ["Pattern", "symbolic", "solve"]

#: the kernels' compilation: the device kernels' settings (``netc.compiler.devices.compiled``), without
#: importing that package, whose every device module would load with it
kernel = numba.njit(cache=True, error_model="numpy", nogil=True)
#: complex entries of the factors of one block of frequencies (the block's memory is 16 bytes each)
_BLOCK_ENTRIES = 1 << 21


class Pattern:
    """The fill pattern of L + U for s E - A in a given order, and where E's and A's entries go in it.

    Attributes
    ----------
    place : the unknowns in the order (``place[k]`` is the unknown at place k)
    indptr, indices : the rows of L + U (CSR, columns sorted), in the order
    diagonal : the position of each row's pivot in ``indices``
    nnz : entries of L + U
    """

    def __init__(self, E, A, place: np.ndarray):
        n = place.size
        inverse = np.empty(n, dtype=np.int64)
        inverse[place] = np.arange(n)
        E, A = sp.coo_array(E), sp.coo_array(A)
        rows = np.concatenate([inverse[E.row], inverse[A.row], np.arange(n)])
        cols = np.concatenate([inverse[E.col], inverse[A.col], np.arange(n)])
        start = sp.csr_array((np.ones(rows.size), (rows, cols)), shape=(n, n))
        start.sum_duplicates()
        start.sort_indices()
        self.place = place
        self.indptr, self.indices, self.diagonal = _fill(
            start.indptr.astype(np.int64), start.indices.astype(np.int64), n
        )
        self.nnz = int(self.indptr[-1])
        self.e_at, self.e_values = self._positions(inverse[E.row], inverse[E.col]), E.data.astype(float)
        self.a_at, self.a_values = self._positions(inverse[A.row], inverse[A.col]), A.data.astype(float)
        self.rows_E = np.bincount(inverse[E.row], weights=np.abs(E.data), minlength=n)
        self.rows_A = np.bincount(inverse[A.row], weights=np.abs(A.data), minlength=n)

    def _positions(self, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
        """Where entries (rows, cols) of the ordered matrix sit in ``indices``."""
        n = self.place.size
        row_of = np.repeat(np.arange(n), np.diff(self.indptr))
        keys = row_of * n + self.indices
        return np.searchsorted(keys, rows * n + cols).astype(np.int64)


def symbolic(E, A, place: np.ndarray) -> Pattern:
    """The fill pattern of s E - A (any s) eliminated without pivoting in the order ``place``."""
    return Pattern(E, A, place)


class Solved(NamedTuple):
    """Solutions of (s E - A) x = b at every s, in the caller's numbering of the unknowns.

    Attributes
    ----------
    X : (n, len(s)) the solutions, each refined once with its factors
    correction : (n, len(s)) that refinement's step (an estimate of the unrefined solution's error)
    lost : (len(s),) bool, where some pivot lost more than ``cancellation`` of its row or is not finite
    """

    X: np.ndarray
    correction: np.ndarray
    lost: np.ndarray


def solve(pattern: Pattern, s: np.ndarray, b: np.ndarray, *, cancellation: float = 1e-8) -> Solved:
    """(s E - A) x = b at every s by the pattern's LU, blocks of frequencies on threads (see the module docstring)."""
    n, count = pattern.place.size, s.size
    per_block = max(1, min(-(-count // thread_count(count)), _BLOCK_ENTRIES // max(pattern.nnz, 1)))
    blocks = [slice(k, min(k + per_block, count)) for k in range(0, count, per_block)]
    ordered_b = np.ascontiguousarray(np.asarray(b, dtype=complex)[pattern.place])
    p = pattern

    def block(where: slice):
        sk = np.ascontiguousarray(s[where], dtype=complex)
        x = np.empty((n, sk.size), dtype=complex)
        dx = np.empty((n, sk.size), dtype=complex)
        worst = np.empty(sk.size)
        _factor_solve(p.indptr, p.indices, p.diagonal, p.e_at, p.e_values, p.a_at, p.a_values, p.rows_E,
                      p.rows_A, sk, ordered_b, x, dx, worst)  # fmt: skip
        return x, dx, worst

    X = np.empty((n, count), dtype=complex)
    correction = np.empty((n, count), dtype=complex)
    lost = np.empty(count, dtype=bool)
    for where, (x, dx, worst) in zip(blocks, threaded_map(block, blocks)):
        X[pattern.place, where] = x
        correction[pattern.place, where] = dx
        lost[where] = ~(worst >= cancellation)
    return Solved(X, correction, lost)


@kernel
def _fill(indptr, indices, n):
    """The rows of L + U of a matrix with rows (indptr, indices) eliminated in its order, and their pivots.

    Row i's pattern is its own, merged with row k's entries right of k for
    every k < i in it, smallest k first (the rows are kept as sorted linked
    lists while they are merged).
    """
    out_ptr = np.zeros(n + 1, dtype=np.int64)
    out = np.empty(max(2 * indices.size, 16), dtype=np.int64)
    diagonal = np.empty(n, dtype=np.int64)
    following = np.full(n + 1, -1, dtype=np.int64)  # the linked list of row i; n is its head
    member = np.full(n, -1, dtype=np.int64)  # member[j] == i: j is in row i
    for i in range(n):
        head = n
        following[head] = -1
        last = head
        for p in range(indptr[i], indptr[i + 1]):  # sorted already
            j = indices[p]
            following[last] = j
            following[j] = -1
            last = j
            member[j] = i
        k = following[head]
        while k != -1 and k < i:
            at = k
            for q in range(diagonal[k] + 1, out_ptr[k + 1]):
                j = out[q]
                if member[j] == i:
                    continue
                while following[at] != -1 and following[at] < j:
                    at = following[at]
                following[j] = following[at]
                following[at] = j
                member[j] = i
                at = j
            k = following[k]
        size = 0
        k = following[head]
        while k != -1:
            size += 1
            k = following[k]
        if out_ptr[i] + size > out.size:
            grown = np.empty(max(2 * out.size, out_ptr[i] + size), dtype=np.int64)
            grown[: out_ptr[i]] = out[: out_ptr[i]]
            out = grown
        q = out_ptr[i]
        k = following[head]
        while k != -1:
            out[q] = k
            if k == i:
                diagonal[i] = q
            q += 1
            k = following[k]
        out_ptr[i + 1] = q
    return out_ptr, out[: out_ptr[n]].copy(), diagonal


@kernel
def _factor_solve(indptr, indices, diagonal, e_at, e_values, a_at, a_values, rows_E, rows_A, s, b, x, dx, worst):
    """Factor s_f E - A for every s_f of the block over the fixed pattern, solve for b and refine once.

    Writes the solutions ``x``, the refinement's steps ``dx`` and, in
    ``worst``, each frequency's smallest |pivot| over the size of its row.
    """
    n = diagonal.size
    m = s.size
    values = np.zeros((indices.size, m), dtype=np.complex128)
    for t in range(e_at.size):
        for f in range(m):
            values[e_at[t], f] += s[f] * e_values[t]
    for t in range(a_at.size):
        for f in range(m):
            values[a_at[t], f] -= a_values[t]
    original = values.copy()
    inverse = np.empty((n, m), dtype=np.complex128)  # the pivots' reciprocals
    where = np.empty(n, dtype=np.int64)
    worst[:] = np.inf
    for i in range(n):
        for p in range(indptr[i], indptr[i + 1]):
            where[indices[p]] = p
        for p in range(indptr[i], diagonal[i]):
            k = indices[p]
            for f in range(m):
                values[p, f] *= inverse[k, f]
            for q in range(diagonal[k] + 1, indptr[k + 1]):
                t = where[indices[q]]
                for f in range(m):
                    values[t, f] -= values[p, f] * values[q, f]
        d = diagonal[i]
        for f in range(m):
            pivot = values[d, f]
            size = max(abs(pivot.real), abs(pivot.imag))
            ratio = size / (abs(s[f]) * rows_E[i] + rows_A[i])
            if not ratio >= worst[f]:
                worst[f] = ratio
            re, im = pivot.real / size, pivot.imag / size  # 1 / pivot without complex division's raise at 0
            scale = 1.0 / ((re * re + im * im) * size)
            inverse[i, f] = complex(re * scale, -im * scale)
    for f in range(m):
        for i in range(n):
            x[i, f] = b[i]
    _substitute(indptr, indices, diagonal, values, inverse, x)
    for f in range(m):  # the residual b - M x, into dx
        for i in range(n):
            dx[i, f] = b[i]
    for i in range(n):
        for p in range(indptr[i], indptr[i + 1]):
            j = indices[p]
            for f in range(m):
                dx[i, f] -= original[p, f] * x[j, f]
    _substitute(indptr, indices, diagonal, values, inverse, dx)
    for i in range(n):
        for f in range(m):
            x[i, f] += dx[i, f]


@kernel
def _substitute(indptr, indices, diagonal, values, inverse, y):
    """y <- U^-1 L^-1 y, column by column of frequencies, with L unit lower and U upper in ``values``
    (the pivots' reciprocals in ``inverse``)."""
    n = diagonal.size
    m = y.shape[1]
    for i in range(n):
        for p in range(indptr[i], diagonal[i]):
            k = indices[p]
            for f in range(m):
                y[i, f] -= values[p, f] * y[k, f]
    for i in range(n - 1, -1, -1):
        d = diagonal[i]
        for p in range(d + 1, indptr[i + 1]):
            j = indices[p]
            for f in range(m):
                y[i, f] -= values[p, f] * y[j, f]
        for f in range(m):
            y[i, f] *= inverse[i, f]
