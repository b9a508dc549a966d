"""The operating point as a mapping of signals, with a report per device.

`BiasPoint` is a dict, signal name -> value, in this order: every node
voltage ``v(n)``, the current ``i(X)`` of every two-terminal element (a
diode's too; at DC a capacitor's is 0), the voltage of every internal node
of a series resistance ``v(Q1#b)`` (netc's names, `netc.compiler.devices`;
ngspice calls it ``q1#base``), then ngspice 39's ``.op`` device vectors, in
lower case with the device's flattened name: first those DESIGN.md fixes,
``@d1[id] @d1[gd] @d1[cd]``; ``@q1[ic] @q1[ib] @q1[gm] @q1[gpi] @q1[gmu]
@q1[go] @q1[cpi] @q1[cmu]``; ``@m1[id] @m1[gm] @m1[gds] @m1[gmbs] @m1[cgs]
@m1[cgd]``; ``@j1[id] @j1[gm] @j1[gds]``, then every other vector of the
device ngspice gives (``@m1[vdsat]``, ``@q1[vbe]``, ``@d1[p]``...,
`netc.compiler.devices.op_vectors`); a device inside subcircuit
instances is named as ngspice names it, its letter, then its path:
``@q.x1.q1[ic]`` for netc's ``X1.Q1``.
Its ``devices`` attribute holds a `DeviceBias` per device, in netlist
order: its region, the current into each terminal and its small-signal
parameters; ``diagnostics`` the warnings about the models; ``strategy`` how
it converged.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from netc.compiler.devices.op_vectors import op_vectors
from netc.compiler.nonlinear.groups import SERIES
from netc.compiler.nonlinear.system import NonlinearSystem
from netc.netlist import elements as el
from netc.netlist.behavioural import BehaviouralCurrent
from netc.netlist.circuit import stored_elements
from netc.netlist.element_store import Elements, column, positions_of, selected
from netc.netlist.semiconductors import Diode

__all__ = ["BiasPoint", "DeviceBias", "VECTORS", "bias_point", "vector_prefix"]

#: device kind -> the ngspice vectors DESIGN.md fixes: the first of a device's keys, and its text report
VECTORS = {
    "diode": ("id", "gd", "cd"),
    "bjt": ("ic", "ib", "gm", "gpi", "gmu", "go", "cpi", "cmu"),
    "mosfet": ("id", "gm", "gds", "gmbs", "cgs", "cgd"),
    "jfet": ("id", "gm", "gds"),
}
#: the names of each kind's terminals in reports
_ON = 10.0  # a BJT junction conducts above this many emission thermal voltages
_TERMINAL_NAMES = {"diode": ("anode", "cathode"), "bjt": ("collector", "base", "emitter", "substrate"),
                   "mosfet": ("drain", "gate", "source", "bulk"), "jfet": ("drain", "gate", "source")}  # fmt: skip


@dataclass(frozen=True)
class DeviceBias:
    """One device at the operating point.

    Attributes
    ----------
    name, kind, model : str
    region : str
        A diode: ``forward``, ``reverse`` or ``breakdown``; a BJT: ``active``,
        ``saturation``, ``cut-off`` or ``reverse active``; a MOSFET or a JFET:
        ``cut-off`` (level 1 has no sub-threshold current), ``triode`` or ``saturation``.
    currents : dict
        Terminal name -> the current into the device there [A].
    vectors : dict
        ngspice's ``.op`` vectors of the device (all of them, not only the reported ones), name -> value.
    """

    name: str
    kind: str
    model: str
    region: str
    currents: dict
    vectors: dict

    @property
    def reported(self) -> dict:
        """The vectors DESIGN.md fixes for the kind (``id``, ``gd``, ``cd`` for a diode...), by name."""
        return {key: self.vectors[key] for key in VECTORS[self.kind]}


class BiasPoint(dict):
    """Signal -> value at the operating point (see the module docstring), with ``devices``, ``diagnostics``, ``strategy``.

    ``unknowns`` is the solution vector itself, internal nodes included (a transient starts from it).
    """

    devices: tuple[DeviceBias, ...] = ()
    unknowns: np.ndarray | None = None
    diagnostics: tuple = ()
    strategy: str = ""
    iterations: int = 0


def bias_point(
    system: NonlinearSystem, x: np.ndarray, evaluations: list, *, strategy: str, iterations: int
) -> BiasPoint:
    """The `BiasPoint` of ``system`` at the solution ``x``, where the devices evaluate to ``evaluations``."""
    circuit = system.circuit
    index = {name: k for k, name in enumerate(system.unknowns)}
    solution = x.tolist()
    node = {n.lower(): k for k, n in enumerate(circuit.nodes)}
    grounded = {**node, "0": len(solution), "gnd": len(solution)}
    solution.append(0.0)  # ground's voltage last, where 0 and gnd point
    voltage = lambda name: solution[grounded[name.lower()]]
    device_current = {}
    reports = {}
    suffixes = {}  # id(group) -> "[key]" of each of its vectors, in order (groups of one kind may differ)
    extended = np.append(x, 0.0)
    for group, evaluation in zip(system.groups, evaluations):
        terminals = _terminal_currents(group, group.currents(evaluation), extended)
        voltages = group.voltages(x)
        found = op_vectors(group.kind, group.parameters, evaluation, voltages, extended[group.nodes])
        fixed = VECTORS[group.kind]
        names = (*fixed, *(key for key in found if key not in fixed))  # DESIGN.md's first
        suffixes[id(group)] = [f"[{key}]" for key in names]
        rows = zip(*(np.asarray(found[key], dtype=float).tolist() for key in names))  # one tuple per instance
        controls = voltages[:, 0].tolist()  # a diode's voltage; the others' regions come from vectors
        for k, (name, row) in enumerate(zip(group.names, rows)):
            vector = dict(zip(names, row))
            reports[name] = (group, k, vector, terminals[k], _region(group, k, vector, controls[k]))
            if group.kind == "diode":
                device_current[name] = terminals[k]["anode"]
    behavioural = {
        s.name: s.value(x, temper=system.options.temp, gmin=system.options.gmin)[0] for s in system.behavioural
    }
    values = BiasPoint()
    for n in circuit.nodes:
        values[f"v({n})"] = solution[node[n.lower()]]
    stored = stored_elements(circuit)
    names = stored.names() if type(stored) is Elements else [element.name for element in stored]
    currents: dict[int, float] = {}  # position -> i(element), for the elements that have one
    for cls, positions in positions_of(stored).items():
        chosen = selected(stored, positions)
        if cls is el.Resistor:  # most elements are: one vectorized pass over their columns
            a, b = (np.fromiter((grounded[n.lower()] for n in column(chosen, end)), np.int64, len(positions))
                    for end in ("n_pos", "n_neg"))  # fmt: skip
            drop = (extended[a] - extended[b]) / np.asarray(column(chosen, "resistance"), dtype=float)
            currents.update(zip(positions, drop.tolist()))
            continue
        for position, element in zip(positions, chosen):
            current = _current(element, solution, index, voltage, device_current, behavioural)
            if current is not None:
                currents[position] = current
    for position in sorted(currents):
        values[f"i({names[position]})"] = currents[position]
    for name in system.internal:
        values[f"v({name})"] = solution[index[f"v({name})"]]
    devices = []
    for element in selected(stored, [p for p, name in enumerate(names) if name in reports]):
        group, k, vectors, terminals, region = reports[element.name]
        prefix = vector_prefix(element.name)
        values.update(zip(map(prefix.__add__, suffixes[id(group)]), vectors.values()))
        devices.append(DeviceBias(element.name, group.kind, element.model, region, terminals, vectors))
    values.devices = tuple(devices)
    values.diagnostics = system.diagnostics
    values.strategy = strategy
    values.iterations = iterations
    values.unknowns = x.copy()
    return values


def vector_prefix(name: str) -> str:
    """``@q1`` for device Q1, ``@q.x1.q1`` for X1.Q1: ngspice's name of a device's vectors, before ``[...]``."""
    lower = name.lower()
    if "." not in lower:
        return f"@{lower}"
    return f"@{lower.rsplit('.', 1)[1][0]}.{lower}"


def _terminal_currents(group, currents: np.ndarray, extended: np.ndarray) -> list[dict]:
    """Per instance, the current into each terminal: the device's own there, or its series resistance's.

    ``currents`` is the group's (N, R) current into each node role, and
    ``extended`` the solution with ground's 0 V appended (where the node
    index -1 points). The group's instances are computed together, a column
    per terminal.
    """
    roles = group.topology.nodes
    series = {terminal: (inner, attribute) for terminal, inner, attribute in SERIES[group.kind]}
    columns = {}
    for role, name in zip(roles, _TERMINAL_NAMES[group.kind]):
        current = currents[:, roles.index(role)]
        if role in series:
            inner, attribute = series[role]
            g = np.asarray(getattr(group.parameters, attribute), dtype=float)
            drop = extended[group.nodes[:, roles.index(role)]] - extended[group.nodes[:, roles.index(inner)]]
            current = np.where(g != 0, current + g * drop, current + currents[:, roles.index(inner)])
        columns[name] = current
    if group.kind == "bjt":
        base = columns["base"]
        columns["base"] = np.where(group.parameters.rb == 0, base + currents[:, roles.index("#b")], base)
    lists = {name: column.tolist() for name, column in columns.items()}
    return [{name: column[k] for name, column in lists.items()} for k in range(len(group.names))]


def _current(element, solution: list, index, voltage, device_current, behavioural) -> float | None:
    """i(X) of a two-terminal element at the operating point (``solution``: the unknowns), or None when it has none."""
    if isinstance(element, el.Resistor):  # first: most elements are
        return (voltage(element.n_pos) - voltage(element.n_neg)) / element.resistance
    if isinstance(element, el.MutualInductance) or (
        len(element.nodes) > 2 and not isinstance(element, (el.VCCS, el.VCVS, el.OpAmp))
    ):
        return None
    if isinstance(element, Diode):
        return device_current[element.name]
    if isinstance(element, BehaviouralCurrent):
        return float(behavioural[element.name])
    if isinstance(element, el.Capacitor):
        return 0.0
    if isinstance(element, el.CurrentSource):
        return float(element.dc)
    if isinstance(element, el.VCCS):
        return element.transconductance * (voltage(element.nc_pos) - voltage(element.nc_neg))
    if isinstance(element, el.CCCS):
        return element.gain * solution[index[f"i({element.control})"]]
    key = f"i({element.name})"
    return solution[index[key]] if key in index else None


def _region(group, k: int, v: dict, control: float) -> str:
    """Instance ``k``'s operating region, from its ``.op`` vectors ``v`` (name -> value; n-type terms)
    and its first control voltage ``control`` (a diode's voltage)."""
    if group.kind == "diode":
        vd = control
        return "breakdown" if vd < -float(group.parameters.breakdown[k]) else "forward" if vd > 0 else "reverse"
    if group.kind == "bjt":
        # a junction conducts when its voltage is above 10 emission thermal voltages (e^10 times its IS)
        q = group.parameters
        on_be = v["vbe"] > _ON * float(q.nf[k] * q.vt[k])
        on_bc = v["vbc"] > _ON * float(q.nr[k] * q.vt[k])
        if on_be:
            return "saturation" if on_bc else "active"
        return "reverse active" if on_bc else "cut-off"
    if group.kind == "mosfet":
        vgs, vds = v["vgs"], v["vds"]
        von = float(group.parameters.polarity[k] * v["von"])
        if vds < 0:  # drain and source exchanged, as ngspice's mode -1
            vgs, vds = vgs - vds, -vds
        if vgs <= von:
            return "cut-off"
        return "triode" if vds < vgs - von else "saturation"
    vgs, vgd = v["vgs"], v["vgd"]
    vto = float(group.parameters.vto[k])
    if vgs < vgd:  # drain and source exchanged
        vgs, vgd = vgd, vgs
    if vgs - vto <= 0:
        return "cut-off"
    return "triode" if vgd - vto > 0 else "saturation"
