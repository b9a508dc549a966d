"""The initial point of a non-linear transient: the operating point at t = 0, or ``uic``'s given state.

Without ``uic`` the sources take their values at t = 0 and the initial
point is the operating point there (`netc.solvers.newton`), with every
``.ic`` node held at its voltage as ngspice holds it (a 1e10 S conductance
to a source of that voltage, for the operating point only: it is released
at the first step). With ``uic`` there is no operating point: the unknowns
are zero but for the ``.ic`` node voltages and the inductors' ``IC=``
currents, and each capacitor's charge is its ``IC=`` voltage's where one is
given, as in ngspice.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from netc.compiler.nonlinear import NonlinearSystem
from netc.netlist import elements as el
from netc.solvers.newton import operating_unknowns

from .dynamics import Dynamics
from .point import Point

__all__ = ["initial_point"]

_HOLD = 1e10  # ngspice's conductance holding an .ic node during the transient's operating point


def initial_point(dynamics: Dynamics, u0: np.ndarray, *, uic: bool) -> Point:
    """The `Point` at t = 0 (see the module docstring); ``u0`` holds the sources' values at t = 0."""
    system = dynamics.system
    node = {name.lower(): k for k, name in enumerate(system.circuit.nodes)}
    held = {node[ic.node.lower()]: ic.voltage for ic in system.circuit.initial_conditions
            if ic.node.lower() in node}  # fmt: skip
    if uic:
        x = np.zeros(system.size)
        for k, voltage in held.items():
            x[k] = voltage
        name = {n.lower(): k for k, n in enumerate(system.unknowns)}
        for element in system.circuit.elements:
            if isinstance(element, el.Inductor) and element.ic is not None:
                x[name[f"i({element.name.lower()})"]] = element.ic
        point = _point_at(system, dynamics, x)
        _capacitor_ics(system, dynamics, point, node)
        return point
    return _point_at(system, dynamics, operating_unknowns(_held_system(system, u0, held)))


def _held_system(system: NonlinearSystem, u0: np.ndarray, held: dict[int, float]) -> NonlinearSystem:
    """The system at the sources' t = 0 values, each held node tied by 1e10 S to its voltage."""
    if not held:
        return system.with_inputs(u0)
    rows = np.array(sorted(held), dtype=np.int64)
    rows_, cols_, values_ = system.conductance
    conductance = (np.concatenate([rows_, rows]), np.concatenate([cols_, rows]),
                   np.concatenate([values_, np.full(len(rows), _HOLD)]))  # fmt: skip
    ties = np.zeros((system.size, len(rows)))
    ties[rows, np.arange(len(rows))] = _HOLD
    return replace(
        system,
        conductance=conductance,
        excitation=np.hstack([system.excitation, ties]),
        u=np.concatenate([u0, [held[r] for r in rows]]),
        inputs=system.inputs + tuple(f".ic {system.unknowns[r]}" for r in rows),
    )


def _point_at(system: NonlinearSystem, dynamics: Dynamics, x: np.ndarray) -> Point:
    """The point at ``x`` with every device evaluated exactly there."""
    controls = [group.voltages(x) for group in system.groups]
    evaluations = [group.evaluate(v, system.options.gmin) for group, v in zip(system.groups, controls)]
    charges = [(ev.charge, ev.capacitance) for ev in evaluations]
    return Point(np.array(x, dtype=float), controls, evaluations, charges, dynamics.linear_charges(x))


def _capacitor_ics(system: NonlinearSystem, dynamics: Dynamics, point: Point, node: dict[str, int]) -> None:
    """Each capacitor with ``IC=`` holds ``C * IC`` instead of its charge at the unknowns, in place."""
    position = {int(r): k for k, r in enumerate(dynamics.rows)}
    for element in system.circuit.elements:
        if not isinstance(element, el.Capacitor) or element.ic is None:
            continue
        a, b = node.get(element.n_pos.lower(), -1), node.get(element.n_neg.lower(), -1)
        across = (point.x[a] if a >= 0 else 0.0) - (point.x[b] if b >= 0 else 0.0)
        change = element.capacitance * (element.ic - across)
        for row, sign in ((a, 1.0), (b, -1.0)):
            if row >= 0:
                point.linear[position[row]] += sign * change
