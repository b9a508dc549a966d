"""A circuit's non-linear MNA system  F(x) = G x - b(u) + (device currents) + (behavioural sources) = 0.

The unknowns x are the linear MNA's (`netc.compiler.mna.unknowns`: node
voltages, then the branch currents of L, V, E, H, op-amp outputs and
behavioural voltage sources, in netlist order), then the internal nodes of
the devices' series resistances (``Q1#b``, ``D1#a``...; netlist order, each
device's in its topology's order). The linear part ``G x - b u`` is
today's stamps (`netc.compiler.mna.stamps`, capacitors open and inductors
shorted at DC) plus the series resistances; each device kind adds the
currents into its terminals (a `DeviceGroup`); each behavioural source adds
its current at its nodes, or ``-f`` in its branch row. `NonlinearSystem`
gives F, its exact Jacobian and the charges for any x, and the linearized
system Newton's method solves (`NonlinearSystem.linearized`).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import NamedTuple

import numpy as np

from netc.compiler.mna.unknowns import Unknowns
from netc.netlist.circuit import Circuit
from netc.netlist.diagnostics import Diagnostic

from .behaviour import Program, compile_expression
from .groups import DeviceGroup, Places
from .options import Options
from .pattern import Pattern

__all__ = ["NonlinearSystem", "BehaviouralSource", "Balance"]


class Balance(NamedTuple):
    """F(x) at a point, its Jacobian's data on the system's pattern, per row the sum of its terms' magnitudes,
    and the devices' evaluations there."""

    residual: np.ndarray
    data: np.ndarray
    scale: np.ndarray
    evaluations: list


@dataclass(frozen=True, eq=False)
class BehaviouralSource:
    """One behavioural source in the system.

    Attributes
    ----------
    element : the netlist element (`netc.netlist.behavioural`)
    rows : ndarray of int
        Where its value enters F: ``[n+, n-]`` for a current source (with signs
        ``[+1, -1]``), ``[branch]`` for a voltage source (sign ``-1``: its row
        is ``v(n+) - v(n-) - f = 0``).
    signs : ndarray
    controls : ndarray of int
        The unknown of each control of its `Behaviour` (a node voltage or a branch current).
    """

    element: object
    rows: np.ndarray
    signs: np.ndarray
    controls: np.ndarray

    @property
    def name(self) -> str:
        return self.element.name

    @cached_property
    def program(self) -> Program:
        """Its expression, compiled once (`netc.compiler.nonlinear.behaviour.compile_expression`)."""
        return compile_expression(self.element.behaviour.tree, len(self.controls))

    def value(self, x: np.ndarray, *, temper: float, gmin: float, time: float = 0.0) -> tuple[float, np.ndarray]:
        """The expression's value and gradient at the unknowns ``x`` (`netc.compiler.nonlinear.behaviour.evaluate`)."""
        return self.program.evaluate(x[self.controls], time=time, temper=temper, gmin=gmin)


