"""A circuit's compilation, held by its caller, and the state-space model compiled from it.

``Compilation`` is what compiling a circuit learns, for one choice of
outputs: the MNA descriptor and its reduction, the eliminated capacitors
and inductors, what each state is, the initial state and the warnings. The
model (``compile_model``), the transfer functions and the differential
equation of a circuit all start from it, so a caller that asks several of
them passes one ``Compilation`` instead of the circuit and the circuit is
reduced once: the caller holds the work, the circuit is never written to.
Each part is computed on first use.

``CircuitModel`` is a ``StateSpace`` that knows its compilation; the
solvers read its sources and the map back to the circuit's unknowns.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse as sp

from netc.compiler.lti.model import StateSpace
from netc.compiler.lti.signals import CIRCUIT_NOUNS, NamedSignals
from netc.compiler.mna.outputs import resolve_outputs
from netc.compiler.report.terms import signed_sum
from netc.compiler.states.explain import explain_eliminations
from netc.compiler.states.initial import initial_state
from netc.netlist.circuit import Circuit
from netc.netlist.diagnostics import CircuitError, error
from netc.netlist.resistors import for_ac
from netc.netlist.signals import Signal

from .compile import SPARSE_STATES, ReducedCircuit, reduce_circuit

if TYPE_CHECKING:  # a linear circuit's compilation does not load the linearizer
    from netc.compiler.linearize import Linearization

__all__ = ["Compilation", "CircuitModel", "compile_circuit", "compile_model"]


def _storage(matrix, states: int):
    """A dense array for models of up to SPARSE_STATES states, sparse beyond."""
    if states > SPARSE_STATES:
        return sp.csr_array(matrix)
    return matrix.toarray() if sp.issparse(matrix) else np.asarray(matrix)


class Compilation(NamedSignals):
    """What compiling ``circuit`` for ``outputs`` learns, computed once and kept by whoever holds it.

    Parameters
    ----------
    circuit : a flattened circuit
    outputs : signals (``v(n)``, ``v(a,b)``, ``i(X)``); default the netlist's
        ``.print``/``.probe``/``.save`` signals, else every node voltage
    method : ``"auto"``, ``"dense"`` or ``"sparse"`` (``netc.compiler.compile.reduce_circuit``)

    Attributes
    ----------
    reduction : the state equations with their input-derivative terms (``ReducedCircuit``)
    descriptor : the MNA descriptor they were reduced from
    states, inputs, outputs : the names (``NamedSignals``: ``find_input``, ``pick``...)
    sources : the independent sources behind ``inputs``
    eliminated : the capacitors and inductors that are not states, and why
    definitions : what each state is in circuit terms (``v_C1 = v(2) - v(3)``)
    initial : (x0, warnings): the state at 0- from ``IC=``/``.ic``
    diagnostics : the reduction's warnings
    input_shift : G of the change of state x~ = z - G u, or None
    state_map : (n, N) sparse matrix of the physical states from the MNA unknowns, z = state_map @ x
    energy_scales : sqrt(C) or sqrt(L) of each state's element, or None
    linearization : for a circuit with devices or behavioural sources, its
        small-signal circuit at the DC operating point and that point
        (`netc.compiler.linearize`, found by `netc.linearize`); ``circuit`` is
        then the small-signal circuit, and every signal a deviation from the
        operating point. None for a linear circuit.

    Examples
    --------
    >>> import netc
    >>> held = netc.compilation(netc.load("samples/course_series_rlc_ic_vc.cir"))
    >>> held.states, held.inputs, held.outputs, held.find_input("v1")
    (('v_C1', 'i_L1'), ('V1',), ('v(3)',), 0)
    >>> netc.compile(held).compilation is held
    True
    """

    nouns = CIRCUIT_NOUNS
    owner = "the circuit"

    def __init__(
        self,
        circuit: Circuit,
        outputs: Sequence[str | Signal] | None = None,
        *,
        method: str = "auto",
        linearization: Linearization | None = None,
    ):
        self.linearization = linearization
        self.circuit = circuit if linearization is None else linearization.circuit
        self.requested = None if outputs is None else tuple(outputs)
        self.method = method

    @cached_property
    def outputs(self) -> tuple[str, ...]:
        return tuple(str(s) for s in resolve_outputs(self.circuit, self.requested))

    @cached_property
    def reduction(self) -> ReducedCircuit:
        # a small-signal model: each resistor at its ac= resistance, as the AC analysis (netc.netlist.resistors)
        return reduce_circuit(for_ac(self.circuit), self.requested, method=self.method)

    @property
    def descriptor(self):
        return self.reduction.descriptor

    @property
    def states(self) -> tuple[str, ...]:
        return self.reduction.states

    @property
    def inputs(self) -> tuple[str, ...]:
        return self.descriptor.inputs

    @property
    def sources(self) -> tuple:
        return self.descriptor.sources

    @property
    def diagnostics(self) -> tuple:
        return self.reduction.diagnostics

    @cached_property
    def initial(self) -> tuple[np.ndarray, tuple]:
        r = self.reduction
        real = r.realization
        return initial_state(self.circuit, r.candidates, real.selected, real.K, real.J[0], r.descriptor.dc_inputs())

    @cached_property
    def eliminated(self) -> tuple:
        r = self.reduction
        real = r.realization
        return explain_eliminations(self.circuit, r.candidates, real.selected, real.K, real.J, r.descriptor.inputs)

    @cached_property
    def definitions(self) -> tuple[str, ...]:
        r = self.reduction
        definitions = [r.candidates.definitions[i] for i in r.realization.selected]
        shift = r.shifted.shift
        if shift is not None:
            for i, row in enumerate(shift.toarray() if sp.issparse(shift) else shift):
                if np.any(row):
                    terms = signed_sum([(1, definitions[i]), *((-g, name) for g, name in zip(row, self.inputs))])
                    definitions[i] = f"{terms} (shifted: the model state is the physical one minus input terms)"
        return tuple(definitions)

    @cached_property
    def input_shift(self):
        shift = self.reduction.shifted.shift
        return None if shift is None else _storage(shift, shift.shape[0])

    @cached_property
    def state_map(self):
        r = self.reduction
        return sp.csr_array(r.candidates.P[list(r.realization.selected)])

    @cached_property
    def energy_scales(self) -> np.ndarray | None:
        r = self.reduction
        scales = []
        for element in (r.candidates.elements[i] for i in r.realization.selected):
            value = getattr(element, "value", None) if self.circuit.has_element(element.name) else None
            if not value:
                return None
            scales.append(np.sqrt(abs(float(value))))
        return np.array(scales)

    def answers(self, outputs: Sequence[str | Signal] | None = None, *, method: str = "auto") -> bool:
        """Whether this is the compilation asked for: ``outputs`` (None: its own) and ``method`` (``"auto"``: any)."""
        if method not in ("auto", self.method):
            return False
        if outputs is None or tuple(outputs) == self.requested:
            return True
        return tuple(str(s) for s in resolve_outputs(self.circuit, outputs)) == self.outputs

    def __repr__(self) -> str:
        return f"<Compilation of {self.circuit.title!r}: outputs {', '.join(self.outputs)}>"


def compile_circuit(subject, outputs: Sequence[str | Signal] | None = None, *, method: str = "auto") -> Compilation:
    """The compilation of ``subject`` for ``outputs``: the one given when it answers them, else a new one.

    Parameters
    ----------
    subject : a ``Circuit``, a ``Compilation`` or a ``CircuitModel`` (its compilation)
    outputs : signals; None: a compilation's own, a circuit's default
    method : see ``Compilation``
    """
    if isinstance(subject, CircuitModel):
        subject = subject.compilation
    if isinstance(subject, Compilation):
        if subject.answers(outputs, method=method):
            return subject
        return Compilation(subject.circuit, outputs, method=method, linearization=subject.linearization)
    return Compilation(subject, outputs, method=method)


class CircuitModel(StateSpace):
    """The state-space model of a circuit, with the compilation it came from.

    Beyond ``StateSpace``: ``compilation``, and from it ``eliminated``,
    ``diagnostics`` (the reduction's warnings and those about the initial
    state), ``circuit``, ``descriptor``, ``state_map``, ``energy_scales`` and
    ``sources`` (the independent sources behind this model's inputs).
    """

    nouns = CIRCUIT_NOUNS
    owner = "the circuit"

    def __init__(
        self,
        A,
        B,
        C,
        D,
        *,
        compilation: Compilation,
        states,
        inputs,
        outputs,
        x0=None,
        title: str = "",
        definitions=(),
        notes=(),
        input_shift=None,
    ):
        super().__init__(
            A,
            B,
            C,
            D,
            states=states,
            inputs=inputs,
            outputs=outputs,
            x0=x0,
            title=title,
            definitions=definitions,
            notes=notes,
            input_shift=input_shift,
        )
        self.compilation = compilation

    @property
    def eliminated(self) -> tuple:
        return self.compilation.eliminated

    @property
    def diagnostics(self) -> tuple:
        return self.compilation.diagnostics + tuple(self.compilation.initial[1])

    @property
    def circuit(self) -> Circuit:
        return self.compilation.circuit

    @property
    def descriptor(self):
        return self.compilation.descriptor

    @property
    def state_map(self):
        return self.compilation.state_map

    @property
    def energy_scales(self) -> np.ndarray | None:
        return self.compilation.energy_scales

    @property
    def sources(self) -> tuple:
        held = self.compilation
        return tuple(held.sources[held.pick("input", name)] for name in self.inputs)

    @property
    def linearization(self) -> Linearization | None:
        """The small-signal circuit and operating point of a non-linear circuit's model, else None."""
        return self.compilation.linearization

    #: at a non-equilibrium point (``--at ic``): f(x0, u0), the Teixeira-Zak A and the absolute state x0
    affine = teixeira_zak_A = state_at = None

    def to_json(self) -> dict:
        """The ``compile`` JSON shape, plus ``"operating_point"`` for a non-linear circuit's small-signal model
        (and ``"at"``, ``"state_at"``, ``"affine"``, ``"teixeira_zak"`` at the ``.ic`` state)."""
        data = super().to_json()
        if self.linearization is not None:
            data["operating_point"] = {k: float(v) for k, v in self.linearization.operating_point.items()}
            data["at"] = self.linearization.at
        if self.affine is not None:
            data["state_at"] = self.state_at.tolist()
            data["affine"] = self.affine.tolist()
            data["teixeira_zak"] = {"A": self.teixeira_zak_A.tolist(), "B": np.asarray(self.dense()[1]).tolist()}
        return data


def _reject_derivative_states(reduced: ReducedCircuit) -> None:
    """Refuse a model whose physical states follow input derivatives (no C x + D u can hold them)."""
    if not reduced.shifted.higher:
        return
    inputs = reduced.descriptor.inputs
    names = sorted({inputs[j] for g in reduced.shifted.higher for j in np.flatnonzero(np.abs(g).max(axis=0))})
    raise CircuitError.at(
        None,
        f"the capacitor voltages or inductor currents of this circuit follow the derivative of {', '.join(names)} "
        "(perfectly coupled inductors or controlled sources carrying a capacitor's current), so its state "
        "equations need second input derivatives",
        "`netc tf` gives its transfer functions; `netc compile --form descriptor` the MNA model; "
        "a coupling factor below 1 removes the degeneracy",
    )


def _reject_derivative_outputs(reduced: ReducedCircuit) -> None:
    """Refuse outputs that need input derivatives, naming each and what works instead."""
    found = reduced.shifted.derivative_outputs()
    if not found:
        return
    descriptor = reduced.descriptor
    problems = []
    for row, terms in sorted(found.items()):
        signal = descriptor.outputs[row]
        needs = ", ".join(
            ("d" if k == 1 else f"d^{k}") + f"{descriptor.inputs[j]}/dt" + ("" if k == 1 else f"^{k}") for j, k in terms
        )
        problems.append(
            error(
                None,
                f"the output {signal} depends on {needs}: a capacitor straight across a source (or in a loop of "
                "capacitors with it) carries C dV/dt, an inductor in series with a current source has L dI/dt; "
                "(A, B, C, D) cannot express that",
                "ask `netc tf` for its transfer function (it is improper), export `--form descriptor`, "
                "or choose another output (e.g. a node voltage)",
            )
        )
    raise CircuitError(*problems)


def at_state(model: CircuitModel, linearization) -> CircuitModel:
    """The Taylor model at a non-equilibrium point without its drift inputs, with its affine term and Teixeira-Zak A."""
    from netc.compiler.linearize.affine import absolute_state, split_drift, teixeira_zak

    model, affine = split_drift(model)
    A, B = (np.asarray(M) for M in model.dense()[:2])
    x0 = absolute_state(model, linearization.operating_point)
    u0 = np.array([s.dc for s in model.sources], dtype=float)
    model.affine, model.state_at = affine, x0
    model.teixeira_zak_A = teixeira_zak(A, B, affine, x0, u0)
    return model


def compile_model(subject, outputs: Sequence[str | Signal] | None = None, *, method: str = "auto") -> CircuitModel:
    """The state-space model of a circuit: states are the independent capacitor
    voltages and inductor currents, in netlist order.

    Parameters
    ----------
    subject : a flattened circuit, or its ``Compilation`` (reused when it answers ``outputs``)
    outputs : signals (``v(n)``, ``v(a,b)``, ``i(X)``); default: the netlist's
        ``.print``/``.probe``/``.save`` signals, else every node voltage
    method : ``"auto"``, ``"dense"`` or ``"sparse"`` (see ``reduce_circuit``)

    Returns
    -------
    CircuitModel
        With ``eliminated`` saying which capacitors and inductors are not states
        and why, ``x0`` from ``IC=``/``.ic``, and ``input_shift`` when a source
        in a capacitor loop or inductor cutset required a change of state.

    Raises
    ------
    CircuitError
        When an output needs input derivatives (it names them and what works
        instead), or the circuit has no unique solution.

    References
    ----------
    P. R. Bryant, "The order of complexity of electrical networks", 1959.
    """
    held = compile_circuit(subject, outputs, method=method)
    reduced = held.reduction
    _reject_derivative_states(reduced)
    _reject_derivative_outputs(reduced)
    shifted = reduced.shifted
    notes = []
    if shifted.shift is not None:
        notes.append(
            "a source sits in a capacitor loop or an inductor cutset: the states are shifted, "
            "x~ = x - input_shift u, to remove the input derivative from x' = A x + B u + B1 u'; "
            "a transient starts from x~(0) = x0 - input_shift u(0)"
        )
    if reduced.note is not None:
        notes.append(reduced.note)
    if held.linearization is not None:
        notes.append(held.linearization.note)
    ac_resistors = [e.name for e in held.circuit.elements if getattr(e, "ac_resistance", None) is not None]
    if ac_resistors:
        notes.append(
            f"a small-signal model: {', '.join(ac_resistors)} at the AC resistance (ac=), as the AC analysis; "
            "the operating point and the transient use R"
        )
    n = shifted.A.shape[0]
    A, B, C, D = (_storage(M, n) for M in (shifted.A, shifted.B, shifted.C, shifted.D[0]))
    model = CircuitModel(
        A,
        B,
        C,
        D,
        compilation=held,
        states=held.states,
        inputs=held.inputs,
        outputs=held.outputs,
        x0=held.initial[0],
        title=held.circuit.title,
        definitions=held.definitions,
        notes=notes,
        input_shift=held.input_shift,
    )
    if held.linearization is not None and held.linearization.at == "ic":
        model = at_state(model, held.linearization)
    return model
