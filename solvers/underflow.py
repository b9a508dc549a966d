"""Flushing negligible values to zero, so that arithmetic never meets subnormal floats.

A response decaying far from its source (the tail of a wave ahead of its
front, the coupling of a cascade's first stage to its last over a short
step) sinks below 1e-308 into subnormal floats, on which arithmetic is a
hundred times slower. Values below `NEGLIGIBLE` are far below any
physical voltage, current or charge (an electron carries 1.6e-19 C), and
below any entry of a circuit's matrices that could matter, so the solvers
set them to zero.
"""

from __future__ import annotations

import numpy as np

__all__ = ["NEGLIGIBLE", "flushed"]

NEGLIGIBLE = 1e-50


def flushed(v: np.ndarray) -> np.ndarray:
    """``v`` with its entries below `NEGLIGIBLE` in magnitude set to zero, in place."""
    v[np.abs(v) < NEGLIGIBLE] = 0.0
    return v
