"""Newton's method at a time point in compiled code: `CompiledNewton`, the fast twin of `solve_point`.

`netc.solvers.ntran.point.solve_point` is the iteration written in
Python over the compiled pieces; `CompiledNewton.solve` makes the same
iterations with the same arithmetic in `netc.solvers.ntran.kernels`, one
compiled call per time point. A dense system is solved by the same
solve (the solver's fixed order where it beats dense elimination,
`netc.solvers.newton.linear.LinearSolver.fixed_order`, else Gaussian
elimination), so both give the same `Point` or `Failure` to the
last bit. A sparse one is factored in the fixed pivot order SuperLU finds
for the run's first matrix (`netc.solvers.newton.refactor`, as ngspice
refactors), which differs from SuperLU's own factors by rounding; a matrix
that order cannot pivot sends its time point to the iterations around
SuperLU (one compiled load and one test per iteration). The behavioural
sources' programs run in Python, so a circuit with one is solved by
`solve_point` (`CompiledNewton.applies`).
"""

from __future__ import annotations

import numpy as np

from netc.solvers.newton.compiled import evaluation, group_tuple, outputs
from netc.solvers.newton.linear import PROBLEMS, SOLVED, LinearSolver, Singular
from netc.solvers.newton.refactor import Refactor

from . import kernels
from .dynamics import Dynamics
from .point import Failure, Point

__all__ = ["CompiledNewton"]


