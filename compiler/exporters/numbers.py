"""Numbers written exactly: the shortest decimal that reads back as the same float64."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from netc.netlist.diagnostics import CircuitError, Span, error

__all__ = ["exact", "exact_all", "dense", "DENSE_TEXT_LIMIT", "check_dense_text"]

#: the most numbers a dense text export (json, latex, modelica) writes: about 200 MB of text
DENSE_TEXT_LIMIT = 10_000_000


def exact(value: float) -> str:
    """``value`` as Python's ``repr`` writes it (``-5000.0``, ``1e-06``); ``-0.0`` is written ``0.0``.

    Any correctly rounded reader (MATLAB, Octave, Modelica tools, ngspice,
    ``float``) gets back the same float64.
    """
    return repr(float(value) + 0.0)


def exact_all(values) -> list[str]:
    """`exact` of every entry of the 1-D ``values``, at the speed of one ``repr`` a number.

    >>> exact_all(np.array([-0.0, 1e-6, 2.5]))
    ['0.0', '1e-06', '2.5']
    """
    return list(map(float.__repr__, (np.asarray(values, dtype=float).reshape(-1) + 0.0).tolist()))


def dense(matrix) -> np.ndarray:
    """A 2-D float64 ndarray of ``matrix`` (dense or scipy.sparse)."""
    return matrix.toarray() if sp.issparse(matrix) else np.asarray(matrix, dtype=float)


def check_dense_text(model, fmt: str) -> None:
    """Refuse a dense text export of ``model`` that would hold more than `DENSE_TEXT_LIMIT` numbers.

    A 10^4-state ladder's JSON would hold 2e8 numbers (4 GB of text and
    more memory to build it); the sparse formats hold what is there.

    Raises
    ------
    CircuitError
        Naming the size and the formats that fit, at the netlist's first line.
    """
    n, m, p = len(model.states), len(model.inputs), len(model.outputs)
    count = (n + p) * (n + m)
    if count > DENSE_TEXT_LIMIT:
        where = Span(model.circuit.file, 1, 1) if model.circuit is not None else None
        raise CircuitError(error(
            where,
            f"the model has {n} states, {m} inputs and {p} outputs: its {fmt} matrices would hold "
            f"{count:.3g} numbers (at most {DENSE_TEXT_LIMIT:.0e} are written as dense text)",
            "write it sparse with --format npz, mat or matlab, or the MNA descriptor with --form descriptor "
            "--format json; or ask for fewer outputs with --output",
        ))  # fmt: skip
