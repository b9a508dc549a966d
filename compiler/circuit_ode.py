"""The differential equation of a circuit: from one source to one signal, with the initial values IC= gives.

The equation itself and its theory are ``netc.compiler.lti.ode``'s; this
module chooses the source and the signal, compiles the circuit (or reuses a
held ``Compilation``) and hands over the model's row and column, the state
at 0- and the energy scales that locate what cancels.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import scipy.sparse as sp

from netc.compiler.lti.ode import DifferentialEquation, differential_equation
from netc.compiler.mna.outputs import resolve_outputs

from .compilation import CircuitModel, Compilation, compile_circuit

__all__ = ["circuit_ode"]


def _output_row(subject, output: str | None) -> tuple[Compilation, int]:
    """The compilation that has ``output`` and its row: a held one when it has it, else one for ``output`` alone."""
    if output is None:
        held = compile_circuit(subject)
        return held, held.pick("output", None, option="--output SIG (output=)")
    held = subject.compilation if isinstance(subject, CircuitModel) else subject
    if isinstance(held, Compilation):
        (signal,) = resolve_outputs(held.circuit, [output])
        row = held.find_output(str(signal))
        if row is not None:
            return held, row
    return compile_circuit(subject, [output]), 0


def circuit_ode(
    subject, input: str | None = None, output: str | None = None, *, rtol: float = 1e-10
) -> DifferentialEquation:
    """Q(D) y = P(D) x from the source ``input`` to the signal ``output`` of a circuit.

    Parameters
    ----------
    subject : a flattened circuit, or its ``Compilation``
    input : an independent source (default: the only one; none for a circuit without sources);
        the other sources are zero in the equation (superposition)
    output : a signal (default: the only signal of the netlist's ``.print``/``.probe``,
        else the only node voltage; a compilation's only output)
    rtol : rank tolerance of the staircases

    Raises
    ------
    CircuitError
        When the choice of input or output is ambiguous or unknown.

    Examples
    --------
    >>> import netc
    >>> from netc.compiler.report import ode_text
    >>> e = circuit_ode(netc.load("samples/course_series_rlc_ic_vc.cir"))
    >>> print(ode_text(e))
    Series RLC with an initial capacitor voltage, output = capacitor voltage
    y = v(3), x = V1, D = d/dt
      (D^2 + 3 D + 2) y = 2 x
      y'' + 3 y' + 2 y = 2 x
    initial values (x = 0 for t < 0; the state at 0- from IC=): y(0-) = 2, y'(0-) = 0
    order 2 = the model's 2 states: nothing cancels
    <BLANKLINE>
    """
    held, row = _output_row(subject, output)
    column = held.pick("input", input, option="--input SRC (input=)") if (held.inputs or input) else None
    shifted = held.reduction.shifted
    dense = lambda M: M.toarray() if sp.issparse(M) else np.asarray(M)  # noqa: E731
    x0, warnings = held.initial
    equation = differential_equation(
        dense(shifted.A),
        None if column is None else dense(shifted.B)[:, column],
        dense(shifted.C)[row],
        [0.0] if column is None else [float(dense(Dk)[row, column]) for Dk in shifted.D],
        x0,
        input="" if column is None else held.inputs[column],
        output=held.outputs[row],
        states=held.states,
        scales=held.energy_scales,
        rtol=rtol,
        title=held.circuit.title,
    )
    others = [name for k, name in enumerate(held.inputs) if k != column]
    notes = (
        (
            f"the other source{'s' if len(others) > 1 else ''} ({', '.join(others)}) "
            f"{'are' if len(others) > 1 else 'is'} zero in this equation (superposition)",
        )
        if others
        else ()
    )
    return dataclasses.replace(equation, diagnostics=tuple(warnings), notes=notes)
