"""Numbers written exactly: the shortest decimal that reads back as the same float64."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

__all__ = ["exact", "dense"]


def exact(value: float) -> str:
    """``value`` as Python's ``repr`` writes it (``-5000.0``, ``1e-06``); ``-0.0`` is written ``0.0``.

    Any correctly rounded reader (MATLAB, Octave, Modelica tools, ngspice,
    ``float``) gets back the same float64.
    """
    return repr(float(value) + 0.0)


def dense(matrix) -> np.ndarray:
    """A 2-D float64 ndarray of ``matrix`` (dense or scipy.sparse)."""
    return matrix.toarray() if sp.issparse(matrix) else np.asarray(matrix, dtype=float)
