"""The linear elements that stand for a non-linear system's Jacobian at a point (see `netc.compiler.linearize`)."""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING

import numpy as np

from netc.netlist import elements as el
from netc.netlist.behavioural import BehaviouralVoltage
from netc.netlist.circuit import GROUND, Circuit
from netc.netlist.kinds import KIND_NAMED
from netc.netlist.signals import Signal

from .affine import DRIFT

if TYPE_CHECKING:  # the non-linear system and its devices load only for a circuit that has them
    from netc.compiler.nonlinear.system import NonlinearSystem

__all__ = ["small_signal_circuit"]

#: a transcapacitance below this fraction of its charge's largest capacitance is rounding, not physics
_NEGLIGIBLE = 1e-14
#: the series resistance of a terminal role, by the parameter name of the card
_SERIES_NAMES = {"a": "rs", "b": "rb", "c": "rc", "e": "re", "d": "rd", "s": "rs"}


class _Builder:
    """The elements and new nodes of a small-signal circuit, collected in order."""

    def __init__(self, system: NonlinearSystem):
        self.system = system
        self.elements: list[el.Element] = []
        self.nodes: list[str] = []
        first_internal = system.size - len(system.internal)
        self._names = {k: n for k, n in enumerate(system.circuit.nodes)}
        self._names.update({first_internal + k: n for k, n in enumerate(system.internal)})

    def node(self, index: int) -> str:
        """The node name of unknown ``index`` (ground for -1)."""
        return GROUND if index < 0 else self._names[index]

    def new_node(self, name: str) -> str:
        self.nodes.append(name)
        return name

    def add(self, element: el.Element) -> None:
        self.elements.append(element)

    def vccs(self, name, plus, minus, c_plus, c_minus, value, span) -> None:
        if value != 0.0 and plus != minus and c_plus != c_minus:
            self.add(el.VCCS(name, plus, minus, c_plus, c_minus, float(value), span=span))

    def transcapacitance(self, name, plus, minus, c_plus, c_minus, value, span) -> None:
        """A current ``value d v(c_plus, c_minus)/dt`` from ``plus`` through the device to ``minus``."""
        if plus == minus or c_plus == c_minus:
            return
        copy = self.new_node(f"{name.replace('.', '#', 1)}")
        self.add(el.VCVS(name, copy, GROUND, c_plus, c_minus, float(np.sign(value)), span=span))
        self.add(el.Capacitor(f"{name}#c", copy, GROUND, float(abs(value)), span=span))
        # the capacitor draws value dv/dt from the copy; the VCVS's current i(name), copy -> ground through it, is minus that
        self.add(el.CCCS(f"{name}#i", plus, minus, name, -1.0, span=span))


def small_signal_circuit(system: NonlinearSystem, x: np.ndarray, *, evaluations=None, drift=None) -> Circuit:
    """The linear circuit whose MNA equations are ``system``'s linearized at the unknowns ``x``.

    Parameters
    ----------
    system : NonlinearSystem
    x : ndarray
        The point of the expansion (the operating point's unknowns).
    evaluations : list of Evaluation, optional
        ``system.evaluations(x)`` when the caller has them.
    drift : dict, optional
        Node -> the current its capacitors take at ``x`` when it is no
        equilibrium: one current source ``I#drift.<node>`` each
        (`netc.compiler.linearize.affine`).
    """
    circuit = system.circuit
    build = _Builder(system)
    evaluations = system.evaluations(x) if evaluations is None else evaluations
    from netc.compiler.devices.stamps import small_signal_terms  # loaded with the system, so free here

    devices = {}
    for group, evaluation in zip(system.groups, evaluations):
        controls = group.topology.controls
        splits = [_split_of(controls, branch) for branch in group.topology.charges]
        terms = [(t.branch, t.control, t.value.tolist()) for t in small_signal_terms(group.kind, evaluation)]
        devices.update({name: (group, k, evaluation, terms, splits) for k, name in enumerate(group.names)})
    behavioural = {source.name: source for source in system.behavioural}
    for element in circuit.elements:  # in netlist order, so that the states are
        if element.name in devices:
            group, k, evaluation, terms, splits = devices[element.name]
            _device(build, group, k, element.name, evaluation, terms, splits, element.span)
        elif element.name in behavioural:
            _behavioural(build, behavioural[element.name], x)
        elif not KIND_NAMED[element.kind].nonlinear:
            build.add(_deviation(element, system, x))
    for node, current in (drift or {}).items():
        build.add(el.CurrentSource(f"{DRIFT}{node}", GROUND, node, dc=float(current)))
    outputs = circuit.outputs or tuple(Signal("v", node) for node in circuit.nodes)
    initial = tuple(
        dataclasses.replace(ic, voltage=ic.voltage - float(x[system.unknowns.index(f"v({circuit.node(ic.node)})")]))
        for ic in circuit.initial_conditions
    )
    return dataclasses.replace(
        circuit,
        elements=tuple(build.elements),
        nodes=circuit.nodes + tuple(system.internal) + tuple(build.nodes),
        outputs=outputs,
        initial_conditions=initial,
        nodesets=(),
        models=(),
    )


