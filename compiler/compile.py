"""Circuit -> StateSpace: the MNA descriptor reduced to capacitor-voltage and inductor-current states."""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from netc.compiler.lti.model import StateSpace
from netc.compiler.mna.assemble import assemble_mna
from netc.compiler.mna.descriptor import Descriptor
from netc.compiler.states.btf import StructurallySingular
from netc.compiler.states.candidates import Candidates, find_candidates
from netc.compiler.states.conditioning import check_finite, condition_warnings, degeneracy_warnings, zero_value_warnings
from netc.compiler.states.derivatives import ShiftedModel, remove_input_derivatives
from netc.compiler.states.explain import explain_eliminations
from netc.compiler.states.initial import initial_state
from netc.compiler.states.normal_tree import topological_states
from netc.compiler.states.reduction import Realization, reduce_dense
from netc.compiler.states.refinement import refine
from netc.compiler.states.relations import Unsupported
from netc.compiler.states.resolution import resolution_warnings
from netc.compiler.states.sparse_reduction import SparseRealization, reduce_sparse
from netc.netlist.circuit import Circuit
from netc.netlist.diagnostics import CircuitError, error
from netc.netlist.signals import Signal

__all__ = ["compile_model", "reduce_circuit", "ReducedCircuit", "is_small", "DENSE_LIMIT"]

#: MNA size up to which the dense general reduction may be used
DENSE_LIMIT = 2000
#: states beyond which the model's matrices stay sparse
SPARSE_STATES = 1000
#: where `reduce_circuit` keeps a circuit's last reduction, in the circuit's own ``__dict__`` (as cached_property does)
_LAST_REDUCTION = "_compiler_last_reduction"


def is_small(circuit: Circuit, *, limit: int = DENSE_LIMIT) -> bool:
    """True when the circuit's MNA system is small enough for dense methods."""
    from netc.compiler.mna.unknowns import Unknowns

    return Unknowns(circuit).size <= limit


@dataclass(frozen=True, eq=False)
class ReducedCircuit:
    """Everything the reduction learned: the descriptor, the candidates, the
    realization with input derivatives, and the model after the change of state."""

    descriptor: Descriptor
    candidates: Candidates
    realization: Realization | SparseRealization
    shifted: ShiftedModel
    diagnostics: tuple = ()

    @property
    def states(self) -> tuple[str, ...]:
        return tuple(self.candidates.names[i] for i in self.realization.selected)


def _rate(descriptor: Descriptor, A: np.ndarray) -> float:
    """A typical rate of the circuit [1/s]: the larger of ||A|| and the MNA pencil's ||A|| / ||E||."""
    e, a = sp.linalg.norm(descriptor.E), sp.linalg.norm(descriptor.A)
    pencil = float(a / e) if e > 0 else 1.0
    return max(float(np.linalg.norm(A, 2)) if A.size else 0.0, pencil)


def reduce_circuit(
    circuit: Circuit,
    outputs: Sequence[str | Signal] | None = None,
    *,
    method: str = "auto",
    dense_limit: int = DENSE_LIMIT,
) -> ReducedCircuit:
    """Reduce ``circuit`` to state equations, keeping input-derivative terms (see ``ReducedCircuit``).

    ``method`` is ``"sparse"`` (exact and linear-time, for circuits whose loops
    and cutsets go through independent sources only and whose states are the
    normal tree's), ``"dense"`` (the general reduction: controlled sources or
    op-amps in loops, perfect coupling; up to a few thousand unknowns) or
    ``"auto"``: sparse, falling back to dense up to ``dense_limit`` unknowns.

    The circuit is immutable, so the last reduction of one with a dense model
    (up to SPARSE_STATES states) is kept on it: ``compile`` then ``tf`` of one
    circuit with the same arguments reduce it once. Callers must not modify
    the arrays of the result.
    """
    outputs = None if outputs is None else tuple(outputs)
    key = (outputs, method, dense_limit)
    last = vars(circuit).get(_LAST_REDUCTION)
    if last is not None and last[0] == key:
        return last[1]
    reduced = _reduce_circuit(circuit, outputs, method=method, dense_limit=dense_limit)
    if not sp.issparse(reduced.shifted.A):  # a large circuit's reduction is not worth its memory
        vars(circuit)[_LAST_REDUCTION] = (key, reduced)
    return reduced


def _reduce_circuit(circuit: Circuit, outputs, *, method: str, dense_limit: int) -> ReducedCircuit:
    descriptor, index = assemble_mna(circuit, outputs)
    candidates = find_candidates(index, descriptor.E)
    keep = topological_states(candidates, index)
    try:
        with np.errstate(over="raise", invalid="raise", divide="raise"):
            return _reduce(circuit, descriptor, index, candidates, keep, method=method, dense_limit=dense_limit)
    except (FloatingPointError, ArithmeticError, np.linalg.LinAlgError, ValueError) as exc:
        raise CircuitError.at(
            None,
            f"the circuit equations are numerically intractable ({exc}): {_extremes(circuit)}",
            "rescale the circuit (for example ohms to kilohms, farads to microfarads) or use less extreme values",
        ) from None


def _extremes(circuit: Circuit) -> str:
    """The elements with the largest and smallest values, which usually explain a numerical failure."""
    valued = [e for e in circuit.elements if e.value is not None and e.value != 0 and np.isfinite(e.value)]
    if not valued:
        return "no element value stands out"
    low = min(valued, key=lambda e: abs(e.value))
    high = max(valued, key=lambda e: abs(e.value))
    return f"its values span {low.name} = {low.value:.3g} to {high.name} = {high.value:.3g}"


