"""Sparse LU of s E - A at many frequencies at once, on one fill pattern found once, compiled.

The matrices s E - A of an AC sweep share one sparsity pattern, so
everything a sparse LU does besides arithmetic (ordering, finding the fill,
walking the structure) can be done once: the unknowns are put in a
fill-reducing order, the pattern of L + U in that order is found by a
symbolic elimination (`symbolic`, `netc.solvers.fill`), and each block of frequencies is then
factored by one pass of row-by-row Gaussian elimination over that fixed
pattern, the innermost loop running over the frequencies of the block
(`solve`). Per frequency that is the arithmetic of the factorization alone,
without SuperLU's per-matrix work of ordering, symbolic analysis and
supernode bookkeeping: on the random network of ``bench/bench_shapes.py``
(5000 nodes, factors of 206 000 entries, 1.9 M multiply-adds) SuperLU took
25 to 50 ns a multiply-add, these passes about 3 (one process, load ~10).

The pivots are not exchanged (the fill pattern is fixed). That is stable
where the matrix's real part is definite (an RC network's conductances
beside j w C), not in general, so each frequency's pivots are watched: one
that lost more than ``cancellation`` of its row's size flags the
frequency, and every solution is refined once with the same factors, its
correction returned, so that the caller can check each output's error and
solve the frequencies it does not trust with a pivoting LU
(``netc.solvers.ac._patterned``).
"""

from __future__ import annotations

from typing import NamedTuple

import numba
import numpy as np
import scipy.sparse as sp

from .fill import fill_pattern
from .threads import thread_count, threaded_map

__all__ = ["Pattern", "symbolic", "solve"]

#: the kernels' compilation: the device kernels' settings (``netc.compiler.devices.compiled``), without
#: importing that package, whose every device module would load with it
kernel = numba.njit(cache=True, error_model="numpy", nogil=True)
#: the most frequencies factored in one pass (the innermost loops run over them)
_CHUNK = 32
#: and the most complex entries of their factors (16 bytes each), held in one buffer per thread
_CHUNK_ENTRIES = 1 << 22


