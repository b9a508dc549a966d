"""One Newton-Raphson run, as ngspice's ``NIiter`` runs it: load with step limiting, solve, test, change mode.

Each iteration evaluates every device at control voltages limited from the
ones it was last evaluated at (ngspice's ``pnjlim``, ``fetlim``, ``limvds``:
each kind's ``limit``), stamps its companion model there, adds the
behavioural sources linearized at the iterate, and solves the linear
system for the next iterate. The iteration runs through ngspice's modes:

``INITJCT``
    the first iteration: every device at ngspice's first guess
    (``initial``; OFF devices at zero), ``.nodeset`` nodes held;
``INITFIX``
    OFF devices held at zero and ``.nodeset`` nodes held, until an iteration
    converges; then
``INITFLOAT``
    every device free; after a ``.nodeset``, one more iteration than
    convergence would need, as ngspice does.

An iteration has converged when no device limited its step (OFF ones in
``INITFIX`` aside), it is not the first, every unknown moved by at most
``reltol * max(|old|, |new|) + (vntol or abstol)`` and, for every device,
the currents the linearization predicts at the new iterate differ from the
ones it was built from by at most ``reltol * max(...) + abstol`` (the test
ngspice's ``DEVconvTest`` makes, here at the new iterate). netc adds one
test: every equation balances at the new iterate to ``reltol`` of its terms
(`netc.solvers.newton.balance`), so that an iterate that barely moved
because a slope was infinite there (``sqrt`` at 0) is not taken for the answer.

This is the iteration in Python, which runs for a circuit with behavioural
sources (their programs are Python); every other circuit runs its compiled
twin, `netc.solvers.newton.compiled.CompiledIteration`, the same iterations
with the same arithmetic (`netc.solvers.newton.compiled.newton_iteration`
chooses).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from netc.compiler.nonlinear.behaviour import OutOfRange
from netc.compiler.nonlinear.kernels import small_step
from netc.compiler.nonlinear.system import Balance, NonlinearSystem

from .balance import imbalance
from .linear import LinearSolver, Singular

__all__ = ["INITJCT", "INITFIX", "INITFLOAT", "State", "Outcome", "iterate"]

INITJCT, INITFIX, INITFLOAT = "initjct", "initfix", "initfloat"
#: ngspice's conductance that holds a ``.nodeset`` node in a row with branch currents
_HOLD = 1e10


@dataclass
class State:
    """What an iteration starts from: the iterate and, per device group, the controls and evaluation of its last load."""

    x: np.ndarray
    controls: list[np.ndarray | None]
    evaluations: list

    @classmethod
    def zero(cls, system: NonlinearSystem) -> State:
        """Every unknown and every stored junction voltage at zero: where GMIN and source stepping start."""
        return cls(np.zeros(system.size), [None] * len(system.groups), [None] * len(system.groups))

    @classmethod
    def first(cls, system: NonlinearSystem) -> State:
        """ngspice's first iterate (``CKTic``): zero, but each ``.nodeset`` and ``.ic`` node at its voltage.

        The junctions take ngspice's first guesses whatever the iterate, so
        the values reach the first iteration through the linear elements and
        behavioural sources: a bistable circuit starts on the side its
        ``.ic`` names (an ``.ic`` overrides a ``.nodeset`` of the same node).
        """
        state = cls.zero(system)
        for row, voltage in system.nodesets.items():
            state.x[row] = voltage
        ics = system.circuit.initial_conditions
        node = {name.lower(): k for k, name in enumerate(system.circuit.nodes)} if ics else {}
        for ic in ics:
            if ic.node.lower() in node:
                state.x[node[ic.node.lower()]] = ic.voltage
        return state

    def copy(self) -> State:
        return State(self.x.copy(), [None if c is None else c.copy() for c in self.controls], list(self.evaluations))


@dataclass
class Outcome:
    """How a run ended: converged or not, after how many iterations, and what to report if it did not."""

    converged: bool
    iterations: int
    mode: str
    problem: str = ""
    limited: list[str] = field(default_factory=list)  # devices whose step was limited in the last iteration
    step: np.ndarray | None = None  # the last change of every unknown
    balance: Balance | None = None  # the equations at the converged iterate, when they were evaluated there


class _Nodesets:
    """ngspice's ``.nodeset`` rows: in INITJCT and INITFIX each nodeset node's row becomes ``v = value``."""

    def __init__(self, system: NonlinearSystem):
        pattern = system.pattern
        self.rows = {row: [] for row in system.nodesets}
        for slot, (row, col) in enumerate(zip(pattern.rows, pattern.cols)):
            if row in self.rows:
                self.rows[row].append((slot, col))
        self.values = system.nodesets
        self.voltages = system.voltages
        self.diagonal = {row: int(pattern.slots(np.array([row]), np.array([row]))[0]) for row in self.rows}

    def apply(self, data: np.ndarray, rhs: np.ndarray, factor: float) -> None:
        for row, entries in self.rows.items():
            currents = False
            for slot, col in entries:
                if self.voltages[col]:
                    data[slot] = 0.0
                else:
                    currents = True
            hold = _HOLD if currents else 1.0
            data[self.diagonal[row]] = hold
            rhs[row] = hold * self.values[row] * factor


def iterate(system: NonlinearSystem, state: State, *, mode: str, limit: int, solver: LinearSolver,
            factor: float = 1.0, diagonal: float = 0.0, gmin: float | None = None) -> Outcome:  # fmt: skip
    """Run Newton's method from ``state`` (updated in place) for at most ``limit`` iterations.

    The `Outcome` says the mode the run ended in, which the next run starts
    from, as ngspice's circuit keeps its mode from one ``NIiter`` to the next.

    Parameters
    ----------
    system : NonlinearSystem
    state : State
    mode : {INITJCT, INITFIX, INITFLOAT}
        The mode of the first iteration.
    limit : int
        ngspice's iteration limit (ITL1 or ITL2).
    solver : LinearSolver
    factor : float
        The independent sources' scale (source stepping).
    diagonal : float
        ngspice's ``diagGmin`` from every node to ground (GMIN stepping).
    gmin : float, optional
        The devices' GMIN (true GMIN stepping); default the circuit's.
    """
    options = system.options
    gmin = options.gmin if gmin is None else gmin
    nodesets = _Nodesets(system) if system.nodesets else None
    tolerance = np.where(system.voltages, options.vntol, options.abstol)
    extra_pass = False
    iterations = 0
    while True:
        try:
            data, rhs, limited = _load(system, state, mode, factor, diagonal, gmin)
        except OutOfRange as problem:
            return Outcome(False, iterations + 1, mode, f"{problem}")
        if nodesets is not None and mode in (INITJCT, INITFIX):
            nodesets.apply(data, rhs, factor)
        iterations += 1
        try:
            new = solver.solve(data, rhs)
        except Singular as problem:
            return Outcome(False, iterations, mode, str(problem))
        step = new - state.x
        if iterations > limit:
            return Outcome(False, iterations, mode, "", limited, step)
        converged = not limited and iterations != 1
        if converged:
            converged = small_step(new, state.x, options.reltol, tolerance)
        if converged:
            converged = _devices_settled(system, state, new, held=mode == INITFIX)
        balance = None
        if converged and mode == INITFLOAT:  # netc's addition: every equation balances to reltol there
            ratio, balance = imbalance(
                system, new, relative=options.reltol, factor=factor, diagonal=diagonal, gmin=gmin
            )
            converged = ratio <= 1.0
        if mode == INITFLOAT:
            if extra_pass:
                converged, extra_pass = False, False
            if converged:
                state.x = new
                exact = factor == 1 and not diagonal and gmin == options.gmin
                return Outcome(True, iterations, mode, balance=balance if exact else None)
        elif mode == INITJCT:
            mode = INITFIX
        elif mode == INITFIX:
            if converged:
                mode = INITFLOAT
            extra_pass = system.nodesets != {}
        state.x = new


def _load(system: NonlinearSystem, state: State, mode: str, factor: float, diagonal: float, gmin: float):
    """Evaluate every device at its limited controls and assemble the linear system (ngspice's ``CKTload``)."""
    limited = []
    for k, group in enumerate(system.groups):
        if mode == INITJCT or state.controls[k] is None:
            v = group.first_guess.copy()
            flags = np.zeros(len(group), dtype=bool)
        else:
            v, flags = group.limit(group.voltages(state.x), state.controls[k], state.evaluations[k])
            if mode == INITFIX and group.off.any():
                v[group.off] = 0.0
                flags = flags & ~group.off
        evaluation = group.evaluate(v, gmin)
        state.controls[k], state.evaluations[k] = v, evaluation
        if flags.any():
            limited.extend(group.names[k] for k in np.flatnonzero(flags))
    behaviours = [source.value(state.x, temper=system.options.temp, gmin=gmin) for source in system.behavioural]
    data, rhs = system.linearized(state.evaluations, state.controls, behaviours, x=state.x, factor=factor,
                                  diagonal=diagonal)  # fmt: skip
    return data, rhs, limited


def _devices_settled(system: NonlinearSystem, state: State, new: np.ndarray, *, held: bool) -> bool:
    """ngspice's device test at ``new`` (`netc.compiler.nonlinear.groups.DeviceGroup.settled`).

    With ``held`` (INITFIX), the OFF devices are held at zero and not tested.
    """
    reltol, abstol = system.options.reltol, system.options.abstol
    return all(
        group.settled(
            evaluation, v, group.voltages(new), reltol=reltol, abstol=abstol, skip=group.off if held else None
        )
        for group, evaluation, v in zip(system.groups, state.evaluations, state.controls)
    )
