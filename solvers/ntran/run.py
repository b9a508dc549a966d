"""Many time steps of a non-linear transient in one compiled call: `advance`, the body of `compiled_steps`' loop.

`netc.solvers.ntran.compiled_steps.integrate_compiled` runs ngspice's step
control in Python around compiled pieces: per time point the sources'
values, the integration formula's history (`control.prepare`), Newton's
method (`netc.solvers.ntran.kernels.newton`), the truncation test
(`control.judge`), the shift of the history (`control.accept`) and the
sampling onto the output grid (`netc.solvers.ntran.output.Sampler`). With
a few hundred unknowns each piece costs less than the Python that calls
it. `advance` makes the same attempts, accepted, rejected and failed, in
one call, operation for operation as that loop (so both give the same
steps to the last bit), until the run reaches ``tstop`` or an attempt
needs Python: a point whose fixed pivot order fails on a sparse system
(SuperLU solves it), a step below the smallest (the error names devices
and unknowns), or the bound on attempts. It then returns its state at
the start of that attempt, and the Python loop makes the attempt and calls
it again.

The devices' state between time points lives in two sets of the kernels'
``out`` tuples (`netc.solvers.newton.compiled.outputs`): ``trial``, the
candidate point's Newton run, and ``kept``, the last accepted point's:
on acceptance the two swap roles (the candidate's arrays become the kept
ones, and the old kept ones the next candidate's, which its Newton run
writes before it reads them). Each group's ``start`` holds the kept
arrays themselves (the controls, charges and capacitances a candidate
integrates from), so there are two sets of ``starts`` that swap with them;
only their history term and the ``works`` are filled before each run, as
`netc.solvers.ntran.compiled.CompiledNewton` fills them from its `Point`.
"""

from __future__ import annotations

import numpy as np

from netc.compiler.devices import mos1
from netc.compiler.devices.compiled import kernel
from netc.solvers.newton.compiled import outputs

from .compiled import CompiledNewton
from .control import METHODS, accept, judge, prepare
from .dynamics import _base, _linear_charges
from .formulas import error_constant
from .kernels import controls_into, load, newton
from .options import TranOptions
from .output import Sampler, _line, _parabola
from .point import Point
from .sources import SourceTable, values_into
from .stepping import Trajectory

__all__ = ["advance", "Runner", "DONE", "TO_PYTHON", "FIRST_MATRIX"]

#: `advance`'s outcomes: the run reached tstop; the next attempt is Python's; the first Newton matrix is returned
DONE, TO_PYTHON, FIRST_MATRIX = 0, 1, 2
_SOLVED = 0  # `netc.solvers.newton.linear.SOLVED`
_REFACTOR_FAILED = -2  # `netc.solvers.newton.kernels.REFACTOR_FAILED`


@kernel
def _fill_starts(groups, starts, works, kept, past, ends):
    """Each group's ``start`` history (its part of ``past``) and ``work`` (the kept controls and ``von``), as
    `CompiledNewton` fills them from a `Point`; the rest of ``start`` is the kept arrays themselves."""
    for g in range(len(groups)):
        work, out = works[g], kept[g]
        history = starts[g][3]
        a = ends[g + 1]
        for n in range(history.shape[0]):
            for b in range(history.shape[1]):
                history[n, b] = past[a + n * history.shape[1] + b]
        last, at = work[0], out[8]
        for n in range(at.shape[0]):  # element by element: numba's 2-D slice assignment costs several times more
            for k in range(at.shape[1]):
                last[n, k] = at[n, k]
        if groups[g][10] >= 0:
            work[1][:] = out[7][groups[g][10]]


@kernel
def _states_into(q, linear, trial, x, ends):
    """`netc.solvers.ntran.point.Point.states` of the trial point at ``x``: the linear charges, then each group's."""
    rows, cols, values, count = linear[4], linear[5], linear[6], linear[7]
    q[: ends[1]] = _linear_charges(rows, cols, values, count, x)
    for g in range(len(trial)):
        charge = trial[g][9]
        a = ends[g + 1]
        for n in range(charge.shape[0]):
            for b in range(charge.shape[1]):
                q[a + n * charge.shape[1] + b] = charge[n, b]


@kernel
def _grown(array, count):
    """``array`` with room for twice ``count`` rows, its first ``count`` kept."""
    shape = (2 * count,) + array.shape[1:]
    bigger = np.empty(shape, dtype=array.dtype)
    bigger[:count] = array[:count]
    return bigger