def _deviation(element: el.Element, system: NonlinearSystem, x: np.ndarray) -> el.Element:
    """A linear element with its ``IC=`` as a deviation from the operating point."""
    ic = getattr(element, "ic", None)
    if ic is None:
        return element
    if isinstance(element, el.Capacitor):
        at = {name: value for name, value in zip(system.unknowns, x)}
        voltage = lambda n: 0.0 if n.lower() in (GROUND, "gnd") else at[f"v({system.circuit.node(n)})"]
        return dataclasses.replace(element, ic=ic - (voltage(element.n_pos) - voltage(element.n_neg)))
    return dataclasses.replace(element, ic=ic - float(x[system.unknowns.index(f"i({element.name})")]))


def _device(build: _Builder, group, k: int, name: str, evaluation, terms, splits, span) -> None:
    """One device's series resistances, conductances, capacitances and transcapacitances.

    ``terms``: its kind's small-signal stamp as (branch, control, values by
    instance), `netc.compiler.devices.stamps`'s; ``splits``: its kind's
    `_split_of` of each charge branch.
    """
    topology = group.topology
    roles = topology.nodes
    node = {role: build.node(int(i)) for role, i in zip(roles, group.nodes[k])}
    from netc.compiler.nonlinear.groups import SERIES  # loaded with the system, so free here

    for terminal, inner, attribute in SERIES[group.kind]:
        g = float(getattr(group.parameters, attribute)[k])
        if g != 0.0 and node[terminal] != node[inner]:
            build.add(el.Resistor(f"{name}.{_SERIES_NAMES[terminal]}", node[terminal], node[inner], 1.0 / g, span=span))
    for branch, control, values in terms:
        build.vccs(f"{name}.g_{branch.name}_{control.name}", node[branch.plus], node[branch.minus],
                   node[control.plus], node[control.minus], values[k], span)  # fmt: skip
    states = topology.state_names(name)
    capacitance = evaluation.capacitance[k]
    split = [_own_capacitance(capacitance[q], plan) for q, plan in enumerate(splits)]
    scales = np.abs(capacitance).max(axis=1).tolist()  # each charge's largest capacitance
    couplings = []  # (charge, control, value): the transcapacitances, but none across a shorted branch or control
    live = [node[b.plus] != node[b.minus] for b in topology.controls]
    for q, (_, rest) in enumerate(split):
        if node[topology.charges[q].plus] != node[topology.charges[q].minus]:
            couplings += [(q, c, value) for c, value in enumerate(rest.tolist())
                          if live[c] and abs(value) > _NEGLIGIBLE * scales[q]]  # fmt: skip
    senses = {}  # charge -> the sensing element of its capacitor's current, when a transcapacitance reads it
    for _, c, _ in couplings:
        found = _charge_of(topology.charges, topology.controls[c], [own for own, _ in split])
        if found is not None:
            senses[found[0]] = f"{states[found[0]][2:]}#i"
    for q, branch in enumerate(topology.charges):
        own = split[q][0]
        plus, minus = node[branch.plus], node[branch.minus]
        if own == 0.0 or plus == minus:
            continue
        if q in senses:  # a 0 V branch in series with the capacitor, whose current is the capacitor's
            inner = build.new_node(f"{name}#{branch.name}")
            build.add(el.VCVS(senses[q], inner, minus, GROUND, GROUND, 0.0, span=span))
            minus = inner
        build.add(el.Capacitor(states[q][2:], plus, minus, own, span=span))
    for q, c, value in couplings:
        branch, control = topology.charges[q], topology.controls[c]
        plus, minus = node[branch.plus], node[branch.minus]
        label = f"{name}.{branch.name}.{control.name}"
        found = _charge_of(topology.charges, control, [own for own, _ in split])
        if found is not None and plus != minus:
            # t dv_k/dt = (t / C_k) i(C_k): a CCCS of the capacitor's current
            p, sign = found
            build.add(el.CCCS(label, plus, minus, senses[p], sign * float(value) / split[p][0], span=span))
        else:
            build.transcapacitance(label, plus, minus, node[control.plus], node[control.minus], value, span)


