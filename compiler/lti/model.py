"""The state-space model: named (A, B, C, D) with what each state means; its dual, its minimal part, its sub-models.

The model is the system only. How a circuit's model was compiled (the
circuit, its MNA descriptor, the eliminated capacitors and inductors, the
warnings) is its compilation's, ``netc.compiler.compilation``.
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from netc.compiler.report.terms import signed_sum

from .minimal import checked_projection
from .signals import NamedSignals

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


def _dense(matrix) -> np.ndarray:
    return matrix.toarray() if sp.issparse(matrix) else matrix


def _combination(row: np.ndarray, names: Sequence[str]) -> str:
    """``-0.7071067812 v_C1 - 0.7071067812 i_L1``: one row of a projection, its rounding noise left out."""
    scale = np.abs(row).max(initial=0.0)
    return signed_sum((0.0 if abs(v) <= 1e-12 * scale else v, name) for v, name in zip(row, names))


def _dual_name(name: str) -> str:
    return name[:-1] if name.endswith("'") else name + "'"


class StateSpace(NamedSignals):
    """x' = A x + B u,  y = C x + D u, with states, inputs and outputs named.

    States are capacitor voltages (``v_C1`` = v(n+) - v(n-)) and inductor
    currents (``i_L1``) in netlist order for a circuit's model, ``q1 ... qn``
    for a realization; inputs are the independent sources; outputs are
    signals such as ``v(2)`` or ``i(R1)``. Matrices are 2-D float64 arrays
    (scipy.sparse for large circuits); an empty dimension has size 0, never
    a squeezed shape. Names are looked up with ``find_input``,
    ``input_index`` and the like (``netc.compiler.lti.signals``).

    When a voltage source closes a capacitor loop (or a current source an
    inductor cutset) the physical states z obey z' = A z + B u + B1 u'; the
    model then uses x~ = z - ``input_shift`` u, which removes u'. ``x0`` is
    the initial value of the model's own state.

    Parameters
    ----------
    A, B, C, D : array_like or sparse, shapes (n, n), (n, m), (p, n), (p, m)
    states, inputs, outputs : names of the n states, m inputs and p outputs
    x0 : initial state, length n (zeros when omitted)
    title : the system's name (a circuit's title)
    definitions : for each state, what it is (``v_C1 = v(2) - v(3)``, ``q1 = xi, where Q(D) xi = x``)
    notes : remarks about the model worth showing to its reader
    input_shift : (n, m) matrix G of the change of state x~ = z - G u, or None

    Attributes
    ----------
    eliminated : the capacitors and inductors that are not states (none but
        in a circuit's model, ``netc.compiler.compilation.CircuitModel``)
    """

    eliminated: tuple[Elimination, ...] = ()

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
        title: str = "",
        definitions=(),
        notes=(),
        input_shift=None,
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
        self.title = title
        self.definitions = tuple(definitions)
        self.notes = tuple(notes)
        self.input_shift = None if input_shift is None else _matrix(input_shift, n, m, "input_shift")

    @property
    def shape(self) -> tuple[int, int, int]:
        """(states, inputs, outputs)."""
        return len(self.states), len(self.inputs), len(self.outputs)

    @property
    def is_sparse(self) -> bool:
        return sp.issparse(self.A)

    def dense(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(A, B, C, D) as dense arrays."""
        return tuple(_dense(m) for m in (self.A, self.B, self.C, self.D))

    def select(self, inputs: Sequence[str] | None = None, outputs: Sequence[str] | None = None) -> StateSpace:
        """The same model with only ``inputs`` and ``outputs`` (names, any case; None keeps them all), states unchanged.

        Raises
        ------
        CircuitError
            For a name the model does not have (with a did-you-mean hint).

        Examples
        --------
        >>> m = StateSpace([[-1]], [[1, 2]], [[1], [3]], [[0, 0], [0, 0]], states=["x"], inputs=["a", "b"],
        ...                outputs=["y", "z"])
        >>> part = m.select(inputs=["B"], outputs=["z"])
        >>> part.inputs, part.outputs, part.B.tolist(), part.C.tolist()
        (('b',), ('z',), [[2.0]], [[3.0]])
        """
        cols = list(range(len(self.inputs))) if inputs is None else [self.pick("input", n) for n in inputs]
        rows = list(range(len(self.outputs))) if outputs is None else [self.pick("output", n) for n in outputs]
        part = copy.copy(self)
        part.inputs = tuple(self.inputs[j] for j in cols)
        part.outputs = tuple(self.outputs[i] for i in rows)
        part.B, part.C, part.D = self.B[:, cols], self.C[rows], self.D[rows][:, cols]
        if self.input_shift is not None:
            part.input_shift = self.input_shift[:, cols]
        return part

    def dual(self) -> StateSpace:
        """The dual (transposed) model (A^T, C^T, B^T, D^T) (seed 000, 6.6 e; seed 001, property 6).

        Its inputs are named after the model's outputs and its outputs after the
        model's inputs; its transfer matrix is the transpose of the model's, so a
        SISO model and its dual have the same H(s). The states are named with a
        prime (``v_C1'``), which the dual of a dual removes, so
        ``m.dual().dual()`` has the matrices and names of ``m``; the dual has no
        physical initial state (x0 = 0).

        Examples
        --------
        Seed 001, example 1.13: the dual of the companion form with c = [-1, -1], d = 1.

        >>> from netc.compiler.lti.realization import controllable_form
        >>> m = controllable_form([1, 1, 0], [1, 2, 1])
        >>> m.C.tolist()
        [[-1.0, -1.0]]
        >>> md = m.dual()
        >>> md.A.tolist(), md.B.ravel().tolist(), md.C.tolist(), md.states
        ([[0.0, -1.0], [1.0, -2.0]], [-1.0, -1.0], [[0.0, 1.0]], ("q1'", "q2'"))
        """
        A, B, C, D = self.A.T, self.C.T, self.B.T, self.D.T
        if sp.issparse(A):
            A, B, C, D = (sp.csr_array(M) for M in (A, B, C, D))
        if self.title.startswith("dual of "):
            title = self.title[len("dual of ") :]
        else:
            title = f"dual of {self.title}" if self.title else ""
        return StateSpace(
            A,
            B,
            C,
            D,
            states=[_dual_name(s) for s in self.states],
            inputs=self.outputs,
            outputs=self.inputs,
            definitions=[f"{_dual_name(s)}: state of the dual, paired with {s}" for s in self.states],
            title=title,
            notes=("the dual (A^T, C^T, B^T, D^T): its transfer matrix is the transpose of the model's",),
        )

    def minimal(self, *, rtol: float = 1e-10) -> StateSpace:
        """The controllable and observable part (Kalman decomposition), with the same transfer matrix.

        A model that is already minimal comes back unchanged (its states keep
        their physical meaning), and so does one whose dropped modes would change
        its transfer matrix at every tolerance tried (``checked_projection``).
        Otherwise the r minimal states are ``q1 ... qr``,
        q = W^T x for the model's state x (``definitions`` spell each out), found by
        two orthogonal staircases on the balanced model (``netc.compiler.lti.minimal``);
        ``x0`` and ``input_shift`` are the model's projected the same way, so the
        free response of the hidden modes is gone from them.

        Examples
        --------
        Seed 001, example 1.13: p(p + 1)/(p + 1)^2 reduces to p/(p + 1).

        >>> from netc.compiler.lti.realization import controllable_form
        >>> m = controllable_form([1, 1, 0], [1, 2, 1]).minimal()
        >>> m.shape, np.round(m.A, 12).tolist(), round((m.C @ m.B).item(), 12), m.D.tolist()
        ((1, 1, 1), [[-1.0]], -1.0, [[1.0]])
        """
        A, B, C, D = self.dense()
        n = A.shape[0]
        projection = checked_projection(A, B, C, D, rtol=rtol)
        if projection is None:
            return self
        Am, Bm, Cm, _, W = projection
        r = Am.shape[0]
        states = [f"q{k + 1}" for k in range(r)]
        hidden = n - r
        return StateSpace(
            Am,
            Bm,
            Cm,
            D,
            states=states,
            inputs=self.inputs,
            outputs=self.outputs,
            x0=W.T @ self.x0,
            definitions=[f"{q} = {_combination(row, self.states)}" for q, row in zip(states, W.T)],
            input_shift=None if self.input_shift is None else W.T @ _dense(self.input_shift),
            title=self.title,
            notes=(
                f"minimal realization: {r} of {n} states; {hidden} hidden mode{'s' if hidden != 1 else ''} removed "
                "(uncontrollable or unobservable)",
            ),
        )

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
            data["input_shift"] = _dense(self.input_shift).tolist()
        return data

    def to_scipy(self):
        """A ``scipy.signal.StateSpace`` (dense) with the same matrices; scipy keeps no names."""
        import scipy.signal

        return scipy.signal.StateSpace(*self.dense())

    def to_control(self):
        """A python-control ``StateSpace`` with the state, input and output names.

        python-control refuses ``.`` in names: in a signal's name it is written
        ``:``, in the system's name (the title) as U+2024, which reads the same
        (``netc.compiler.exporters.names``).
        """
        import control

        from netc.compiler.exporters.names import control_name, control_system_name

        return control.ss(
            *self.dense(),
            states=[control_name(s) for s in self.states],
            inputs=[control_name(s) for s in self.inputs],
            outputs=[control_name(s) for s in self.outputs],
            name=control_system_name(self.title) if self.title else None,
        )

    def _repr_latex_(self) -> str:
        from netc.compiler.exporters.latex import model_latex

        return model_latex(self)

    def __repr__(self) -> str:
        n, m, p = self.shape
        return f"<{type(self).__name__} {self.title!r}: {n} states, {m} inputs, {p} outputs>"
