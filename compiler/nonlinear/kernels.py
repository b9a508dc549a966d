"""The compiled loops of a Newton iteration outside the devices: control voltages, stamps, convergence tests.

A Newton iteration of a circuit with a few dozen devices does a few
thousand multiply-adds outside the device equations; written as numpy
calls on (N, R, R) arrays they cost a microsecond of overhead each, many
times the arithmetic. These kernels do that arithmetic in one compiled
loop per device group (`netc.compiler.devices.compiled.kernel`), reading
the topology as index arrays: for each branch of a kind, the node roles
at its plus and minus ends.

A branch's entry ``g`` in a matrix of derivatives with respect to the
control voltages (``conductance`` or ``capacitance``, (N, B, K)) puts
``+g`` at (plus of branch, plus of control), ``-g`` at (plus, minus) and
(minus, plus), ``+g`` at (minus, minus): the node stamp
``incidence(branches) @ g @ incidence(controls).T`` without the zeros.
Ground (node or slot -1) is skipped. Those four slots of every entry are
found once per circuit (`targets`), so that the stamp of each Newton
iteration only scatters. The arithmetic is IEEE's: a runaway
junction's infinite conductance gives an infinite or NaN stamp, which the
linear solve refuses.
"""

from __future__ import annotations

import numpy as np

from netc.compiler.devices.compiled import inlined, kernel

__all__ = ["control_voltages", "targets", "stamp", "stamp_transient", "charge_partners", "settled", "small_step"]


@kernel
def control_voltages(x, nodes, plus, minus):
    """The (N, K) control voltages ``x[nodes[:, plus]] - x[nodes[:, minus]]``, ground (-1) at 0 V."""
    count, controls = nodes.shape[0], plus.shape[0]
    out = np.empty((count, controls))
    for n in range(count):
        for k in range(controls):
            a, b = nodes[n, plus[k]], nodes[n, minus[k]]
            out[n, k] = (x[a] if a >= 0 else 0.0) - (x[b] if b >= 0 else 0.0)
    return out


def targets(slots, ends, columns):
    """Where `stamp` adds each entry (n, b, k) of a group's derivatives: (N, B, K, 4) int32 slots, -1 at ground.

    The slots of (plus of branch, plus of control), (plus, minus), (minus,
    plus) and (minus, minus), from the (N, R, R) ``slots`` of each pair of node
    roles, the (2, B) roles at the branches' ends and the (2, K) at the controls'.
    Found once per group, so numpy's indexing (no kernel to load) is enough.
    """
    plus, minus = ends[0][:, None], ends[1][:, None]
    column_plus, column_minus = columns[0][None, :], columns[1][None, :]
    pairs = [slots[:, plus, column_plus], slots[:, plus, column_minus], slots[:, minus, column_plus],
             slots[:, minus, column_minus]]  # fmt: skip
    return np.stack(pairs, axis=-1).astype(np.int32, order="C")  # half int64's cache: every iteration reads them


@kernel
def stamp(data, rhs, targets, nodes, derivative, value, v, rows, scale, extra):
    """Add one group's linearized branch quantities into a Newton system's ``data`` and ``rhs``, in place.

    The branches carry ``scale * (value + derivative @ (vc - v)) + extra``
    at the control voltages ``vc`` of the new iterate: ``scale * derivative``
    goes into the Jacobian's slots and the constant part
    ``scale * (value - derivative @ v) + extra`` to the right-hand side
    (with the sign of a current leaving the node).

    Parameters
    ----------
    data, rhs : the matrix's data on its pattern and the right-hand side (added to)
    targets : (N, B, K, 4) int, the slots of each entry of ``derivative`` (`targets`)
    nodes : (N, R) int, the unknown of each node role (-1: ground)
    derivative : (N, B, K), value : (N, B), v : (N, K) the controls they were evaluated at
    rows : (2, B) int, the node roles at each branch's plus and minus ends
    scale : float
    extra : (N, B)
    """
    count, branches, controls = derivative.shape
    for n in range(count):
        for b in range(branches):
            constant = value[n, b]
            for k in range(controls):
                g = derivative[n, b, k]
                constant -= g * v[n, k]
                if g == 0.0:  # adding zeros leaves the entries as they are (a device's are half zeros)
                    continue
                g *= scale
                at = targets[n, b, k]
                _add(data, at[0], g)
                _add(data, at[1], -g)
                _add(data, at[2], -g)
                _add(data, at[3], g)
            constant = scale * constant + extra[n, b]
            _add(rhs, nodes[n, rows[0, b]], -constant)
            _add(rhs, nodes[n, rows[1, b]], constant)


