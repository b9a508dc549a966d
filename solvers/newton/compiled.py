"""The operating point's Newton iteration in compiled code: `CompiledIteration`, the fast twin of `iterate`.

`netc.solvers.newton.iteration.iterate` is the iteration written in
Python over the compiled pieces; `CompiledIteration` makes the same
iterations with the same arithmetic in `netc.solvers.newton.kernels`, one
compiled call per run of ngspice's ``NIiter`` (GMIN stepping's and source
stepping's levels included), back in Python only to test an iterate's
balance (`netc.solvers.newton.balance`) at the circuit itself once SPICE's
tests pass; a homotopy level's balance is tested in the same compiled call,
its sums in another order (so equal to rounding). A dense system is solved by
the same solves (the solver's fixed order where it beats dense
elimination, else Gaussian elimination: `LinearSolver.solve`), so both
give the same `Outcome` and iterates to the last bit. A sparse one is factored in the
fixed pivot order SuperLU finds for the first Newton matrix
(`netc.solvers.newton.refactor`, as ngspice refactors), which differs from
SuperLU's own factors by rounding; a run whose matrix that order cannot
pivot is run again, from where it started, by `iterate` around SuperLU.

Which runs when (`newton_iteration`): the compiled iteration for every
circuit with devices and no behavioural source; `iterate` for a circuit
with behavioural sources (their programs run in Python) or without devices.

This module also gathers, once per circuit, the device groups' arrays as
the kernels read them (`group_tuple`, `outputs`, `evaluation`), which a
transient's compiled iteration (`netc.solvers.ntran.compiled`) shares.
"""

from __future__ import annotations

from functools import partial

import numpy as np

from netc.compiler.devices import bjt, diode, jfet, mos1
from netc.compiler.devices.evaluation import Evaluation
from netc.compiler.nonlinear.kernels import targets
from netc.compiler.nonlinear.system import NonlinearSystem

from . import kernels
from .balance import imbalance
from .iteration import _HOLD, INITFIX, INITFLOAT, INITJCT, Outcome, State, iterate
from .linear import PROBLEMS, LinearSolver
from .refactor import Refactor

__all__ = ["CompiledIteration", "newton_iteration", "group_tuple", "outputs", "evaluation"]

#: element kind -> the number of ``.op`` vectors its kernel writes
_VECTOR_COUNT = {"diode": 0, "bjt": len(bjt._VECTORS), "mosfet": len(mos1._VECTORS), "jfet": len(jfet.VECTORS)}
_MODES = {INITJCT: kernels.INITJCT, INITFIX: kernels.INITFIX, INITFLOAT: kernels.INITFLOAT}
_NAMES = {code: name for name, code in _MODES.items()}


def newton_iteration(system: NonlinearSystem, solver: LinearSolver, *, compiled: bool = True):
    """The iteration `netc.solvers.newton.homotopy` runs: ``run(state, mode=, limit=, factor=, diagonal=, gmin=)``.

    The compiled one where it applies (and ``compiled``), else `iterate`.
    """
    if compiled and CompiledIteration.applies(system):
        return CompiledIteration(system, solver)
    return partial(iterate, system, solver=solver)


def _diode_evaluation(current, conductance, small_signal, charge, capacitance, vectors) -> Evaluation:
    return diode._evaluation(current[:, 0], conductance[:, 0, 0], charge[:, 0], capacitance[:, 0, 0])


def _jfet_evaluation(current, conductance, small_signal, charge, capacitance, vectors) -> Evaluation:
    return jfet._evaluation(current, conductance, charge, capacitance, vectors)


def _six(module):
    return lambda *arrays: module._evaluation(arrays)


#: element kind -> the `Evaluation` of its kernel's outputs, as its module's ``evaluate`` returns it
_EVALUATION = {"diode": _diode_evaluation, "bjt": _six(bjt), "mosfet": _six(mos1), "jfet": _jfet_evaluation}


def evaluation(group, out: tuple) -> Evaluation:
    """The `Evaluation` held by a group's ``out`` tuple (its arrays, not copies)."""
    return _EVALUATION[group.kind](*out[2:8])


def group_tuple(group, slots: np.ndarray, meyer: np.ndarray) -> tuple:
    """A group's static arrays as `netc.solvers.newton.kernels` reads them (its ``group`` tuple)."""
    table = group.parameters.packed if group.kind == "mosfet" else group.parameters.table
    plus, minus = group.control_pair
    von_row = mos1._VECTORS.index("von") if group.kind == "mosfet" else -1
    contiguous = np.ascontiguousarray
    slots = contiguous(slots, dtype=np.int64)
    ends = [contiguous(e, dtype=np.int64) for e in (group.current_ends, group.control_ends, group.charge_ends)]
    return (
        kernels.KINDS[group.kind], contiguous(table, dtype=float), contiguous(group.nodes, dtype=np.int64),
        contiguous(plus, dtype=np.int64), contiguous(minus, dtype=np.int64), *ends, slots,
        contiguous(meyer, dtype=np.bool_), von_row, np.zeros((len(group), len(group.topology.currents))),
        np.zeros(len(group), dtype=np.bool_), contiguous(group.first_guess, dtype=float),
        contiguous(group.off, dtype=np.bool_), targets(slots, ends[0], ends[1]), targets(slots, ends[2], ends[1]),
    )  # fmt: skip


