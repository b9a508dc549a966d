"""What every device kind returns: branch currents, branch charges and their derivatives, for all instances at once.

A device kind describes itself by a :class:`Topology`: the roles of its
nodes, the branches whose voltages control it, the branches its currents
flow in and the branches its charges sit on. One call of the kind's
``evaluate`` returns an :class:`Evaluation` whose arrays have one row per
instance, so a Newton solver or an MNA linearizer stamps every device of
every kind with the same few lines (:func:`node_matrix` shows how).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

__all__ = ["Branch", "Topology", "Evaluation", "Vectors", "Transconductance", "jacobian_terms", "terminal_currents",
           "node_matrix"]  # fmt: skip


@dataclass(frozen=True)
class Branch:
    """A named pair of node roles; its voltage is ``v(plus) - v(minus)``.

    A current on a branch flows from ``plus`` through the device to ``minus``;
    a charge on a branch sits at ``plus`` (and its opposite at ``minus``).
    """

    name: str
    plus: str
    minus: str


@dataclass(frozen=True)
class Topology:
    """The shape of one device kind.

    Attributes
    ----------
    nodes : tuple of str
        Node roles: the card's terminals (``"c", "b", "e", "s"``), then the
        internal nodes of series resistances, written ``"#c"``. An internal node
        of instance Q1 is the circuit node ``Q1#c``; where the resistance is zero
        it is the terminal itself (the device's ``internal`` masks say which).
    controls : tuple of Branch
        The voltages the device's currents and charges depend on, in the order
        of the last axis of ``conductance`` and ``capacitance``.
    currents : tuple of Branch
        The branches of ``Evaluation.current``.
    charges : tuple of Branch
        The branches of ``Evaluation.charge``. The state of a charge branch is
        its voltage, named ``v_<device>.<branch>`` (``v_<device>`` for a kind
        with one charge branch).
    """

    nodes: tuple[str, ...]
    controls: tuple[Branch, ...]
    currents: tuple[Branch, ...]
    charges: tuple[Branch, ...]

    def state_names(self, device: str) -> list[str]:
        """The state name of each charge branch of instance ``device``."""
        if len(self.charges) == 1:
            return [f"v_{device}"]
        return [f"v_{device}.{branch.name}" for branch in self.charges]


@dataclass(frozen=True, eq=False)
class Evaluation:
    """N instances of one device kind evaluated at their control voltages.

    Every array's first axis is the instance; signs are physical (a PNP's or a
    PMOS's currents are negative where an NPN's or NMOS's are positive).

    Attributes
    ----------
    current : ndarray, shape (N, B)
        Current on each of the topology's current branches [A].
    conductance : ndarray, shape (N, B, K)
        Exact derivative of each current with respect to each control voltage [S].
    charge : ndarray, shape (N, Q)
        Charge on each charge branch [C].
    capacitance : ndarray, shape (N, Q, K)
        Derivative of each charge with respect to each control voltage [F]
        (for the MOSFET's Meyer capacitances, which are not derivatives of a
        charge, the capacitance ngspice uses; see :mod:`netc.compiler.devices.mos1`).
    small_signal : ndarray, shape (N, B, K)
        The conductances ngspice's ``.ac`` uses: ``conductance`` itself, except
        where ngspice linearises a bias-dependent element as a plain
        conductance (the BJT's base resistance) or leaves one out (the BJT's
        substrate diode).
    vectors : mapping of str to ndarray
        ngspice 39's ``.op`` device vectors by their lower-case names (``"id"``,
        ``"gm"``, ...), each of shape (N,), with ngspice's own sign conventions.
    """

    current: np.ndarray
    conductance: np.ndarray
    charge: np.ndarray
    capacitance: np.ndarray
    small_signal: np.ndarray
    vectors: Mapping[str, np.ndarray]


class Vectors(Mapping):
    """The ``.op`` vectors of an evaluation: the rows of one (V, N) array, by name.

    A device kernel writes every vector into one array as it evaluates;
    naming its rows costs nothing until a vector is read, and Newton's
    method reads at most one of them per iteration.

    Parameters
    ----------
    names : tuple of str
        The name of each row, in row order.
    rows : ndarray, shape (V, N)
    """

    __slots__ = ("_names", "_rows")

    def __init__(self, names: tuple[str, ...], rows: np.ndarray):
        self._names, self._rows = names, rows

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self._rows[self._names.index(name)]
        except ValueError:
            raise KeyError(name) from None

    def __iter__(self):
        return iter(self._names)

    def __len__(self) -> int:
        return len(self._names)


@dataclass(frozen=True, eq=False)
class Transconductance:
    """One term of a kind's small-signal stamp: a current ``value * v(control)`` on ``branch``, for N instances.

    ``branch`` and ``control`` join node roles of the kind's topology but
    need not be its branches: a FET's channel conductance is the term whose
    control is the channel itself. A kind whose currents ngspice stamps in
    other terms than the topology's controls (gm controlled by v_gs and gds
    across the channel, where the controls are v_gs and v_gd) gives its
    stamp in ngspice's terms, so that each matrix entry is the sum ngspice
    makes and not the difference of two larger numbers: ``(gm + gds) -
    gds`` loses ``gm`` beside a large ``gds``.

    Attributes
    ----------
    branch : Branch
        The current flows from ``branch.plus`` through the device to ``branch.minus``.
    control : Branch
    value : ndarray, shape (N,)
        [S]; zero where the term is absent.
    """

    branch: Branch
    control: Branch
    value: np.ndarray


def jacobian_terms(topology: Topology, jacobian: np.ndarray) -> tuple[Transconductance, ...]:
    """The stamp of a (N, B, K) branch Jacobian as it stands: one term per current branch and control, where not zero."""
    return tuple(
        Transconductance(branch, control, jacobian[:, b, c])
        for b, branch in enumerate(topology.currents)
        for c, control in enumerate(topology.controls)
        if jacobian[:, b, c].any()
    )


def terminal_currents(topology: Topology, current: np.ndarray) -> np.ndarray:
    """The (N, n) current into the device at each node of ``topology.nodes``, from ``Evaluation.current``.

    Each branch's current enters at its plus node and leaves at its minus
    node, so every row sums to zero (Kirchhoff's current law for the device).
    """
    return current @ _incidence(topology.nodes, topology.currents).T


def node_matrix(topology: Topology, jacobian: np.ndarray, *, charges: bool = False) -> np.ndarray:
    """The (N, n, n) node form of a branch Jacobian, nodes in ``topology.nodes`` order.

    With ``Evaluation.conductance`` (or ``small_signal``) it is
    ``d(current leaving each node into the device)/d(node voltage)``; with
    ``Evaluation.capacitance`` and ``charges=True``, ``d(charge at each
    node)/d(node voltage)``. This is the matrix an MNA stamp adds at the
    instance's node indices.
    """
    branches = topology.charges if charges else topology.currents
    incidence = _incidence(topology.nodes, branches)
    controls = _incidence(topology.nodes, topology.controls)
    return np.einsum("ib,nbk,jk->nij", incidence, jacobian, controls)


def _incidence(nodes: tuple[str, ...], branches: tuple[Branch, ...]) -> np.ndarray:
    matrix = np.zeros((len(nodes), len(branches)))
    for column, branch in enumerate(branches):
        matrix[nodes.index(branch.plus), column] += 1.0
        matrix[nodes.index(branch.minus), column] -= 1.0
    return matrix
