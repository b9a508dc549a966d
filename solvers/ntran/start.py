"""The initial point of a non-linear transient: the operating point at t = 0, held at ``.ic`` or at ``uic``'s state.

Without ``uic`` the sources take their values at t = 0 and the initial
point is the operating point there (`netc.solvers.newton`), with every
``.ic`` node held at its voltage as ngspice holds it (a 1e10 S conductance
to a source of that voltage, for the operating point only: it is released
at the first step).

With ``uic`` there is no operating point of the circuit's own: the state
is given. As in ngspice, each capacitor's charge is its ``IC=`` voltage's,
else the one its nodes' ``uic`` unknowns give it (the ``.ic`` voltages,
zero elsewhere), each inductor's flux its ``IC=`` current's (else zero),
and each device's junction charges are those at the ``uic`` unknowns. The
point at t = 0 is the circuit at t = 0+ with that state: every capacitor
held at its voltage and every inductor at its current (and every ``.ic``
node at its voltage) by the same 1e10 S ties, and the rest, resistors,
sources and devices, solved by the operating point's Newton method. So
t = 0 shows what the state defines (a capacitor's ``IC=``, the supply a
source holds) rather than the zeros ngspice's first Newton iteration
starts from, and the first step's Newton iteration starts from a point
where every device already carries its current: a junction a capacitor's
``IC=`` biases forward is not climbed to from zero one limited step at a
time (where ngspice climbs it within its first step, netc gave up). Where
the state contradicts the circuit the charges stay the state's, and the
first step moves them as ngspice's does: a capacitor's ``IC=`` across an
ideal source (the source wins at t = 0), a supply that ``uic`` starts at
zero behind a device's junction capacitance, a device that draws more
current than the ties hold (a diode 5 V forward). A MOSFET's Meyer gate
charges, integrated from point to point, start at t = 0's point, not at
the ``uic`` unknowns as ngspice's do.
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
        return _uic_point(dynamics, u0, held, node)
    ties = [(k, -1, voltage, f".ic {system.unknowns[k]}") for k, voltage in held.items()]
    return _point_at(system, dynamics, operating_unknowns(_held_system(system, u0, ties)))


def _uic_point(dynamics: Dynamics, u0: np.ndarray, held: dict[int, float], node: dict[str, int]) -> Point:
    """``uic``'s start (the module docstring): the circuit solved with its capacitors, inductors and
    ``.ic`` nodes held at the given state, whose charges and fluxes the point keeps."""
    system = dynamics.system
    state = np.zeros(system.size)  # uic's unknowns: the .ic voltages and the inductors' currents, else zero
    ties = []
    for k, voltage in held.items():
        state[k] = voltage
        ties.append((k, -1, voltage, f".ic {system.unknowns[k]}"))
    name = {n.lower(): k for k, n in enumerate(system.unknowns)}
    for element in system.circuit.elements:
        if isinstance(element, el.Inductor):
            row = name[f"i({element.name.lower()})"]
            state[row] = element.ic or 0.0
            ties.append((row, -1, state[row], f"uic {element.name}"))
    for element in system.circuit.elements:
        if isinstance(element, el.Capacitor):
            a, b = node.get(element.n_pos.lower(), -1), node.get(element.n_neg.lower(), -1)
            ties.append((a, b, _across(state, a, b) if element.ic is None else element.ic, f"uic {element.name}"))
    point = _point_at(system, dynamics, operating_unknowns(_held_system(system, u0, ties)))
    given = _point_at(system, dynamics, state)
    point.charges = [(np.where(group.meyer, charge, q), capacitance)
                     for group, (charge, capacitance), (q, _) in zip(dynamics.charge_groups, point.charges, given.charges)]  # fmt: skip
    point.linear = given.linear
    _capacitor_ics(system, dynamics, point.linear, state, node)
    return point


def _held_system(system: NonlinearSystem, u0: np.ndarray, ties: list[tuple[int, int, float, str]]) -> NonlinearSystem:
    """The system at the sources' t = 0 values, with each tie ``(plus, minus, value, name)`` holding the
    unknown ``plus`` less ``minus`` (-1: ground) at ``value`` by 1e10 S (a branch current's row: 1e10 times
    it), as an input named ``name``."""
    ties = [tie for tie in ties if tie[0] >= 0 or tie[1] >= 0]
    if not ties:
        return system.with_inputs(u0)
    rows, cols, values, columns = [], [], [], np.zeros((system.size, len(ties)))
    for k, (a, b, _, _) in enumerate(ties):
        for row, sign in ((a, 1.0), (b, -1.0)):
            if row < 0:
                continue
            columns[row, k] = sign * _HOLD
            for col, other in ((a, 1.0), (b, -1.0)):
                if col >= 0:
                    rows.append(row), cols.append(col), values.append(sign * other * _HOLD)
    rows_, cols_, values_ = system.conductance
    conductance = (np.concatenate([rows_, np.array(rows, dtype=rows_.dtype)]),
                   np.concatenate([cols_, np.array(cols, dtype=cols_.dtype)]),
                   np.concatenate([values_, values]))  # fmt: skip
    return replace(
        system,
        conductance=conductance,
        excitation=np.hstack([system.excitation, columns]),
        u=np.concatenate([u0, [tie[2] for tie in ties]]),
        inputs=system.inputs + tuple(tie[3] for tie in ties),
    )


def _across(x: np.ndarray, a: int, b: int) -> float:
    """The voltage from node ``a`` to node ``b`` (-1: ground) at the unknowns ``x``."""
    return (x[a] if a >= 0 else 0.0) - (x[b] if b >= 0 else 0.0)


def _point_at(system: NonlinearSystem, dynamics: Dynamics, x: np.ndarray) -> Point:
    """The point at ``x`` with every device evaluated exactly there."""
    controls = [group.voltages(x) for group in system.groups]
    evaluations = [group.evaluate(v, system.options.gmin) for group, v in zip(system.groups, controls)]
    charges = [(ev.charge, ev.capacitance) for ev in evaluations]
    return Point(np.array(x, dtype=float), controls, evaluations, charges, dynamics.linear_charges(x))


def _capacitor_ics(system: NonlinearSystem, dynamics: Dynamics, linear: np.ndarray, state: np.ndarray,
                   node: dict[str, int]) -> None:  # fmt: skip
    """Each capacitor with ``IC=`` holds ``C * IC`` in ``linear`` (the charges at ``state``), in place."""
    position = {int(r): k for k, r in enumerate(dynamics.rows)}
    for element in system.circuit.elements:
        if not isinstance(element, el.Capacitor) or element.ic is None:
            continue
        a, b = node.get(element.n_pos.lower(), -1), node.get(element.n_neg.lower(), -1)
        change = element.capacitance * (element.ic - _across(state, a, b))
        for row, sign in ((a, 1.0), (b, -1.0)):
            if row >= 0:
                linear[position[row]] += sign * change