class CompiledNewton:
    """The compiled Newton iteration of one circuit's time points (the groups' arrays gathered once)."""

    def __init__(self, dynamics: Dynamics, solver: LinearSolver):
        self.dynamics, self.solver = dynamics, solver
        system = dynamics.system
        self._groups = tuple(group_tuple(group, slots, charges.meyer) + (group.charge_partners,)
                             for group, slots, charges in zip(system.groups, dynamics.group_slots,
                                                              dynamics.charge_groups))  # fmt: skip
        self._order: Refactor | bool | None = None  # found at the first time point; False: dense, or SuperLU failed
        empty = np.zeros(0, dtype=np.int64)
        self._no_order = (empty, empty, empty, empty, empty, empty, np.zeros(0), np.zeros(0))

    @staticmethod
    def applies(dynamics: Dynamics) -> bool:
        """Whether the circuit has devices and no behavioural source (whose programs run in Python)."""
        return bool(dynamics.system.groups) and not dynamics.system.behavioural

    def solve(self, start: Point, guess: np.ndarray, *, t: float, u: np.ndarray, alpha: float,
              history: list[np.ndarray], limit: int) -> Point | Failure:  # fmt: skip
        """`netc.solvers.ntran.point.solve_point`'s iterations: the same `Point` or `Failure`, to rounding."""
        dynamics = self.dynamics
        options = dynamics.system.options
        base_data, base_rhs = dynamics.base(alpha, u, history)
        x = np.ascontiguousarray(guess, dtype=float)
        dense = dynamics.pattern.dense
        if self._order is None:
            self.order_from(self._first_matrix(start, history, base_data, base_rhs, x, float(alpha)))
        lu, refactored = (self._order.arrays, True) if self._order else (self._no_order, False)
        gmin, reltol, abstol, tolerance = float(options.gmin), options.reltol, options.abstol, dynamics.tolerance
        if refactored or dense:
            state = self._state(start, history)
            x, iterations, outcome, step = kernels.newton(
                self._groups, *state, base_data, base_rhs, lu, refactored, dense, self.solver.scratch,
                self.solver.places, x, gmin, float(alpha), reltol, abstol, tolerance, int(limit),
            )  # fmt: skip
            step = step if step.size else None
            if outcome == SOLVED:
                return self._point(x, state[2], iterations)
            if outcome != kernels.REFACTOR_FAILED:
                reason = (
                    f"no convergence in {limit} iterations" if outcome == kernels.NOT_CONVERGED else PROBLEMS[outcome]
                )
                return Failure(reason, self._limited(state[2]), step, iterations)
            x = np.ascontiguousarray(guess, dtype=float)
        return self._sparse(self._state(start, history), base_data, base_rhs, x, float(alpha), int(limit))

    def order_from(self, data: np.ndarray) -> None:
        """Fix the pivot order of every later solve from the data of the run's first Newton matrix: the
        solver's for a dense system (none where dense elimination is cheaper), SuperLU's for a sparse one
        (none where SuperLU fails)."""
        dynamics = self.dynamics
        dense = dynamics.pattern.dense
        order = self.solver.fixed_order(data) if dense else Refactor.ordered(dynamics.pattern, data)
        self._order = order or False

    def _state(self, start: Point, history: list[np.ndarray]) -> tuple[tuple, tuple, tuple]:
        """The kernels' ``start``, ``work`` and ``out`` tuples of every group at a time point from ``start``."""
        starts, works, outs = [], [], []
        for k, group in enumerate(self.dynamics.system.groups):
            evaluation = start.evaluations[k]
            v0 = np.ascontiguousarray(start.controls[k], dtype=float)
            charge = np.ascontiguousarray(start.charges[k][0], dtype=float)
            c0 = np.ascontiguousarray(evaluation.capacitance, dtype=float)
            starts.append((v0, charge, c0, np.ascontiguousarray(history[k + 1]).reshape(charge.shape)))
            von = evaluation.vectors["von"].copy() if group.kind == "mosfet" else np.zeros(len(group))
            works.append((v0.copy(), von))
            outs.append(outputs(group))
        return tuple(starts), tuple(works), tuple(outs)

    def _first_matrix(self, start, history, base_data, base_rhs, x, alpha) -> np.ndarray:
        """The data of the run's first Newton matrix (its pivot order is found from it)."""
        starts, works, outs = self._state(start, history)
        kernels.controls_into(self._groups, outs, x)
        data, _, _ = kernels.load(self._groups, starts, works, outs, base_data, base_rhs,
                                  float(self.dynamics.system.options.gmin), alpha)  # fmt: skip
        return data

    def _sparse(self, state, base_data, base_rhs, x, alpha, limit) -> Point | Failure:
        """The iterations around SuperLU: one compiled `load` and one `settle` each."""
        groups, (starts, works, outs) = self._groups, state
        options = self.dynamics.system.options
        gmin, reltol, abstol, tolerance = float(options.gmin), options.reltol, options.abstol, self.dynamics.tolerance
        kernels.controls_into(groups, outs, x)
        step = None
        for iteration in range(1, limit + 1):
            data, rhs, limited = kernels.load(groups, starts, works, outs, base_data, base_rhs, gmin, alpha)
            try:
                new = self.solver.solve(data, rhs)
            except Singular as problem:
                return Failure(str(problem), self._limited(outs), step, iteration)
            step = new - x
            converged = kernels.settle(groups, works, outs, new, x, iteration > 1 and not limited, reltol, abstol,
                                       tolerance)  # fmt: skip
            x = new
            if converged:
                kernels.extend_groups(outs)
                return self._point(x, outs, iteration)
        return Failure(f"no convergence in {limit} iterations", self._limited(outs), step, limit)

    def _point(self, x: np.ndarray, outs, iterations: int) -> Point:
        """The `Point` at ``x`` on ``outs``' arrays (of a MOSFET's ``.op`` vectors only ``von`` is written:
        `netc.solvers.newton.kernels.limit_and_evaluate`)."""
        system = self.dynamics.system
        evaluations = [evaluation(group, out) for group, out in zip(system.groups, outs)]
        return Point(x, [out[8] for out in outs], evaluations, [(out[9], out[10]) for out in outs],
                     self.dynamics.linear_charges(x), iterations)  # fmt: skip

    def _limited(self, outs) -> list[str]:
        """The devices whose step the last evaluation limited."""
        return [group.names[i] for group, out in zip(self.dynamics.system.groups, outs) for i in np.flatnonzero(out[1])]
