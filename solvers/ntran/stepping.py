"""The time loop of a non-linear transient: variable steps under truncation-error control, ngspice's way.

From the initial point the loop takes steps of the integration formula
(`netc.solvers.ntran.formulas`), solving each time point by Newton's method
(`netc.solvers.ntran.point`). A step is accepted when ngspice's truncation
test on every charge and flux allows at least 0.9 of it, and the next one
is what the test allows, at most twice as long and at most ``tmax``. As
ngspice's ``DCtran``, the first step (``min(tstop/100, tstep)/100``, at
most a hundredth of the first breakpoint's time) is not tested and
the second is as long: its truncation estimate would see the start's
inconsistency (a ``uic`` state that the circuit moves at once, a supply
``uic`` starts at zero behind a junction's charge) as a jump of the charges
and cut the step down to where Newton's method stalls in rounding. A
step whose Newton iteration does not converge in ITL4 iterations is cut
to an eighth and retried at the first order; the order rises to 2 after two first-order steps
past the start or a breakpoint, where the second order's truncation test
allows a step 5 % longer (ngspice's test); below the smallest step
(1e-11 tmax, ngspice's ``delmin``) the run stops with an error naming the
time, the unknowns that moved most and the devices still limited. Every
source corner is a breakpoint: a step ends on it, the order drops to 1
there and the next step is at most a tenth of the previous one or of the
gap to the next breakpoint, as in ngspice's ``DCtran``. The run is bounded
by a step count, so it cannot hang.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import partial

import numpy as np

from netc.netlist.diagnostics import CircuitError
from netc.solvers.newton.linear import LinearSolver

from .compiled import CompiledNewton
from .dynamics import Dynamics
from .formulas import coefficients, history, truncation_step
from .options import TranOptions
from .point import Failure, Point, solve_point

__all__ = ["Trajectory", "integrate", "stuck", "MAX_STEPS"]

#: step attempts (accepted and rejected) any run may make before it stops with an error
MAX_STEPS = 5_000_000


@dataclass
class Trajectory:
    """The accepted time points: times, unknowns, the order each step used, and which points are breakpoints."""

    times: list[float] = field(default_factory=list)
    states: list[np.ndarray] = field(default_factory=list)
    orders: list[int] = field(default_factory=list)
    corners: list[bool] = field(default_factory=list)
    rejected: int = 0
    failed: int = 0
    iterations: int = 0


def integrate(dynamics: Dynamics, signals, start: Point, *, tstop: float, tmax: float, tstep: float,
              options: TranOptions, on_step=None, compiled: bool = True) -> Trajectory:  # fmt: skip
    """Integrate from ``start`` at t = 0 to ``tstop``; ``on_step(trajectory)`` is called after each accepted step.

    With ``compiled`` (the default) each time point's Newton iteration runs in
    compiled code where it can (`netc.solvers.ntran.compiled`), else in
    Python (`netc.solvers.ntran.point.solve_point`): the same numbers. This
    loop is the reference of `netc.solvers.ntran.compiled_steps`, which takes
    the same steps with the step control compiled and which `simulate` runs
    where the Newton iteration is compiled; this one serves the circuits with
    behavioural sources and ``compiled=False``.
    """
    system = dynamics.system
    nl = system.options
    solver = LinearSolver(dynamics.pattern, fixed_order=True)
    if compiled and CompiledNewton.applies(dynamics):
        solve = CompiledNewton(dynamics, solver).solve
    else:
        solve = partial(solve_point, dynamics, solver)
    breaks = list(signals.corners(tstop)) + [tstop]
    delmin = 1e-11 * tmax
    trajectory = Trajectory([0.0], [start.x], [1], [True])
    q0 = start.states()
    charges = [q0, q0, q0, q0]  # newest first; padded with the start, as ngspice's states
    currents = [np.zeros_like(q0), np.zeros_like(q0)]
    steps = [tmax, tmax, tmax]
    ends = np.cumsum([0] + dynamics.sizes)
    parts = [slice(a, b) for a, b in zip(ends[:-1], ends[1:])]  # each part's states in the vector of all
    point, t, order = start, 0.0, 1
    delta = min(min(tstop / 100, tstep) / 10, tmax, 0.1 * breaks[0]) / 10  # ngspice's, cut for the first step
    for _ in range(MAX_STEPS):
        if t >= tstop * (1 - 1e-12):
            return trajectory
        while breaks[0] <= t * (1 + 1e-12) + 1e-300 and len(breaks) > 1:
            breaks.pop(0)
        h = min(delta, tmax)
        corner = t + h >= breaks[0] - 1e-3 * h
        if corner:
            h = breaks[0] - t
        alpha, weights = coefficients(options.method, order, (h, steps[0]))
        past = history(weights, charges[0], charges[1], currents[0])
        guess = point.x
        if len(trajectory.times) > 1 and not trajectory.corners[-1]:
            guess = point.x + (point.x - trajectory.states[-2]) * (h / steps[0])
        u = signals.at(t + h)
        found = solve(
            point, guess, t=t + h, u=u, alpha=alpha, history=[past[part] for part in parts], limit=options.itl4
        )
        trajectory.iterations += found.iterations
        if isinstance(found, Failure):
            trajectory.failed += 1
            delta, order = h / 8, 1
            if delta < delmin:
                raise stuck(system, t + h, delmin, found)
            continue
        q = found.states()
        i = alpha * q + past
        allowed = truncation_step(
            [q] + charges[: order + 1], (i, currents[0]), (h, *steps)[: order + 1], method=options.method,
            order=order, reltol=nl.reltol, abstol=nl.abstol, chgtol=options.chgtol, trtol=options.trtol,
        )  # fmt: skip
        first = len(trajectory.times) == 1  # no truncation test on the first step, as ngspice's
        if allowed < 0.9 * h and h > delmin * 10 and not first:
            trajectory.rejected += 1
            delta = max(allowed, h / 8)
            continue
        t = breaks[0] if corner else t + h
        point = found
        charges = [q] + charges[:3]
        currents = [i, currents[0]]
        steps = [h] + steps[:2]
        trajectory.times.append(t)
        trajectory.states.append(found.x)
        trajectory.orders.append(order)
        trajectory.corners.append(corner)
        if on_step is not None:
            on_step(trajectory)
        delta = h if first else min(2 * h, allowed)
        if corner:
            order = 1
            gap = breaks[1] - breaks[0] if len(breaks) > 1 else tstop - t
            delta = min(delta, 0.1 * min(h, gap)) if gap > 0 else delta
        elif order == 1 and options.maxord >= 2 and _settled_history(trajectory):
            raised = truncation_step(
                charges, tuple(currents), tuple(steps), method=options.method, order=2,
                reltol=nl.reltol, abstol=nl.abstol, chgtol=options.chgtol, trtol=options.trtol,
            )  # fmt: skip
            if raised > 1.05 * h:
                order, delta = 2, min(2 * h, raised)
    raise CircuitError.at(None, f"the transient took {MAX_STEPS} steps without reaching tstop = {tstop:g} s",
                          "give a larger tmax, or looser .options reltol")  # fmt: skip


def _settled_history(trajectory: Trajectory) -> bool:
    """Whether the last three points are past the start or the last breakpoint: the second order's
    truncation estimate needs real history, not the start's padding (after an inconsistent ``uic``
    start the trapezoid would ring)."""
    return len(trajectory.corners) >= 4 and not any(trajectory.corners[-3:])


def stuck(system, t: float, delmin: float, failure: Failure) -> CircuitError:
    """The error of a time point Newton's method cannot solve at the smallest step."""
    parts = [f"the transient does not converge at t = {t:.6g} s: the step fell below {delmin:.3g} s"]
    if failure.step is not None and failure.step.size:
        worst = np.argsort(-np.abs(failure.step))[:3]
        moving = ", ".join(f"{system.unknowns[k]} (moved {failure.step[k]:.3g})" for k in worst)
        parts.append(f"still moving: {moving}")
    if failure.limited:
        parts.append("limited devices: " + ", ".join(failure.limited[:5]))
    if failure.reason:
        parts.append(failure.reason)
    return CircuitError.at(None, "; ".join(parts), "try .options method=gear, a smaller tmax, or check the models")
