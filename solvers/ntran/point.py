"""Newton's method at one time point of a non-linear transient, with the DC solver's device limiting.

At the time ``t`` the equations are ``F(x, t) + dq/dt = 0`` with
``dq/dt = alpha q(x) + history`` (`netc.solvers.ntran.formulas`). Each
iteration evaluates every device at controls limited from the ones it was
last evaluated at (each kind's ``limit``, as the operating point's Newton
does, `netc.solvers.newton.iteration`), stamps its currents and charges
linearized there, adds the behavioural sources at ``t``, and solves the
sparse (or, for a small circuit, dense) linear system. It has converged,
as ngspice's ``NIiter`` in transient, when it is past its first iteration,
no device limited its step, every unknown moved by at most ``reltol``
of its size plus VNTOL or ABSTOL, and every device's currents are
predicted to within ``reltol`` at the new iterate.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from netc.compiler.nonlinear.behaviour import OutOfRange
from netc.compiler.nonlinear.kernels import small_step
from netc.solvers.newton.linear import LinearSolver, Singular

from .dynamics import Dynamics, extend_charges

__all__ = ["Point", "Failure", "solve_point"]


@dataclass
class Point:
    """A solved time point: the unknowns, and per device group its controls, evaluation and charges there.

    ``charges`` are per group ``(charge, capacitance)`` (the charge extended to
    the solution by the linearization Newton solved, so that the charges
    balance the currents exactly), ``linear`` the linear charges and fluxes.
    """

    x: np.ndarray
    controls: list[np.ndarray]
    evaluations: list
    charges: list
    linear: np.ndarray
    iterations: int = 0

    def states(self) -> np.ndarray:
        """Every charge and flux, the linear ones first, as one vector."""
        return np.concatenate([self.linear] + [charge.ravel() for charge, _ in self.charges])


@dataclass
class Failure:
    """Why Newton's method did not converge at a time point."""

    reason: str
    limited: list[str]
    step: np.ndarray | None
    iterations: int = 0


def solve_point(dynamics: Dynamics, solver: LinearSolver, start: Point, guess: np.ndarray, *, t: float, u: np.ndarray,
                alpha: float, history: list[np.ndarray], limit: int) -> Point | Failure:  # fmt: skip
    """Newton's method from ``guess`` at time ``t``; ``start`` is the last accepted point (limiting, Meyer)."""
    system = dynamics.system
    options = system.options
    tolerance = dynamics.tolerance
    base = dynamics.base(alpha, u, history)
    previous = [(c[0], e.capacitance, v) for c, e, v in zip(start.charges, start.evaluations, start.controls)]
    last_controls, last_evaluations = list(start.controls), list(start.evaluations)
    x = guess
    at = [group.voltages(x) for group in system.groups]  # the controls at x, unlimited
    step, limited = None, []
    for iteration in range(1, limit + 1):
        limited, controls, evaluations = [], [], []
        try:
            for k, group in enumerate(system.groups):
                v, flags, evaluation = group.limit_and_evaluate(at[k], last_controls[k], last_evaluations[k],
                                                                options.gmin)  # fmt: skip
                controls.append(v)
                evaluations.append(evaluation)
                if np.count_nonzero(flags):
                    limited.extend(group.names[i] for i in np.flatnonzero(flags))
            behaviours = [s.value(x, temper=options.temp, gmin=options.gmin, time=t) for s in system.behavioural]
        except OutOfRange as problem:
            return Failure(str(problem), limited, step, iteration)
        charges = dynamics.device_charges(evaluations, controls, previous)
        data, rhs = dynamics.newton(base, evaluations, behaviours, charges, controls, history, alpha, x)
        try:
            new = solver.solve(data, rhs)
        except Singular as problem:
            return Failure(str(problem), limited, step, iteration)
        step = new - x
        at = [group.voltages(new) for group in system.groups]
        converged = iteration > 1 and not limited and small_step(new, x, options.reltol, tolerance)
        if converged:
            converged = all(group.settled(evaluation, v, a, reltol=options.reltol, abstol=options.abstol)
                            for group, evaluation, v, a in zip(system.groups, evaluations, controls, at))  # fmt: skip
        last_controls, last_evaluations = controls, evaluations
        x = new
        if converged:
            extended = [(extend_charges(charge, capacitance, v, a), capacitance)
                        for (charge, capacitance), v, a in zip(charges, controls, at)]  # fmt: skip
            return Point(x, at, evaluations, extended, dynamics.linear_charges(x), iteration)
    return Failure(f"no convergence in {limit} iterations", limited, step, limit)
