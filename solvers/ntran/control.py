"""The step control of a non-linear transient as compiled kernels: the per-point arithmetic of `stepping`.

`netc.solvers.ntran.stepping.integrate` writes ngspice's step control in
Python over lists of arrays: the integration formula's coefficients and
history term, the predictor, the truncation test, the shift of the past
charges, currents and steps. Each is a few array operations on a few
hundred states, and each Python call and array costs a microsecond or
more, so around a compiled Newton run those operations cost as much as
the run itself. Here they are held in `History`, fixed arrays updated in
place, and made by three kernels per time point: `prepare` (before Newton's
method), `judge` (the truncation test of its solution) and `accept` (the
shift, and the test whether the second order may take over). The arithmetic
is `stepping`'s and `netc.solvers.ntran.formulas`', operation for
operation, so both loops give the same steps to the last bit.

The layout of `History`: row 0 of ``charges``, ``currents`` and ``steps``
holds the candidate time point's values, the rows after it the accepted
points', newest first (four charges, two currents, three steps, as
`stepping`'s lists).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from netc.compiler.devices.compiled import kernel

from .formulas import _truncation_step

__all__ = ["History", "prepare", "judge", "accept", "METHODS"]

#: method name -> its code in the kernels
METHODS = {"trap": 0, "gear": 1}


@dataclass(frozen=True, eq=False)
class History:
    """The past of the integration: charges (5, S), currents (3, S), steps (4,), candidate first (see above)."""

    charges: np.ndarray
    currents: np.ndarray
    steps: np.ndarray

    @classmethod
    def start(cls, q0: np.ndarray, tmax: float) -> History:
        """The history at t = 0: every past charge the start's, the currents zero, the steps ``tmax``."""
        q0 = np.asarray(q0, dtype=float)
        return cls(np.tile(q0, (5, 1)), np.zeros((3, q0.size)), np.full(4, float(tmax)))


@kernel
def _coefficients(gear, order, h, last):
    """`netc.solvers.ntran.formulas.coefficients` as scalars: ``(alpha, w0, w1, w2)``."""
    if order == 1:
        return 1.0 / h, -1.0 / h, 0.0, 0.0
    if not gear:
        return 2.0 / h, -2.0 / h, 0.0, -1.0
    rho = h / last
    return (1 + 2 * rho) / (h * (1 + rho)), -(1 + rho) / h, rho * rho / (h * (1 + rho)), 0.0


@kernel
def prepare(charges, currents, steps, past, guess, x_last, x_before, predict, gear, order, h):
    """Before Newton's method at a step ``h``: the formula's ``alpha`` (returned) and history term into
    ``past``, and into ``guess`` the predictor (the line through the last two points when ``predict``,
    else the last point)."""
    alpha, w0, w1, w2 = _coefficients(gear, order, h, steps[1])
    last, before, current = charges[1], charges[2], currents[1]
    for k in range(past.shape[0]):
        past[k] = w0 * last[k] + w1 * before[k] + w2 * current[k]
    if predict:
        ratio = h / steps[1]
        for k in range(guess.shape[0]):
            guess[k] = x_last[k] + (x_last[k] - x_before[k]) * ratio
    else:
        guess[:] = x_last
    return alpha


@kernel
def judge(charges, currents, steps, q, past, alpha, h, order, factor, reltol, abstol, chgtol, trtol):
    """The candidate point's charges ``q`` and currents ``alpha q + past`` into row 0, and the largest step
    ngspice's truncation test allows after it (`netc.solvers.ntran.formulas.truncation_step`)."""
    charge, current = charges[0], currents[0]
    for k in range(q.shape[0]):
        charge[k] = q[k]
        current[k] = alpha * q[k] + past[k]
    steps[0] = h
    if order == 1:
        return _truncation_step((charges[0], charges[1], charges[2]), current, currents[1], (h, steps[1]), factor,
                                reltol, abstol, chgtol, trtol)  # fmt: skip
    return _truncation_step((charges[0], charges[1], charges[2], charges[3]), current, currents[1],
                            (h, steps[1], steps[2]), factor, reltol, abstol, chgtol, trtol)  # fmt: skip


@kernel
def accept(charges, currents, steps, raise_test, factor, reltol, abstol, chgtol, trtol):
    """The candidate becomes the newest accepted point (the older ones shift back); with ``raise_test``, the
    step the second order's truncation test allows after it (else NaN)."""
    for r in range(charges.shape[0] - 1, 0, -1):
        charges[r] = charges[r - 1]
    for r in range(currents.shape[0] - 1, 0, -1):
        currents[r] = currents[r - 1]
    for r in range(steps.shape[0] - 1, 0, -1):
        steps[r] = steps[r - 1]
    if not raise_test:
        return np.nan
    return _truncation_step((charges[1], charges[2], charges[3], charges[4]), currents[1], currents[2],
                            (steps[1], steps[2], steps[3]), factor, reltol, abstol, chgtol, trtol)  # fmt: skip
