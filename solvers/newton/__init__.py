"""The DC operating point of a non-linear circuit, found as ngspice 39 finds it, then polished.

`operating_point` takes a `netc.compiler.nonlinear.NonlinearSystem` and runs
ngspice's search (`netc.solvers.newton.homotopy`: Newton-Raphson with each
device's step limiting, `netc.solvers.newton.iteration`; then dynamic GMIN
stepping; then source stepping), with ngspice's tolerances, iteration limits
and schedules. Where that converges, to SPICE's test of ``reltol`` (1e-3 by
default), a few plain Newton iterations on the exact equations (no limiting,
the exact Jacobian) polish the answer to the last digits, so that it equals
ngspice's answer at tight tolerances, not only at ``reltol``; and the answer
is accepted only if every equation then balances (each row's imbalance
within 1e-6 of the sum of the magnitudes of its terms, plus ABSTOL or
VNTOL), so an iterate that SPICE's test would pass while a current still
does not balance (an infinite slope at the start, say) is never reported.
Otherwise a `CircuitError` says what was tried and what did not settle
(`netc.solvers.newton.failure`).

References
----------
L. W. Nagel, *SPICE2: A Computer Program to Simulate Semiconductor Circuits*,
UC Berkeley ERL-M520, 1975 (the limiting and convergence tests);
ngspice 39, ``src/spicelib/analysis/cktop.c`` and ``src/maths/ni/niiter.c``.
"""

from __future__ import annotations

import numpy as np

from netc.compiler.nonlinear.system import NonlinearSystem

from .balance import imbalance
from .bias import BiasPoint, DeviceBias, bias_point
from .failure import not_converged
from .homotopy import search
from .linear import LinearSolver, Singular

__all__ = ["operating_point", "BiasPoint", "DeviceBias", "imbalance"]

_POLISH = 8  # plain Newton iterations after SPICE's convergence, at most
_BALANCE = 1e-6  # each equation's accepted imbalance, relative to its terms


def operating_point(system: NonlinearSystem) -> BiasPoint:
    """The operating point of ``system`` as a `BiasPoint` (signal -> value, and a report per device).

    Raises
    ------
    CircuitError
        When no strategy converges to a point where every equation balances;
        it names the strategies tried, how far each got, and the unknowns and
        devices that did not settle.

    Examples
    --------
    >>> import netc
    >>> from netc.compiler.nonlinear import build_system
    >>> ckt = netc.parse("d\\nV1 1 0 5\\nR1 1 2 1k\\nD1 2 0 dmod\\n.model dmod d(is=1e-14)\\n")
    >>> op = operating_point(build_system(ckt))
    >>> round(op["v(2)"], 6), op.devices[0].region
    (0.692888, 'forward')
    """
    solver = LinearSolver(system.pattern)
    found = search(system, solver=solver)
    if found.converged:
        x = _polish(system, found.state.x, solver)
        if imbalance(system, x, relative=_BALANCE) <= 1.0:
            return bias_point(system, x, strategy=found.attempts[-1].name, iterations=found.iterations)
        found.attempts[-1].converged = False
        found.attempts[-1].reached += ", but the currents do not balance there"
    raise not_converged(system, found)


def _polish(system: NonlinearSystem, x: np.ndarray, solver: LinearSolver) -> np.ndarray:
    """Plain Newton from ``x`` on the exact equations; the iterate that balances best."""
    best, best_measure = x, imbalance(system, x, relative=_BALANCE)
    floor = np.where(system.voltages, 1e-15, 1e-21)
    for _ in range(_POLISH):
        residual, data = system.residual_and_jacobian(x)
        try:
            step = solver.solve(data, -residual)
        except Singular:
            break
        x = x + step
        measure = imbalance(system, x, relative=_BALANCE)
        if measure <= best_measure:
            best, best_measure = x, measure
        if np.all(np.abs(step) <= 1e-13 * np.abs(x) + floor):
            break
    return best
