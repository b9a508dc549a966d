"""Transfer functions of a circuit for every (input, output) pair, and impedances between nodes."""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp

from netc.compiler.lti.model import StateSpace
from netc.compiler.lti.siso import model_transfer_functions, siso_transfer
from netc.compiler.lti.transfer import TransferFunction, TransferFunctions
from netc.compiler.mna.origin import origin_zero_counts
from netc.netlist import elements as el
from netc.netlist.circuit import GROUND, Circuit
from netc.netlist.diagnostics import CircuitError
from netc.netlist.signals import Signal

from .compilation import CircuitModel, Compilation, compile_circuit
from .probes import node_of as _node
from .probes import probe_name, voltage, zeroed

__all__ = [
    "transfer_functions",
    "combined_function",
    "ac_weights",
    "ac_response_functions",
    "no_ac_values",
    "impedance",
    "admittance",
    "transfer_impedance",
    "source_impedance",
    "why_zero",
    "zeroed",
    "probe_name",
    "voltage",
]


def transfer_functions(
    subject,
    inputs: Sequence[str] | None = None,
    outputs: Sequence[str | Signal] | None = None,
    *,
    max_states: int = 3000,
) -> TransferFunctions:
    """H(s) from each input to each output, inputs outermost, exact and minimal.

    Parameters
    ----------
    subject : a flattened circuit, its ``Compilation`` (reused when it answers
        ``outputs``), or a state-space model (a circuit's, or any other)
    inputs : independent source names (default: all, in netlist order; a model's own)
    outputs : signals (default: the netlist's ``.print``/``.probe``, else every
        node voltage; a compilation's or a model's own)
    max_states : models with more states are refused (dense eigenvalues cost n^3)

    Returns
    -------
    TransferFunctions
        A list of ``TransferFunction`` with the names of its inputs and outputs
        (``get(input, output)``) and the compilation's warnings (``diagnostics``).

    Outputs that ``compile`` must refuse because they need input derivatives
    (a capacitor current driven by a voltage source) have improper transfer
    functions here, their polynomial part kept.

    Examples
    --------
    >>> import netc
    >>> ckt = netc.parse("rc\\nV1 1 0 AC 1\\nR1 1 2 1k\\nC1 2 0 1u\\n")
    >>> (h,) = netc.transfer_functions(ckt, outputs=["v(2)"])
    >>> h.num.round(9).tolist(), h.den.round(9).tolist()
    ([1000.0], [1.0, 1000.0])
    """
    if isinstance(subject, CircuitModel):
        inputs = subject.inputs if inputs is None else inputs
        outputs = subject.outputs if outputs is None else outputs
    elif isinstance(subject, StateSpace):
        return model_transfer_functions(subject, inputs, outputs)
    held = compile_circuit(subject, outputs)
    model = _dense_reduction(held, max_states)
    columns = range(len(held.inputs)) if inputs is None else [held.pick("input", name) for name in inputs]
    origins = _origin_counts(held, model, columns)
    functions = [
        _pair(
            model,
            model.B[:, j],
            model.C[i],
            [Dk[i, j] for Dk in model.D],
            held.inputs[j],
            held.outputs[i],
            origin=None if origins is None else int(origins[i, j]),
        )
        for j in columns
        for i in range(len(held.outputs))
    ]
    inputs = [held.inputs[j] for j in columns]
    return TransferFunctions(functions, inputs=inputs, outputs=held.outputs, diagnostics=held.diagnostics)


