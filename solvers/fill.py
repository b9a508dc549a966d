"""The fill of a sparse LU without pivoting: the pattern of L + U, found once, for refactorizations on it.

Both the Newton matrices of the operating point and the transient
(`netc.solvers.newton.refactor`) and the AC matrices s E - A of a wide
sparse circuit (`netc.solvers.pattern_lu`) keep one pattern over many
numerical factorizations; this is that pattern.
"""

from __future__ import annotations

import numpy as np

from netc.compiler.devices.compiled import kernel

__all__ = ["fill_pattern"]


@kernel
def fill_pattern(n, indptr, cols):
    """The pattern of L + U of the n x n matrix with rows ``cols[indptr[i]:indptr[i + 1]]`` (ascending),
    eliminated in its own order: ``(indptr, cols, diagonal)``, each row's columns ascending.

    Row i's pattern is its own columns, the diagonal, and the columns right of k
    of every row k < i in it, taken in ascending k (a sorted linked list merged forward).
    """
    after = np.full(n + 1, -1, dtype=np.int64)  # the linked list of a row's columns; its head is n
    mark = np.full(n, -1, dtype=np.int64)
    out_indptr = np.zeros(n + 1, dtype=np.int64)
    out_cols = np.empty(2 * indptr[n] + n, dtype=np.int64)
    count = 0
    diagonal = np.zeros(n, dtype=np.int64)
    for i in range(n):
        head = n
        after[head] = -1
        tail = head
        inserted = False
        for p in range(indptr[i], indptr[i + 1]):
            c = cols[p]
            if not inserted and c >= i:
                if c != i:
                    after[tail], after[i], tail = i, -1, i
                    mark[i] = i
                inserted = True
            if mark[c] != i:
                after[tail], after[c], tail = c, -1, c
                mark[c] = i
        if not inserted:
            after[tail], after[i], tail = i, -1, i
            mark[i] = i
        k = after[head]
        while k != -1 and k < i:
            place = k  # merge row k's columns right of k, ascending, after k
            for q in range(diagonal[k] + 1, out_indptr[k + 1]):
                j = out_cols[q]
                if mark[j] == i:
                    continue
                while after[place] != -1 and after[place] < j:
                    place = after[place]
                after[j] = after[place]
                after[place] = j
                mark[j] = i
                place = j
            k = after[k]
        k = after[head]
        while k != -1:
            if count == out_cols.shape[0]:
                grown = np.empty(2 * count, dtype=np.int64)
                grown[:count] = out_cols
                out_cols = grown
            if k == i:
                diagonal[i] = count
            out_cols[count] = k
            count += 1
            k = after[k]
        out_indptr[i + 1] = count
    return out_indptr, out_cols[:count].copy(), diagonal
