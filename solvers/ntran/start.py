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
time (where ngspice climbs it within its first step, netc gave up).

A tie gives way where the circuit itself fixes what it would hold, since
a tie against an ideal constraint shows its 1e10 S times the mismatch in
the outputs (a current source into an inductor that uic starts at 0 A:
v = 1e7 V at t = 0; a capacitor's ``IC=2`` across a 1 V source: 1e10 A
through it). The rule is topological, so it depends on no tolerance: an
inductor is not held when no path of elements that can carry any current
(all but current sources and the held inductors) joins its nodes, since a
cut of current sources and held inductors then fixes its current by
Kirchhoff's current law (it is the operating point's short, carrying the
current the circuit gives); a voltage tie (an ``.ic`` node, then each
capacitor in turn) is not held when voltage sources, inductors not held
and the ties kept before it already join its nodes. So the source wins at
t = 0, as physics and ngspice's first step say (ngspice's is 1 V for the
capacitor across 1 V, 1 mA through the inductor with its L di/dt spike on
that step alone). The same rule drops an ``.ic`` on a node a source holds
in the operating point without ``uic``.

Where the state contradicts the circuit the charges stay the state's, and
the first step moves them as ngspice's does: a capacitor's ``IC=`` across
an ideal source, a supply that ``uic`` starts at zero behind a device's
junction capacitance, a device that draws more current than the ties
hold (a diode 5 V forward). A MOSFET's Meyer gate
charges, integrated from point to point, start at t = 0's point, not at
the ``uic`` unknowns as ngspice's do.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from netc.compiler.nonlinear import NonlinearSystem
from netc.netlist import elements as el
from netc.netlist.behavioural import BehaviouralCurrent, BehaviouralVoltage
from netc.netlist.topology import NodeSets
from netc.solvers.newton import operating_unknowns

from .dynamics import Dynamics
from .point import Point

__all__ = ["initial_point"]

_HOLD = 1e10  # ngspice's conductance holding an .ic node during the transient's operating point

#: the elements that fix the voltage across their two nodes, and those that fix the current through them
_FIXES_VOLTAGE = (el.VoltageSource, el.VCVS, el.CCVS, BehaviouralVoltage)
_FIXES_CURRENT = (el.CurrentSource, el.VCCS, el.CCCS, BehaviouralCurrent)


def initial_point(dynamics: Dynamics, u0: np.ndarray, *, uic: bool) -> Point:
    """The `Point` at t = 0 (see the module docstring); ``u0`` holds the sources' values at t = 0."""
    system = dynamics.system
    node = {name.lower(): k for k, name in enumerate(system.circuit.nodes)}
    held = {node[ic.node.lower()]: ic.voltage for ic in system.circuit.initial_conditions
            if ic.node.lower() in node}  # fmt: skip
    if uic:
        return _uic_point(dynamics, u0, held, node)
    ties = [(k, -1, voltage, f".ic {system.unknowns[k]}") for k, voltage in held.items()]
    ties = _free(system.circuit, node, [], ties)[1]
    return _point_at(system, dynamics, operating_unknowns(_held_system(system, u0, ties)))


def _uic_point(dynamics: Dynamics, u0: np.ndarray, held: dict[int, float], node: dict[str, int]) -> Point:
    """``uic``'s start (the module docstring): the circuit solved with its capacitors, inductors and
    ``.ic`` nodes held at the given state, whose charges and fluxes the point keeps."""
    system = dynamics.system
    state = np.zeros(system.size)  # uic's unknowns: the .ic voltages and the inductors' currents, else zero
    fluxes, ties = [], []
    for k, voltage in held.items():
        state[k] = voltage
        ties.append((k, -1, voltage, f".ic {system.unknowns[k]}"))
    name = {n.lower(): k for k, n in enumerate(system.unknowns)}
    for element in system.circuit.elements:
        if isinstance(element, el.Inductor):
            row = name[f"i({element.name.lower()})"]
            state[row] = element.ic or 0.0
            fluxes.append((element, (row, -1, state[row], f"uic {element.name}")))
    for element in system.circuit.elements:
        if isinstance(element, el.Capacitor):
            a, b = node.get(element.n_pos.lower(), -1), node.get(element.n_neg.lower(), -1)
            ties.append((a, b, _across(state, a, b) if element.ic is None else element.ic, f"uic {element.name}"))
    fluxes, ties = _free(system.circuit, node, fluxes, ties)
    point = _point_at(system, dynamics, operating_unknowns(_held_system(system, u0, fluxes + ties)))
    given = _point_at(system, dynamics, state)
    point.charges = [(np.where(group.meyer, charge, q), capacitance)
                     for group, (charge, capacitance), (q, _) in zip(dynamics.charge_groups, point.charges, given.charges)]  # fmt: skip
    point.linear = given.linear
    _capacitor_ics(system, dynamics, point.linear, state, node)
    return point


def _free(circuit, node: dict[str, int], fluxes: list, ties: list) -> tuple[list, list]:
    """The ties the circuit leaves free: ``fluxes`` (``(inductor, tie)``) less each whose current Kirchhoff's
    current law fixes, and ``ties`` (voltage ties ``(plus, minus, value, name)``, in order) less each across
    a voltage the circuit already fixes (see the module docstring).

    An inductor's current is fixed when no path of elements that can carry any current (everything but
    current sources and the held inductors) joins its nodes: a cut of current sources and held inductors
    then holds it. A voltage is fixed when a path of voltage sources, inductors that are not held (a short
    in the operating point's system) and earlier voltage ties joins its nodes (ground is -1).
    """
    inductors = {id(inductor) for inductor, _ in fluxes}
    carries = NodeSets()
    for element in circuit.elements:
        if not isinstance(element, _FIXES_CURRENT) and id(element) not in inductors:
            first, *rest = (node.get(n.lower(), -1) for n in element.nodes)
            for other in rest:
                carries.union(first, other)
    for a, b, _, _ in ties:  # a voltage tie carries any current too
        carries.union(a, b)
    held, shorts = [], []
    for inductor, tie in fluxes:
        a, b = node.get(inductor.n_pos.lower(), -1), node.get(inductor.n_neg.lower(), -1)
        (held if carries.find(a) == carries.find(b) else shorts).append((tie, a, b))
    fixed = NodeSets()
    for element in circuit.elements:
        if isinstance(element, _FIXES_VOLTAGE):
            fixed.union(node.get(element.n_pos.lower(), -1), node.get(element.n_neg.lower(), -1))
    for _, a, b in shorts:
        fixed.union(a, b)
    free = [tie for tie in ties if fixed.union(tie[0], tie[1])]  # (False: the circuit fixed it already)
    return [tie for tie, _, _ in held], free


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
