"""How well the equations of a non-linear system balance at a point: each row's imbalance against its terms."""

from __future__ import annotations

import numpy as np

from netc.compiler.nonlinear.system import Balance, NonlinearSystem

__all__ = ["imbalance", "measure"]


def imbalance(system: NonlinearSystem, x: np.ndarray, *, relative: float, factor: float = 1.0,
              diagonal: float = 0.0, gmin: float | None = None) -> tuple[float, Balance | None]:  # fmt: skip
    """The largest imbalance of an equation at ``x``, in units of what is accepted (1: just accepted),
    and the `Balance` it was measured on (None where the equations cannot be evaluated).

    Each row's accepted imbalance is ``relative`` times the sum of the
    magnitudes of its terms (linear, source, device and behavioural), plus
    ABSTOL for a node's current balance or VNTOL for a branch's voltage
    equation. ``factor``, ``diagonal`` and ``gmin`` are the source factor, the
    GMIN stepping conductance and the devices' GMIN of the equations being solved.
    """
    try:
        found = system.balance(x, factor=factor, diagonal=diagonal, gmin=gmin)
    except (ArithmeticError, ValueError):  # a behavioural function out of its domain
        return np.inf, None
    return measure(system, found, relative=relative), found


def measure(system: NonlinearSystem, found: Balance, *, relative: float) -> float:
    """`imbalance` of an already evaluated `Balance`."""
    floor = np.where(system.voltages, system.options.abstol, system.options.vntol)
    ratio = np.abs(found.residual) / (relative * found.scale + floor)
    if not ratio.size:
        return 0.0
    return float(np.max(ratio)) if np.all(np.isfinite(ratio)) else np.inf
