"""The operating point as a mapping of signals, with a report per device.

`BiasPoint` is a dict, signal name -> value, in this order: every node
voltage ``v(n)``, the current ``i(X)`` of every two-terminal element (a
diode's too; at DC a capacitor's is 0), the voltage of every internal node
of a series resistance ``v(Q1#b)`` (netc's names, `netc.compiler.devices`;
ngspice calls it ``q1#base``), then ngspice 39's ``.op`` device vectors, in
lower case with the device's flattened name, as DESIGN.md fixes them:
``@d1[id] @d1[gd] @d1[cd]``; ``@q1[ic] @q1[ib] @q1[gm] @q1[gpi] @q1[gmu]
@q1[go] @q1[cpi] @q1[cmu]``; ``@m1[id] @m1[gm] @m1[gds] @m1[gmbs] @m1[cgs]
@m1[cgd]``; ``@j1[id] @j1[gm] @j1[gds]``; a device inside subcircuit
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

from netc.compiler.nonlinear.groups import SERIES
from netc.compiler.nonlinear.system import NonlinearSystem
from netc.netlist import elements as el
from netc.netlist.behavioural import BehaviouralCurrent
from netc.netlist.semiconductors import Diode

__all__ = ["BiasPoint", "DeviceBias", "VECTORS", "bias_point", "vector_prefix"]

#: device kind -> the ngspice vectors reported, as DESIGN.md fixes them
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
        ngspice's ``.op`` vectors of the device (all of them, not only the reported ones).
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
    node = {n.lower(): k for k, n in enumerate(circuit.nodes)}
    voltage = lambda name: 0.0 if name.lower() in ("0", "gnd") else float(x[node[name.lower()]])
    device_current = {}
    reports = {}
    extended = np.append(x, 0.0)  # ground's voltage last, where the node index -1 points
    for group, evaluation in zip(system.groups, evaluations):
        currents, controls = group.currents(evaluation), group.voltages(x)
        for k, name in enumerate(group.names):
            terminals = _terminal_currents(group, k, currents[k], extended)
            reports[name] = (group, k, evaluation, terminals, controls)
            if group.kind == "diode":
                device_current[name] = terminals["anode"]
    behavioural = {
        s.name: s.value(x, temper=system.options.temp, gmin=system.options.gmin)[0] for s in system.behavioural
    }
    values = BiasPoint()
    for n in circuit.nodes:
        values[f"v({n})"] = float(x[node[n.lower()]])
    for element in circuit.elements:
        current = _current(element, x, index, voltage, device_current, behavioural)
        if current is not None:
            values[f"i({element.name})"] = current
    for name in system.internal:
        values[f"v({name})"] = float(x[index[f"v({name})"]])
    devices = []
    for element in circuit.elements:
        if element.name not in reports:
            continue
        group, k, evaluation, terminals, controls = reports[element.name]
        vectors = {key: float(value[k]) for key, value in evaluation.vectors.items()}
        for key in VECTORS[group.kind]:
            values[f"{vector_prefix(element.name)}[{key}]"] = vectors[key]
        region = _region(group, k, evaluation, controls)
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


def _terminal_currents(group, k: int, currents: np.ndarray, extended: np.ndarray) -> dict:
    """The current into each terminal of instance ``k``: the device's own there, or its series resistance's.

    ``extended`` is the solution with ground's 0 V appended.
    """
    roles = group.topology.nodes
    found = {}
    series = {terminal: (inner, attribute) for terminal, inner, attribute in SERIES[group.kind]}
    for role, name in zip(roles, _TERMINAL_NAMES[group.kind]):
        current = currents[roles.index(role)]
        if role in series:
            inner, attribute = series[role]
            g = getattr(group.parameters, attribute)[k]
            if g != 0:
                current = current + g * (
                    extended[group.nodes[k, roles.index(role)]] - extended[group.nodes[k, roles.index(inner)]]
                )
            else:
                current = current + currents[roles.index(inner)]
        found[name] = float(current)
    if group.kind == "bjt" and group.parameters.rb[k] == 0:
        found["base"] += float(currents[roles.index("#b")])
    return found


def _current(element, x, index, voltage, device_current, behavioural) -> float | None:
    """i(X) of a two-terminal element at the operating point, or None when it has none."""
    if isinstance(element, el.MutualInductance) or (
        len(element.nodes) > 2 and not isinstance(element, (el.VCCS, el.VCVS, el.OpAmp))
    ):
        return None
    if isinstance(element, Diode):
        return device_current[element.name]
    if isinstance(element, BehaviouralCurrent):
        return float(behavioural[element.name])
    if isinstance(element, el.Resistor):
        return (voltage(element.n_pos) - voltage(element.n_neg)) / element.resistance
    if isinstance(element, el.Capacitor):
        return 0.0
    if isinstance(element, el.CurrentSource):
        return float(element.dc)
    if isinstance(element, el.VCCS):
        return element.transconductance * (voltage(element.nc_pos) - voltage(element.nc_neg))
    if isinstance(element, el.CCCS):
        return element.gain * float(x[index[f"i({element.control})"]])
    key = f"i({element.name})"
    return float(x[index[key]]) if key in index else None


def _region(group, k: int, evaluation, controls: np.ndarray) -> str:
    """The device's operating region, from its control voltages and ``.op`` vectors (n-type terms)."""
    v = evaluation.vectors
    if group.kind == "diode":
        vd = float(controls[k, 0])
        return "breakdown" if vd < -float(group.parameters.breakdown[k]) else "forward" if vd > 0 else "reverse"
    if group.kind == "bjt":
        # a junction conducts when its voltage is above 10 emission thermal voltages (e^10 times its IS)
        q = group.parameters
        on_be = float(v["vbe"][k]) > _ON * float(q.nf[k] * q.vt[k])
        on_bc = float(v["vbc"][k]) > _ON * float(q.nr[k] * q.vt[k])
        if on_be:
            return "saturation" if on_bc else "active"
        return "reverse active" if on_bc else "cut-off"
    if group.kind == "mosfet":
        vgs, vds = float(v["vgs"][k]), float(v["vds"][k])
        von = float(group.parameters.polarity[k] * v["von"][k])
        if vds < 0:  # drain and source exchanged, as ngspice's mode -1
            vgs, vds = vgs - vds, -vds
        if vgs <= von:
            return "cut-off"
        return "triode" if vds < vgs - von else "saturation"
    vgs, vgd = float(v["vgs"][k]), float(v["vgd"][k])
    vto = float(group.parameters.vto[k])
    if vgs < vgd:  # drain and source exchanged
        vgs, vgd = vgd, vgs
    if vgs - vto <= 0:
        return "cut-off"
    return "triode" if vgd - vto > 0 else "saturation"
