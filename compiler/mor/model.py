"""The reduced model as a named ``StateSpace``: states ``z1 .. zN``, the circuit's inputs and outputs."""

from __future__ import annotations

import numpy as np

from netc.compiler.lti.model import StateSpace
from netc.netlist.circuit import Circuit

from .projection import DenseStateSpace
from .system import MnaSystem

__all__ = ["reduced_state_space", "STATE_PREFIX"]

#: reduced states are named STATE_PREFIX + 1, 2, ...: they are coordinates, not capacitor voltages
STATE_PREFIX = "z"

_METHOD_NAMES = {
    "prima": "PRIMA",
    "balanced": "balanced truncation",
    "prima+balanced": "balanced truncation of a PRIMA model",
}


def _definitions(states: tuple[str, ...], method: str, hankel: np.ndarray | None) -> tuple[str, ...]:
    if method == "prima":
        return tuple(
            f"{z}: PRIMA coordinate {k} (|z|^2/2 is the energy the reduced model stores)"
            for k, z in enumerate(states, 1)
        )
    return tuple(
        f"{z}: balanced coordinate {k} (Hankel singular value {hankel[k - 1]:.6g})" for k, z in enumerate(states, 1)
    )


def reduced_state_space(
    circuit: Circuit,
    system: MnaSystem,
    model: DenseStateSpace,
    *,
    method: str,
    hankel: np.ndarray | None = None,
) -> StateSpace:
    """``model`` named for ``circuit``: x0 = 0, no circuit or descriptor attached (it is not the circuit's own model)."""
    states = tuple(f"{STATE_PREFIX}{k}" for k in range(1, model.order + 1))
    notes = [
        f"reduced by {_METHOD_NAMES[method]} from the {system.size} MNA unknowns; the states are coordinates of the "
        "reduction, not capacitor voltages or inductor currents"
    ]
    if circuit.initial_conditions or any(getattr(e, "ic", None) for e in circuit.elements):
        notes.append("the reduced model starts from rest (x0 = 0): the circuit's initial conditions are not in it")
    return StateSpace(
        model.A,
        model.B,
        model.C,
        model.D,
        states=states,
        inputs=system.inputs,
        outputs=system.outputs,
        definitions=_definitions(states, method, hankel),
        title=system.title,
        notes=notes,
    )
