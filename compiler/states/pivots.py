"""Is a block of circuit equations singular, or only ill-conditioned? Elimination that tracks cancellation.

A block of MNA equations can be regular and still have a condition number
of 1e13: a node held by 1e-15 S beside a 3e-3 S resistor to a neighbour
makes the sum of the two KCL rows the only one that sees the small
conductance, the 3e-3 entries cancelling in it. That cancellation is
exact (both entries are the same stamped value), so elimination loses
nothing, yet a normwise condition number cannot tell this block from one
whose determinant is rounding noise (a controlled source whose gain
cancels a loop exactly).

Gaussian elimination with partial pivoting that carries, beside every
entry, the sum of the magnitudes of the terms it was made of tells them
apart: an entry below ``noise`` times its bound is what exact cancellation
leaves (``netc.compiler.states.btf.clean`` uses the same rule), and set to
zero; a block is singular when a column of a Schur complement has nothing
else left. The decision depends on no diagonal scaling of the block.

Each elimination step rounds every entry it updates again (the factor, the
product, the difference: up to three unit roundoffs u of the entry's bound),
on top of what the pivot row and the factor already carry. So what
cancellation leaves in an entry can reach ``noise + 3 d u`` of its bound,
d the depth of the updates it depends on (Gaussian elimination's gamma_k
growth, counted per entry: a block that no earlier step touched keeps
d = 0, however many steps ran elsewhere). ``echelon(..., grows=True)`` takes
that as each entry's threshold: for a matrix whose exact rank is lower than
its rounded entries show (the capacitance matrix of a node set joined only
by capacitors: the stamped sum of each node's capacitances is rounded, so
the set's KCL rows add up to a few u of their size, not to zero; seven steps
left 6.4 u of the bound and counted a mode too many). Without it the
threshold stays ``noise``, for rows whose small remainders are the stamped
equations' own values. Where the rank is known beforehand (the topology
fixes the circuit's E: ``rank``), no threshold decides it: a loop of
capacitors over seven decades leaves 31 u of its bound, more than any such
bound tracks.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

__all__ = ["Echelon", "echelon", "regular_by_elimination"]

#: the unit roundoff of double precision
_U = 2.0**-53


def regular_by_elimination(block: np.ndarray, *, noise: float = 2.0**-46) -> bool:
    """True when elimination of the square ``block`` finds a pivot above ``noise`` of its bound in every column."""
    values = np.array(block, dtype=float)
    bound = np.abs(values)
    size = values.shape[0]
    for k in range(size):
        column = np.abs(values[k:, k])
        live = column > noise * bound[k:, k]
        if not live.any():
            return False
        pivot = k + int(np.argmax(np.where(live, column, -1.0)))
        values[[k, pivot]], bound[[k, pivot]] = values[[pivot, k]], bound[[pivot, k]]
        factors = values[k + 1 :, k] / values[k, k]
        values[k + 1 :, k + 1 :] -= np.outer(factors, values[k, k + 1 :])
        bound[k + 1 :, k + 1 :] += np.outer(np.abs(factors), bound[k, k + 1 :])
        values[k + 1 :, k] = 0.0
        rest, rest_bound = values[k + 1 :, k + 1 :], bound[k + 1 :, k + 1 :]
        rest[np.abs(rest) <= noise * rest_bound] = 0.0
    return True


@dataclass(frozen=True, eq=False)
class Echelon:
    """Row echelon form T M = R of a matrix by elimination that tracks cancellation.

    The first ``rank`` rows of R are the pivot rows, row k with its pivot in column ``cols[k]``
    (R[:rank, cols] is upper triangular); the other rows are exactly zero: every entry left in
    them was cancellation noise. T is invertible (a row permutation and unit lower triangular
    combinations), and ``T_bound``, ``R_bound`` bound the magnitudes of the terms each entry was
    made of.
    """

    rank: int
    cols: np.ndarray
    T: np.ndarray
    T_bound: np.ndarray
    R: np.ndarray
    R_bound: np.ndarray


def echelon(
    matrix: np.ndarray,
    bound: np.ndarray,
    *,
    groups: Sequence[np.ndarray] | None = None,
    noise: float = 2.0**-46,
    grows: bool = False,
    rank: int | None = None,
) -> Echelon:
    """The row echelon form of ``matrix`` (entries bounded by ``bound``), by elimination with complete pivoting.

    ``groups`` (column indices) orders the pivot search: every pivot the first group's columns
    offer is taken before the second group is searched, and so on (the default: one group of all
    columns), so the rank found in the first group's columns is theirs alone. An entry at or below
    ``noise`` of its bound is what exact cancellation leaves, and is set to zero; with ``grows``,
    ``noise`` plus 3 u for each level of updates the entry depends on (the module's docstring says when).
    A known ``rank`` (the topology's, ``netc.compiler.states.normal_tree.dynamic_rank``) ends the
    elimination after that many pivots: what is left is zero, however its rounded sums came out.
    """
    m, n = matrix.shape
    work = np.hstack([np.array(matrix, dtype=float), np.eye(m)])
    work_bound = np.hstack([np.abs(bound).astype(float), np.eye(m)])
    work[np.abs(work) <= noise * work_bound] = 0.0
    depth = np.zeros(work.shape)  # the levels of rounded updates each entry depends on
    cols: list[int] = []
    most = m if rank is None else min(m, rank)
    for group in [np.arange(n)] if groups is None else groups:
        group = np.asarray(group, dtype=int)
        while len(cols) < most and group.size:
            k = len(cols)
            candidates = np.abs(work[k:, group])
            if not candidates.any():
                break
            i, j = np.unravel_index(int(np.argmax(candidates)), candidates.shape)
            pivot, col = k + int(i), int(group[j])
            for array in (work, work_bound, depth):
                array[[k, pivot]] = array[[pivot, k]]
            factors = work[k + 1 :, col] / work[k, col]
            work[k + 1 :] -= np.outer(factors, work[k])
            work_bound[k + 1 :] += np.outer(np.abs(factors), work_bound[k])
            work[k + 1 :, col] = 0.0
            rest, rest_bound = work[k + 1 :], work_bound[k + 1 :]
            if grows:
                updated = np.outer(factors != 0, work[k] != 0)
                inherited = np.maximum(depth[k][None, :], np.maximum(depth[k + 1 :, col], depth[k, col])[:, None])
                depth[k + 1 :] = np.where(updated, np.maximum(depth[k + 1 :], inherited) + 1, depth[k + 1 :])
                rest[np.abs(rest) <= (noise + 3 * _U * depth[k + 1 :]) * rest_bound] = 0.0
            else:
                rest[np.abs(rest) <= noise * rest_bound] = 0.0
            cols.append(col)
    rank = len(cols)
    work[rank:, :n] = 0.0
    return Echelon(rank, np.array(cols, dtype=int), work[:, n:], work_bound[:, n:], work[:, :n], work_bound[:, :n])
