"""The DC operating point of a non-linear circuit, found as ngspice 39 finds it, then polished.

`operating_point` takes a `netc.compiler.nonlinear.NonlinearSystem` and runs
ngspice's search (`netc.solvers.newton.homotopy`: Newton-Raphson with each
device's step limiting, `netc.solvers.newton.iteration`, run in compiled code by
`netc.solvers.newton.compiled` where there is no behavioural source; then dynamic GMIN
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
(`netc.solvers.newton.failure`); equations singular whatever the unknowns
(a loop of voltage sources and inductors) are refused before the search.

References
----------
L. W. Nagel, *SPICE2: A Computer Program to Simulate Semiconductor Circuits*,
UC Berkeley ERL-M520, 1975 (the limiting and convergence tests);
ngspice 39, ``src/spicelib/analysis/cktop.c`` and ``src/maths/ni/niiter.c``.
"""

from __future__ import annotations

import numpy as np

from netc.compiler.nonlinear.system import Balance, NonlinearSystem

from .balance import imbalance, measure
from .bias import BiasPoint, DeviceBias, bias_point
from .failure import not_converged, structurally_singular
from .homotopy import search
from .linear import LinearSolver, Singular

__all__ = ["operating_point", "operating_unknowns", "BiasPoint", "DeviceBias", "imbalance"]

_POLISH = 8  # plain Newton iterations after SPICE's convergence, at most
_BALANCE = 1e-6  # each equation's accepted imbalance, relative to its terms
#: from this many unknowns a dense system's Newton matrices are refactored in a fixed order where it beats dense
#: elimination (`LinearSolver.fixed_order`): finding the order costs about 0.25 ms, what a few dozen iterations
#: save on a chain of 50 stages (54 unknowns: 3 against 30 us a solve), and more than a small circuit's whole
#: operating point (10 unknowns: 0.2 ms, its solves a microsecond each)
_FIXED_ORDER_SIZE = 32


def operating_point(system: NonlinearSystem, *, compiled: bool = True) -> BiasPoint:
    """The operating point of ``system`` as a `BiasPoint` (signal -> value, and a report per device).

    ``compiled`` False runs the Python iteration where the compiled one
    would run (`netc.solvers.newton.compiled`): the same answer, slower.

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
    x, at, found = _solve(system, compiled)
    return bias_point(system, x, at.evaluations, strategy=found.attempts[-1].name, iterations=found.iterations)


def operating_unknowns(system: NonlinearSystem, *, compiled: bool = True) -> np.ndarray:
    """The unknowns at `operating_point`'s answer, without its report (a transient starts from them alone).

    The same search, polish and balance test, and the same `CircuitError`
    where they fail; only the signals and device reports are not built.
    """
    return _solve(system, compiled)[0]


def _solve(system: NonlinearSystem, compiled: bool):
    """The search and the polish: the unknowns, their `Balance` and the `Search`; raises where they fail."""
    refused = structurally_singular(system)
    if refused is not None:
        raise refused
    solver = LinearSolver(system.pattern, fixed_order=system.size >= _FIXED_ORDER_SIZE)
    found = search(system, solver=solver, compiled=compiled)
    if found.converged:
        last = found.attempts[-1].last
        x, balanced, at = _polish(system, found.state.x, solver, last.balance if last is not None else None)
        if balanced <= 1.0:
            return x, at, found
        found.attempts[-1].converged = False
        found.attempts[-1].reached += ", but the currents do not balance there"
    raise not_converged(system, found)


def _polish(system: NonlinearSystem, x: np.ndarray, solver: LinearSolver, found: Balance | None):
    """Plain Newton from ``x`` on the exact equations: the iterate that balances best, its imbalance and `Balance`.

    ``found`` is the `Balance` at ``x`` when the search evaluated it. It
    stops when a step is below 1e-6 of the unknowns' scale (voltages and
    currents apart: the next would be near 1e-12, Newton converging
    quadratically), or no longer shrinks: the rounding floor is reached.
    Each step is solved in the compiled iteration's pivot order where it
    found one (`LinearSolver.solve_in_order`).
    """
    try:
        found = system.balance(x) if found is None else found
    except (ArithmeticError, ValueError):
        return x, np.inf, None
    best, best_measure, best_found = x, measure(system, found, relative=_BALANCE), found
    sizes = {kind: max(float(np.max(np.abs(x[system.voltages == kind]), initial=0.0)), floor)
             for kind, floor in ((True, 1e-6), (False, 1e-12))}  # fmt: skip
    scale = np.where(system.voltages, sizes[True], sizes[False])
    previous = np.inf
    for _ in range(_POLISH):
        try:
            step = solver.solve_in_order(found.data, -found.residual)
            x = x + step
            found = system.balance(x)
        except (Singular, ArithmeticError, ValueError):
            break
        current = measure(system, found, relative=_BALANCE)
        if current <= best_measure:
            best, best_measure, best_found = x, current, found
        size = float(np.max(np.abs(step) / scale))
        if size <= 1e-6 or size >= previous:
            break
        previous = size
    return best, best_measure, best_found