class Pattern:
    """The fill pattern of L + U for s E - A in a given order, and where E's and A's entries go in it.

    Attributes
    ----------
    place : the unknowns in the order (``place[k]`` is the unknown at place k)
    indptr, indices : the rows of L + U (CSR, columns sorted), in the order
    diagonal : the position of each row's pivot in ``indices``
    nnz : entries of L + U
    e, a : E's and A's entries in the order: rows, columns, positions in ``indices``, values
    rows_E, rows_A : the sums of |E| and |A| along each row, in the order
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
        self.indptr, self.indices, self.diagonal = fill_pattern(
            n, start.indptr.astype(np.int64), start.indices.astype(np.int64)
        )
        self.nnz = int(self.indptr[-1])
        self.e = self._entries(inverse[E.row], inverse[E.col], E.data)
        self.a = self._entries(inverse[A.row], inverse[A.col], A.data)
        self.rows_E = np.bincount(inverse[E.row], weights=np.abs(E.data), minlength=n)
        self.rows_A = np.bincount(inverse[A.row], weights=np.abs(A.data), minlength=n)

    def _entries(self, rows: np.ndarray, cols: np.ndarray, values: np.ndarray) -> tuple:
        """Entries (rows, cols, values) of the ordered E or A, with where each sits in ``indices``."""
        n = self.place.size
        row_of = np.repeat(np.arange(n), np.diff(self.indptr))
        at = np.searchsorted(row_of * n + self.indices, rows * n + cols)
        return rows.astype(np.int64), cols.astype(np.int64), at.astype(np.int64), values.astype(float)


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
    """(s E - A) x = b at every s by the pattern's LU (see the module docstring).

    The frequencies are split in as many runs as there are threads (``netc.solvers.threads``);
    each thread factors its run a chunk at a time in one buffer.
    """
    n, count = pattern.place.size, s.size
    chunk = max(1, min(_CHUNK, _CHUNK_ENTRIES // max(pattern.nnz, 1)))
    runs = [run for run in np.array_split(np.arange(count), thread_count(-(-count // chunk))) if run.size]
    ordered_b = np.ascontiguousarray(np.asarray(b, dtype=complex)[pattern.place])
    p = pattern

    def solved(run: np.ndarray):
        sk = np.ascontiguousarray(s[run], dtype=complex)
        x, dx = np.empty((n, sk.size), dtype=complex), np.empty((n, sk.size), dtype=complex)
        worst = np.empty(sk.size)
        _solve_run(p.indptr, p.indices, p.diagonal, p.e, p.a, p.rows_E, p.rows_A, sk, ordered_b, chunk, x, dx, worst)
        return x, dx, worst

    X = np.empty((n, count), dtype=complex)
    correction = np.empty((n, count), dtype=complex)
    lost = np.empty(count, dtype=bool)
    for run, (x, dx, worst) in zip(runs, threaded_map(solved, runs)):
        X[np.ix_(pattern.place, run)] = x
        correction[np.ix_(pattern.place, run)] = dx
        lost[run] = ~(worst >= cancellation)
    return Solved(X, correction, lost)


@kernel
def _solve_run(indptr, indices, diagonal, e, a, rows_E, rows_A, s, b, chunk, x, dx, worst):
    """Solve (s_f E - A) x = b for every s_f of a run, ``chunk`` frequencies at a time, and refine once.

    Writes the solutions ``x``, the refinement's steps ``dx`` and, in
    ``worst``, each frequency's smallest |pivot| over the size of its row.
    """
    n = diagonal.size
    values = np.empty((indices.size, chunk), dtype=np.complex128)
    inverse = np.empty((n, chunk), dtype=np.complex128)  # the pivots' reciprocals
    where = np.empty(n, dtype=np.int64)
    y = np.empty((n, chunk), dtype=np.complex128)
    r = np.empty((n, chunk), dtype=np.complex128)
    for start in range(0, s.size, chunk):
        m = min(chunk, s.size - start)
        sk = s[start : start + m]
        values[:, :m] = 0.0
        for t in range(e[2].size):
            for f in range(m):
                values[e[2][t], f] += sk[f] * e[3][t]
        for t in range(a[2].size):
            for f in range(m):
                values[a[2][t], f] -= a[3][t]
        _eliminate(indptr, indices, diagonal, values, inverse, where, m)
        for f in range(m):
            worst[start + f] = np.inf
        for i in range(n):
            for f in range(m):
                pivot = values[diagonal[i], f]
                ratio = max(abs(pivot.real), abs(pivot.imag)) / (abs(sk[f]) * rows_E[i] + rows_A[i])
                if not ratio >= worst[start + f]:
                    worst[start + f] = ratio
            for f in range(m):
                y[i, f] = b[i]
        _substitute(indptr, indices, diagonal, values, inverse, y, m)
        for i in range(n):  # the residual b - (s E - A) y
            for f in range(m):
                r[i, f] = b[i]
        for t in range(e[0].size):
            i, j, v = e[0][t], e[1][t], e[3][t]
            for f in range(m):
                r[i, f] -= sk[f] * v * y[j, f]
        for t in range(a[0].size):
            i, j, v = a[0][t], a[1][t], a[3][t]
            for f in range(m):
                r[i, f] += v * y[j, f]
        _substitute(indptr, indices, diagonal, values, inverse, r, m)
        for i in range(n):
            for f in range(m):
                x[i, start + f] = y[i, f] + r[i, f]
                dx[i, start + f] = r[i, f]


@kernel
def _eliminate(indptr, indices, diagonal, values, inverse, where, m):
    """L + U of the first m columns of ``values`` in place, row by row, and the pivots' reciprocals."""
    for i in range(diagonal.size):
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
            re, im = pivot.real / size, pivot.imag / size  # 1 / pivot without complex division's raise at 0
            scale = 1.0 / ((re * re + im * im) * size)
            inverse[i, f] = complex(re * scale, -im * scale)


@kernel
def _substitute(indptr, indices, diagonal, values, inverse, y, m):
    """y <- U^-1 L^-1 y in the first m columns, with L unit lower and U upper in ``values``
    (the pivots' reciprocals in ``inverse``)."""
    n = diagonal.size
    for i in range(n):
        for p in range(indptr[i], diagonal[i]):
            k = indices[p]
            for f in range(m):
                y[i, f] -= values[p, f] * y[k, f]
    for i in range(n - 1, -1, -1):
        for p in range(diagonal[i] + 1, indptr[i + 1]):
            j = indices[p]
            for f in range(m):
                y[i, f] -= values[p, f] * y[j, f]
        for f in range(m):
            y[i, f] *= inverse[i, f]
