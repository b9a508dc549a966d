"""The lengths of the Radau IIA's steps: a few quantized lengths, resized by the error, fitted to the stops.

Each length a run factors is one of tmax / 2^(k/4) (but for the last one
or two before a stop), so that a handful of factorizations serve a run
(``netc.solvers.implicit``).
"""

from __future__ import annotations

import math

__all__ = ["quantized", "resized", "fitted", "SHRINK", "SAFETY"]

#: step lengths are tmax / _QUANTUM^k, but for the last one or two before a stop (see fitted)
_QUANTUM = 2.0**0.25
#: the error estimate may be this fraction of the tolerance after a step is resized
SAFETY = 0.9
#: the most a step length may shrink after a rejection and grow after an acceptance
SHRINK, _GROW = 0.2, 2.0


def quantized(h: float, longest: float) -> float:
    """The longest of the lengths longest / _QUANTUM^k (k >= 0) that is at most h."""
    k = max(0, math.ceil(math.log(longest / h, _QUANTUM) - 1e-9))
    return longest * _QUANTUM**-k


def resized(h: float, h_wanted: float, ratio: float, longest: float, order: int) -> float:
    """The step length wanted after a step of length h (at most h_wanted) and error ratio ``ratio``,
    for an error estimate of O(h^order).

    A step shortened to end on a stop, and accurate enough, leaves h_wanted as it was.
    """
    factor = min(_GROW, max(SHRINK, SAFETY * max(ratio, 1e-12) ** (-1 / order)))
    proposal = quantized(h * factor, longest)
    return proposal if factor < 1.0 else max(h_wanted, proposal)


def fitted(remaining: float, wanted: float) -> tuple[float, bool]:
    """The next step's length toward a stop ``remaining`` ahead, and whether it reaches the stop.

    Steps keep the wanted length (one of a few, each factored once) until the
    stop is less than two of them away; the rest is then split into one or
    two equal steps.
    """
    if remaining <= wanted * (1 + 1e-9):
        return remaining, True
    if remaining < 2 * wanted:
        return remaining / 2, False
    return wanted, False
