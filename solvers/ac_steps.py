"""The AC response of many circuits of one structure: ``.step`` points and Monte Carlo runs, in process.

Each circuit differs from the first in element values only; its matrices
are the first one's restamped (`netc.solvers.restamp`), and a small system
is solved densely at every frequency in one batched call. A circuit of
another structure, or a large one, goes through `netc.solvers.ac`. The
responses equal the single analysis's to rounding (about 1e-12 relative
or better): the dense solve does not condense the algebraic unknowns first.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np

from netc.netlist.circuit import Circuit
from netc.netlist.resistors import for_ac

from .ac import ac
from .restamp import Restamp

__all__ = ["ac_steps"]

#: systems up to this many unknowns take the dense batched path
_DENSE = 80


def ac_steps(circuits: Iterable[Circuit], freqs, outputs: Sequence[str] | None = None) -> list[dict[str, np.ndarray]]:
    """The complex response of ``outputs`` at ``freqs`` [Hz] for each circuit, in order.

    Parameters
    ----------
    circuits : circuits of one structure (the first sets it; others are solved afresh)
    freqs : frequencies [Hz]
    outputs : signals (default: the first circuit's ``.print``/``.save``, else every node voltage)

    Returns
    -------
    list of dict
        Per circuit, signal -> complex ndarray over ``freqs``.

    Raises
    ------
    CircuitError
        When some circuit's equations are singular at some frequency.
    """
    freqs = np.atleast_1d(np.asarray(freqs, dtype=float)).ravel()
    s = 2j * np.pi * freqs
    restamp: Restamp | None = None
    outputs_dense = None
    results = []
    for circuit in circuits:
        circuit = for_ac(circuit)
        restamp = restamp or Restamp(circuit, outputs)
        dense = restamp.dense(circuit) if restamp.desc.size <= _DENSE else None
        if dense is None:
            results.append(ac(restamp.descriptor(circuit), freqs)[1])
            continue
        E, A, B, sources = dense
        desc = restamp.desc
        if outputs_dense is None:
            outputs_dense = (desc.C.toarray(), desc.F.toarray(), desc.D.toarray())
        C, F, D = outputs_dense
        U = np.array([src.ac_magnitude * np.exp(1j * np.deg2rad(src.ac_phase)) for src in sources], dtype=complex)
        rhs = B @ U if U.size else np.zeros(desc.size, dtype=complex)
        try:
            X = np.linalg.solve(
                s[:, None, None] * E[None] - A[None], np.broadcast_to(rhs, (s.size, desc.size))[:, :, None]
            )
        except np.linalg.LinAlgError:
            results.append(ac(restamp.descriptor(circuit), freqs)[1])  # names what is singular
            continue
        X = X[:, :, 0].T
        direct = D @ U if U.size else np.zeros(len(desc.outputs), dtype=complex)
        Y = C @ X + (F @ X) * s + direct[:, None]
        results.append({name: np.asarray(Y[i]).copy() for i, name in enumerate(desc.outputs)})
    return results
