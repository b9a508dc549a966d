"""The initial state x0 from ``IC=`` and ``.ic``, made consistent with capacitor loops and inductor cutsets."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import scipy.sparse as sp

from netc.netlist import elements as el
from netc.netlist.circuit import GROUND, Circuit
from netc.netlist.diagnostics import Diagnostic, warning

from .candidates import Candidates

__all__ = ["initial_conditions", "initial_state"]


def initial_conditions(circuit: Circuit, candidates: Candidates) -> dict[int, float]:
    """Candidate index -> its initial value: the element's ``IC=``, else for a
    capacitor with a ``.ic`` node the difference of its nodes' ``.ic`` voltages,
    a node without one at 0 V as under ngspice's ``uic`` (whose unknowns are
    zero but for the ``.ic`` nodes): ``.ic v(x)=2`` charges ``C1 x y`` to 2 V."""
    node_ic = {ic.node.lower(): ic.voltage for ic in circuit.initial_conditions}
    node_ic.pop(GROUND, None)
    values = {}
    for i, e in enumerate(candidates.elements):
        if e.ic is not None:
            values[i] = e.ic
        elif isinstance(e, el.Capacitor) and (e.n_pos.lower() in node_ic or e.n_neg.lower() in node_ic):
            values[i] = node_ic.get(e.n_pos.lower(), 0.0) - node_ic.get(e.n_neg.lower(), 0.0)
    return values


def _dense_rows(matrix, rows: list[int]) -> np.ndarray:
    block = matrix[rows]
    return block.toarray() if sp.issparse(block) else np.asarray(block)


def initial_state(
    circuit: Circuit,
    candidates: Candidates,
    selected: Sequence[int],
    K: np.ndarray,
    J0: np.ndarray,
    u0: np.ndarray,
    *,
    rtol: float = 1e-9,
) -> tuple[np.ndarray, tuple[Diagnostic, ...]]:
    """The physical initial state z0 and any warning about inconsistent initial conditions.

    Each candidate obeys q = K z + J0 u. When the given values contradict
    that (two parallel capacitors with different ``IC=``), z0 minimizes the
    capacitance- and inductance-weighted misfit, which is charge (flux)
    conservation, and among such states stays closest to the values given
    for the states themselves.
    """
    given = initial_conditions(circuit, candidates)
    z0 = np.array([given.get(i, 0.0) for i in selected], dtype=float)
    if set(given) <= set(selected):
        return z0, ()
    rows = sorted(given)
    values = np.array([given[i] for i in rows])
    K, J0 = _dense_rows(K, rows), _dense_rows(J0, rows)
    misfit = values - J0 @ u0 - K @ z0
    if np.allclose(misfit, 0.0, atol=1e-12 + rtol * np.abs(values).max()):
        return z0, ()
    elements = [candidates.elements[i] for i in rows]
    weights = np.sqrt(np.abs([e.value for e in elements]))
    z0 = z0 + np.linalg.lstsq(K * weights[:, None], misfit * weights, rcond=None)[0]
    span = next(e.span for i, e in zip(rows, elements) if i not in set(selected))
    names = ", ".join(e.name for e in elements)
    values = ", ".join(f"{candidates.names[i]}(0) = {z:.6g}" for i, z in zip(selected, z0))
    message = (
        f"the initial conditions of {names} contradict each other (they are tied by a capacitor loop "
        f"or an inductor cutset); projected onto a consistent state by charge/flux conservation: {values}"
    )
    return z0, (warning(span, message, "give IC= only to the capacitors and inductors that are states"),)
