"""A transient time point's Newton iteration as compiled loops: one call per iteration, or one per time point.

An iteration at a time point (`netc.solvers.ntran.point`) limits and
evaluates every device group, integrates the MOSFETs' Meyer charges, stamps
currents and charges into the linear part's matrix, solves, and tests
convergence. Each of those is a compiled kernel already; what made an
iteration slow was the Python around them, a microsecond per call and
per array passed. Here the whole iteration is compiled: `load` evaluates
and stamps every group, `settle` makes the convergence test, and
`newton` runs the iterations, the solve included (in a fixed pivot
order, `netc.solvers.newton.refactor`), in one call per time point.
The device dispatch and the control voltages are the operating point's
(`netc.solvers.newton.kernels`), and so are the ``group``, ``work`` and
``out`` tuples that describe every group; a transient's ``group`` ends with
the charge branch on each current branch's node roles
(`netc.compiler.nonlinear.kernels.charge_partners`), and a time point adds:

``start``
    ``(v0, q0, c0, history)``: the controls, charges and device
    capacitances at the last accepted point (the Meyer branches are
    integrated from them) and the integration formula's history term (N, Q).

The stamp is called with each kind's shape as constants, so that the
compiled loops over a device's few branches and controls are unrolled.

The arithmetic is the Python iteration's, operation for operation, so both
give the same numbers to the last bit.
"""

from __future__ import annotations

import numpy as np

from netc.compiler.devices import bjt, diode, jfet, mos1
from netc.compiler.devices.compiled import inlined, kernel
from netc.compiler.nonlinear.kernels import settled, small_step, stamp_transient
from netc.solvers.newton import kernels
from netc.solvers.newton.kernels import controls_into, limit_and_evaluate
from netc.solvers.newton.linear import SOLVED, dense_solve
from netc.solvers.newton.refactor import factor_solve

from .dynamics import extend_into, integrate_meyer_into

__all__ = ["NOT_CONVERGED", "REFACTOR_FAILED", "load", "settle", "newton", "controls_into", "extend_groups"]

#: `newton`'s outcomes besides `dense_solve`'s: the iterations ran out, a sparse refactorization failed
NOT_CONVERGED, REFACTOR_FAILED = kernels.NOT_CONVERGED, kernels.REFACTOR_FAILED
#: each kind's (B, K, Q): its current branches, controls and charge branches, constants of the compiled code
_DIODE, _BJT, _MOSFET, _JFET = (
    (len(module.TOPOLOGY.currents), len(module.TOPOLOGY.controls), len(module.TOPOLOGY.charges))
    for module in (diode, bjt, mos1, jfet)
)


@inlined
def load(groups, starts, works, outs, base_data, base_rhs, gmin, alpha):
    """One Newton system: every group limited and evaluated at its ``at``, its currents and charges stamped
    into copies of ``base_data`` and ``base_rhs``; ``(data, rhs, whether any device limited its step)``."""
    data, rhs = base_data.copy(), base_rhs.copy()
    limited = False
    for g in range(len(groups)):
        group, out = groups[g], outs[g]
        limit_and_evaluate(group, works[g], out, gmin)
        kind, flags = group[0], out[1]
        if kind == kernels.DIODE:
            _charges_and_stamp(data, rhs, group, starts[g], out, alpha, _DIODE[0], _DIODE[1], _DIODE[2])
        elif kind == kernels.BJT:
            _charges_and_stamp(data, rhs, group, starts[g], out, alpha, _BJT[0], _BJT[1], _BJT[2])
        elif kind == kernels.MOSFET:
            _charges_and_stamp(data, rhs, group, starts[g], out, alpha, _MOSFET[0], _MOSFET[1], _MOSFET[2])
        else:
            _charges_and_stamp(data, rhs, group, starts[g], out, alpha, _JFET[0], _JFET[1], _JFET[2])
        for n in range(flags.shape[0]):
            limited = limited or flags[n]
    return data, rhs, limited