def outputs(group) -> tuple:
    """Fresh arrays for an evaluation of ``group`` (its ``out`` tuple)."""
    n, topology = len(group), group.topology
    b, q, k = len(topology.currents), len(topology.charges), len(topology.controls)
    return (np.empty((n, k)), np.zeros(n, dtype=np.bool_), np.empty((n, b)), np.empty((n, b, k)),
            np.empty((n, b, k)), np.empty((n, q)), np.empty((n, q, k)), np.empty((_VECTOR_COUNT[group.kind], n)),
            np.empty((n, k)), np.empty((n, q)), np.empty((n, q, k)))  # fmt: skip


class CompiledIteration:
    """`iterate` of one system in compiled code (see the module docstring); called as `iterate` is, less the system."""

    def __init__(self, system: NonlinearSystem, solver: LinearSolver):
        self.system, self.solver = system, solver
        self._groups = tuple(group_tuple(group, slots, np.zeros(len(group.topology.charges), dtype=bool))
                             for group, slots in zip(system.groups, system.group_slots))  # fmt: skip
        self._diagonal_slots = np.ascontiguousarray(system.diagonal_slots, dtype=np.int64)
        self._nodesets = _nodeset_arrays(system)
        options = system.options
        self._tolerance = np.where(system.voltages, options.vntol, options.abstol)
        floor = np.where(system.voltages, options.abstol, options.vntol)  # `balance.measure`'s
        scratch = tuple(outputs(group) for group in system.groups)  # the evaluations of balance tests
        linear = tuple(np.ascontiguousarray(part) for part in system.conductance)
        self._balance = (scratch, (system.pattern.rows, system.pattern.cols), linear, system.voltages, floor)
        self._order: Refactor | bool | None = None  # the fixed pivot order; False: none (dense elimination, SuperLU)
        empty = np.zeros(0, dtype=np.int64)
        self._no_order = (empty, empty, empty, empty, empty, empty, np.zeros(0), np.zeros(0))

    @staticmethod
    def applies(system: NonlinearSystem) -> bool:
        """Whether the system has devices and no behavioural source (whose programs run in Python)."""
        return bool(system.groups) and not system.behavioural

    def __call__(self, state: State, *, mode: str, limit: int, factor: float = 1.0, diagonal: float = 0.0,
                 gmin: float | None = None) -> Outcome:  # fmt: skip
        """`iterate`'s run from ``state`` (updated in place): the same `Outcome`."""
        system, options = self.system, self.system.options
        gmin = float(options.gmin if gmin is None else gmin)
        dense = system.pattern.dense
        base_data, base_rhs = system.linear_data, system.sources(factor)
        works, outs = self._works(state), tuple(outputs(group) for group in system.groups)
        fresh = state.controls[0] is None
        if self._order is None:
            self._order = self._first_order(state, base_data, base_rhs, mode, fresh, gmin, diagonal) or False
            if not dense:
                self.solver.sparse_order = self._order or None  # the polish refactors in it too
        if not dense and not self._order:
            return iterate(system, state, mode=mode, limit=limit, solver=self.solver, factor=factor,
                           diagonal=diagonal, gmin=gmin)  # fmt: skip
        lu = self._order.arrays if self._order else self._no_order
        x, code, extra_pass, iterations = np.ascontiguousarray(state.x, dtype=float), _MODES[mode], False, 0
        exact = factor == 1 and not diagonal and gmin == options.gmin  # the circuit's own equations
        while True:
            x, new, iterations, code, extra_pass, outcome = kernels.dc_newton(
                self._groups, works, outs, base_data, base_rhs, lu, dense, self.solver.scratch,
                self.solver.places, x, gmin, float(diagonal), self._diagonal_slots, self._nodesets, float(factor),
                options.reltol, options.abstol, self._tolerance, code, fresh, extra_pass, iterations, int(limit),
                exact, self._balance,
            )  # fmt: skip
            if outcome == kernels.SOLVED:  # a homotopy level's answer, its balance tested in the kernel
                self._store(state, new, outs)
                return Outcome(True, iterations, INITFLOAT)
            if outcome != kernels.CANDIDATE:
                break
            ratio, balance = imbalance(system, new, relative=options.reltol, gmin=gmin)  # the polish reuses it
            if ratio <= 1.0:
                self._store(state, new, outs)
                return Outcome(True, iterations, INITFLOAT, balance=balance)
            x, fresh = new, False
        if outcome == kernels.REFACTOR_FAILED:
            return iterate(system, state, mode=mode, limit=limit, solver=self.solver, factor=factor,
                           diagonal=diagonal, gmin=gmin)  # fmt: skip
        self._store(state, x, outs)
        if outcome == kernels.NOT_CONVERGED:
            return Outcome(False, iterations, _NAMES[code], "", self._limited(outs), new - x)
        return Outcome(False, iterations, _NAMES[code], PROBLEMS[outcome])

    def imbalance(self, x: np.ndarray, *, factor: float = 1.0, diagonal: float = 0.0,
                  gmin: float | None = None) -> float:  # fmt: skip
        """`imbalance`'s ratio at ``x`` (relative to ``reltol``), in compiled code: the same, but for the
        rounding of its sums, made in another order."""
        system = self.system
        gmin = float(system.options.gmin if gmin is None else gmin)
        x = np.ascontiguousarray(x, dtype=float)
        scratch, pattern, linear, voltages, floor = self._balance
        return kernels.dc_imbalance(self._groups, scratch, system.linear_data, system.sources(factor), gmin,
                                    float(diagonal), self._diagonal_slots, x, pattern, linear, voltages,
                                    system.options.reltol, floor)  # fmt: skip

    def _works(self, state: State) -> tuple:
        """Every group's ``work`` tuple from ``state``'s last evaluation (zeros before the first)."""
        works = []
        for k, group in enumerate(self.system.groups):
            controls = state.controls[k]
            if controls is None:
                works.append((np.zeros(group.first_guess.shape), np.zeros(len(group))))
                continue
            von = state.evaluations[k].vectors["von"] if group.kind == "mosfet" else np.zeros(len(group))
            works.append((np.array(controls, dtype=float), np.array(von, dtype=float)))
        return tuple(works)

    def _store(self, state: State, x: np.ndarray, outs: tuple) -> None:
        """``state`` at the iterate ``x`` with the groups' last evaluation, as `iterate` leaves it."""
        state.x = x
        for k, (group, out) in enumerate(zip(self.system.groups, outs)):
            state.controls[k], state.evaluations[k] = out[0], evaluation(group, out)

    def _first_order(self, state, base_data, base_rhs, mode, fresh, gmin, diagonal) -> Refactor | None:
        """The fixed pivot order SuperLU finds for the first Newton matrix of this run: a sparse system's,
        and a dense one's where the solver has one and it beats dense elimination
        (`LinearSolver.fixed_order`, which `iterate`'s solves use alike).

        `kernels.dc_newton` without an order loads that matrix and returns
        it, from copies of the run's ``work`` and fresh outputs (the run
        itself then starts from ``state`` untouched): the same kernel as the
        iterations', so no other is loaded.
        """
        dense = self.system.pattern.dense
        if dense and not self.solver.fixes_order:
            return None
        x = np.ascontiguousarray(state.x, dtype=float)
        outs = tuple(outputs(group) for group in self.system.groups)
        _, data, _, _, _, outcome = kernels.dc_newton(
            self._groups, self._works(state), outs, base_data, base_rhs, self._no_order, False, self.solver.scratch,
            self.solver.places, x, gmin, float(diagonal), self._diagonal_slots, self._nodesets, 1.0,
            self.system.options.reltol, self.system.options.abstol, self._tolerance, _MODES[mode], fresh, False, 0,
            1, False, self._balance,
        )  # fmt: skip
        if outcome != kernels.FIRST_MATRIX:
            return None
        return self.solver.fixed_order(data) if dense else Refactor.ordered(self.system.pattern, data)

    def _limited(self, outs) -> list[str]:
        """The devices whose step the last load limited."""
        return [group.names[i] for group, out in zip(self.system.groups, outs) for i in np.flatnonzero(out[1])]


def _nodeset_arrays(system: NonlinearSystem) -> tuple:
    """``.nodeset`` rows as `kernels.dc_newton` holds them: rows, the voltage slots to zero, diagonals, holds, values."""
    pattern = system.pattern
    rows = np.array(sorted(system.nodesets), dtype=np.int64)
    zeros, holds = [], []
    for row in rows:
        slots = np.flatnonzero(pattern.rows == row)
        voltage = system.voltages[pattern.cols[slots]]
        zeros.extend(slots[voltage])
        holds.append(_HOLD if not voltage.all() else 1.0)
    diagonal = pattern.slots(rows, rows) if len(rows) else np.zeros(0, dtype=np.int64)
    values = np.array([system.nodesets[row] for row in rows], dtype=float)
    return (rows, np.array(zeros, dtype=np.int64), np.ascontiguousarray(diagonal, dtype=np.int64),
            np.array(holds, dtype=float), values)  # fmt: skip
