"""The integration formulas of d q/dt and ngspice's estimate of their truncation error.

Each formula writes the current of a charge at the new time point as
``i_n = alpha q_n + history``: backward Euler at order 1, the trapezoid
(``i_n = 2/h (q_n - q_{n-1}) - i_{n-1}``) or the variable-step BDF2 at
order 2. `truncation_step` is ngspice's ``CKTterr``: the (order + 1)-th
divided difference of every charge over the last points bounds the step
at which the local error, in current, stays within ``trtol`` times
``reltol`` of the charge's current (or ``abstol``), and of its charge per
step (or ``chgtol``).

References
----------
ngspice 39, ``src/spicelib/analysis/cktterr.c`` and ``src/maths/ni/nicomcof.c``.
"""

from __future__ import annotations

import numpy as np

from netc.compiler.devices.compiled import kernel

__all__ = ["coefficients", "history", "truncation_step", "error_constant"]

#: the error constants of ngspice's CKTterr, by method, at orders 1 and 2
_ERROR = {"trap": (0.5, 1.0 / 12.0), "gear": (0.5, 2.0 / 9.0)}


def coefficients(method: str, order: int, steps: tuple[float, ...]) -> tuple[float, np.ndarray]:
    """``alpha`` and the weights of the past (q_{n-1}, q_{n-2}, i_{n-1}) in the history term.

    ``steps`` are the last step sizes, newest first (h_n, h_{n-1}).
    """
    h = steps[0]
    if order == 1:
        return 1.0 / h, np.array([-1.0 / h, 0.0, 0.0])
    if method == "trap":
        return 2.0 / h, np.array([-2.0 / h, 0.0, -1.0])
    rho = h / steps[1]
    return (1 + 2 * rho) / (h * (1 + rho)), np.array([-(1 + rho) / h, rho * rho / (h * (1 + rho)), 0.0])


def error_constant(method: str, order: int) -> float:
    """The error constant of ngspice's truncation test for ``method`` at ``order`` (1 or 2)."""
    return _ERROR[method][order - 1]


@kernel
def history(weights, last, before, current):
    """The history term ``weights[0] q_{n-1} + weights[1] q_{n-2} + weights[2] i_{n-1}`` (`coefficients`),
    summed in that order, in one pass over the states."""
    out = np.empty_like(last)
    w0, w1, w2 = weights[0], weights[1], weights[2]
    for k in range(last.shape[0]):
        out[k] = w0 * last[k] + w1 * before[k] + w2 * current[k]
    return out


def truncation_step(
    charges: list[np.ndarray], currents: tuple[np.ndarray, np.ndarray], steps: tuple[float, ...], *,
    method: str, order: int, reltol: float, abstol: float, chgtol: float, trtol: float,
) -> float:  # fmt: skip
    """The largest step ngspice's truncation test allows after the newest point [s].

    Parameters
    ----------
    charges : the charges at the newest points, newest first (order + 2 of them)
    currents : their currents at the newest two points
    steps : the step sizes between those points, newest first (order + 1 of them)
    """
    return _truncation_step(tuple(charges[: order + 2]), currents[0], currents[1], tuple(steps[: order + 1]),
                            error_constant(method, order), reltol, abstol, chgtol, trtol)  # fmt: skip


@kernel
def _truncation_step(charges, current, last_current, steps, factor, reltol, abstol, chgtol, trtol):
    """`truncation_step`, ``factor`` the formula's error constant: per charge, its divided difference
    over the last points, ngspice's tolerance and the step they allow; the smallest (NaN if any is NaN).

    The divided differences are taken a level at a time over every charge (the spans between the points
    are the same for all), so that the divisions of many charges run side by side; the first level is
    taken from the charges themselves. The second order's square root is taken of the smallest bound
    alone: the square root is monotonic and correctly rounded, so that is the smallest of the roots.
    """
    order = len(steps) - 1
    count = charges[0].shape[0]
    delta = steps[0]
    diff = np.empty((order + 1, count))
    for i in range(order + 1):
        span, upper, lower, into = steps[i], charges[i], charges[i + 1], diff[i]
        for s in range(count):
            into[s] = (upper[s] - lower[s]) / span
    spans = np.empty(order + 1)
    for i in range(order + 1):
        spans[i] = steps[i]
    for j in range(order - 1, -1, -1):
        for i in range(j + 1):
            spans[i] = spans[i + 1] + steps[i]
        for i in range(j + 1):
            span, upper, lower = spans[i], diff[i], diff[i + 1]
            for s in range(count):
                upper[s] = (upper[s] - lower[s]) / span
    newest, last, first = charges[0], charges[1], diff[0]
    limits = np.empty(count)
    for s in range(count):
        by_current = abstol + reltol * max(abs(current[s]), abs(last_current[s]))
        by_charge = reltol * max(max(abs(newest[s]), abs(last[s])), chgtol) / delta
        error = factor * abs(first[s])
        limits[s] = trtol * max(by_current, by_charge) / (error if error > abstol else abstol)
    allowed = np.inf
    for s in range(count):
        error = factor * abs(first[s])
        if error != error or current[s] != current[s] or last_current[s] != last_current[s]:
            return np.nan  # as numpy's minimum over the bounds would
        allowed = min(allowed, limits[s])
    return np.sqrt(allowed) if order == 2 else allowed
