"""The instances of one device kind in a non-linear system: their parameters, their nodes, their stamps.

A `DeviceGroup` holds everything the Newton solver and a linearizer need
about, say, every BJT of a circuit: the device module (``build``,
``evaluate``, ``limit``, ``initial``, ``TOPOLOGY`` of `netc.compiler.devices`),
the built parameter arrays, and the unknown index of each node role of each
instance (``nodes``, -1 for ground; an internal node is the terminal itself
where its series resistance is zero). Control voltages, terminal currents
and the Jacobian blocks are computed for all instances at once.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from types import ModuleType

import numpy as np

from netc.compiler.devices import Evaluation, Topology, bjt, diode, jfet, mos1

__all__ = ["DeviceGroup", "DEVICE_MODULES", "SERIES", "incidence"]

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
        """The (N, K) control voltages at the unknowns ``x`` (ground at 0)."""
        extended = np.append(x, 0.0)
        return extended[self.nodes] @ self._controls.T

    def limit(self, new: np.ndarray, old: np.ndarray, previous: Evaluation | None) -> tuple[np.ndarray, np.ndarray]:
        """ngspice's step limiting from the controls ``old`` (the last ones evaluated) to ``new``."""
        if self.kind == "mosfet":
            return self.module.limit(self.parameters, new, old, von=previous.vectors["von"])
        return self.module.limit(self.parameters, new, old)

    def evaluate(self, v: np.ndarray, gmin: float) -> Evaluation:
        """Currents, charges and derivatives at the control voltages ``v``."""
        return self.module.evaluate(self.parameters, v, gmin=gmin)

    def companion(self, evaluation: Evaluation, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The Jacobian blocks (N, R, R) and the equivalent currents (N, R) of the linearization at ``v``.

        At the node voltages x the devices draw ``blocks @ x[nodes] + currents``
        from their nodes: the exact currents at ``v``, extended by the
        Jacobian (ngspice's companion model). At ``v`` equal to the controls
        of x, that is the exact current. (`netc.compiler.devices.node_matrix`
        and ``terminal_currents``, with the incidences computed once.)
        """
        conductance = evaluation.conductance
        with np.errstate(over="ignore", invalid="ignore"):  # a runaway junction: inf, caught by the linear solve
            blocks = (self._branches @ conductance) @ self._controls
            linear = (conductance @ v[:, :, None])[:, :, 0]
            return blocks, (evaluation.current - linear) @ self._branches.T

    def currents(self, evaluation: Evaluation) -> np.ndarray:
        """The (N, R) current into each instance at each node role [A] (`netc.compiler.devices.terminal_currents`)."""
        return evaluation.current @ self._branches.T

    @cached_property
    def _controls(self) -> np.ndarray:
        """Control branches x node roles: a control voltage is this times the node voltages."""
        return incidence(self.topology, self.topology.controls).T

    @cached_property
    def _branches(self) -> np.ndarray:
        """Node roles x current branches: +1 where a branch's current enters the device, -1 where it leaves."""
        return incidence(self.topology, self.topology.currents)
