"""AC analysis of a circuit with delays, exact: (sE - A - sum_k e^{-s T_k} P_k) X = B U.

A transmission line's e^{-sT} is no rational function of s, so the
pencil machinery of `netc.solvers.ac` (condensation once, a banded
elimination vectorized over frequencies) does not apply: the matrix is
assembled and factored at each frequency, sparse, as ngspice's ``tra``
loads its two-port per frequency.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .factor import sparse_lu
from .singular import singular_error, undetermined

__all__ = ["delayed_ac"]


def delayed_ac(delayed, freqs) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """The AC response of every output of ``delayed`` (``netc.compiler.mna.delays.Delayed``) at ``freqs`` [Hz].

    Returns ``(freqs, {signal: complex ndarray})``, as `netc.solvers.ac.ac`.

    Raises
    ------
    CircuitError
        When the equations are singular at some frequency; it names the
        unknowns left undetermined.
    """
    desc = delayed.descriptor
    freqs = np.atleast_1d(np.asarray(freqs, dtype=float)).ravel()
    U = desc.ac_inputs()
    rhs = desc.B @ U if U.size else np.zeros(desc.size, dtype=complex)
    direct = desc.D @ U if U.size else np.zeros(len(desc.outputs), dtype=complex)
    E, A = sp.csr_array(desc.E, dtype=complex), sp.csr_array(desc.A, dtype=complex)
    C, F = sp.csr_array(desc.C), sp.csr_array(desc.F)
    Y = np.empty((len(desc.outputs), freqs.size), dtype=complex)
    for column, f in enumerate(freqs):
        s = 2j * np.pi * f
        M = sp.csc_array(s * E - A - delayed.delayed_part(s))
        try:
            x = sparse_lu(M).solve(np.asarray(rhs, dtype=complex))
        except RuntimeError:
            raise singular_error(desc.unknowns, undetermined(sp.csr_array(M))) from None
        Y[:, column] = C @ x + s * (F @ x) + direct
    return freqs, {name: Y[i].copy() for i, name in enumerate(desc.outputs)}
