"""How many zeros each transfer function of a circuit has at s = 0, read from its MNA equations' Taylor series.

The state-space model cannot always hold them: its A is the MNA pencil
with the algebraic unknowns eliminated, and where time constants are decades
apart that elimination rounds the exact cancellation a zero at the origin
is (a 22 ohm || 10 nH stage driving 4.7 Mohm || 1 uH: the model's H has a
zero at +1457 where the circuit's has a double zero at 0). The descriptor
keeps the circuit's own stamps, so the cancellation is exact there:

    H(s) = (C + sF)(sE - A)^-1 B + D = h_0 + h_1 s + h_2 s^2 + ...,
    x_0 = A^-1 b,  x_k = A^-1 E x_(k-1),
    h_0 = D - C x_0,  h_k = -C x_k - F x_(k-1),

and H has k zeros at the origin when h_0 ... h_(k-1) vanish, each to
``RTOL`` of the terms it is summed from.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

__all__ = ["RTOL", "origin_zero_counts"]

#: a Taylor coefficient is zero when it is this small beside the terms it is summed from
RTOL = 1e-13


def origin_zero_counts(descriptor, limit: int, inputs=None) -> np.ndarray | None:
    """(outputs, inputs) counts of each transfer function's zeros at s = 0, at most ``limit`` each.

    ``inputs`` are the columns counted (default all); the others' counts stay 0.
    None when A is singular (a pole at the origin, or a node only capacitors
    hold at DC): the series at 0 does not exist.
    """
    A = sp.csc_array(descriptor.A, dtype=float)
    if A.shape[0] == 0:
        return None
    try:
        lu = spla.splu(A)
    except RuntimeError:
        return None
    E, C, F = (sp.csr_array(getattr(descriptor, k), dtype=float) for k in "ECF")
    B, D = sp.csc_array(descriptor.B, dtype=float).toarray(), sp.csr_array(descriptor.D, dtype=float).toarray()
    magnitude_c, magnitude_f = np.abs(C), np.abs(F)
    counts = np.zeros(D.shape, dtype=int)
    for j in range(B.shape[1]) if inputs is None else inputs:
        x_prev, x = None, lu.solve(B[:, j])
        alive = np.ones(D.shape[0], bool)  # outputs whose coefficients so far all vanish
        for k in range(limit + 1):
            if not np.all(np.isfinite(x)):
                return None
            h, size = -(C @ x), magnitude_c @ np.abs(x)
            if x_prev is not None:
                h, size = h - F @ x_prev, size + magnitude_f @ np.abs(x_prev)
            if k == 0:
                h, size = h + D[:, j], size + np.abs(D[:, j])
            alive &= np.abs(h) <= RTOL * size
            if not alive.any() or k == limit:
                break
            counts[alive, j] += 1
            x_prev, x = x, lu.solve(E @ x)
    return counts
