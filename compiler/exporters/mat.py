"""The ``mat`` export: a MATLAB/Octave struct written with ``scipy.io.savemat``."""

from __future__ import annotations

import io

import numpy as np
import scipy.sparse as sp

__all__ = ["model_mat"]


def _cell(names) -> np.ndarray:
    """A column cell array of char vectors (n x 1, as MATLAB's ``ss`` keeps its names)."""
    cell = np.empty((len(names), 1), dtype=object)
    for row, name in enumerate(names):
        cell[row, 0] = name
    return cell


def _matrix(matrix):
    return sp.csc_array(matrix, dtype=float) if sp.issparse(matrix) else np.asarray(matrix, dtype=float)


def model_mat(model, *, variable: str = "model") -> bytes:
    """The model as a MATLAB 5 ``.mat`` file holding one struct.

    The struct ``variable`` has fields ``A``, ``B``, ``C``, ``D`` (double; a
    sparse model's matrices are MATLAB sparse), ``x0`` (n x 1), ``StateName``,
    ``InputName``, ``OutputName`` (n x 1, m x 1 and p x 1 cell arrays of
    netc's names, unchanged) and ``Title`` (char). In MATLAB::

        s = load('rc.mat'); m = s.model;
        sys = ss(full(m.A), full(m.B), full(m.C), full(m.D), ...
                 'StateName', m.StateName, 'InputName', m.InputName, 'OutputName', m.OutputName);

    Parameters
    ----------
    model : compiler.StateSpace
    variable : the name of the struct in the file

    Returns
    -------
    bytes
        The file's contents; ``scipy.io.loadmat`` reads them back.

    Examples
    --------
    >>> import netc
    >>> model = netc.compile(netc.parse("rc\\nV1 1 0 AC 1\\nR1 1 2 1k\\nC1 2 0 1u\\n.print ac v(2)\\n"))
    >>> import io, scipy.io
    >>> struct = scipy.io.loadmat(io.BytesIO(model_mat(model)), simplify_cells=True)["model"]
    >>> struct["StateName"], struct["OutputName"], struct["Title"]
    ('v_C1', 'v(2)', 'rc')
    """
    import scipy.io

    struct = {name: _matrix(getattr(model, name)) for name in "ABCD"}
    struct["x0"] = np.asarray(model.x0, dtype=float).reshape(-1, 1)
    struct["StateName"] = _cell(model.states)
    struct["InputName"] = _cell(model.inputs)
    struct["OutputName"] = _cell(model.outputs)
    struct["Title"] = model.title
    buffer = io.BytesIO()
    scipy.io.savemat(buffer, {variable: struct}, oned_as="column", do_compression=True)
    return buffer.getvalue()
