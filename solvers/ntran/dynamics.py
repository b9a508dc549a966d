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
from functools import cached_property

import numpy as np

from netc.compiler.devices import Evaluation
from netc.compiler.devices.compiled import inlined, kernel
from netc.compiler.nonlinear import NonlinearSystem
from netc.compiler.nonlinear.groups import incidence
from netc.compiler.nonlinear.pattern import Pattern

__all__ = ["Dynamics", "MEYER", "extend_charges", "extend_into", "integrate_meyer_into"]

#: device kind -> its charge branches integrated from capacitances (Meyer's), not charges
MEYER = {"mosfet": (0, 1, 2)}


@dataclass(frozen=True, eq=False)
class _GroupCharges:
    """Where one device group's charges act: charge branches -> node roles, and its Meyer branches."""

    scatter: np.ndarray  # node roles x charge branches (+1 at plus, -1 at minus)
    meyer: np.ndarray  # bool per charge branch
    integrated: bool  # whether any branch is Meyer's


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
    group_places : list of netc.compiler.nonlinear.groups.Places
        Per device group, where its stamps go in `pattern` (`netc.compiler.nonlinear.groups.DeviceGroup.places`).
    group_slots : list of ndarray of int
        Per device group, the (N, R, R) slot in `pattern` of each pair of an instance's nodes (-1: ground).
    charge_groups : list
        Per device group, where its charges act and which of its charge branches are Meyer's.
    """

    def __init__(self, system: NonlinearSystem):
        self.system = system
        n = system.size
        r, c, v = system.capacitance
        self.rows = np.unique(r[v != 0]).astype(np.int64)
        self._excitation = np.ascontiguousarray(system.excitation, dtype=float)
        self._linear_states = (*_row_entries(r, c, v, self.rows, n), len(self.rows))
        base = system.pattern
        self.pattern = Pattern(n, np.concatenate([base.rows, r]), np.concatenate([base.cols, c]))
        self.static_slots = self.pattern.slots(base.rows, base.cols)
        self._linear_data = np.zeros(self.pattern.count)
        self._linear_data[self.static_slots] = system.linear_data
        self._c_data = np.zeros(self.pattern.count)
        self.pattern.add(self._c_data, self.pattern.slots(r, c), v)
        self._behaviour_places = []
        for source in system.behavioural:
            slots = self.pattern.slots(source.rows[:, None].repeat(len(source.controls), 1),
                                       source.controls[None, :].repeat(len(source.rows), 0)).ravel()  # fmt: skip
            self._behaviour_places.append((slots[slots >= 0], slots >= 0))  # the slots off ground, and which
        self.charge_groups = []
        for group in system.groups:
            topology = group.topology
            meyer = np.zeros(len(topology.charges), dtype=bool)
            meyer[list(MEYER.get(group.kind, ()))] = True
            self.charge_groups.append(_GroupCharges(incidence(topology, topology.charges), meyer, bool(meyer.any())))
        self.group_places = [group.places(self.pattern) for group in system.groups]
        self.group_slots = [places.slots for places in self.group_places]

    @property
    def sizes(self) -> list[int]:
        """How many states each part contributes: the linear rows, then each group's N x Q charges."""
        return [len(self.rows)] + [len(g) * len(g.topology.charges) for g in self.system.groups]

    @cached_property
    def tolerance(self) -> np.ndarray:
        """Each unknown's absolute tolerance of Newton's step: VNTOL for a voltage, ABSTOL for a current."""
        options = self.system.options
        return np.where(self.system.voltages, options.vntol, options.abstol)

    @property
    def linear_arrays(self) -> tuple:
        """What `base` and `linear_charges` compute from, as the compiled time loop reads it
        (`netc.solvers.ntran.run`): ``(linear_data, c_data, excitation, rows, state rows, state cols,
        state values, count)``."""
        rows, cols, values, count = self._linear_states
        return (self._linear_data, self._c_data, self._excitation, self.rows, rows, cols,
                np.ascontiguousarray(values, dtype=float), count)  # fmt: skip

    def linear_charges(self, x: np.ndarray) -> np.ndarray:
        """The linear charges and fluxes ``(C x)[rows]``: `_linear_charges`' sums in numpy (``bincount`` adds in
        the entries' order too, so to the last bit), since a point's Python calls it once while its kernel,
        called from Python, would be one more compiled entry point to load from numba's cache."""
        rows, cols, values, count = self._linear_states
        sums = np.bincount(rows, weights=values * np.asarray(x, dtype=float)[cols], minlength=count)
        return sums.astype(float, copy=False)  # without entries bincount's zeros are integers

    def device_charges(self, evaluations: list[Evaluation], controls: list[np.ndarray], previous) -> list:
        """Per group, the (N, Q) charges and (N, Q, K) capacitances at the controls ``controls``.

        ``previous`` is, per group, ``(charge, capacitance, controls)`` at the last
        accepted time point (the device's own capacitances there, not their
        means), or None at the first: the Meyer branches are integrated from
        it, and their capacitances are the means of both points'.
        """
        found = []
        for k, (group, evaluation, v) in enumerate(zip(self.charge_groups, evaluations, controls)):
            charge, capacitance = evaluation.charge, evaluation.capacitance
            if previous is not None and group.integrated:
                q0, c0, v0 = previous[k]
                charge, capacitance = _integrate_meyer(charge, capacitance, q0, c0, v, v0, group.meyer)
            found.append((charge, capacitance))
        return found

    def base(self, alpha: float, u: np.ndarray, history: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
        """What one time point's Newton systems share: the linear part's matrix with ``alpha`` times the
        linear charges' (``G + alpha C`` on `pattern`), and the sources ``b u`` less the linear charges'
        history currents (the first part of ``history``)."""
        return _base(self._linear_data, self._c_data, float(alpha), self._excitation,
                     np.ascontiguousarray(u, dtype=float), self.rows, np.ascontiguousarray(history[0], dtype=float))  # fmt: skip

    def newton(self, base: tuple[np.ndarray, np.ndarray], evaluations, behaviours, charges, controls,
               history: list[np.ndarray], alpha: float, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
        """One Newton system ``A x_new = rhs`` on `pattern`: `base` plus every device's and behavioural
        source's stamp at its linearization point.

        Parameters
        ----------
        base : `base` at this time point
        evaluations : per group, its devices' `Evaluation` at ``controls``
        behaviours : per behavioural source, its ``(value, gradient)`` at ``x``
        charges : per group, ``(charge, capacitance)`` at ``controls`` (`device_charges`)
        controls : per group, the (N, K) controls the devices were evaluated at
        history : per part (linear, then each group), the history term of d q/dt:
            ``dq/dt = alpha q + history``
        alpha : the integration formula's coefficient of the new charge [1/s]
        x : the iterate the behavioural sources were evaluated at
        """
        data, rhs = base[0].copy(), base[1].copy()
        for group, places, evaluation, (charge, capacitance), v, past in zip(
            self.system.groups, self.group_places, evaluations, charges, controls, history[1:]
        ):
            # the devices' own currents, and the charges' current alpha (q(v) + Cap (vc(x) - v)) + history
            group.stamp_transient(data, rhs, places, evaluation, (charge, capacitance), v, alpha=alpha,
                                  history=past.reshape(charge.shape))  # fmt: skip
        for source, (slots, kept), (value, gradient) in zip(self.system.behavioural, self._behaviour_places,
                                                              behaviours):  # fmt: skip
            data += np.bincount(slots, weights=np.outer(source.signs, gradient).ravel()[kept], minlength=len(data))
            rhs[source.rows] -= source.signs * (value - gradient @ x[source.controls])
        return data, rhs

    def node_currents(self, currents: list[np.ndarray]) -> np.ndarray:
        """The charges' currents d q/dt at every row, from each part's state currents."""
        n = self.system.size
        total = np.zeros(n)
        total[self.rows] += currents[0]
        for group, dev, current in zip(self.charge_groups, self.system.groups, currents[1:]):
            node = current.reshape(len(dev), -1) @ group.scatter.T
            valid = dev.nodes >= 0
            total += np.bincount(dev.nodes[valid], weights=node[valid], minlength=n)
        return total


def _row_entries(r, c, v, rows, n):
    """The entries of the n x n triplets ``(r, c, v)`` on ``rows`` (ascending), repeats summed, row by row and
    each row's columns ascending: ``(state, col, value)``, ``state`` the entry's row's place in ``rows``."""
    on = np.isin(r, rows)
    keys = r[on] * n + c[on]
    order = np.argsort(keys, kind="stable")
    keys, values = keys[order], v[on][order]
    first = np.flatnonzero(np.concatenate(([True], keys[1:] != keys[:-1]))) if len(keys) else np.zeros(0, np.int64)
    summed = np.add.reduceat(values, first) if len(first) else np.zeros(0)
    keys = keys[first]
    return np.searchsorted(rows, keys // n).astype(np.int64), (keys % n).astype(np.int64), summed.astype(float)


@kernel
def _linear_charges(rows, cols, values, count, x):
    """``(C x)[rows]`` from C's entries on those rows, summed row by row in the entries' order."""
    out = np.zeros(count)
    for k in range(rows.shape[0]):
        out[rows[k]] += values[k] * x[cols[k]]
    return out


@kernel
def _base(linear_data, c_data, alpha, excitation, u, rows, history):
    """`Dynamics.base`: ``linear_data + alpha c_data``, and ``excitation u`` less ``history`` on ``rows``."""
    data = np.empty_like(linear_data)
    for k in range(data.shape[0]):
        data[k] = linear_data[k] + alpha * c_data[k]
    rhs = np.empty(excitation.shape[0])
    for r in range(excitation.shape[0]):
        total = 0.0
        for j in range(excitation.shape[1]):
            total += excitation[r, j] * u[j]
        rhs[r] = total
    for k in range(rows.shape[0]):
        rhs[rows[k]] -= history[k]
    return data, rhs


def _integrate_meyer(charge, capacitance, q0, c0, v, v0, meyer):
    """Copies of ``charge`` and ``capacitance`` integrated on the Meyer branches (`integrate_meyer_into`)."""
    q, cap = np.empty_like(charge), np.empty_like(capacitance)
    integrate_meyer_into(q, cap, charge, capacitance, q0, c0, v, v0, meyer, *capacitance.shape[1:])
    return q, cap


@inlined
def integrate_meyer_into(q, cap, charge, capacitance, q0, c0, v, v0, meyer, charges, controls):
    """``q`` and ``cap``: ``charge`` and ``capacitance``, except that on the Meyer branches the capacitance is
    the mean of both points' and the charge ``q0`` plus that mean times the controls' change since ``v0``.

    ``charges`` and ``controls`` are the (Q, K) of ``capacitance``'s (N, Q, K): the compiled Newton
    iteration passes its kind's constants, which unrolls the loops (`netc.solvers.ntran.kernels`).
    """
    for n in range(capacitance.shape[0]):
        for b in range(charges):
            if not meyer[b]:
                q[n, b] = charge[n, b]
                for k in range(controls):
                    cap[n, b, k] = capacitance[n, b, k]
                continue
            change = 0.0
            for k in range(controls):
                mean = 0.5 * (capacitance[n, b, k] + c0[n, b, k])
                cap[n, b, k] = mean
                change += mean * (v[n, k] - v0[n, k])
            q[n, b] = q0[n, b] + change


def extend_charges(charge, capacitance, v, at):
    """The charges ``charge`` at the controls ``v`` extended by their linearization to the controls ``at``:
    ``charge + capacitance @ (at - v)`` per instance."""
    extended = charge.copy()
    extend_into(extended, capacitance, v, at)
    return extended


@kernel
def extend_into(charge, capacitance, v, at):
    """``charge += capacitance @ (at - v)`` per instance, in place."""
    count, charges, controls = capacitance.shape
    for n in range(count):
        for b in range(charges):
            total = 0.0
            for k in range(controls):
                total += capacitance[n, b, k] * (at[n, k] - v[n, k])
            charge[n, b] += total
