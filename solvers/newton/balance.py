"""How well the equations of a non-linear system balance at a point: each row's imbalance against its terms."""

from __future__ import annotations

import numpy as np

from netc.compiler.nonlinear.system import NonlinearSystem

__all__ = ["imbalance"]


def imbalance(system: NonlinearSystem, x: np.ndarray, *, relative: float, factor: float = 1.0,
              diagonal: float = 0.0) -> float:  # fmt: skip
    """The largest imbalance of an equation at ``x``, in units of what is accepted (1: just accepted).

    Each row's accepted imbalance is ``relative`` times the sum of the
    magnitudes of its terms (linear, source, device and behavioural), plus
    ABSTOL for a node's current balance or VNTOL for a branch's voltage
    equation. ``factor`` and ``diagonal`` are the source factor and the GMIN
    stepping conductance of the equations being solved.
    """
    try:
        residual = system.residual(x, factor=factor) + np.where(system.voltages, diagonal * x, 0.0)
    except (ArithmeticError, ValueError):  # a behavioural function out of its domain
        return np.inf
    rows, cols, values = system.conductance
    scale = np.bincount(rows, weights=np.abs(values * x[cols]), minlength=system.size).astype(float)
    scale += np.abs(system.sources(factor)) + np.where(system.voltages, np.abs(diagonal * x), 0.0)
    for group, evaluation in zip(system.groups, system.evaluations(x)):
        currents = np.abs(group.currents(evaluation))
        valid = group.nodes >= 0
        scale += np.bincount(group.nodes[valid], weights=currents[valid], minlength=system.size)
    for source in system.behavioural:
        value, _ = source.value(x, temper=system.options.temp, gmin=system.options.gmin)
        scale[source.rows] += abs(value)
    floor = np.where(system.voltages, system.options.abstol, system.options.vntol)
    measure = np.abs(residual) / (relative * scale + floor)
    return (
        float(np.max(measure))
        if measure.size and np.all(np.isfinite(measure))
        else (0.0 if not measure.size else np.inf)
    )