@inlined
def _charges_and_stamp(data, rhs, group, start, out, alpha, branches, controls, charges):
    """One group's charges ``q`` and ``cap`` (the evaluation's, the Meyer branches integrated from ``start``:
    `netc.solvers.ntran.dynamics.integrate_meyer_into`) and its stamp
    (`netc.compiler.nonlinear.kernels.stamp_transient`), its kind's (B, K, Q) given as constants."""
    v, q, cap = out[0], out[9], out[10]
    integrate_meyer_into(q, cap, out[5], out[6], start[1], start[2], v, start[0], group[9], charges, controls)
    stamp_transient(data, rhs, group[2], out[3], out[2], v, group[15], group[5], group[11], cap, q, group[16],
                    group[7], alpha, start[3], group[17], branches, controls, charges)  # fmt: skip


@inlined
def settle(groups, works, outs, new, x, tested, reltol, abstol, tolerance):
    """The convergence test of the iterate ``new`` after ``x``, ngspice's: ``tested`` (past the first iteration,
    no device limited), every unknown's step small, every device's currents predicted to ``reltol``.

    Sets every group's ``at`` to the controls at ``new`` and its ``work`` to the last evaluation's.
    """
    controls_into(groups, outs, new)
    converged = tested and small_step(new, x, reltol, tolerance)
    for g in range(len(groups)):
        if not converged:
            break
        out = outs[g]
        converged = settled(out[3], out[2], out[0], out[8], reltol, abstol, groups[g][12])
    for g in range(len(groups)):
        last_v, last_von = works[g]
        out, von_row = outs[g], groups[g][10]
        v = out[0]
        for n in range(v.shape[0]):  # element by element: numba's 2-D slice assignment costs several times more
            for k in range(v.shape[1]):
                last_v[n, k] = v[n, k]
        if von_row >= 0:
            last_von[:] = out[7][von_row]
    return converged


@inlined
def extend_groups(outs):
    """Every group's charges ``q`` extended by their linearization from ``v`` to ``at``, in place."""
    for g in range(len(outs)):
        extend_into(outs[g][9], outs[g][10], outs[g][0], outs[g][8])


@kernel
def newton(groups, starts, works, outs, base_data, base_rhs, lu, refactored, dense, scratch, places, guess, gmin,
           alpha, reltol, abstol, tolerance, limit):  # fmt: skip
    """Newton's method at one time point from ``guess``: `load`, the solve, `settle`, until converged.

    Each matrix is factored in the fixed order ``lu``
    (`netc.solvers.newton.refactor.factor_solve`) when ``refactored``; where
    that fails (or without it), a ``dense`` system is solved by
    `netc.solvers.newton.linear.dense_solve`, while for a sparse one the run
    stops with `REFACTOR_FAILED` (its caller solves the point with SuperLU).

    Returns ``(x, iterations, outcome, step)``: the last iterate, the
    iterations made, `SOLVED` when converged (the charges then extended
    to ``x``), `NOT_CONVERGED` after ``limit`` iterations, `REFACTOR_FAILED`,
    or the dense solve's outcome when it failed; and the last step (empty before one).
    """
    x = before = guess.copy()  # the iterate and the one before it (the last step is their difference)
    controls_into(groups, outs, x)
    for iteration in range(1, limit + 1):
        data, rhs, limited = load(groups, starts, works, outs, base_data, base_rhs, gmin, alpha)
        solved = False
        if refactored:
            new, solved = factor_solve(lu, data, rhs)
        if not solved:
            if not dense:
                return x, iteration, REFACTOR_FAILED, _step(x, before, iteration)
            new, outcome = dense_solve(scratch, places, data, rhs)
            if outcome != SOLVED:
                return x, iteration, outcome, _step(x, before, iteration)
        converged = settle(groups, works, outs, new, x, iteration > 1 and not limited, reltol, abstol, tolerance)
        x, before = new, x
        if converged:
            extend_groups(outs)
            return x, iteration, SOLVED, x - before
    return x, limit, NOT_CONVERGED, x - before


@inlined
def _step(x, before, iteration):
    """The last step of `newton` stopped before its solve in ``iteration``: ``x - before``, empty before one."""
    return x - before if iteration > 1 else np.empty(0)
