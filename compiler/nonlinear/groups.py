"""The instances of one device kind in a non-linear system: their parameters, their nodes, their stamps.

A `DeviceGroup` holds everything the Newton solver and a linearizer need
about, say, every BJT of a circuit: the device module (``build``,
``evaluate``, ``limit``, ``initial``, ``TOPOLOGY`` of `netc.compiler.devices`),
the built parameter arrays, and the unknown index of each node role of each
instance (``nodes``, -1 for ground; an internal node is the terminal itself
where its series resistance is zero). Control voltages, terminal currents,
the stamps of the companion model and ngspice's convergence test are
computed for all instances at once, the per-iteration ones by the compiled
loops of `netc.compiler.nonlinear.kernels`.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from types import ModuleType

import numpy as np

from netc.compiler.devices import Evaluation, Topology, bjt, diode, jfet, mos1

from . import kernels

__all__ = ["DeviceGroup", "Places", "DEVICE_MODULES", "SERIES", "incidence"]

#: element kind (`netc.netlist.kinds`) -> the module of its physics
DEVICE_MODULES: dict[str, ModuleType] = {"diode": diode, "bjt": bjt, "mosfet": mos1, "jfet": jfet}
#: element kind -> (terminal role, internal role, attribute of its series conductance in the built parameters)
SERIES: dict[str, tuple[tuple[str, str, str], ...]] = {
    "diode": (("a", "#a", "series_conductance"),),
    "bjt": (("c", "#c", "collector_conductance"), ("e", "#e", "emitter_conductance")),
    "mosfet": (("d", "#d", "drain_conductance"), ("s", "#s", "source_conductance")),
    "jfet": (("d", "#d", "drain_conductance"), ("s", "#s", "source_conductance")),
}


def incidence(topology: Topology, branches) -> np.ndarray:
    """Node roles x branches: +1 at a branch's plus role, -1 at its minus role."""
    matrix = np.zeros((len(topology.nodes), len(branches)))
    for column, branch in enumerate(branches):
        matrix[topology.nodes.index(branch.plus), column] += 1.0
        matrix[topology.nodes.index(branch.minus), column] -= 1.0
    return matrix


def _ends(topology: Topology, branches) -> np.ndarray:
    """(2, len(branches)): the index of each branch's plus and minus node role."""
    return np.array([[topology.nodes.index(b.plus) for b in branches], [topology.nodes.index(b.minus) for b in branches]],
                    dtype=np.int64).reshape(2, len(branches))  # fmt: skip


