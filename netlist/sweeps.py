"""The values a sweep takes: ``.dc`` and ``.step`` ranges (linear, per decade, per octave) and lists.

A linear range ``start stop step`` runs ``start + k step`` for k = 0, 1, ...
while the value has not passed ``stop``, ``stop`` included when the steps
land on it up to rounding (ngspice's ``.dc`` and LTspice's ``.step`` agree
there); ``dec``/``oct`` ranges take ``points`` values per decade or octave
from ``start``, ``stop`` included likewise.
"""

from __future__ import annotations

import math

__all__ = ["sweep_count", "linear_values", "log_values"]

#: a sweep's last step may fall short of ``stop`` by this fraction of a step and still count
_LANDS = 1e-9


def sweep_count(start: float, stop: float, step: float) -> float:
    """How many values ``start stop step`` gives (a float: it may be huge or infinite before any is made)."""
    if step == 0 or (stop - start) * step < 0:
        return 0.0
    return math.floor((stop - start) / step + _LANDS) + 1.0


def linear_values(start: float, stop: float, step: float) -> list[float]:
    """``start, start + step, ...`` up to ``stop`` (see the module docstring).

    Examples
    --------
    >>> linear_values(0.0, 1.0, 0.25)
    [0.0, 0.25, 0.5, 0.75, 1.0]
    >>> linear_values(5.0, 0.0, -2.5)
    [5.0, 2.5, 0.0]
    """
    return [start + k * step for k in range(int(sweep_count(start, stop, step)))]


def log_values(variation: str, points: float, start: float, stop: float) -> list[float]:
    """``points`` values per decade (``"dec"``) or octave (``"oct"``) from ``start`` to ``stop`` (both positive).

    Examples
    --------
    >>> [round(v, 9) for v in log_values("dec", 2, 1.0, 100.0)]
    [1.0, 3.16227766, 10.0, 31.622776602, 100.0]
    """
    ratio = 10.0 if variation == "dec" else 2.0
    count = math.floor(points * math.log(stop / start, ratio) + _LANDS) + 1
    return [start * ratio ** (k / points) for k in range(count)]
