"""The ``spice`` export of a model that has no circuit of its own (a reduced model): a subcircuit of its equations.

A circuit's model is written back as the circuit itself
(``netc.compiler.exporters.spice``). A reduced model's states are
coordinates of the reduction, with no element behind them, so it is
written as the analog computer of x' = A x + B u, y = C x + D u: each
state ``z_i`` is the voltage of a node across a 1 F capacitor, fed by one
voltage-controlled current source per nonzero entry of A and B (the
capacitor's current is x_i'), and each output a voltage-controlled voltage
source whose linear ``POLY`` sums its row of C and D. Inputs and outputs are
the subcircuit's pins, each a voltage to ground: input k's value (in volts
for a voltage source, in amperes for a current source) is the voltage of
pin ``u_k``, output j the voltage of pin ``y_j``, as the header's comment
lists them. ngspice and netc read it (``X1 u1 0 y1 name``, as any
subcircuit); the model's numbers are written exactly.
"""

from __future__ import annotations

import numpy as np

from .numbers import dense, exact

__all__ = ["model_spice"]


def model_spice(model, *, name: str = "reduced") -> str:
    """The ``.subckt`` ``name`` realizing ``model``'s state equations (see the module docstring).

    Raises
    ------
    ValueError
        For a model whose equations need the inputs' derivatives (an
        ``input_shift``): a subcircuit of integrators cannot take them.

    Examples
    --------
    >>> from netc.compiler.lti.model import StateSpace
    >>> m = StateSpace([[-2.0]], [[1.0]], [[3.0]], [[0.0]], states=["z1"], inputs=["V1"], outputs=["v(2)"])
    >>> print(model_spice(m, name="rc"))  # doctest: +NORMALIZE_WHITESPACE
    * x' = A x + B u, y = C x + D u, written by netc: 1 state, 1 input, 1 output
    * pin u1: V1
    * pin y1: v(2)
    .subckt rc u1 y1
    Cz1 z1 0 1
    Ga1_1 0 z1 z1 0 -2.0
    Gb1_1 0 z1 u1 0 1.0
    Ey1 y1 0 POLY(1) z1 0 0 3.0
    .ends rc
    <BLANKLINE>
    """
    if model.input_shift is not None and np.any(model.input_shift):
        raise ValueError("this model's equations need its inputs' derivatives (an input shift): no SPICE subcircuit")
    A, B, C, D = (dense(m) for m in (model.A, model.B, model.C, model.D))
    n, m, p = A.shape[0], B.shape[1], C.shape[0]
    states = [f"z{i + 1}" for i in range(n)]
    pins = [f"u{k + 1}" for k in range(m)] + [f"y{j + 1}" for j in range(p)]
    plural = lambda count, word: f"{count} {word}{'' if count == 1 else 's'}"  # noqa: E731
    lines = [
        f"* x' = A x + B u, y = C x + D u, written by netc: {plural(n, 'state')}, {plural(m, 'input')}, "
        f"{plural(p, 'output')}"
    ]
    if model.title.strip():
        lines.append(f"* of: {model.title.strip()}")
    lines += [f"* pin u{k + 1}: {label}" for k, label in enumerate(model.inputs)]
    lines += [f"* pin y{j + 1}: {label}" for j, label in enumerate(model.outputs)]
    lines.append(f".subckt {name} {' '.join(pins)}")
    for i, state in enumerate(states):
        lines.append(f"C{state} {state} 0 1")
        lines += [f"Ga{i + 1}_{j + 1} 0 {state} {states[j]} 0 {exact(A[i, j])}" for j in np.flatnonzero(A[i])]
        lines += [f"Gb{i + 1}_{k + 1} 0 {state} u{k + 1} 0 {exact(B[i, k])}" for k in np.flatnonzero(B[i])]
    for j in range(p):
        controls = [(states[i], C[j, i]) for i in np.flatnonzero(C[j])]
        controls += [(f"u{k + 1}", D[j, k]) for k in np.flatnonzero(D[j])]
        if not controls:
            lines.append(f"Ey{j + 1} y{j + 1} 0 0 0 0")  # (an output the model never moves)
            continue
        nodes = " ".join(f"{node} 0" for node, _ in controls)
        gains = " ".join(exact(value) for _, value in controls)
        lines.append(f"Ey{j + 1} y{j + 1} 0 POLY({len(controls)}) {nodes} 0 {gains}")
    lines.append(f".ends {name}")
    return "\n".join(lines) + "\n"
