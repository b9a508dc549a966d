"""The ``modelica`` export: a model wrapping ``Modelica.Blocks.Continuous.StateSpace`` with the exact matrices."""

from __future__ import annotations

import numpy as np

from .names import modelica_identifier, modelica_identifiers
from .numbers import dense, exact

__all__ = ["model_modelica"]

_BLOCK = "plant"


def _matrix(matrix: np.ndarray) -> str:
    rows, cols = matrix.shape
    if rows == 0 or cols == 0:
        return f"zeros({rows}, {cols})"
    return "[" + "; ".join(", ".join(exact(v) for v in row) for row in matrix) + "]"


def _vector(values) -> str:
    return "{" + ", ".join(exact(v) for v in np.asarray(values, dtype=float)) + "}"


def _comment(text: str) -> str:
    """A Modelica description string: ``"..."`` with ``"`` and ``\\`` escaped."""
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def model_modelica(model, *, name: str | None = None) -> str:
    """A Modelica model: the state-space block ``plant`` with one connector per input and output.

    ``plant`` is a ``Modelica.Blocks.Continuous.StateSpace`` with A, B, C, D
    written exactly and ``x_start`` = x0 (``initType = InitialState``). Each
    input becomes a ``RealInput`` and each output a ``RealOutput`` connector
    named by :func:`netc.compiler.exporters.names.modelica_identifiers`
    (``v(out)`` -> ``v_out``), with netc's name as its description string;
    a comment lists the states in order with what they are.

    Parameters
    ----------
    model : compiler.StateSpace
    name : the Modelica model's name; default the title mapped to an identifier
        (``netc_model`` when the title is empty)

    Returns
    -------
    str
        The model, to be saved as ``NAME.mo``.

    Examples
    --------
    >>> import netc
    >>> model = netc.compile(netc.parse("rc\\nV1 1 0 AC 1\\nR1 1 2 1k\\nC1 2 0 1u\\n.print ac v(2)\\n"))
    >>> print("\\n".join(model_modelica(model).splitlines()[-6:]))
      Modelica.Blocks.Interfaces.RealInput V1 "V1";
      Modelica.Blocks.Interfaces.RealOutput v_2 "v(2)";
    equation
      connect(V1, plant.u[1]);
      connect(plant.y[1], v_2);
    end rc;
    """
    model_name = name or (modelica_identifier(model.title) if model.title.strip() else "netc_model")
    inputs = modelica_identifiers(model.inputs, taken=[_BLOCK, model_name])
    outputs = modelica_identifiers(model.outputs, taken=[_BLOCK, model_name, *inputs])
    A, B, C, D = (dense(getattr(model, m)) for m in "ABCD")
    n = len(model.states)
    lines = [f"model {model_name} {_comment(model.title)}", "  // written by netc: x' = A x + B u, y = C x + D u"]
    lines += ["  // states x, in order:"]
    lines += [f"  //   x[{k + 1}]: {text}" for k, text in enumerate(model.definitions or model.states)]
    lines += [f"  //   {e.element} is not a state: {e.reason}" for e in model.eliminated]
    lines += [f"  // {note}" for note in model.notes]
    lines += [
        f"  Modelica.Blocks.Continuous.StateSpace {_BLOCK}(",
        f"    A = {_matrix(A)},",
        f"    B = {_matrix(B)},",
        f"    C = {_matrix(C)},",
        f"    D = {_matrix(D)},",
        "    initType = Modelica.Blocks.Types.Init.InitialState,",
        f"    x_start = {_vector(model.x0) if n else 'zeros(0)'});",
    ]
    lines += [
        f"  Modelica.Blocks.Interfaces.RealInput {ident} {_comment(signal)};"
        for ident, signal in zip(inputs, model.inputs)
    ]
    lines += [
        f"  Modelica.Blocks.Interfaces.RealOutput {ident} {_comment(signal)};"
        for ident, signal in zip(outputs, model.outputs)
    ]
    lines.append("equation")
    lines += [f"  connect({ident}, {_BLOCK}.u[{k + 1}]);" for k, ident in enumerate(inputs)]
    lines += [f"  connect({_BLOCK}.y[{k + 1}], {ident});" for k, ident in enumerate(outputs)]
    lines.append(f"end {model_name};")
    return "\n".join(lines) + "\n"
