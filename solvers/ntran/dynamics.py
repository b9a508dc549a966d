"""The charges and fluxes of a non-linear circuit: what its transient integrates, d q(x)/dt + F(x, t) = 0.

`netc.compiler.nonlinear.NonlinearSystem` holds F (capacitors open,
inductors shorted). The dynamic part is added here, in charge form so that
charge is conserved whatever the step: the linear capacitors' and
inductors' stamps (`netc.compiler.mna.stamps`, the C matrix) give the
linear charges and fluxes ``C x`` once, one per row that has any; each
device's charge branches (`netc.compiler.devices.Evaluation.charge`) give
its charges at every evaluation. A MOSFET's Meyer capacitances are not the
derivatives of a charge: as ngspice does, its gate charges are integrated
from one time point to the next with the mean of the capacitances at both
(``q_n = q_{n-1} + (C_n + C_{n-1})/2 (v_n - v_{n-1})``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from netc.compiler.devices import Evaluation
from netc.compiler.mna.stamps import STAMPS, Stamp
from netc.compiler.mna.unknowns import Unknowns
from netc.compiler.nonlinear import NonlinearSystem
from netc.compiler.nonlinear.groups import incidence
from netc.compiler.nonlinear.pattern import Pattern
from netc.netlist.kinds import KIND_NAMED

__all__ = ["Dynamics", "MEYER"]

#: device kind -> its charge branches integrated from capacitances (Meyer's), not charges
MEYER = {"mosfet": (0, 1, 2)}


@dataclass(frozen=True, eq=False)
class _GroupCharges:
    """Where one device group's charges act: charge branches -> node roles, and its Meyer branches."""

    scatter: np.ndarray  # node roles x charge branches (+1 at plus, -1 at minus)
    controls: np.ndarray  # control branches x node roles
    meyer: np.ndarray  # bool per charge branch


class Dynamics:
    """The linear C matrix and the device charges of ``system``, on a Jacobian pattern that holds both.

    Attributes
    ----------
    system : NonlinearSystem
    pattern : Pattern
        ``system.pattern`` plus the linear C matrix's positions.
    static_slots : ndarray of int
        Where each slot of ``system.pattern`` sits in ``pattern``.
    rows : ndarray of int
        The rows with a linear charge or flux (one linear state each).
    """

    def __init__(self, system: NonlinearSystem):
        self.system = system
        index = Unknowns(system.circuit, nonlinear=True)
        stamp = Stamp()
        for cls in index.kinds:
            if not KIND_NAMED[cls.kind].nonlinear:
                stamp.extend(STAMPS[cls.kind](index.of(cls), index))
        import scipy.sparse as sp

        if stamp.C:
            r = np.concatenate([t[0] for t in stamp.C])
            c = np.concatenate([t[1] for t in stamp.C])
            v = np.concatenate([t[2] for t in stamp.C]).astype(float)
            keep = (r >= 0) & (c >= 0)
            r, c, v = r[keep], c[keep], v[keep]
        else:
            r = c = np.zeros(0, dtype=np.int64)
            v = np.zeros(0)
        n = system.size
        self.capacitance = sp.csr_matrix((v, (r, c)), shape=(n, n))
        self.rows = np.unique(r[v != 0]) if len(r) else np.zeros(0, dtype=np.int64)
        self._linear_states = self.capacitance[self.rows]
        base = system.pattern
        self.pattern = Pattern(n, np.concatenate([base.rows, r]), np.concatenate([base.cols, c]))
        self.static_slots = self.pattern.slots(base.rows, base.cols)
        self._c_slots = self.pattern.slots(r, c)
        self._c_values = v
        self._groups = []
        self._group_slots = []
        for group in system.groups:
            topology = group.topology
            meyer = np.zeros(len(topology.charges), dtype=bool)
            meyer[list(MEYER.get(group.kind, ()))] = True
            self._groups.append(
                _GroupCharges(incidence(topology, topology.charges), incidence(topology, topology.controls).T, meyer)
            )
            roles = group.nodes.shape[1]
            self._group_slots.append(self.pattern.slots(group.nodes[:, :, None].repeat(roles, 2),
                                                        group.nodes[:, None, :].repeat(roles, 1)))  # fmt: skip

    @property
    def sizes(self) -> list[int]:
        """How many states each part contributes: the linear rows, then each group's N x Q charges."""
        return [len(self.rows)] + [len(g) * len(g.topology.charges) for g in self.system.groups]

    def linear_charges(self, x: np.ndarray) -> np.ndarray:
        """The linear charges and fluxes ``(C x)[rows]``."""
        return self._linear_states @ x

    def device_charges(self, evaluations: list[Evaluation], controls: list[np.ndarray], previous) -> list:
        """Per group, the (N, Q) charges and (N, Q, K) capacitances at the controls ``controls``.

        ``previous`` is, per group, ``(charge, capacitance, controls)`` at the last
        accepted time point (the device's own capacitances there, not their
        means), or None at the first: the Meyer branches are integrated from
        it, and their capacitances are the means of both points'.
        """
        found = []
        for k, (group, evaluation, v) in enumerate(zip(self._groups, evaluations, controls)):
            charge, capacitance = evaluation.charge.copy(), evaluation.capacitance.copy()
            if group.meyer.any() and previous is not None:
                q0, c0, v0 = previous[k]
                mean = 0.5 * (capacitance[:, group.meyer] + c0[:, group.meyer])
                charge[:, group.meyer] = q0[:, group.meyer] + np.einsum("nqk,nk->nq", mean, v - v0)
                capacitance[:, group.meyer] = mean
            found.append((charge, capacitance))
        return found

    def stamp(self, data: np.ndarray, rhs: np.ndarray, currents: list[np.ndarray], charges: list, controls,
              alpha: float) -> None:  # fmt: skip
        """Add the charges' currents, linearized at the device controls, to one Newton system, in place.

        Parameters
        ----------
        data, rhs : the Newton matrix on `pattern` and right-hand side ``A x = rhs``
        currents : per part (linear, then each group), the history term of d q/dt:
            ``dq/dt = alpha q + history``
        charges : per group, ``(charge, capacitance)`` at ``controls``
        controls : per group, the (N, K) controls the devices were evaluated at
        alpha : the integration formula's coefficient of the new charge [1/s]
        """
        n = self.system.size
        self.pattern.add(data, self._c_slots, alpha * self._c_values)
        rhs[self.rows] -= currents[0]
        for group, dev, slots, history, (charge, capacitance), v in zip(
            self._groups, self.system.groups, self._group_slots, currents[1:], charges, controls
        ):
            blocks = alpha * (group.scatter @ capacitance) @ group.controls
            self.pattern.add(data, slots, blocks)
            # i = alpha (q(v) + Cap (vc(x) - v)) + history: the constant part goes to the right
            constant = alpha * (charge - np.einsum("nqk,nk->nq", capacitance, v)) + history.reshape(charge.shape)
            node_currents = constant @ group.scatter.T
            valid = dev.nodes >= 0
            rhs -= np.bincount(dev.nodes[valid], weights=node_currents[valid], minlength=n)

    def node_currents(self, currents: list[np.ndarray]) -> np.ndarray:
        """The charges' currents d q/dt at every row, from each part's state currents."""
        n = self.system.size
        total = np.zeros(n)
        total[self.rows] += currents[0]
        for group, dev, current in zip(self._groups, self.system.groups, currents[1:]):
            node = current.reshape(len(dev), -1) @ group.scatter.T
            valid = dev.nodes >= 0
            total += np.bincount(dev.nodes[valid], weights=node[valid], minlength=n)
        return total
