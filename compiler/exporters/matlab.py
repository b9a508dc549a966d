"""The ``matlab`` export: a ``.m`` script that builds the model with ``ss`` (or ``dss`` for a descriptor).

Every number is written exactly (``netc.compiler.exporters.numbers.exact``), so
MATLAB and Octave read back the same float64 matrices. Names are kept as
they are (``netc.compiler.exporters.names``).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .names import matlab_string
from .numbers import exact

__all__ = ["model_matlab", "descriptor_matlab"]


def _dense_assignment(name: str, matrix: np.ndarray) -> str:
    rows, cols = matrix.shape
    if rows == 0 or cols == 0:
        return f"{name} = zeros({rows}, {cols});\n"
    body = ";\n".join("  " + ", ".join(exact(v) for v in row) for row in matrix)
    return f"{name} = [\n{body}\n];\n"


def _sparse_assignment(name: str, matrix) -> str:
    coo = sp.coo_array(matrix)
    rows, cols = coo.shape
    if coo.nnz == 0:
        return f"{name} = sparse({rows}, {cols});\n"
    order = np.lexsort((coo.row, coo.col))
    lines = "\n".join(
        f"  {i + 1}, {j + 1}, {exact(v)}" for i, j, v in zip(coo.row[order], coo.col[order], coo.data[order])
    )
    return f"ijv = [\n{lines}\n];\n{name} = sparse(ijv(:, 1), ijv(:, 2), ijv(:, 3), {rows}, {cols});\n"


def _assignment(name: str, matrix) -> str:
    if sp.issparse(matrix):
        return _sparse_assignment(name, matrix)
    return _dense_assignment(name, np.asarray(matrix, dtype=float))


def _cell(names) -> str:
    return "{" + "; ".join(matlab_string(n) for n in names) + "}" if names else "cell(0, 1)"


def _column(values) -> str:
    values = np.asarray(values, dtype=float)
    return "[" + "; ".join(exact(v) for v in values) + "]" if values.size else "zeros(0, 1)"


def _names_call(function: str, matrices: list[str], title: str, states, inputs, outputs) -> str:
    lines = [
        f"sys = {function}({', '.join(matrices)}, ...",
        f"    'StateName', {_cell(states)}, ...",
        f"    'InputName', {_cell(inputs)}, ...",
        f"    'OutputName', {_cell(outputs)}" + (", ..." if title else ");"),
    ]
    if title:
        lines.append(f"    'Name', {matlab_string(title)});")
    return "\n".join(lines) + "\n"


def _header(title: str, equations: str, sections: list[tuple[str, list[str]]]) -> str:
    lines = [f"% {title}" if title else "% (untitled)", f"% written by netc: {equations}"]
    for heading, items in sections:
        if items:
            lines.append(f"% {heading}:")
            lines.extend(f"%   {item}" for item in items)
    return "\n".join(lines) + "\n"


def model_matlab(model) -> str:
    """A MATLAB/Octave script that builds ``sys = ss(A, B, C, D, 'StateName', ...)`` and ``x0``.

    The matrices are assigned first (``A = [...]``; a sparse model's with
    ``sparse(i, j, v, rows, cols)`` from its triplets, passed to ``ss``
    through ``full``), then ``x0``, the initial state, then ``sys`` with
    netc's state, input and output names and the title as ``Name``.

    Parameters
    ----------
    model : compiler.StateSpace

    Returns
    -------
    str
        The script, to be saved as a ``.m`` file.

    Examples
    --------
    >>> import netc
    >>> model = netc.compile(netc.parse("rc\\nV1 1 0 AC 1\\nR1 1 2 1k\\nC1 2 0 1u\\n.print ac v(2)\\n"))
    >>> print("\\n".join(model_matlab(model).splitlines()[-5:]))
    sys = ss(A, B, C, D, ...
        'StateName', {'v_C1'}, ...
        'InputName', {'V1'}, ...
        'OutputName', {'v(2)'}, ...
        'Name', 'rc');
    """
    header = _header(
        model.title,
        "x' = A x + B u,  y = C x + D u;  sys is the system, x0 its initial state",
        [
            ("states", list(model.definitions) or list(model.states)),
            ("inputs", list(model.inputs)),
            ("outputs", list(model.outputs)),
            ("eliminated", [f"{e.element}: {e.reason}" for e in model.eliminated]),
            ("notes", list(model.notes)),
        ],
    )
    body = "".join(_assignment(name, getattr(model, name)) for name in "ABCD")
    body += f"x0 = {_column(model.x0)};\n"
    matrices = [f"full({m})" if model.is_sparse else m for m in "ABCD"]
    body += _names_call("ss", matrices, model.title, model.states, model.inputs, model.outputs)
    if model.is_sparse:
        body += "clear ijv\n"
    return header + body


def _without_derivative_outputs(descriptor):
    """(E, A, B, C, D, unknowns) with y = C x + F x' + D u rewritten without F.

    Each unknown x_j whose derivative an output uses gets a new unknown
    w_j = x_j' (one more row E: x_j' = w_j), and F's columns move into C.
    """
    used = np.flatnonzero(np.diff(sp.csc_array(descriptor.F).indptr))
    if used.size == 0:
        return descriptor.E, descriptor.A, descriptor.B, descriptor.C, descriptor.D, list(descriptor.unknowns)
    size, extra = descriptor.size, used.size
    pick = sp.csr_array((np.ones(extra), (np.arange(extra), used)), shape=(extra, size))
    E = sp.block_array([[descriptor.E, None], [pick, sp.csr_array((extra, extra))]], format="csr")
    A = sp.block_array([[descriptor.A, None], [None, sp.eye_array(extra)]], format="csr")
    B = sp.vstack([descriptor.B, sp.csr_array((extra, descriptor.B.shape[1]))], format="csr")
    C = sp.hstack([descriptor.C, sp.csc_array(descriptor.F)[:, used]], format="csr")
    names = list(descriptor.unknowns) + [f"d/dt {descriptor.unknowns[j]}" for j in used]
    return E, A, B, C, descriptor.D, names


def descriptor_matlab(descriptor) -> str:
    """A MATLAB/Octave script that builds the MNA descriptor model with ``dss``.

    ``sys = dss(A, B, C, D, E, 'StateName', unknowns, ...)`` for
    E x' = A x + B u, y = C x + D u. ``dss`` has no term in x' for the
    outputs, so an output that uses a derivative (y = C x + F x' + D u, such as
    a capacitor's current) gets one more unknown ``d/dt v(n)`` per derivative
    it needs, defined by one more equation (x_j' = w_j); the response is
    unchanged.

    Parameters
    ----------
    descriptor : compiler.Descriptor

    Returns
    -------
    str
        The script, to be saved as a ``.m`` file.
    """
    E, A, B, C, D, names = _without_derivative_outputs(descriptor)
    header = _header(
        descriptor.title,
        "E x' = A x + B u,  y = C x + D u (MNA descriptor);  sys is the system",
        [("unknowns", names), ("inputs", list(descriptor.inputs)), ("outputs", list(descriptor.outputs))],
    )
    body = "".join(_assignment(name, matrix) for name, matrix in zip("EABCD", (E, A, B, C, D)))
    matrices = [f"full({m})" for m in "ABCDE"]
    body += _names_call("dss", matrices, descriptor.title, names, descriptor.inputs, descriptor.outputs)
    return header + body + "clear ijv\n"
