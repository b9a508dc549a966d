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

__all__ = ["coefficients", "truncation_step"]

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
    if charges[0].size == 0:
        return np.inf
    delta = steps[0]
    tol = np.maximum(abstol + reltol * np.maximum(np.abs(currents[0]), np.abs(currents[1])),
                     reltol * np.maximum(np.maximum(np.abs(charges[0]), np.abs(charges[1])), chgtol) / delta)  # fmt: skip
    diff = [q.copy() for q in charges[: order + 2]]
    spans = list(steps[: order + 1])
    j = order
    while True:
        for i in range(j + 1):
            diff[i] = (diff[i] - diff[i + 1]) / spans[i]
        j -= 1
        if j < 0:
            break
        for i in range(j + 1):
            spans[i] = spans[i + 1] + steps[i]
    factor = _ERROR[method][order - 1]
    with np.errstate(divide="ignore", over="ignore"):
        limit = trtol * tol / np.maximum(abstol, factor * np.abs(diff[0]))
    if order == 2:
        limit = np.sqrt(limit)
    return float(np.min(limit))