@inlined
def stamp_transient(data, rhs, nodes, conductance, current, v, current_targets, current_ends, extra, capacitance,
                    charge, charge_targets, charge_ends, alpha, history, partners, branches, controls, charges):  # fmt: skip
    """`stamp` of a group's currents (scale 1, ``extra`` added) and of its charges' currents (``alpha`` times
    the charge, ``history`` added) in one pass: a transient's Newton iteration.

    A charge on the same two node roles as a current (a junction's
    depletion charge beside its current: ``partners[b]``, the charge branch
    of current branch ``b``, -1 for none) is stamped with it, ``g + alpha c``
    once into the four slots instead of each into them, which saves a
    diode half its scatters and a MOSFET a quarter. ``branches``,
    ``controls`` and ``charges`` are the derivatives' shape (B, K, Q): a
    caller that passes its kind's constants (`netc.solvers.ntran.kernels`)
    has the loops unrolled, a fifth of the stamp's time.
    """
    for n in range(nodes.shape[0]):
        for b in range(branches):
            q = partners[b]
            constant = current[n, b]
            held = charge[n, q] if q >= 0 else 0.0
            for k in range(controls):
                g = conductance[n, b, k]
                constant -= g * v[n, k]
                if q >= 0:
                    c = capacitance[n, q, k]
                    held -= c * v[n, k]
                    g += alpha * c
                if g == 0.0:  # adding zeros leaves the entries as they are (a device's are half zeros)
                    continue
                _scatter(data, current_targets[n, b, k], g)
            constant += extra[n, b]
            if q >= 0:
                constant += alpha * held + history[n, q]
            _add(rhs, nodes[n, current_ends[0, b]], -constant)
            _add(rhs, nodes[n, current_ends[1, b]], constant)
        for b in range(charges):
            if _partnered(partners, b, branches):
                continue
            constant = charge[n, b]
            for k in range(controls):
                g = capacitance[n, b, k]
                constant -= g * v[n, k]
                if g == 0.0:
                    continue
                _scatter(data, charge_targets[n, b, k], alpha * g)
            constant = alpha * constant + history[n, b]
            _add(rhs, nodes[n, charge_ends[0, b]], -constant)
            _add(rhs, nodes[n, charge_ends[1, b]], constant)


def charge_partners(current_ends: np.ndarray, charge_ends: np.ndarray) -> np.ndarray:
    """(B,) int: for each current branch, the charge branch with the same (2,) node roles at its ends (-1: none),
    which `stamp_transient` stamps with it."""
    found = np.full(current_ends.shape[1], -1, dtype=np.int64)
    for b in range(current_ends.shape[1]):
        same = np.flatnonzero((charge_ends[0] == current_ends[0, b]) & (charge_ends[1] == current_ends[1, b]))
        if same.size:
            found[b] = same[0]
    return found


@inlined
def _partnered(partners, q, branches):
    """Whether the charge branch ``q`` is some current branch's partner (stamped with it)."""
    for b in range(branches):
        if partners[b] == q:
            return True
    return False


@inlined
def _scatter(data, at, g):
    """``+g`` at (plus, plus) and (minus, minus) of a derivative's four slots ``at``, ``-g`` at the others."""
    _add(data, at[0], g)
    _add(data, at[1], -g)
    _add(data, at[2], -g)
    _add(data, at[3], g)


@kernel
def _add(target, slot, value):
    if slot >= 0:
        target[slot] += value


@kernel
def settled(conductance, current, v, at, reltol, abstol, skip):
    """ngspice's device test: whether each branch current extrapolated from ``v`` to ``at`` changed by at
    most ``reltol`` of the larger of both plus ``abstol``, the instances where ``skip`` is true aside."""
    count, branches, controls = conductance.shape
    for n in range(count):
        if skip[n]:
            continue
        for b in range(branches):
            change = 0.0
            for k in range(controls):
                change += conductance[n, b, k] * (at[n, k] - v[n, k])
            now = current[n, b]
            if abs(change) > reltol * max(abs(now + change), abs(now)) + abstol:
                return False
    return True


@kernel
def small_step(new, old, reltol, tolerance):
    """Whether every unknown moved by at most ``reltol * max(|new|, |old|) + tolerance``."""
    for i in range(new.shape[0]):
        if not abs(new[i] - old[i]) <= reltol * max(abs(new[i]), abs(old[i])) + tolerance[i]:
            return False
    return True