@kernel
def _sample(grid, xs, slopes, next_row, due, times, states, orders, corners, count):
    """`netc.solvers.ntran.output.Sampler.__call__` after the point ``count - 1``: ``(next_row, due)``."""
    reach = times[count - 1] * (1 + 1e-12) + 1e-300
    if reach < due:
        return next_row, due
    stop = np.searchsorted(grid, reach, side="right")
    due = grid[stop] if stop < grid.shape[0] else np.inf
    at = grid[next_row:stop]
    x, slope = xs[next_row:stop], slopes[next_row:stop]
    if orders[count - 1] == 2 and count >= 3 and not corners[count - 2]:
        _parabola(x, slope, at, times[count - 3], times[count - 2], times[count - 1], states[count - 3],
                  states[count - 2], states[count - 1])  # fmt: skip
    elif count >= 2:
        _line(x, slope, at, times[count - 2], times[count - 1], states[count - 2], states[count - 1])
    else:
        for r in range(x.shape[0]):
            x[r, :] = states[count - 1]
    return stop, due


@kernel
def advance(groups, starts, spare, works, trial, kept, linear, table, lu, refactored, dense, scratch, places, tolerance,
            numbers, flags, history, breaks, position, x_last, x_before, tail, sampler, attempts):  # fmt: skip
    """`integrate_compiled`'s attempts from its state, until ``tstop`` (`DONE`) or one needs Python (`TO_PYTHON`).

    Parameters
    ----------
    groups, works, trial, kept : the device groups' tuples (`netc.solvers.ntran.kernels`; see above)
    starts, spare : the groups' ``start`` tuples on ``kept``'s arrays and on ``trial``'s (see above)
    linear : ``(linear_data, c_data, excitation, rows, state rows, state cols, state values, count)`` of
        `netc.solvers.ntran.dynamics.Dynamics`
    table : the sources (`netc.solvers.ntran.sources.SourceTable.arrays`)
    lu, refactored, dense, scratch, places : the linear solve's (`kernels.newton`)
    tolerance : each unknown's absolute tolerance
    numbers : ``(gmin, reltol, abstol, chgtol, trtol, tstop, tmax, delmin, factor1, factor2, raise_factor)``
    flags : ``(itl4, gear, can_raise, first)``; with ``first`` no attempt is made: the next attempt's first
        Newton matrix is loaded and returned (`FIRST_MATRIX`), for its pivot order
    history : ``(charges, currents, steps)`` of `control.History`, updated in place
    breaks : the breakpoints, tstop last
    position : ``(t, delta, order, next break)``, the loop's state
    x_last, x_before : the last two accepted points' unknowns
    tail : ``(times, states, orders, corners, count)``: the trajectory's last three points, then room
    sampler : ``(grid, x, slope, next row, due)``
    attempts : how many attempts the run may still make

    Returns
    -------
    ``(outcome, position, x_last, x_before, tail, counts, next row, due, (trial, kept, starts, spare), matrix)``,
    ``counts`` the attempts made and the rejected, failed and Newton iterations among them, then the groups'
    arrays in their roles at the end (each acceptance swaps them) and the first matrix's data (with
    ``first``; else empty).
    """
    gmin, reltol, abstol, chgtol, trtol, tstop, tmax, delmin, factor1, factor2, raise_factor = numbers
    itl4, gear, can_raise, first = flags
    charges, currents, steps = history
    t, delta, order, b = position
    times, states, orders, corners, count = tail
    grid, xs, slopes, next_row, due = sampler
    ends = np.zeros(len(groups) + 2, dtype=np.int64)  # each part's first state: the linear ones, each group's
    ends[1] = linear[7]
    for g in range(len(groups)):
        ends[g + 2] = ends[g + 1] + trial[g][9].size
    q, past, guess = np.empty(charges.shape[1]), np.empty(charges.shape[1]), np.empty(x_last.shape[0])
    u = np.empty(table[0].shape[0])
    rejected = failed = iterations = made = 0
    outcome, matrix = TO_PYTHON, np.empty(0)
    while made < attempts:
        if t >= tstop * (1 - 1e-12):
            outcome = DONE
            break
        while breaks[b] <= t * (1 + 1e-12) + 1e-300 and b < breaks.shape[0] - 1:
            b += 1
        h = delta if not tmax < delta else tmax
        corner = t + h >= breaks[b] - 1e-3 * h
        if corner:
            h = breaks[b] - t
        predict = count > 1 and not corners[count - 1]
        alpha = prepare(charges, currents, steps, past, guess, x_last, x_before, predict, gear, order, h)
        values_into(table, t + h, u)
        base_data, base_rhs = _base(linear[0], linear[1], alpha, linear[2], u, linear[3], past[: ends[1]])
        _fill_starts(groups, starts, works, kept, past, ends)
        for g in range(len(trial)):
            trial[g][1][:] = False
        if first:  # as `CompiledNewton`'s first matrix: the devices at the guess, on fresh outputs
            controls_into(groups, trial, guess)
            matrix, _, _ = load(groups, starts, works, trial, base_data, base_rhs, gmin, alpha)
            outcome = FIRST_MATRIX
            break
        x, used, solved, _ = newton(groups, starts, works, trial, base_data, base_rhs, lu, refactored, dense,
                                    scratch, places, guess, gmin, alpha, reltol, abstol, tolerance, itl4)  # fmt: skip
        if solved == _REFACTOR_FAILED:
            break  # SuperLU solves this point, in Python
        made += 1
        iterations += used
        if solved != _SOLVED:
            if h / 8 < delmin:
                made -= 1
                iterations -= used
                break  # the error names the devices, in Python
            failed += 1
            delta, order = h / 8, 1
            continue
        _states_into(q, linear, trial, x, ends)
        allowed = judge(charges, currents, steps, q, past, alpha, h, order, factor1 if order == 1 else factor2,
                        reltol, abstol, chgtol, trtol)  # fmt: skip
        opening = count == 1  # no truncation test on the run's first step, as `stepping`'s
        if allowed < 0.9 * h and h > delmin * 10 and not opening:
            rejected += 1
            delta = h / 8 if h / 8 > allowed else allowed
            continue
        t = breaks[b] if corner else t + h
        x_before, x_last = x_last, x
        trial, kept = kept, trial
        starts, spare = spare, starts
        if count == times.shape[0]:
            times, states, orders, corners = (_grown(times, count), _grown(states, count), _grown(orders, count),
                                              _grown(corners, count))  # fmt: skip
        times[count], states[count], orders[count], corners[count] = t, x, order, corner
        count += 1
        settled = count >= 4 and not (corners[count - 1] or corners[count - 2] or corners[count - 3])
        raise_test = not corner and order == 1 and can_raise and settled
        raised = accept(charges, currents, steps, raise_test, raise_factor, reltol, abstol, chgtol, trtol)
        next_row, due = _sample(grid, xs, slopes, next_row, due, times, states, orders, corners, count)
        delta = h if opening else allowed if allowed < 2 * h else 2 * h
        if corner:
            order = 1
            gap = breaks[b + 1] - breaks[b] if b + 1 < breaks.shape[0] else tstop - t
            if gap > 0:
                least = gap if gap < h else h
                delta = 0.1 * least if 0.1 * least < delta else delta
        elif raise_test and raised > 1.05 * h:
            order, delta = 2, raised if raised < 2 * h else 2 * h
    return (outcome, (t, delta, order, b), x_last, x_before, (times, states, orders, corners, count),
            (made, rejected, failed, iterations), next_row, due, (trial, kept, starts, spare), matrix)  # fmt: skip


