"""Solve K X = R for sparse K and sparse R, keeping X sparse: block triangular back-substitution.

A maximum transversal puts a structural nonzero on every diagonal entry;
the strongly connected components of the resulting graph are the
irreducible diagonal blocks of K's block triangular form (Dulmage–Mendelsohn),
and X is computed level by level of the block dependency graph, each level
with one sparse product and one block-diagonal inverse. The fill of X is
exactly the coupling the circuit has: a ladder's unknowns depend on a few
neighbours each, so the work is linear in its size.

References
----------
I. S. Duff, J. K. Reid, "An implementation of Tarjan's algorithm for the
block triangularization of a matrix", ACM TOMS 4(2), 1978.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components, maximum_bipartite_matching

__all__ = ["solve_block_triangular", "StructurallySingular"]


class StructurallySingular(ValueError):
    """K has no block triangular solve: it is (structurally or numerically) singular, or too coupled."""


def _levels(graph: sp.csr_array, labels: np.ndarray, count: int, max_depth: int) -> np.ndarray:
    """Level of each block: 0 for blocks that depend on no other, else 1 + the deepest dependency."""
    coo = graph.tocoo()
    src, dst = labels[coo.row], labels[coo.col]
    keep = src != dst
    src, dst = src[keep], dst[keep]
    level = np.zeros(count, dtype=np.int64)
    for _ in range(max_depth + 1):
        proposed = level.copy()
        np.maximum.at(proposed, src, level[dst] + 1)
        if np.array_equal(proposed, level):
            return level
        level = proposed
    raise StructurallySingular(f"the unknowns depend on each other in chains deeper than {max_depth}")


def _block_inverse(K: np.ndarray | sp.csr_array, blocks: list[np.ndarray], max_block: int) -> sp.csr_array:
    """The block-diagonal inverse of the square matrix K whose diagonal blocks are ``blocks``
    (index arrays covering 0..n-1), inverted in batches of equal size."""
    size = K.shape[0]
    by_size: dict[int, list[np.ndarray]] = {}
    for rows in blocks:
        if rows.size > max_block:
            raise StructurallySingular(f"{rows.size} unknowns are all coupled to each other")
        by_size.setdefault(rows.size, []).append(rows)
    K = sp.csr_array(K)
    rows_out, cols_out, values_out = [], [], []
    for s, groups in by_size.items():
        idx = np.stack(groups)  # (count, s)
        if s == 1:
            blocks_s = np.asarray(K[idx[:, 0], idx[:, 0]], dtype=float).reshape(-1, 1, 1)
        else:
            blocks_s = np.stack([K[g][:, g].toarray() for g in groups])
        with np.errstate(all="ignore"):
            regular = np.all(np.isfinite(blocks_s)) and np.all(np.abs(np.linalg.det(blocks_s)) > 0)
        if not regular:
            raise StructurallySingular("a diagonal block is numerically singular")
        inverse = np.linalg.inv(blocks_s)
        rows_out.append(np.repeat(idx, s, axis=1).ravel())
        cols_out.append(np.tile(idx, (1, s)).ravel())
        values_out.append(inverse.ravel())
    return sp.csr_array(
        (np.concatenate(values_out), (np.concatenate(rows_out), np.concatenate(cols_out))), shape=(size, size)
    )


def solve_block_triangular(
    K: sp.csr_array, R: sp.csr_array, *, max_depth: int = 500, max_block: int = 2000
) -> sp.csr_array:
    """X with K X = R, sparse.

    Raises
    ------
    StructurallySingular
        When K has no perfect transversal or a singular diagonal block, when the
        dependency chain is deeper than ``max_depth`` or a block larger than
        ``max_block`` (the answer would be dense: use the descriptor instead).
    """
    K = sp.csr_array(K)
    n = K.shape[0]
    pattern = sp.csr_array((np.ones(K.nnz), K.indices, K.indptr), shape=K.shape)
    match = maximum_bipartite_matching(pattern, perm_type="column")
    if np.any(match < 0):
        raise StructurallySingular("the equations have no perfect transversal")
    Kp = sp.csr_array(K[:, match])  # column i of Kp is unknown match[i]; Kp[i, i] is a structural nonzero
    count, labels = connected_components(Kp, directed=True, connection="strong")
    level = _levels(Kp, labels, count, max_depth)[labels]
    order = np.lexsort((labels, level))  # rows grouped by level, then by block
    Ko = sp.csr_array(Kp[order][:, order])
    Ro = sp.csr_array(R)[order]
    lo, lab = level[order], labels[order]
    starts = np.flatnonzero(np.r_[True, np.diff(lo) != 0])
    stops = np.r_[starts[1:], n]
    solved: list[sp.csr_array] = []
    for start, stop in zip(starts, stops):
        rhs = Ro[start:stop]
        if start:
            rhs = rhs - Ko[start:stop, :start] @ sp.vstack(solved, format="csr")
        local = lab[start:stop]
        cuts = np.flatnonzero(np.diff(local)) + 1
        blocks = np.split(np.arange(stop - start), cuts)
        solved.append(sp.csr_array(_block_inverse(Ko[start:stop, start:stop], blocks, max_block) @ rhs))
    Xo = sp.vstack(solved, format="csr") if solved else sp.csr_array((0, R.shape[1]))
    position = np.empty(n, dtype=np.int64)
    position[order] = np.arange(n)  # row i of Kp sits at position[i] in the level order
    X = Xo[position]  # rows in Kp's unknown order: unknown match[i] at row i
    result = np.empty(n, dtype=np.int64)
    result[match] = np.arange(n)
    return sp.csr_array(X[result])
