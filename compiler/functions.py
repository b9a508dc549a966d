"""Transfer functions of a circuit for every (input, output) pair, and impedances between nodes."""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp

from netc.compiler.lti.model import StateSpace
from netc.compiler.lti.signals import suggestion
from netc.compiler.lti.siso import model_transfer_functions, siso_transfer
from netc.compiler.lti.transfer import TransferFunction, TransferFunctions
from netc.netlist import elements as el
from netc.netlist.circuit import GROUND, Circuit
from netc.netlist.diagnostics import CircuitError
from netc.netlist.signals import Signal

from .compilation import CircuitModel, Compilation, compile_circuit

__all__ = ["transfer_functions", "impedance", "admittance", "transfer_impedance"]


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
    model = held.reduction.shifted
    if model.A.shape[0] > max_states:
        raise CircuitError.at(
            None,
            f"transfer functions of a {model.A.shape[0]}-state model are not computed (more than {max_states}): "
            "their poles need the eigenvalues of a dense matrix of that size",
            "use `netc ac` for the frequency response, or `netc compile --form descriptor`",
        )
    if sp.issparse(model.A):
        model = dataclasses.replace(
            model, A=model.A.toarray(), B=model.B.toarray(), C=model.C.toarray(), D=tuple(d.toarray() for d in model.D)
        )
    if not held.inputs:
        raise CircuitError.at(
            None,
            "the circuit has no independent sources, so it has no transfer functions",
            "add a source (e.g. V1 in 0 AC 1), or ask for an impedance: netc impedance FILE NODE",
        )
    columns = range(len(held.inputs)) if inputs is None else [held.pick("input", name) for name in inputs]
    modes = la.eigvals(model.A) if model.A.size else np.zeros(0, complex)
    functions = [
        siso_transfer(
            model.A,
            model.B[:, j],
            model.C[i],
            [Dk[i, j] for Dk in model.D],
            input=held.inputs[j],
            output=held.outputs[i],
            modes=modes,
        )
        for j in columns
        for i in range(len(held.outputs))
    ]
    inputs = [held.inputs[j] for j in columns]
    return TransferFunctions(functions, inputs=inputs, outputs=held.outputs, diagnostics=held.diagnostics)


def _circuit(subject) -> Circuit:
    """The circuit of a circuit, a compilation or a circuit's model."""
    return subject.circuit if isinstance(subject, (Compilation, CircuitModel)) else subject


def _node(circuit: Circuit, name: str) -> str:
    try:
        return circuit.node(name)
    except KeyError:
        raise CircuitError.at(None, f"there is no node {name!r}", suggestion(name, circuit.nodes)) from None


def _test_source_name(circuit: Circuit) -> str:
    name = "Itest"
    while circuit.has_element(name):
        name += "_"
    return name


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
    name = _test_source_name(circuit)
    probe = el.CurrentSource(name, b, a, ac_magnitude=1.0)
    zeroed = tuple(
        dataclasses.replace(e, dc=0.0, ac_magnitude=0.0, waveform=None)
        if isinstance(e, (el.VoltageSource, el.CurrentSource))
        else e
        for e in circuit.elements
    )
    probed = dataclasses.replace(circuit, elements=zeroed + (probe,), outputs=())
    signal = f"v({c},{d})" if d != GROUND else f"v({c})"
    (tf,) = transfer_functions(probed, inputs=[name], outputs=[signal])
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


def admittance(subject, node: str, node2: str = GROUND) -> TransferFunction:
    """Y(s) = 1 / Z(s) between ``node`` and ``node2``."""
    z = impedance(subject, node, node2)
    if z.gain == 0:
        raise CircuitError.at(None, f"the impedance between {node} and {node2} is zero (a short): no admittance")
    return TransferFunction(z.poles, z.zeros, 1.0 / z.gain, input=z.output, output=z.input, symbol="Y")