def _charge_of(charges, control, own) -> tuple[int, float] | None:
    """The charge branch with a capacitor across ``control`` and the sign of its voltage in it, or None."""
    for p, branch in enumerate(charges):
        if own[p] != 0.0 and (branch.plus, branch.minus) == (control.plus, control.minus):
            return p, 1.0
        if own[p] != 0.0 and (branch.plus, branch.minus) == (control.minus, control.plus):
            return p, -1.0
    return None


def _own_capacitance(row: np.ndarray, split: tuple) -> tuple[float, np.ndarray]:
    """A charge's capacitance on its own branch, and its other derivatives by control branch (transcapacitances).

    ``row`` is dq/d(control voltages) of the charge on a branch, ``split``
    its `_split_of`. Where the
    branch is one of the controls, its entry is the capacitor; otherwise, where
    the charge's derivative by node voltage lies along the branch (a Meyer
    gate-drain charge, controlled by v_gs - v_ds), its ratio is; else every
    derivative is a transcapacitance.
    """
    control, sign, by_nodes, own, norm = split
    if control >= 0:
        rest = row.copy()
        rest[control] = 0.0
        return sign * float(row[control]), rest
    by_node = row @ by_nodes
    value = float(by_node @ own / norm)
    tolerance = 1e-12 * float(np.abs(row).max())
    if np.isfinite(by_node).all():
        along = bool((np.abs(by_node - value * own) <= tolerance).all())
    else:
        along = bool(np.allclose(by_node, value * own, rtol=0.0, atol=tolerance))
    if along:
        return value, np.zeros_like(row)
    return 0.0, row


def _split_of(controls, branch) -> tuple[int, float, np.ndarray | None, np.ndarray | None, float]:
    """How `_own_capacitance` splits the charge on ``branch`` of a topology with ``controls`` .

    ``(control, sign, by_nodes, own, norm)``: the control that is the branch
    and the sign of its voltage in it; or -1 and the (K, roles) incidence of
    the controls, the branch's own incidence and its squared length.
    """
    for k, control in enumerate(controls):
        if (control.plus, control.minus) in ((branch.plus, branch.minus), (branch.minus, branch.plus)):
            return k, (1.0 if control.plus == branch.plus else -1.0), None, None, 1.0
    roles = sorted({role for c in (*controls, branch) for role in (c.plus, c.minus)})
    incidence = lambda b: np.array([float(r == b.plus) - float(r == b.minus) for r in roles])  # noqa: E731
    own = incidence(branch)
    return -1, 1.0, np.array([incidence(c) for c in controls]), own, float(own @ own)


def _behavioural(build: _Builder, source, x: np.ndarray) -> None:
    """``B1``: the gradient of its expression, summed on node ``B1#f`` by one VCVS or CCVS per control."""
    system = build.system
    element = source.element
    _, gradient = source.value(x, temper=system.options.temp, gmin=system.options.gmin)
    total = build.new_node(f"{element.name}#f")
    top = total
    for j, (control, g) in enumerate(zip(source.controls, gradient)):
        bottom = build.new_node(f"{element.name}#f{j + 1}") if j < len(gradient) - 1 else GROUND
        name = f"{element.name}#{j + 1}"
        unknown = system.unknowns[int(control)]
        if int(control) < system.nodes:
            build.add(el.VCVS(name, top, bottom, build.node(int(control)), GROUND, float(g), span=element.span))
        else:
            build.add(el.CCVS(name, top, bottom, unknown[2:-1], float(g), span=element.span))
        top = bottom
    if not len(gradient):
        build.add(el.VCVS(f"{element.name}#1", total, GROUND, GROUND, GROUND, 0.0, span=element.span))
    if isinstance(element, BehaviouralVoltage):
        build.add(el.VCVS(element.name, element.n_pos, element.n_neg, total, GROUND, 1.0, span=element.span))
    else:
        build.add(el.VCCS(element.name, element.n_pos, element.n_neg, total, GROUND, 1.0, span=element.span))