@dataclasses.dataclass(frozen=True)
class _Dense:
    """A compilation's state equations as dense arrays, with every mode of A."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: tuple[np.ndarray, ...]
    modes: np.ndarray


def _dense_reduction(held: Compilation, max_states: int) -> _Dense:
    """The reduced model of ``held``, dense; refused past ``max_states`` states or without sources."""
    model = held.reduction.shifted
    if model.A.shape[0] > max_states:
        raise CircuitError.at(
            None,
            f"transfer functions of a {model.A.shape[0]}-state model are not computed (more than {max_states}): "
            "their poles need the eigenvalues of a dense matrix of that size",
            "use `netc ac` for the frequency response, or `netc compile --form descriptor`",
        )
    dense = lambda m: m.toarray() if sp.issparse(m) else np.asarray(m)  # noqa: E731
    if not held.inputs:
        raise CircuitError.at(
            None,
            "the circuit has no independent sources, so it has no transfer functions",
            "add a source (e.g. V1 in 0 AC 1), or ask for an impedance: netc impedance FILE NODE",
        )
    A = dense(model.A)
    modes = la.eigvals(A) if A.size else np.zeros(0, complex)
    return _Dense(A, dense(model.B), dense(model.C), tuple(dense(d) for d in model.D), modes)


def _pair(model: _Dense, b, c, d, input: str, output: str, *, origin: int | None = None) -> TransferFunction:
    return siso_transfer(model.A, b, c, d, input=input, output=output, modes=model.modes, origin=origin)


def _origin_counts(held: Compilation, model: _Dense, columns) -> np.ndarray | None:
    """Each (output, input) function's zeros at s = 0, for the inputs in ``columns``, from the circuit's MNA
    equations (None: A is singular)."""
    descriptor = held.descriptor
    if tuple(descriptor.outputs) != tuple(held.outputs) or tuple(descriptor.inputs) != tuple(held.inputs):
        return None
    return origin_zero_counts(descriptor, limit=model.A.shape[0] + len(model.D), inputs=columns)


def combined_function(
    subject,
    input_weights: Sequence[float],
    output_weights: Sequence[float],
    *,
    offset: float = 0.0,
    input: str = "",
    output: str = "",
    outputs: Sequence[str | Signal] | None = None,
    max_states: int = 3000,
) -> TransferFunction:
    """One exact SISO function: a weighted sum of the outputs per a weighted sum of the inputs, plus ``offset``.

    H(s) = w_y^T (C (sI - A)^-1 B + D(s)) w_u + offset, from the one reduced
    model of ``subject`` (its zeros from the Rosenbrock pencil of that
    combination, not from adding polynomials). Two-port scattering
    parameters (2 V_k / E_j - 1) and responses to several AC sources at once
    are such combinations.

    Parameters
    ----------
    subject : a circuit or its compilation for ``outputs``
    input_weights : one weight per input of the compilation, in its order
    output_weights : one weight per output
    offset : a constant added to H
    input, output : the names the result carries
    """
    held = compile_circuit(subject, outputs)
    model = _dense_reduction(held, max_states)
    u = np.asarray(input_weights, dtype=float)
    y = np.asarray(output_weights, dtype=float)
    d = [float(y @ Dk @ u) for Dk in model.D]
    d[0] += offset
    return _pair(model, model.B @ u, y @ model.C, d, input, output)


def ac_weights(held: Compilation) -> np.ndarray:
    """Each input's AC phasor (``AC mag phase``) as the real weight of the response to all of them.

    Raises
    ------
    CircuitError
        When no source has an AC value, or a phasor is not real (a phase other
        than 0 or 180 degrees: the response is then no real function of s).
    """
    weights, skewed = [], []
    for source in held.sources:
        phasor = source.ac_magnitude * np.exp(1j * np.radians(source.ac_phase))
        if abs(phasor.imag) > 1e-12 * abs(phasor):
            skewed.append(f"{source.name} (phase {source.ac_phase:g} deg)")
        weights.append(phasor.real if abs(phasor.imag) <= 1e-12 * abs(phasor) else 0.0)
    if skewed:
        raise CircuitError.at(
            None,
            f"the AC response is no real function of s: {', '.join(skewed)} has a phase other than 0 or 180 degrees",
            "give each source's AC phase as 0 (or 180), or ask `netc tf` for each source's H(s)",
        )
    if not any(weights):
        raise CircuitError.at(None, *no_ac_values(held.sources))
    return np.array(weights)


def no_ac_values(sources) -> tuple[str, str]:
    """(message, hint) for a circuit whose sources have no AC value: its AC response is zero everywhere."""
    names = ", ".join(s.name for s in sources) or "none"
    example = sources[0].name if sources else "V1"
    return (
        f"no source has an AC value ({names}), so every AC response is zero (-inf dB)",
        f"give the input an AC magnitude on its card, e.g. `{example} in 0 DC 0 AC 1`",
    )


def ac_response_functions(subject, outputs: Sequence[str | Signal] | None = None) -> TransferFunctions:
    """Each output's AC response as one function of s: R(s) = sum_k U_k H_k(s) over the sources' AC phasors U_k.

    This is what ``netc ac`` sweeps, R(j 2 pi f), as a transfer function with
    poles and zeros (each U_k must be real: an AC phase of 0 or 180 degrees).
    Its input is named ``"ac"`` when several sources have an AC value, else
    after the one source (scaled by its AC magnitude and sign).

    Examples
    --------
    >>> import netc
    >>> ckt = netc.parse("rc\\nV1 1 0 AC 2\\nR1 1 2 1k\\nC1 2 0 1u\\n")
    >>> (r,) = ac_response_functions(ckt, ["v(2)"])
    >>> r.input, r.num.round(9).tolist(), r.den.round(9).tolist()
    ('V1', [2000.0], [1.0, 1000.0])
    """
    held = compile_circuit(subject, outputs)
    weights = ac_weights(held)
    active = [held.inputs[j] for j in np.flatnonzero(weights)]
    name = active[0] if len(active) == 1 else "ac"
    functions = [
        combined_function(held, weights, np.eye(len(held.outputs))[i], input=name, output=held.outputs[i])
        for i in range(len(held.outputs))
    ]
    return TransferFunctions(functions, inputs=[name], outputs=held.outputs, diagnostics=held.diagnostics)


def _circuit(subject) -> Circuit:
    """The circuit of a circuit, a compilation or a circuit's model."""
    return subject.circuit if isinstance(subject, (Compilation, CircuitModel)) else subject


