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
"""

from __future__ import annotations

import numpy as np

__all__ = ["regular_by_elimination"]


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
