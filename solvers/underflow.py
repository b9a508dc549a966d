"""Flushing negligible values to zero, so that arithmetic never meets subnormal floats.

A response decaying far from its source (the tail of a wave ahead of its
front, the coupling of a cascade's first stage to its last over a short
step) sinks below 1e-308 into subnormal floats, on which arithmetic is a
hundred times slower. The solvers set to zero what is below `NEGLIGIBLE`:
in absolute terms (far below any physical voltage, current or charge; an
electron carries 1.6e-19 C), or relative to the largest entry of its kind.
Two numbers above 1e-154 multiply to a normal float, so products of
flushed values never reach the subnormal range.
"""

from __future__ import annotations

import numpy as np

__all__ = ["NEGLIGIBLE", "flushed"]

NEGLIGIBLE = 1e-50


def flushed(v: np.ndarray, below: float = NEGLIGIBLE) -> np.ndarray:
    """``v`` with its entries below ``below`` in magnitude set to zero, in place."""
    v[np.abs(v) < below] = 0.0
    return v