def transfer_impedance(subject, port_in: tuple[str, str], port_out: tuple[str, str]) -> TransferFunction:
    """V(port_out) / I(port_in) with every independent source zeroed (V short, I open).

    The test current enters the circuit at ``port_in[0]`` and leaves at
    ``port_in[1]``; ``subject`` is a circuit (or its compilation).
    """
    circuit = _circuit(subject)
    a, b = (_node(circuit, n) for n in port_in)
    c, d = (_node(circuit, n) for n in port_out)
    if a == b:
        raise CircuitError.at(None, f"the port {a}-{b} is one node; give two different nodes")
    name = probe_name(circuit, "Itest")
    probed = zeroed(circuit, el.CurrentSource(name, b, a, ac_magnitude=1.0))
    (tf,) = transfer_functions(probed, inputs=[name], outputs=[voltage(c, d)])
    tf.input = f"I({a},{b})"
    tf.output = f"V({c},{d})"
    tf.symbol = "Z"
    return tf


def impedance(subject, node: str, node2: str = GROUND) -> TransferFunction:
    """The driving-point impedance Z(s) between ``node`` and ``node2``, every source zeroed.

    Examples
    --------
    >>> import netc
    >>> ckt = netc.parse("rl\\nR1 1 0 2\\nL1 1 0 1\\n")
    >>> z = netc.impedance(ckt, "1")
    >>> z.num.round(12).tolist(), z.den.round(12).tolist()
    ([2.0, 0.0], [1.0, 2.0])
    """
    return transfer_impedance(subject, (node, node2), (node, node2))


def source_impedance(subject, source: str) -> TransferFunction:
    """The impedance the independent source ``source`` sees at its terminals: the circuit without it, its other sources zeroed.

    Z(s) between the source's n+ and n-; a voltage source across a node is
    what makes ``impedance`` of that node zero, and this is the impedance
    behind it.

    Examples
    --------
    >>> import netc
    >>> ckt = netc.parse("rc\\nV1 1 0 AC 1\\nR1 1 2 1k\\nC1 2 0 1u\\n")
    >>> z = source_impedance(ckt, "V1")
    >>> z.num.round(6).tolist(), z.den.round(6).tolist(), z.input  # R + 1/(s C)
    ([1000.0, 1000000.0], [1.0, 0.0], 'I(1,0)')
    """
    circuit = _circuit(subject)
    element = circuit.element(source) if circuit.has_element(source) else None
    if not isinstance(element, (el.VoltageSource, el.CurrentSource)):
        raise CircuitError.at(None, f"{source!r} is not an independent source of the circuit")
    rest = dataclasses.replace(circuit, elements=tuple(e for e in circuit.elements if e is not element))
    return impedance(rest, element.n_pos, element.n_neg)


def why_zero(subject, node: str, node2: str = GROUND) -> tuple:
    """(span, message, hint) for an impedance that is zero: which sources hold the port (at the first one's card),
    and what to ask instead."""
    circuit = _circuit(subject)
    a, b = _node(circuit, node), _node(circuit, node2)
    holding = [e for e in circuit.elements if isinstance(e, el.VoltageSource) and {a, b} & set(e.nodes) - {GROUND}]
    across = [e for e in holding if set(e.nodes) == {a, b}]
    if across or holding:
        names = ", ".join(e.name for e in across or holding)
        return (
            (across or holding)[0].span,
            f"Z({a},{b}) = 0: {names} holds the voltage there, and a zeroed voltage source is a short",
            f"the impedance {(across or holding)[0].name} sees at its terminals: --source {(across or holding)[0].name} "
            f'(netc.impedance(circuit, source="{(across or holding)[0].name}"))',
        )
    return (
        None,
        f"Z({a},{b}) = 0: nothing but ideal elements lies between {a} and {b} (a short, or an ideal op-amp or "
        "controlled voltage source output)",
        None,
    )


def admittance(subject, node: str, node2: str = GROUND) -> TransferFunction:
    """Y(s) = 1 / Z(s) between ``node`` and ``node2``."""
    z = impedance(subject, node, node2)
    if z.gain == 0:
        raise CircuitError.at(None, f"the impedance between {node} and {node2} is zero (a short): no admittance")
    return TransferFunction(z.poles, z.zeros, 1.0 / z.gain, input=z.output, output=z.input, symbol="Y")
