"""Static condensation: eliminate the purely algebraic MNA unknowns once, for every frequency and time step.

An unknown whose row and column of E are both zero (a node with no
capacitor, a voltage-source current) enters E x' = A x + B u only through
A. Splitting x into kept unknowns r and such unknowns c, the c rows read
0 = A_cr x_r + A_cc x_c + B_c u, so x_c = -A_cc^-1 (A_cr x_r + B_c u) and

    E_rr x_r' = (A_rr - A_rc A_cc^-1 A_cr) x_r + (B_r - A_rc A_cc^-1 B_c) u,

exactly, with no s or t in the correction. This is Guyan reduction of the
pencil (s E - A). The connected blocks of A_cc are eliminated when they are
small, well conditioned and add little fill; the rest stay. Unknowns that
F (capacitor currents) reads stay too, so the outputs keep the form
y = C x_r + F x_r' + D u.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components

__all__ = ["Reduced", "condense"]

#: blocks of A_cc larger than this stay in the system
_MAX_BLOCK = 32
#: a block is eliminated only if it adds at most this many entries to A
_MAX_FILL = 64
#: and only if its condition number is below this
_MAX_CONDITION = 1e10


@dataclass(frozen=True, eq=False)
class Reduced:
    """The pencil and output maps over the kept unknowns (CSR, float64).

    ``E x' = A x + B u``,  ``y = C x + F x' + D u``; ``kept`` are the indices
    of the kept unknowns among the descriptor's, ``names`` their names.
    """

    E: sp.csr_array
    A: sp.csr_array
    B: sp.csr_array
    C: sp.csr_array
    F: sp.csr_array
    D: sp.csr_array
    kept: np.ndarray
    names: tuple[str, ...]

    @property
    def size(self) -> int:
        return self.A.shape[0]


def condense(desc) -> Reduced:
    """Eliminate the small algebraic blocks of a descriptor (see the module docstring).

    Parameters
    ----------
    desc : compiler.Descriptor (or any object with E, A, B, C, F, D and unknowns)

    Returns
    -------
    Reduced
    """
    E, A = sp.csr_array(desc.E, dtype=float), sp.csr_array(desc.A, dtype=float)
    B, C = sp.csr_array(desc.B, dtype=float), sp.csr_array(desc.C, dtype=float)
    F, D = sp.csr_array(desc.F, dtype=float), sp.csr_array(desc.D, dtype=float)
    n = A.shape[0]
    E.eliminate_zeros()
    dynamic = (np.diff(E.indptr) > 0) | (np.bincount(E.indices, minlength=n) > 0)
    F.eliminate_zeros()
    read = np.bincount(F.indices, minlength=n) > 0
    algebraic = np.flatnonzero(~dynamic & ~read)
    eliminated, inverse = _eliminable(A, algebraic)
    if eliminated.size == 0:
        return Reduced(E, A, B, C, F, D, np.arange(n), tuple(desc.unknowns))
    mask = np.ones(n, dtype=bool)
    mask[eliminated] = False
    r = np.flatnonzero(mask)
    A_rc, A_cr, A_cc = A[r][:, eliminated], A[eliminated][:, r], A[eliminated][:, eliminated]
    W = _refined(inverse, A_cc, A_cr)  # x_c = -(W x_r + V u)
    V = _refined(inverse, A_cc, B[eliminated])
    C_c = C[:, eliminated]
    return Reduced(
        E=E[r][:, r].tocsr(),
        A=(A[r][:, r] - A_rc @ W).tocsr(),
        B=(B[r] - A_rc @ V).tocsr(),
        C=(C[:, r] - C_c @ W).tocsr(),
        F=F[:, r].tocsr(),
        D=(D - C_c @ V).tocsr(),
        kept=r,
        names=tuple(desc.unknowns[i] for i in r),
    )


def _refined(inverse: sp.csr_array, A_cc: sp.csr_array, R: sp.csr_array) -> sp.csr_array:
    """A_cc^-1 R from the inverse, with one step of iterative refinement.

    The inverse's product leaves rounding of a block's largest terms in each
    entry; a node that the block holds 1e-9 below its neighbours (a JFET's
    gate, reached through the 1e-12 S of gmin beside a 1e-3 S gm) then read
    4e-7 off. One step on the residual R - A_cc X makes each entry as exact
    as its own equation allows.
    """
    X = inverse @ R
    return (X + inverse @ (R - A_cc @ X)).tocsr()


def _eliminable(A: sp.csr_array, algebraic: np.ndarray) -> tuple[np.ndarray, sp.csr_array]:
    """The algebraic unknowns whose blocks of A are eliminated, and the block-diagonal inverse over them."""
    if algebraic.size == 0:
        return algebraic, sp.csr_array((0, 0))
    block = A[algebraic][:, algebraic].tocoo()
    pattern = sp.csr_array((np.ones(block.nnz), (block.row, block.col)), shape=block.shape)
    count, label = connected_components(pattern + pattern.T, directed=False)
    sizes = np.bincount(label, minlength=count)
    fill = _fill(A, algebraic, label, count)
    order = np.argsort(label, kind="stable")
    start = np.concatenate([[0], np.cumsum(sizes)])
    local = np.empty(algebraic.size, dtype=np.int64)
    local[order] = np.arange(algebraic.size) - start[label[order]]
    chosen = np.zeros(count, dtype=bool)
    pieces = []  # (global rows, global cols, values) of the inverse
    for s in np.unique(sizes[(sizes <= _MAX_BLOCK)]):
        comps = np.flatnonzero((sizes == s) & (fill <= _MAX_FILL))
        if comps.size == 0:
            continue
        slot = np.full(count, -1)
        slot[comps] = np.arange(comps.size)
        blocks = np.zeros((comps.size, s, s))
        inside = slot[label[block.row]] >= 0
        rows, cols = block.row[inside], block.col[inside]
        np.add.at(blocks, (slot[label[rows]], local[rows], local[cols]), block.data[inside])
        sigma = np.linalg.svd(blocks, compute_uv=False)
        good = sigma[:, -1] > sigma[:, 0] / _MAX_CONDITION
        if not good.any():
            continue
        chosen[comps[good]] = True
        inverses = np.linalg.inv(blocks[good])
        members = order[start[comps[good]][:, None] + np.arange(s)[None, :]]  # (k, s) algebraic-local
        pieces.append(
            (
                np.repeat(members, s, axis=1).ravel(),
                np.tile(members, (1, s)).ravel(),
                inverses.ravel(),
            )
        )
    keep = chosen[label]
    if not keep.any():
        return algebraic[:0], sp.csr_array((0, 0))
    position = np.cumsum(keep) - 1  # algebraic-local -> eliminated-local
    rows = np.concatenate([p[0] for p in pieces])
    cols = np.concatenate([p[1] for p in pieces])
    vals = np.concatenate([p[2] for p in pieces])
    size = int(keep.sum())
    inverse = sp.csr_array((vals, (position[rows], position[cols])), shape=(size, size))
    return algebraic[keep], inverse


def _fill(A: sp.csr_array, algebraic: np.ndarray, label: np.ndarray, count: int) -> np.ndarray:
    """For each algebraic block, (kept rows it couples to) x (kept columns it couples to): the entries its elimination may add."""
    n = A.shape[0]
    member = sp.csr_array((np.ones(algebraic.size), (label, algebraic)), shape=(count, n))
    kept = np.ones(n, dtype=bool)
    kept[algebraic] = False
    others = np.flatnonzero(kept)
    touch = sp.csr_array(abs(A) > 0, dtype=float)
    into = sp.csr_array((member @ touch)[:, others])  # the kept columns its rows read
    out_of = sp.csr_array((member @ touch.T)[:, others])  # the kept rows that read it
    into.eliminate_zeros()
    out_of.eliminate_zeros()
    return np.diff(into.indptr) * np.diff(out_of.indptr)
