"""Circuit -> `NonlinearSystem`: the linear stamps, the device groups with their internal nodes, the behavioural sources.

The linear elements are stamped by today's stamps (`netc.compiler.mna.stamps`,
read, not changed); each device kind is built once for all its instances
(`netc.compiler.devices`), its models resolved against the tables
(`netc.compiler.nonlinear.models`); then the internal nodes get their
unknowns, in netlist order, and the series resistances their conductances.
"""

from __future__ import annotations

import math
from operator import attrgetter

import numpy as np

from netc.compiler.mna.stamps import STAMPS, Stamp
from netc.compiler.mna.unknowns import Unknowns
from netc.netlist.behavioural import BehaviouralCurrent, BehaviouralVoltage
from netc.netlist.circuit import Circuit
from netc.netlist.diagnostics import CircuitError, error
from netc.netlist.element_store import column
from netc.netlist.elements import Resistor
from netc.netlist.kinds import KIND_NAMED
from netc.netlist.semiconductors import Bjt, Diode, Jfet, Mosfet

from .groups import DEVICE_MODULES, SERIES, DeviceGroup
from .models import resolve_models
from .options import Options, options_of
from .system import BehaviouralSource, NonlinearSystem

__all__ = ["build_system", "TERMINALS"]

#: element kind -> the attributes of its terminals, in the order of its topology's first node roles
TERMINALS = {
    "diode": ("n_pos", "n_neg"),
    "bjt": ("collector", "base", "emitter", "substrate"),
    "mosfet": ("drain", "gate", "source", "bulk"),
    "jfet": ("drain", "gate", "source"),
}


def build_system(circuit: Circuit, *, options: Options | None = None) -> NonlinearSystem:
    """The non-linear MNA system of ``circuit`` (see `netc.compiler.nonlinear`).

    Parameters
    ----------
    circuit : Circuit
    options : Options, optional
        Default: the circuit's own ``.options`` (`options_of`).

    Raises
    ------
    CircuitError
        For a model netc cannot reproduce (every error at its ``.model``
        parameter), an instance geometry no model accepts, or a value no
        system can hold (a zero resistance).
    """
    options = options_of(circuit) if options is None else options
    index = Unknowns(circuit, nonlinear=True)
    _check_resistors(circuit, index)
    stamp = Stamp()
    for cls in index.kinds:
        if not KIND_NAMED[cls.kind].nonlinear:
            stamp.extend(STAMPS[cls.kind](index.of(cls), index))
    devices = index.of(Diode, Bjt, Mosfet, Jfet)
    parameters, diagnostics = resolve_models(circuit, devices, options)
    model_of = {id(device): model for device, model in zip(devices, parameters)}
    built = {}
    for kind in DEVICE_MODULES:
        members = [d for d in devices if d.kind == kind]
        if members:
            with np.errstate(divide="ignore", invalid="ignore"):  # a degenerate card (PB = VTO) gives ngspice's inf/nan
                built[kind] = (members, _build(kind, members, [model_of[id(d)] for d in members], options))
    internal = _internal_nodes(devices, built, index.size)
    size = index.size + len(internal)
    groups = []
    for kind, (members, params) in built.items():
        nodes = _node_indices(kind, members, params, index, internal)
        groups.append(DeviceGroup(kind, DEVICE_MODULES[kind], tuple(d.name for d in members), params, nodes,
                                  np.array([d.off for d in members]), _first_guess(kind, members, params)))  # fmt: skip
        _series(stamp, kind, params, nodes)
    behavioural = _behavioural(circuit, index, stamp)
    rows, cols, values = _triplets(stamp.G)
    capacitance = _triplets(stamp.C)
    excitation = np.zeros((size, len(index.sources)))
    for r, c, v in stamp.b:
        keep = r >= 0
        np.add.at(excitation, (r[keep], c[keep]), v[keep])
    voltages = np.zeros(size, dtype=bool)
    voltages[: index.node_count] = True
    voltages[index.size :] = True
    names = index.names + tuple(f"v({name})" for name in internal)
    nodesets = {index.node(ns.node): ns.voltage for ns in circuit.nodesets}
    return NonlinearSystem(
        circuit=circuit,
        unknowns=names,
        voltages=voltages,
        nodes=index.node_count,
        internal=tuple(internal),
        inputs=index.inputs,
        u=np.array([s.dc for s in index.sources], dtype=float),
        conductance=(rows, cols, values),
        excitation=excitation,
        capacitance=capacitance,
        index=index,
        groups=tuple(groups),
        behavioural=tuple(behavioural),
        nodesets=nodesets,
        options=options,
        diagnostics=tuple(diagnostics),
    )


