"""The ``npz`` export: the model as plain NumPy arrays, readable with ``allow_pickle=False``."""

from __future__ import annotations

import io

import numpy as np
import scipy.sparse as sp

__all__ = ["model_npz"]


def _names(names) -> np.ndarray:
    return np.array(list(names), dtype=str).reshape(len(names))


def _matrix_arrays(name: str, matrix) -> dict[str, np.ndarray]:
    if not sp.issparse(matrix):
        return {name: np.asarray(matrix, dtype=float)}
    csr = sp.csr_array(matrix, dtype=float)
    csr.sort_indices()
    return {
        f"{name}_data": csr.data,
        f"{name}_indices": csr.indices.astype(np.int64),
        f"{name}_indptr": csr.indptr.astype(np.int64),
        f"{name}_shape": np.array(csr.shape, dtype=np.int64),
    }


def model_npz(model) -> bytes:
    """The model as a compressed ``.npz`` archive of plain arrays (no pickled objects).

    Layout (every entry loads with ``numpy.load(path, allow_pickle=False)``):

    - ``A``, ``B``, ``C``, ``D``: 2-D float64, shapes (n, n), (n, m), (p, n),
      (p, m). For a sparse model each matrix ``M`` is stored instead as its
      CSR components ``M_data`` (float64), ``M_indices``, ``M_indptr`` and
      ``M_shape`` (int64), so that
      ``scipy.sparse.csr_array((M_data, M_indices, M_indptr), shape=M_shape)``
      rebuilds it; a key ``A`` or ``A_data`` says which.
    - ``x0``: 1-D float64 of length n, the initial state.
    - ``states``, ``inputs``, ``outputs``, ``definitions``: 1-D unicode arrays
      with netc's names unchanged (``v_X1.C1``, ``v(a,b)``).
    - ``eliminated_element``, ``eliminated_reason``: 1-D unicode arrays, the
      capacitors and inductors that are not states and why.
    - ``title``: a 0-d unicode array.

    Parameters
    ----------
    model : compiler.StateSpace

    Returns
    -------
    bytes
        The archive, to be written to a ``.npz`` file.

    Examples
    --------
    >>> import netc
    >>> model = netc.compile(netc.parse("rc\\nV1 1 0 AC 1\\nR1 1 2 1k\\nC1 2 0 1u\\n.print ac v(2)\\n"))
    >>> import io, numpy as np
    >>> archive = np.load(io.BytesIO(model_npz(model)), allow_pickle=False)
    >>> archive["states"], archive["A"].shape, archive["B"].shape
    (array(['v_C1'], dtype='<U4'), (1, 1), (1, 1))
    """
    arrays: dict[str, np.ndarray] = {}
    for name in "ABCD":
        arrays.update(_matrix_arrays(name, getattr(model, name)))
    arrays["x0"] = np.asarray(model.x0, dtype=float)
    arrays["states"] = _names(model.states)
    arrays["inputs"] = _names(model.inputs)
    arrays["outputs"] = _names(model.outputs)
    arrays["definitions"] = _names(model.definitions)
    arrays["eliminated_element"] = _names([e.element for e in model.eliminated])
    arrays["eliminated_reason"] = _names([e.reason for e in model.eliminated])
    arrays["title"] = np.array(model.title, dtype=str)
    buffer = io.BytesIO()
    np.savez_compressed(buffer, **arrays)
    return buffer.getvalue()