def _reduce(circuit, descriptor, index, candidates, keep, *, method: str, dense_limit: int) -> ReducedCircuit:
    if method != "dense":
        try:
            realization, shifted = reduce_sparse(circuit, descriptor, index, candidates, keep)
            check_finite("state-space model", shifted.A, shifted.B, shifted.C, *shifted.D)
            if shifted.A.shape[0] <= SPARSE_STATES:
                shifted = _dense_model(shifted)
            warnings = zero_value_warnings(candidates) + resolution_warnings(descriptor, shifted)
            return ReducedCircuit(descriptor, candidates, realization, shifted, warnings)
        except (Unsupported, StructurallySingular) as exc:
            if method == "sparse" or descriptor.size > dense_limit:
                raise CircuitError.at(
                    None,
                    f"this circuit ({descriptor.size} unknowns) has no sparse state-space reduction: {exc}",
                    "export the sparse descriptor instead: netc compile FILE --form descriptor",
                ) from None
    dense = [
        m.toarray()
        for m in (descriptor.E, descriptor.A, descriptor.B, candidates.P, descriptor.C, descriptor.F, descriptor.D)
    ]
    check_finite("circuit equations", *dense)
    reduction = reduce_dense(*dense[:4], eligible=keep)
    realization = refine(circuit, descriptor, candidates, reduction, functools.partial(_rate, descriptor))
    realization = realization or reduction.realization(*dense[4:])
    rate = _rate(descriptor, realization.A)
    shifted = remove_input_derivatives(realization, rate)
    check_finite("state-space model", shifted.A, shifted.B, shifted.C, *shifted.D)
    warnings = (
        zero_value_warnings(candidates)
        + degeneracy_warnings(realization.margin)
        + condition_warnings(circuit, descriptor, rate)
        + resolution_warnings(descriptor, shifted)
    )
    return ReducedCircuit(descriptor, candidates, realization, shifted, warnings)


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


def _definitions(reduced: ReducedCircuit) -> tuple[str, ...]:
    definitions = [reduced.candidates.definitions[i] for i in reduced.realization.selected]
    shift = reduced.shifted.shift
    if shift is None:
        return tuple(definitions)
    inputs = reduced.descriptor.inputs
    for i, row in enumerate(shift):
        terms = "".join(f" {'-' if g > 0 else '+'} {abs(g):.6g} {inputs[j]}" for j, g in enumerate(row) if g != 0)
        if terms:
            definitions[i] += f"{terms} (shifted: the model state is the physical one minus input terms)"
    return tuple(definitions)


def _dense_model(model: ShiftedModel) -> ShiftedModel:
    """The same model with dense arrays (what small models are everywhere else)."""
    dense = lambda m: m.toarray() if sp.issparse(m) else m  # noqa: E731
    shift = None if model.shift is None else dense(model.shift)
    return ShiftedModel(dense(model.A), dense(model.B), dense(model.C), tuple(dense(d) for d in model.D), shift)


def _storage(*matrices):
    """Dense arrays for models of up to SPARSE_STATES states, sparse beyond."""
    n = matrices[0].shape[0]
    if n > SPARSE_STATES:
        return tuple(sp.csr_array(m) for m in matrices)
    return tuple(m.toarray() if sp.issparse(m) else np.asarray(m) for m in matrices)


def compile_model(
    circuit: Circuit, outputs: Sequence[str | Signal] | None = None, *, method: str = "auto"
) -> StateSpace:
    """The state-space model of ``circuit``: states are the independent capacitor
    voltages and inductor currents, in netlist order.

    Parameters
    ----------
    circuit : a flattened circuit
    outputs : signals (``v(n)``, ``v(a,b)``, ``i(X)``); default: the netlist's
        ``.print``/``.probe``/``.save`` signals, else every node voltage
    method : ``"auto"``, ``"dense"`` or ``"sparse"`` (see ``reduce_circuit``)

    Returns
    -------
    StateSpace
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
    reduced = reduce_circuit(circuit, outputs, method=method)
    _reject_derivative_states(reduced)
    _reject_derivative_outputs(reduced)
    real, shifted, candidates, descriptor = reduced.realization, reduced.shifted, reduced.candidates, reduced.descriptor
    eliminated = explain_eliminations(circuit, candidates, real.selected, real.K, real.J, descriptor.inputs)
    x0, warnings = initial_state(circuit, candidates, real.selected, real.K, real.J[0], descriptor.dc_inputs())
    notes = []
    if shifted.shift is not None:
        notes.append(
            "a source sits in a capacitor loop or an inductor cutset: the states are shifted, "
            "x~ = x - input_shift u, to remove the input derivative from x' = A x + B u + B1 u'; "
            "a transient starts from x~(0) = x0 - input_shift u(0)"
        )
    A, B, C, D = _storage(shifted.A, shifted.B, shifted.C, shifted.D[0])
    return StateSpace(
        A,
        B,
        C,
        D,
        states=reduced.states,
        inputs=descriptor.inputs,
        outputs=descriptor.outputs,
        x0=x0,
        eliminated=eliminated,
        definitions=_definitions(reduced),
        input_shift=_storage(shifted.shift)[0] if shifted.shift is not None else None,
        sources=descriptor.sources,
        title=circuit.title,
        notes=notes,
        diagnostics=reduced.diagnostics + warnings,
        circuit=circuit,
        descriptor=descriptor,
        state_map=sp.csr_array(candidates.P[list(real.selected)]),
    )
