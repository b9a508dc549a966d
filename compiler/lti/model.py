"""The compiled state-space model: named (A, B, C, D) with what each state means."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from netc.netlist.elements import IndependentSource

__all__ = ["Elimination", "StateSpace"]


@dataclass(frozen=True)
class Elimination:
    """A capacitor or inductor that is not a state, and why."""

    element: str
    reason: str

    def to_json(self) -> dict:
        return {"element": self.element, "reason": self.reason}


def _matrix(value, rows: int, cols: int, name: str):
    if sp.issparse(value):
        matrix = sp.csr_array(value, dtype=float)
    else:
        matrix = np.array(value, dtype=float)
        if matrix.size == 0:
            matrix = np.zeros((rows, cols))
    if matrix.shape != (rows, cols):
        raise ValueError(f"{name} has shape {matrix.shape}, expected {(rows, cols)}")
    return matrix


class StateSpace:
    """x' = A x + B u,  y = C x + D u, with states, inputs and outputs named.

    States are capacitor voltages (``v_C1`` = v(n+) - v(n-)) and inductor
    currents (``i_L1``) in netlist order; inputs are the independent sources;
    outputs are signals such as ``v(2)`` or ``i(R1)``. Matrices are 2-D
    float64 arrays (scipy.sparse for large circuits); an empty dimension has
    size 0, never a squeezed shape.

    When a voltage source closes a capacitor loop (or a current source an
    inductor cutset) the physical states obey x' = A x + B u + B1 u'; the
    model then uses x~ = x - ``input_shift`` u, which removes u', and
    ``notes`` says so. ``x0`` is the initial value of the model's own state.

    Parameters
    ----------
    A, B, C, D : array_like or sparse, shapes (n, n), (n, m), (p, n), (p, m)
    states, inputs, outputs : names of the n states, m inputs and p outputs
    x0 : initial state, length n (zeros when omitted)
    eliminated : the capacitors and inductors that are not states
    definitions : for each state, what it is in circuit terms (``v_C1 = v(2) - v(3)``)
    input_shift : (n, m) matrix of the change of state, or None
    sources : the source elements behind ``inputs`` (for responses)
    title : the netlist's title
    notes : remarks about the model worth showing to its reader
    diagnostics : warnings the compilation gave (``netlist.Diagnostic``)
    circuit : the flattened ``netlist.Circuit`` the model was compiled from, or None
    descriptor : the MNA ``Descriptor`` the model was reduced from, or None
    state_map : (n, N) sparse matrix giving the physical states from the MNA
        unknowns, z = state_map @ x (so x~ = z - input_shift u), or None
    """

    def __init__(
        self,
        A,
        B,
        C,
        D,
        *,
        states,
        inputs,
        outputs,
        x0=None,
        eliminated=(),
        definitions=(),
        input_shift=None,
        sources: tuple[IndependentSource, ...] = (),
        title: str = "",
        notes=(),
        diagnostics=(),
        circuit=None,
        descriptor=None,
        state_map=None,
    ):
        self.states = tuple(states)
        self.inputs = tuple(inputs)
        self.outputs = tuple(outputs)
        n, m, p = len(self.states), len(self.inputs), len(self.outputs)
        self.A = _matrix(A, n, n, "A")
        self.B = _matrix(B, n, m, "B")
        self.C = _matrix(C, p, n, "C")
        self.D = _matrix(D, p, m, "D")
        self.x0 = np.zeros(n) if x0 is None else np.asarray(x0, dtype=float).reshape(n)
        self.eliminated = tuple(eliminated)
        self.definitions = tuple(definitions)
        self.input_shift = None if input_shift is None else _matrix(input_shift, n, m, "input_shift")
        self.sources = tuple(sources)
        self.title = title
        self.notes = tuple(notes)
        self.diagnostics = tuple(diagnostics)
        self.circuit = circuit
        self.descriptor = descriptor
        self.state_map = state_map

    @property
    def shape(self) -> tuple[int, int, int]:
        """(states, inputs, outputs)."""
        return len(self.states), len(self.inputs), len(self.outputs)

    @property
    def is_sparse(self) -> bool:
        return sp.issparse(self.A)

    def dense(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(A, B, C, D) as dense arrays."""
        return tuple(m.toarray() if sp.issparse(m) else m for m in (self.A, self.B, self.C, self.D))

    def to_json(self) -> dict:
        """The ``compile`` JSON shape of DESIGN.md (extra keys: definitions, notes, input_shift)."""
        A, B, C, D = self.dense()
        data = {
            "title": self.title,
            "states": list(self.states),
            "inputs": list(self.inputs),
            "outputs": list(self.outputs),
            "A": A.tolist(),
            "B": B.tolist(),
            "C": C.tolist(),
            "D": D.tolist(),
            "x0": self.x0.tolist(),
            "eliminated": [e.to_json() for e in self.eliminated],
            "definitions": list(self.definitions),
            "notes": list(self.notes),
        }
        if self.input_shift is not None:
            shift = self.input_shift
            data["input_shift"] = (shift.toarray() if sp.issparse(shift) else shift).tolist()
        return data

    def to_scipy(self):
        """A ``scipy.signal.StateSpace`` (dense) with the same matrices; scipy keeps no names."""
        import scipy.signal

        return scipy.signal.StateSpace(*self.dense())

    def to_control(self):
        """A python-control ``StateSpace`` with the state, input and output names.

        python-control refuses ``.`` in names; it is written ``:`` (see
        ``netc.compiler.exporters.names``).
        """
        import control

        from netc.compiler.exporters.names import control_name

        return control.ss(
            *self.dense(),
            states=[control_name(s) for s in self.states],
            inputs=[control_name(s) for s in self.inputs],
            outputs=[control_name(s) for s in self.outputs],
            name=control_name(self.title) if self.title else None,
        )

    def dual(self) -> StateSpace:
        """The dual model (A^T, C^T, B^T, D^T): inputs and outputs swap roles."""
        from .realization import dual

        return dual(self)

    def minimal(self, *, rtol: float = 1e-10) -> StateSpace:
        """The controllable and observable part (Kalman decomposition), with the same transfer function."""
        from .kalman import minimal_model

        return minimal_model(self, rtol=rtol)

    def _repr_latex_(self) -> str:
        from netc.compiler.exporters.latex import model_latex

        return model_latex(self)

    def __repr__(self) -> str:
        n, m, p = self.shape
        return f"<StateSpace {self.title!r}: {n} states, {m} inputs, {p} outputs>"