@dataclass(frozen=True, eq=False)
class DeviceGroup:
    """The N instances of one device kind.

    Attributes
    ----------
    kind : str
        The element kind: ``diode``, ``bjt``, ``mosfet`` or ``jfet``.
    module : module
        Its physics in `netc.compiler.devices`.
    names : tuple of str
        The instances, in netlist order.
    parameters : object
        The module's ``build`` result (``Diodes``, ``Bjts``, ``Mos1s``, ``Jfets``).
    nodes : ndarray of int, shape (N, R)
        The unknown index of each of ``topology.nodes`` per instance; -1 is ground.
    off : ndarray of bool, shape (N,)
        The instances marked OFF: held at zero control voltages until Newton's second phase.
    first_guess : ndarray, shape (N, K)
        ngspice's first Newton guess of the control voltages (zero for OFF instances).
    """

    kind: str
    module: ModuleType
    names: tuple[str, ...]
    parameters: object
    nodes: np.ndarray
    off: np.ndarray
    first_guess: np.ndarray

    @property
    def topology(self) -> Topology:
        return self.module.TOPOLOGY

    def __len__(self) -> int:
        return len(self.names)

    def voltages(self, x: np.ndarray) -> np.ndarray:
        """The (N, K) control voltages at the unknowns ``x`` (ground at 0): `kernels.control_voltages`'
        differences in numpy (ground's -1 reads the 0 appended), since Python asks for them once per test of
        an iterate, where the kernel would be one more compiled entry point to load from numba's cache."""
        plus, minus = self.control_pair
        grounded = np.append(np.asarray(x, dtype=float), 0.0)
        return grounded[self.nodes[:, plus]] - grounded[self.nodes[:, minus]]

    def limit(self, new: np.ndarray, old: np.ndarray, previous: Evaluation | None) -> tuple[np.ndarray, np.ndarray]:
        """ngspice's step limiting from the controls ``old`` (the last ones evaluated) to ``new``."""
        if self.kind == "mosfet":
            return self.module.limit(self.parameters, new, old, von=previous.vectors["von"])
        return self.module.limit(self.parameters, new, old)

    def limit_and_evaluate(self, new: np.ndarray, old: np.ndarray, previous: Evaluation | None,
                           gmin: float) -> tuple[np.ndarray, np.ndarray, Evaluation]:  # fmt: skip
        """`limit`, then `evaluate` at the limited controls, in one compiled call: ``(v, limited, evaluation)``."""
        if self.kind == "mosfet":
            return self.module.limit_and_evaluate(self.parameters, new, old, von=previous.vectors["von"], gmin=gmin)
        return self.module.limit_and_evaluate(self.parameters, new, old, gmin=gmin)

    def evaluate(self, v: np.ndarray, gmin: float) -> Evaluation:
        """Currents, charges and derivatives at the control voltages ``v``."""
        return self.module.evaluate(self.parameters, v, gmin=gmin)

    def places(self, pattern) -> Places:
        """Where this group's stamps go in a Newton system of the `netc.compiler.nonlinear.pattern.Pattern`
        ``pattern``: computed once per system, read by every iteration's stamps."""
        roles = self.nodes.shape[1]
        return Places(
            self, pattern.slots(self.nodes[:, :, None].repeat(roles, 2), self.nodes[:, None, :].repeat(roles, 1))
        )

    def stamp(self, data: np.ndarray, rhs: np.ndarray, places: Places, evaluation: Evaluation, v: np.ndarray) -> None:
        """Add the companion model at the controls ``v`` into a Newton system ``A x = rhs``, in place.

        ``data`` is A's data on its pattern and ``places`` this group's `places`
        in it: the Jacobian blocks go there, the equivalent currents (the exact
        currents at ``v`` less the Jacobian times ``v``) into ``rhs`` as currents
        leaving their nodes.
        """
        kernels.stamp(data, rhs, places.currents, self.nodes, evaluation.conductance, evaluation.current, v,
                      self.current_ends, 1.0, self._zero_currents)  # fmt: skip

    def stamp_charges(self, data: np.ndarray, rhs: np.ndarray, places: Places, charge: np.ndarray,
                      capacitance: np.ndarray, v: np.ndarray, *, alpha: float, history: np.ndarray) -> None:  # fmt: skip
        """Add the currents of the charges, ``alpha q + history`` linearized at the controls ``v``, as `stamp`.

        ``charge`` (N, Q) and ``capacitance`` (N, Q, K) are the charges and their
        derivatives at ``v``, ``history`` the (N, Q) history term of the
        integration formula (`netc.solvers.ntran.formulas`).
        """
        kernels.stamp(data, rhs, places.charges, self.nodes, capacitance, charge, v, self.charge_ends, alpha,
                      history)  # fmt: skip

    def stamp_transient(self, data: np.ndarray, rhs: np.ndarray, places: Places, evaluation: Evaluation,
                        charges: tuple[np.ndarray, np.ndarray], v: np.ndarray, *, alpha: float,
                        history: np.ndarray) -> None:  # fmt: skip
        """`stamp` and `stamp_charges` (``charges`` is ``(charge, capacitance)``) in one compiled call (a charge on
        a current's node roles stamped with it: the same sums, in another order)."""
        capacitance = charges[1]
        kernels.stamp_transient(data, rhs, self.nodes, evaluation.conductance, evaluation.current, v, places.currents,
                                self.current_ends, self._zero_currents, capacitance, charges[0], places.charges,
                                self.charge_ends, alpha, history, self.charge_partners,
                                *evaluation.conductance.shape[1:], capacitance.shape[1])  # fmt: skip

    def settled(self, evaluation: Evaluation, v: np.ndarray, at: np.ndarray, *, reltol: float, abstol: float,
                skip: np.ndarray | None = None) -> bool:  # fmt: skip
        """ngspice's device test: the currents evaluated at the controls ``v``, extrapolated by the Jacobian
        to the controls ``at``, changed by at most ``reltol`` of the larger plus ``abstol`` (``skip``: the
        instances not tested)."""
        skip = self._tested if skip is None else skip
        return kernels.settled(evaluation.conductance, evaluation.current, v, at, reltol, abstol, skip)

    def companion(self, evaluation: Evaluation, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The Jacobian blocks (N, R, R) and the equivalent currents (N, R) of the linearization at ``v``.

        At the node voltages x the devices draw ``blocks @ x[nodes] + currents``
        from their nodes: the exact currents at ``v``, extended by the
        Jacobian (ngspice's companion model). At ``v`` equal to the controls
        of x, that is the exact current. (`stamp` into the instances' own blocks.)
        """
        count, roles = self.nodes.shape
        blocks, rhs = np.zeros((count, roles, roles)), np.zeros((count, roles))
        local = np.arange(count * roles).reshape(count, roles)
        places = Places(self, np.arange(count * roles * roles).reshape(count, roles, roles))
        kernels.stamp(blocks.ravel(), rhs.ravel(), places.currents, local, evaluation.conductance, evaluation.current,
                      v, self.current_ends, 1.0, self._zero_currents)  # fmt: skip
        return blocks, -rhs

    def currents(self, evaluation: Evaluation) -> np.ndarray:
        """The (N, R) current into each instance at each node role [A] (`netc.compiler.devices.terminal_currents`)."""
        return evaluation.current @ self._branches.T

    @cached_property
    def control_ends(self) -> np.ndarray:
        """(2, K): the node roles at each control branch's plus and minus ends."""
        return _ends(self.topology, self.topology.controls)

    @cached_property
    def control_pair(self) -> tuple[np.ndarray, np.ndarray]:
        """`control_ends`' two rows, contiguous."""
        plus, minus = self.control_ends
        return np.ascontiguousarray(plus), np.ascontiguousarray(minus)

    @cached_property
    def current_ends(self) -> np.ndarray:
        """(2, B): the node roles at each current branch's ends."""
        return _ends(self.topology, self.topology.currents)

    @cached_property
    def charge_ends(self) -> np.ndarray:
        """(2, Q): the node roles at each charge branch's ends."""
        return _ends(self.topology, self.topology.charges)

    @cached_property
    def charge_partners(self) -> np.ndarray:
        """(B,): the charge branch on each current branch's node roles, -1 for none (`kernels.charge_partners`)."""
        return kernels.charge_partners(self.current_ends, self.charge_ends)

    @cached_property
    def _zero_currents(self) -> np.ndarray:
        return np.zeros((len(self), len(self.topology.currents)))

    @cached_property
    def _tested(self) -> np.ndarray:
        """No instance skipped by `settled`."""
        return np.zeros(len(self), dtype=bool)

    @cached_property
    def _branches(self) -> np.ndarray:
        """Node roles x current branches: +1 where a branch's current enters the device, -1 where it leaves."""
        return incidence(self.topology, self.topology.currents)


class Places:
    """Where one group's stamps go in one Newton system's pattern (`DeviceGroup.places`).

    Attributes
    ----------
    slots : ndarray of int, shape (N, R, R)
        The slot of each pair of an instance's node roles; -1 where either is ground.
    currents : ndarray of int, shape (N, B, K, 4)
        The slots of each current branch's derivative by each control
        (`netc.compiler.nonlinear.kernels.targets`), where `DeviceGroup.stamp` adds them.
    charges : ndarray of int, shape (N, Q, K, 4)
        The same for the charge branches (made on first use: only a transient stamps charges).
    """

    __slots__ = ("slots", "currents", "_group", "_charges")

    def __init__(self, group: DeviceGroup, slots: np.ndarray):
        self.slots = np.ascontiguousarray(slots, dtype=np.int64)
        self.currents = kernels.targets(self.slots, group.current_ends, group.control_ends)
        self._group, self._charges = group, None

    @property
    def charges(self) -> np.ndarray:
        if self._charges is None:
            self._charges = kernels.targets(self.slots, self._group.charge_ends, self._group.control_ends)
        return self._charges
