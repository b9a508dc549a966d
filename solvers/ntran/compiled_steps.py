"""The time loop of a non-linear transient with its step control compiled: `stepping`'s loop, faster.

`integrate_compiled` takes the same steps as
`netc.solvers.ntran.stepping.integrate` (ngspice's truncation-error
control, breakpoints, order changes, the error below the smallest step:
see there), with the same arithmetic to the last bit. Its attempts are made
by one compiled call, `netc.solvers.ntran.run.advance`, from the second
attempt to ``tstop``: the sources' values, the predictor, Newton's method
with the devices' limiting, the truncation test, the acceptance and the
sampling onto the output grid, all in numba; its first call also loads the
first Newton matrix, whose pivot order is found in Python, so a run loads
`advance` alone of the transient's compiled entry points. The Python loop here
makes every attempt `advance` hands back (a sparse point its fixed order cannot
factor, which SuperLU solves; a step below the smallest, whose error Python
words), and all of them where there is no `Runner` (see `Runner.of`), then
calls it again; each of its attempts is three compiled calls on fixed
arrays (`netc.solvers.ntran.control`) and one compiled Newton run
(`netc.solvers.ntran.compiled.CompiledNewton.solve`). It serves the
circuits `CompiledNewton.applies` to; a circuit with behavioural sources,
whose programs run in Python, is integrated by `stepping.integrate`.
"""

from __future__ import annotations

import numpy as np

from netc.netlist.diagnostics import CircuitError
from netc.solvers.newton.linear import LinearSolver

from .compiled import CompiledNewton
from .control import METHODS, History, accept, judge, prepare
from .dynamics import Dynamics
from .formulas import error_constant
from .options import TranOptions
from .point import Failure, Point
from .run import DONE, Runner
from .stepping import MAX_STEPS, Trajectory, stuck

__all__ = ["integrate_compiled"]


def integrate_compiled(dynamics: Dynamics, signals, start: Point, *, tstop: float, tmax: float, tstep: float,
                       options: TranOptions, on_step=None) -> Trajectory:  # fmt: skip
    """`netc.solvers.ntran.stepping.integrate` with the step control compiled, for a circuit
    `CompiledNewton.applies` to; ``on_step(trajectory)`` is called after each accepted step (a
    `netc.solvers.ntran.output.Sampler` is written by `advance` itself; another callable keeps every
    attempt in this Python loop)."""
    system = dynamics.system
    nl = system.options
    reltol, abstol, chgtol, trtol = nl.reltol, nl.abstol, options.chgtol, options.trtol
    newton = CompiledNewton(dynamics, LinearSolver(dynamics.pattern, fixed_order=True))
    solve = newton.solve
    runner = Runner.of(newton, signals, options, tstop=tstop, tmax=tmax, on_step=on_step)
    breaks = list(signals.corners(tstop)) + [tstop]
    b = 0  # the next breakpoint's index: the ones before it are behind
    delmin = 1e-11 * tmax
    trajectory = Trajectory([0.0], [start.x], [1], [True])
    past_of = History.start(start.states(), tmax)
    charges, currents, steps = past_of.charges, past_of.currents, past_of.steps
    ends = np.cumsum([0] + dynamics.sizes).tolist()
    parts = list(zip(ends[:-1], ends[1:]))  # each part's states in the vector of all
    gear, raise_factor = METHODS[options.method] == 1, error_constant(options.method, 2)
    factors = {order: error_constant(options.method, order) for order in (1, 2)}
    can_raise = options.maxord >= 2
    point, t, order = start, 0.0, 1
    x_before = start.x
    delta = min(min(tstop / 100, tstep) / 10, tmax, 0.1 * breaks[0]) / 10  # ngspice's, cut for the first step
    attempts, returned = 0, False  # attempts made; whether `advance` just returned an attempt to Python
    while attempts < MAX_STEPS:
        if runner is not None and not returned and runner.applies():
            outcome, t, delta, order, b, point, x_before, made = runner(
                t=t, delta=delta, order=order, b=b, point=point, x_before=x_before,
                history=(charges, currents, steps), breaks=np.array(breaks), trajectory=trajectory,
                attempts=MAX_STEPS - attempts,
            )  # fmt: skip
            attempts += made
            if outcome == DONE:
                return trajectory
            returned = True
            continue
        returned = False
        attempts += 1
        if t >= tstop * (1 - 1e-12):
            return trajectory
        while breaks[b] <= t * (1 + 1e-12) + 1e-300 and b < len(breaks) - 1:
            b += 1
        h = delta if not tmax < delta else tmax  # min(delta, tmax), as `stepping`'s, NaN included
        corner = t + h >= breaks[b] - 1e-3 * h
        if corner:
            h = breaks[b] - t
        past, guess = np.empty(charges.shape[1]), np.empty(point.x.shape[0])
        predict = len(trajectory.times) > 1 and not trajectory.corners[-1]
        alpha = prepare(charges, currents, steps, past, guess, point.x, x_before, predict, gear, order, h)
        history = [past[first:last] for first, last in parts]
        found = solve(point, guess, t=t + h, u=signals.at(t + h), alpha=alpha, history=history, limit=options.itl4)
        trajectory.iterations += found.iterations
        if isinstance(found, Failure):
            trajectory.failed += 1
            delta, order = h / 8, 1
            if delta < delmin:
                raise stuck(system, t + h, delmin, found)
            continue
        allowed = judge(charges, currents, steps, found.states(), past, alpha, h, order, factors[order], reltol,
                        abstol, chgtol, trtol)  # fmt: skip
        first = len(trajectory.times) == 1  # no truncation test on the first step, as `stepping`'s
        if allowed < 0.9 * h and h > delmin * 10 and not first:
            trajectory.rejected += 1
            delta = h / 8 if h / 8 > allowed else allowed  # max(allowed, h / 8), as `stepping`'s
            continue
        t = breaks[b] if corner else t + h
        x_before, point = point.x, found
        trajectory.times.append(t)
        trajectory.states.append(found.x)
        trajectory.orders.append(order)
        trajectory.corners.append(corner)
        raise_test = not corner and order == 1 and can_raise and _settled(trajectory.corners)
        raised = accept(charges, currents, steps, raise_test, raise_factor, reltol, abstol, chgtol, trtol)
        if on_step is not None:
            on_step(trajectory)
        delta = h if first else allowed if allowed < 2 * h else 2 * h  # as `stepping`'s
        if corner:
            order = 1
            gap = breaks[b + 1] - breaks[b] if b + 1 < len(breaks) else tstop - t
            if gap > 0:
                least = gap if gap < h else h
                delta = 0.1 * least if 0.1 * least < delta else delta
        elif raise_test and raised > 1.05 * h:
            order, delta = 2, raised if raised < 2 * h else 2 * h
    raise CircuitError.at(None, f"the transient took {MAX_STEPS} steps without reaching tstop = {tstop:g} s",
                          "give a larger tmax, or looser .options reltol")  # fmt: skip


def _settled(corners: list[bool]) -> bool:
    """`netc.solvers.ntran.stepping`'s test that the last three points are past the start and the last
    breakpoint."""
    return len(corners) >= 4 and not any(corners[-3:])