def _check_resistors(circuit: Circuit, index: Unknowns) -> None:
    """Refuse a zero resistance and a non-finite value (every one named, in netlist order).

    Each class's values are tested at once (`_clean`); only a circuit that
    fails takes the pass over the elements that names them.
    """
    if all(_clean(cls, index.of(cls)) for cls in index.kinds if cls.value_field is not None):
        return
    shorts, infinite = [], []
    for e in circuit.elements:
        if isinstance(e, Resistor) and e.resistance == 0:
            shorts.append(error(e.span, f"{e.name} has zero resistance",
                                f"use a 0 V voltage source for a short: V{e.name} {e.n_pos} {e.n_neg} 0"))  # fmt: skip
        value = e.value
        if value is not None and not (math.isfinite(value) if type(value) is float else np.isfinite(value)):
            infinite.append(error(e.span, f"{e.name} has a non-finite value"))
    if shorts or infinite:
        raise CircuitError(*shorts, *infinite)


def _clean(cls: type, members: list) -> bool:
    """Whether every value of ``members`` (all of class ``cls``) is a finite float, and a resistor's not zero."""
    try:  # a selection of the reader's columns gives its values without making the elements
        values = np.fromiter(column(members, cls.value_field), float, len(members))
    except (TypeError, ValueError):  # a value that is not a float (None...): the pass over the elements decides
        return False
    return bool(np.isfinite(values).all()) and (cls is not Resistor or bool(values.all()))


def _triplets(entries) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    if not entries:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64), np.zeros(0)
    rows = np.concatenate([r for r, _, _ in entries])
    cols = np.concatenate([c for _, c, _ in entries])
    values = np.concatenate([v for _, _, v in entries])
    keep = (rows >= 0) & (cols >= 0)
    return rows[keep], cols[keep], values[keep].astype(float)


def _array(values) -> np.ndarray:
    return np.array(values, dtype=float)


def _build(kind: str, members, models, options: Options):
    """The module's ``build`` of the instances' parameters."""
    module = DEVICE_MODULES[kind]
    m = _array([d.m for d in members])
    if kind == "diode":
        area = _array([d.area if d.area is not None else model["AREA"] for d, model in zip(members, models)])
        return module.build(models, area=area, m=m, reltol=options.reltol)
    if kind == "bjt":
        area = _array([d.area for d in members])
        areab = _array([d.areab if d.areab is not None else d.area for d in members])
        areac = _array([d.areac if d.areac is not None else d.area for d in members])
        return module.build(models, area=area, areab=areab, areac=areac, m=m)
    if kind == "jfet":
        return module.build(models, area=_array([d.area for d in members]), m=m)
    try:
        return module.build(
            models,
            width=_array([d.width for d in members]),
            length=_array([d.length for d in members]),
            area_drain=_array([d.area_drain for d in members]),
            area_source=_array([d.area_source for d in members]),
            perimeter_drain=_array([d.perimeter_drain for d in members]),
            perimeter_source=_array([d.perimeter_source for d in members]),
            squares_drain=_array([d.squares_drain for d in members]),
            squares_source=_array([d.squares_source for d in members]),
            m=m,
        )
    except ValueError:
        bad = [d for d, model in zip(members, models) if d.length - 2 * model["LD"] <= 0]
        raise CircuitError(*(error(d.span, f"{d.name}: the effective channel length L - 2 LD is not positive "
                                   f"(L = {d.length:g} m)", "give a longer L, or a smaller LD in its model")
                             for d in bad)) from None  # fmt: skip


