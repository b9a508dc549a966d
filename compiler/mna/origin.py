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

and H has k zeros at the origin when h_0 ... h_(k-1) vanish: each to
``RTOL`` of the terms it is summed from, or to four times the first-order
bound of the solves' rounding. The stamps cancel exactly, the solves do
not: beside L1 shorting the ends of C2 at DC, i(C2)'s h_1 is exactly zero,
and the LU solve left it at 3e-28 where the other entries of x_1 are 1e-7
(one term, so as large as its own terms). Each solve is backward stable,
A x_k = E x_(k-1) + rho_k with |rho_k| <= u (|A| |x_k| + |E| |x_(k-1)|) to
first order, so the error of c^T x_k is sum_m w_m^T rho_(k-m), with
w_0 = A^-T c and w_m = A^-T E^T w_(m-1): transposed solves with the same
factors, one per order for each output whose coefficient is small beside
its terms (a coefficient of their size needs no bound to tell).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

__all__ = ["RTOL", "origin_zero_counts"]

#: a Taylor coefficient is zero when it is this small beside the terms it is summed from
RTOL = 1e-13

#: the unit roundoff of double precision
_EPS = 2.0**-53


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
    magnitude_c, magnitude_f, magnitude_a, magnitude_e = np.abs(C), np.abs(F), np.abs(A), np.abs(E)
    reach = np.asarray(magnitude_c.sum(axis=1)).ravel() + np.asarray(magnitude_f.sum(axis=1)).ravel()
    through_c, through_f = _Chains(lu, E, C), _Chains(lu, E, F)
    counts = np.zeros(D.shape, dtype=int)
    for j in range(B.shape[1]) if inputs is None else inputs:
        x_prev, x = None, lu.solve(B[:, j])
        rounding = [_EPS * (magnitude_a @ np.abs(x) + np.abs(B[:, j]))]  # the bounds on |rho_0|, |rho_1|, ...
        alive = np.ones(D.shape[0], bool)  # outputs whose coefficients so far all vanish
        for k in range(limit + 1):
            if not np.all(np.isfinite(x)):
                return None
            h, size = -(C @ x), magnitude_c @ np.abs(x)
            if x_prev is not None:
                h, size = h - F @ x_prev, size + magnitude_f @ np.abs(x_prev)
            if k == 0:
                h, size = h + D[:, j], size + np.abs(D[:, j])
            zero = np.abs(h) <= RTOL * size
            largest = max(np.abs(x).max(initial=0.0), 0.0 if x_prev is None else np.abs(x_prev).max(initial=0.0))
            # a coefficient of the size of its terms needs no bound to tell (the model's rule, `lti.zeros`)
            for i in np.flatnonzero(alive & ~zero & (np.abs(h) <= 1e-3 * (size + reach * largest))).tolist():
                error = through_c.bound(i, rounding)
                if x_prev is not None and F.nnz:
                    error += through_f.bound(i, rounding[:-1])
                zero[i] = abs(h[i]) <= 4.0 * error
            alive &= zero
            if not alive.any() or k == limit:
                break
            counts[alive, j] += 1
            x_prev, x = x, lu.solve(E @ x)
            rounding.append(_EPS * (magnitude_a @ np.abs(x) + magnitude_e @ np.abs(x_prev)))
    return counts


class _Chains:
    """w_0 = A^-T m and w_k = A^-T E^T w_(k-1) for a row m of C (or of F), solved the first time the row asks."""

    def __init__(self, lu, E, M):
        self.lu, self.Et, self.M, self.rows = lu, sp.csr_array(E.T), sp.csr_array(M), {}

    def bound(self, i: int, rounding: list[np.ndarray]) -> float:
        """Row i's bound sum_m |w_m|^T |rho_(k-m)| on the rounding of its k-th coefficient, k = len(rounding) - 1."""
        chain = self.rows.get(i)
        if chain is None:
            chain = self.rows[i] = [self.lu.solve(self.M[[i]].toarray().ravel(), trans="T")]
        while len(chain) < len(rounding):
            chain.append(self.lu.solve(self.Et @ chain[-1], trans="T"))
        return float(sum(np.abs(w) @ rho for w, rho in zip(chain, reversed(rounding))))