class Runner:
    """`advance` for one run: the arrays it reads gathered once, and its calls from `integrate_compiled`'s state.

    Built by `of` where `advance` can make the attempts: every source's wave
    is one `SourceTable` packs, and the accepted points are reported to
    nothing or to a `netc.solvers.ntran.output.Sampler` (which `advance`
    writes into); it `applies` until the run's first Newton matrix is
    loaded (by `advance` itself, so that a run of a few hundred steps loads
    no other compiled entry point from numba's cache: its first call finds
    the pivot order) and after where that matrix's solve is compiled too (a
    dense system, or a sparse one with its fixed pivot order).
    """

    def __init__(self, newton: CompiledNewton, table: SourceTable, options: TranOptions, *, tstop: float,
                 tmax: float, sampler: Sampler | None):  # fmt: skip
        dynamics = newton.dynamics
        system, nl = dynamics.system, dynamics.system.options
        self.newton, self.sampler, self.size = newton, sampler, system.size
        outs = tuple(outputs(group) for group in system.groups)
        self._trial, self.kept = outs, tuple(outputs(group) for group in system.groups)
        histories = tuple(np.empty_like(out[9]) for out in outs)  # both sets' ``start`` share the history
        self._starts, self._spare = (tuple((out[8], out[9], out[6], past) for out, past in zip(kept, histories))
                                     for kept in (self.kept, self._trial))  # fmt: skip
        self._works = tuple((np.empty_like(out[8]), np.empty(len(group))) for out, group in zip(outs, system.groups))
        self._linear = dynamics.linear_arrays
        self._table = table.arrays
        factor = {order: error_constant(options.method, order) for order in (1, 2)}
        self._numbers = (float(nl.gmin), nl.reltol, nl.abstol, options.chgtol, options.trtol, float(tstop),
                         float(tmax), 1e-11 * tmax, factor[1], factor[2], factor[2])  # fmt: skip
        self._flags = (int(options.itl4), METHODS[options.method] == 1, options.maxord >= 2, False)

    @classmethod
    def of(cls, newton: CompiledNewton, signals, options: TranOptions, *, tstop: float, tmax: float,
           on_step) -> Runner | None:  # fmt: skip
        """The runner of a run, or None where `advance` cannot make its attempts (see the class docstring)."""
        table = SourceTable.of(signals)
        if table is None or not (on_step is None or isinstance(on_step, Sampler)):
            return None
        return cls(newton, table, options, tstop=tstop, tmax=tmax, sampler=on_step)

    def applies(self) -> bool:
        """Whether the Newton iteration's solve is still to be found, or found and compiled (see the class
        docstring)."""
        order = self.newton._order
        return order is None or bool(order or self.newton.dynamics.pattern.dense)

    def __call__(self, *, t: float, delta: float, order: int, b: int, point: Point, x_before: np.ndarray,
                 history: tuple, breaks: np.ndarray, trajectory: Trajectory, attempts: int) -> tuple:  # fmt: skip
        """`advance` from the loop's state: ``(outcome, t, delta, order, b, point, x_before, attempts made)``,
        the trajectory and ``history`` extended in place, and the sampler's grid sampled; at the first call,
        first the pivot order from the first Newton matrix, and no attempt where its solve is Python's."""
        newton = self.newton
        self._keep(point)
        count = len(trajectory.times)
        room = 2 * count + 64
        times, states = np.empty(room), np.empty((room, self.size))
        orders, corners = np.empty(room, dtype=np.int64), np.empty(room, dtype=np.bool_)
        times[:count], states[:count], orders[:count], corners[:count] = (trajectory.times, trajectory.states,
                                                                          trajectory.orders, trajectory.corners)  # fmt: skip
        s = self.sampler
        sampler = (s.grid, s.x, s.slope, s.next, s._due) if s else (np.zeros(0), np.zeros((0, self.size)),
                                                                    np.zeros((0, self.size)), 0, np.inf)  # fmt: skip
        solver = newton.solver

        def run(first: bool) -> tuple:
            lu, refactored = (newton._order.arrays, True) if newton._order else (newton._no_order, False)
            return advance(
                newton._groups, self._starts, self._spare, self._works, self._trial, self.kept, self._linear,
                self._table, lu, refactored, newton.dynamics.pattern.dense, solver.scratch, solver.places,
                newton.dynamics.tolerance, self._numbers, (*self._flags[:3], first), history, breaks,
                (float(t), float(delta), int(order), int(b)), np.ascontiguousarray(point.x, dtype=float),
                np.ascontiguousarray(x_before, dtype=float), (times, states, orders, corners, count), sampler,
                int(attempts),
            )  # fmt: skip

        if newton._order is None:
            newton.order_from(run(True)[-1])
            if not self.applies():  # a sparse system SuperLU could not order: the attempts are Python's
                return TO_PYTHON, float(t), float(delta), int(order), int(b), point, x_before, 0
        outcome, position, x_last, x_before, tail, counts, next_row, due, roles, _ = run(False)
        self._trial, self.kept, self._starts, self._spare = roles
        times, states, orders, corners, total = tail
        trajectory.times.extend(times[count:total].tolist())
        trajectory.states.extend(states[count:total])
        trajectory.orders.extend(orders[count:total].tolist())
        trajectory.corners.extend(corners[count:total].tolist())
        made, rejected, failed, iterations = counts
        trajectory.rejected += int(rejected)
        trajectory.failed += int(failed)
        trajectory.iterations += int(iterations)
        if s:
            s.next, s._due = int(next_row), float(due)
        if total > count:  # the last accepted point, on the kept arrays (`advance` no longer writes them)
            point = newton._point(x_last, self.kept, 0)
        t, delta, order, b = position
        return int(outcome), float(t), float(delta), int(order), int(b), point, x_before, int(made)

    def _keep(self, point: Point) -> None:
        """The kept arrays `advance` reads (controls, charges, capacitances, ``von``) from ``point``."""
        for group, out, controls, (charge, _), evaluation in zip(self.newton.dynamics.system.groups, self.kept,
                                                                 point.controls, point.charges,
                                                                 point.evaluations):  # fmt: skip
            out[8][:] = controls
            out[9][:] = np.reshape(charge, out[9].shape)
            out[6][:] = np.reshape(evaluation.capacitance, out[6].shape)
            if group.kind == "mosfet":
                out[7][mos1._VECTORS.index("von")] = evaluation.vectors["von"]