def _internal_nodes(devices, built, first: int) -> dict[str, int]:
    """Internal node name (``Q1#b``) -> unknown index, in netlist order, each device's in its topology's order."""
    masks = {}
    for kind, (members, params) in built.items():
        present = params.internal
        roles = [role for role in DEVICE_MODULES[kind].TOPOLOGY.nodes if role.startswith("#")]
        columns = [np.broadcast_to(np.asarray(present[role], dtype=bool), len(members)).tolist() for role in roles]
        for device, flags in zip(members, zip(*columns)):
            masks[id(device)] = [role for role, flag in zip(roles, flags) if flag]
    internal = {}
    for device in devices:
        for role in masks[id(device)]:
            internal[f"{device.name}{role}"] = first + len(internal)
    return internal


def _node_indices(kind: str, members, params, index: Unknowns, internal: dict[str, int]) -> np.ndarray:
    """Each instance's unknown at each node role of its topology: a terminal's node, an internal node's own
    unknown, or, where a device has no such internal node, the terminal's."""
    roles = DEVICE_MODULES[kind].TOPOLOGY.nodes
    terminal = {role: list(map(index.node, map(attrgetter(attribute), members)))
                for role, attribute in zip(roles, TERMINALS[kind])}  # fmt: skip
    nodes = np.empty((len(members), len(roles)), dtype=np.int64)
    names = [device.name for device in members]
    for j, role in enumerate(roles):
        if role.startswith("#"):
            nodes[:, j] = [internal.get(f"{name}{role}", at) for name, at in zip(names, terminal[role[1:]])]
        else:
            nodes[:, j] = terminal[role]
    return nodes


def _series(stamp: Stamp, kind: str, params, nodes: np.ndarray) -> None:
    """The linear series resistances between terminals and internal nodes, as conductances."""
    roles = DEVICE_MODULES[kind].TOPOLOGY.nodes
    for terminal, inner, attribute in SERIES[kind]:
        g = getattr(params, attribute)
        present = g != 0
        if present.any():
            a, b = nodes[present, roles.index(terminal)], nodes[present, roles.index(inner)]
            stamp.conductance("G", a, b, g[present])


def _first_guess(kind: str, members, params) -> np.ndarray:
    """ngspice's first Newton guess of the controls: ``initial``, zero for OFF devices, a MOSFET's IC= when given."""
    guess = DEVICE_MODULES[kind].initial(params).astype(float)
    off = np.array([d.off for d in members])
    guess[off] = 0.0
    if kind == "mosfet":
        for k, device in enumerate(members):
            ic = tuple(device.ic) + (0.0,) * (3 - len(device.ic))
            if not device.off and any(ic):  # ngspice's icVDS, icVGS, icVBS, as vgs, vds, vbs
                guess[k] = (ic[1], ic[0], ic[2])
    return guess


def _behavioural(circuit: Circuit, index: Unknowns, stamp: Stamp) -> list[BehaviouralSource]:
    """Each behavioural source's place in F; a voltage source's branch row and incidence go into ``stamp``."""
    sources = []
    for element in circuit.elements:
        if not isinstance(element, (BehaviouralVoltage, BehaviouralCurrent)):
            continue
        plus, minus = index.node(element.n_pos), index.node(element.n_neg)
        controls = np.array([index.node(c.name) if c.kind == "v" else index.branch(c.name)
                             for c in element.behaviour.controls], dtype=np.int64)  # fmt: skip
        if isinstance(element, BehaviouralVoltage):
            k = index.branch(element.name)
            stamp.incidence(np.array([plus]), np.array([minus]), np.array([k]))
            stamp.voltage_row(np.array([k]), np.array([plus]), np.array([minus]))
            rows, signs = np.array([k]), np.array([-1.0])
        else:
            pairs = [(node, sign) for node, sign in ((plus, 1.0), (minus, -1.0)) if node >= 0]
            rows = np.array([node for node, _ in pairs], dtype=np.int64)
            signs = np.array([sign for _, sign in pairs])
        sources.append(BehaviouralSource(element, rows, signs, controls))
    return sources