@dataclass(frozen=True, eq=False)
class NonlinearSystem:
    """The equations of a non-linear circuit's operating point, with their structure explicit.

    Attributes
    ----------
    circuit : Circuit
    unknowns : tuple of str
        The name of each unknown: ``v(node)``, ``i(element)``, ``v(Q1#b)`` (see the module docstring).
    voltages : ndarray of bool
        Which unknowns are voltages (tested against VNTOL; the others against ABSTOL).
    nodes : int
        The circuit's node count: unknowns ``0 .. nodes - 1`` are its node voltages.
    internal : tuple of str
        The internal nodes' names (``Q1#b``), the last unknowns.
    inputs : tuple of str
        The independent sources, in netlist order; ``u`` their DC values.
    u : ndarray
    conductance : tuple of ndarray
        The linear part G as (rows, cols, values) triplets (ground dropped).
    excitation : ndarray, shape (size, len(inputs))
        b: ``G x = b u`` for the linear circuit.
    capacitance : tuple of ndarray
        The linear part's C (capacitors' and inductors' stamps) as (rows, cols, values) triplets (ground
        dropped): what a transient integrates (`netc.solvers.ntran.dynamics`), stamped once with G.
    index : Unknowns
        The linear MNA's numbering of the circuit: its unknowns are the first ``index.size``, its
        sources ``inputs`` (a transient's sources and outputs are read from it).
    groups : tuple of DeviceGroup
        Per device kind present: diodes, BJTs, MOSFETs, JFETs.
    behavioural : tuple of BehaviouralSource
    nodesets : dict
        Unknown index -> ``.nodeset`` voltage.
    options : Options
    diagnostics : tuple of Diagnostic
        Warnings about the models.
    """

    circuit: Circuit
    unknowns: tuple[str, ...]
    voltages: np.ndarray
    nodes: int
    internal: tuple[str, ...]
    inputs: tuple[str, ...]
    u: np.ndarray
    conductance: tuple[np.ndarray, np.ndarray, np.ndarray]
    excitation: np.ndarray
    capacitance: tuple[np.ndarray, np.ndarray, np.ndarray]
    index: Unknowns
    groups: tuple[DeviceGroup, ...]
    behavioural: tuple[BehaviouralSource, ...]
    nodesets: dict[int, float]
    options: Options
    diagnostics: tuple[Diagnostic, ...] = field(default=())

    @property
    def size(self) -> int:
        return len(self.unknowns)

    @cached_property
    def pattern(self) -> Pattern:
        """Every position the Jacobian may fill."""
        rows, cols = [self.conductance[0]], [self.conductance[1]]
        for group in self.groups:
            rows.append(np.repeat(group.nodes, group.nodes.shape[1], axis=1).ravel())
            cols.append(np.tile(group.nodes, (1, group.nodes.shape[1])).ravel())
        for source in self.behavioural:
            rows.append(np.repeat(source.rows, len(source.controls)))
            cols.append(np.tile(source.controls, len(source.rows)))
        diagonal = np.flatnonzero(self.voltages)
        rows.append(diagonal)
        cols.append(diagonal)
        return Pattern(self.size, np.concatenate(rows), np.concatenate(cols))

    @cached_property
    def linear_data(self) -> np.ndarray:
        """The linear part G's data on `pattern` (every Newton matrix starts from it)."""
        data = np.zeros(self.pattern.count)
        self.pattern.add(data, self.pattern.slots(self.conductance[0], self.conductance[1]), self.conductance[2])
        return data

    @cached_property
    def group_places(self) -> list[Places]:
        """Per device group, where its stamps go in `pattern` (`DeviceGroup.places`)."""
        return [group.places(self.pattern) for group in self.groups]

    @property
    def group_slots(self) -> list[np.ndarray]:
        """Per device group, the (N, R, R) slot of each pair of an instance's node roles (-1 at ground)."""
        return [places.slots for places in self.group_places]

    @cached_property
    def _behavioural_slots(self) -> list[np.ndarray]:
        return [self.pattern.slots(s.rows[:, None].repeat(len(s.controls), 1), s.controls[None, :].repeat(len(s.rows), 0))
                for s in self.behavioural]  # fmt: skip

    @cached_property
    def diagonal_slots(self) -> np.ndarray:
        """The slots of the node rows' diagonal (where GMIN stepping adds its conductance)."""
        diagonal = np.flatnonzero(self.voltages)
        return self.pattern.slots(diagonal, diagonal)

    def with_inputs(self, u: np.ndarray) -> NonlinearSystem:
        """This system with the independent sources at ``u``; what does not depend on them (the pattern, the
        linear part's data, the places of the stamps), once built, is shared, not built again."""
        moved = replace(self, u=np.asarray(u, dtype=float))
        for name in _STRUCTURE:
            if name in self.__dict__:
                moved.__dict__[name] = self.__dict__[name]
        return moved

    def sources(self, factor: float = 1.0) -> np.ndarray:
        """b u with every independent source scaled by ``factor`` (ngspice's source stepping)."""
        return self.excitation @ (self.u * factor)

    def linearized(self, evaluations, controls, behaviours, *, x: np.ndarray, factor: float = 1.0,
                   diagonal: float = 0.0):  # fmt: skip
        """The matrix and right-hand side of one Newton iteration: ``A x_new = rhs``.

        Parameters
        ----------
        evaluations : list of Evaluation
            Per group, its devices evaluated at ``controls``.
        controls : list of ndarray
            Per group, the (N, K) (limited) control voltages: each device's companion model is stamped there.
        behaviours : list of (value, gradient)
            Per behavioural source, at ``x``.
        x : ndarray
            The iterate the behavioural sources were evaluated at.
        factor : float
            The source factor.
        diagonal : float
            ngspice's ``diagGmin``: a conductance from every node to ground (GMIN stepping).
        """
        pattern = self.pattern
        data = self.linear_data.copy()
        rhs = self.sources(factor)
        for group, places, evaluation, v in zip(self.groups, self.group_places, evaluations, controls):
            group.stamp(data, rhs, places, evaluation, v)
        for source, slots, (value, gradient) in zip(self.behavioural, self._behavioural_slots, behaviours):
            pattern.add(data, slots, np.outer(source.signs, gradient))
            rhs[source.rows] -= source.signs * (value - gradient @ x[source.controls])
        if diagonal:
            pattern.add(data, self.diagonal_slots, np.full(len(self.diagonal_slots), diagonal))
        return data, rhs

    def evaluations(self, x: np.ndarray, *, gmin: float | None = None):
        """Every group's `Evaluation` at the exact control voltages of ``x`` (no limiting)."""
        gmin = self.options.gmin if gmin is None else gmin
        return [group.evaluate(group.voltages(x), gmin) for group in self.groups]

    def balance(
        self, x: np.ndarray, *, factor: float = 1.0, diagonal: float = 0.0, gmin: float | None = None
    ) -> Balance:
        """F(x), its exact Jacobian and the size of each row's terms, from one evaluation of every device.

        ``factor`` scales the independent sources and ``diagonal`` adds GMIN
        stepping's conductance from every node to ground, as in `linearized`;
        ``gmin`` is the devices' GMIN (default the circuit's).
        """
        gmin = self.options.gmin if gmin is None else gmin
        controls = [group.voltages(x) for group in self.groups]
        evaluations = [group.evaluate(v, gmin) for group, v in zip(self.groups, controls)]
        behaviours = [s.value(x, temper=self.options.temp, gmin=self.options.gmin) for s in self.behavioural]
        data, rhs = self.linearized(evaluations, controls, behaviours, x=x, factor=factor, diagonal=diagonal)
        residual = self.pattern.matrix(data) @ x - rhs
        rows, cols, values = self.conductance
        scale = np.bincount(rows, weights=np.abs(values * x[cols]), minlength=self.size).astype(float)
        scale += np.abs(self.sources(factor)) + np.where(self.voltages, np.abs(diagonal * x), 0.0)
        for group, evaluation in zip(self.groups, evaluations):
            valid = group.nodes >= 0
            scale += np.bincount(
                group.nodes[valid], weights=np.abs(group.currents(evaluation))[valid], minlength=self.size
            )
        for source, (value, _) in zip(self.behavioural, behaviours):
            scale[source.rows] += abs(value)
        return Balance(residual, data, scale, evaluations)

    def residual_and_jacobian(self, x: np.ndarray, *, factor: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
        """F(x) and the data of its exact Jacobian on `pattern` (at the source factor ``factor``)."""
        found = self.balance(x, factor=factor)
        return found.residual, found.data

    def residual(self, x: np.ndarray, *, factor: float = 1.0) -> np.ndarray:
        """F(x): each row's imbalance (the current leaving a node, or a branch equation's error)."""
        return self.residual_and_jacobian(x, factor=factor)[0]

    def jacobian(self, x: np.ndarray):
        """dF/dx at ``x``: a dense array for a small system, else a CSC matrix."""
        return self.pattern.matrix(self.residual_and_jacobian(x)[1])

    def charges(self, x: np.ndarray) -> list[np.ndarray]:
        """Per group, the (N, Q) charge on each charge branch at ``x`` [C]."""
        return [ev.charge for ev in self.evaluations(x)]


#: `NonlinearSystem`'s cached structure, the same at any source values (`NonlinearSystem.with_inputs`)
_STRUCTURE = ("pattern", "linear_data", "group_places", "_behavioural_slots", "diagonal_slots")
