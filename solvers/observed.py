"""How much of a step's local error reaches the outputs: its response there, sampled over a band of frequencies.

A local error d (unknowns, after the error estimate's filter) made at one
time moves on with the circuit's own dynamics; what it does to an output
row c later is y(t) = c exp(M t) d with M = E^-1 A, whose Laplace transform
is Y(s) = c (s E - A)^-1 E d. For one mode r exp(lambda t), |s Y(s)| at
s = j omega is |r| well above the mode's frequency and 2 Q |r| at its
resonance, never much below |r| within a factor of two of it: the largest
|s Y(s)| over a band sampled at two frequencies a decade is an estimate of
the largest output error the local error can ever cause, from above for
lightly damped modes. It sums the unknowns' errors with their phases, and
it sees the losses on the way: a ringing that a lossy line attenuates by
e^-16 before the far end, or that a low-pass cascade filters out, weighs
that little at an output there. The rows w(s) = s c (s E - A)^-1 are
computed once per run, one transposed solve a frequency, so a step's
measure is a few dot products.

The band runs from 2 pi / (the run's length) to 2 pi 10^4 / (the longest
step); s = sigma + j omega with sigma = 1 / (the run's length), so that the
samples stay off a lossless mode's pole and errors that would show only
after the run count little. An error above the band is left to the state
safeguard of ``netc.solvers.implicit``.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .factor import Factorizations
from .ordering import Ordered

__all__ = ["OutputErrors"]

#: frequencies a decade of the band
_PER_DECADE = 2
#: the band's top is this many times 2 pi / (the longest step)
_TOP = 1e4
#: the rows w(s) are kept when they hold at most this many numbers (frequencies x outputs x unknowns)
_LARGEST = 2e7


class OutputErrors:
    """The largest output response of a local error, per output, against rtol times each output's scale.

    Parameters
    ----------
    pencil : E and A, ordered
    C, F : the output maps over the ordered unknowns (y = C x + F x' + D u)
    span : the run's length [s]
    longest : the longest step [s]
    rtol : the local error tolerance, relative to each output's scale
    floor : the smallest scale of each output (its DC value at the inputs' largest magnitudes)

    Raises
    ------
    ValueError
        From :meth:`build` when the band cannot be sampled (a singular s E - A or too many numbers).
    """

    def __init__(self, columns: np.ndarray, outputs: int, rtol: float, floor: np.ndarray):
        self.columns = columns  # (unknowns, 2 samples): the real parts of every w(s), then their imaginary parts
        self.outputs = outputs
        self.rtol = rtol
        self.scale = np.array(floor, dtype=float)

    @classmethod
    def build(
        cls, pencil: Ordered, C: sp.csr_array, F: sp.csr_array, *, span: float, longest: float, rtol: float, floor
    ) -> OutputErrors:
        """The rows w(s) = s (c + s f) (s E - A)^-1 for each output row c of C and f of F, over the band."""
        p, n = C.shape
        lowest, highest = 2 * np.pi / span, 2 * np.pi * _TOP / longest
        count = max(2, int(np.ceil(_PER_DECADE * np.log10(highest / lowest))) + 1)
        if count * p * n > _LARGEST:
            raise ValueError("too many outputs and unknowns to sample the band")
        transposed = Ordered(sp.csr_array(pencil.E.T), sp.csr_array(pencil.A.T), pencil.half)
        factors = Factorizations(transposed, keep=1)
        C, F = C.toarray(), F.toarray()
        rows = np.empty((count, p, n), dtype=complex)
        for k, omega in enumerate(np.geomspace(lowest, highest, count)):
            s = 1 / span + 1j * omega
            try:
                solve = factors.solver(1 / s)  # (E^T - A^T / s)^-1 = s (s E - A)^-T
            except ZeroDivisionError:
                raise ValueError("s E - A is singular on the band") from None
            for r in range(p):
                rows[k, r] = solve(C[r] + s * F[r])
        if not np.all(np.isfinite(rows)):
            raise ValueError("s E - A is singular on the band")
        rows = rows.reshape(count * p, n)
        return cls(np.ascontiguousarray(np.concatenate([rows.real, rows.imag]).T), p, rtol, floor)

    def ratio(self, charge: np.ndarray) -> float:
        """The largest output response of E d (``charge``, on a leading part of the unknowns) over its tolerance."""
        real, imaginary = np.split(charge @ self.columns[: charge.size], 2)
        response = np.hypot(real, imaginary).reshape(-1, self.outputs).max(axis=0)
        return float(np.max(response / (self.rtol * self.scale + 1e-300)))

    def update(self, Y: np.ndarray) -> None:
        """Take in the outputs at some output times (one column each)."""
        if Y.size:
            np.maximum(self.scale, np.abs(Y).max(axis=1), out=self.scale)

    def raise_floor(self, floor: np.ndarray) -> None:
        """Keep each output's scale at least ``floor``."""
        np.maximum(self.scale, floor, out=self.scale)
