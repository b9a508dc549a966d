"""The sparse MNA descriptor model  E x' = A x + B u,  y = C x + F x' + D u."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from netc.netlist.elements import IndependentSource

if TYPE_CHECKING:
    import scipy.sparse as sp

__all__ = ["Descriptor"]


@dataclass(frozen=True, eq=False)
class Descriptor:
    """Modified nodal analysis equations of a circuit, sparse (CSR, float64).

    The unknowns ``x`` are the non-ground node voltages, in the circuit's
    node order, then the branch currents that need unknowns (inductors,
    voltage sources, E, H and op-amp outputs) in netlist order; the inputs
    ``u`` are the independent sources in netlist order. ``F`` carries the
    outputs that depend on derivatives (a capacitor's current
    ``C d/dt v``), so ``y = C x + F x' + D u``.

    Attributes
    ----------
    E, A : (N, N) sparse
    B : (N, m) sparse
    C, F : (p, N) sparse
    D : (p, m) sparse
    unknowns : names of x: ``v(node)`` or ``i(element)``
    inputs : source names, the columns of B and D
    outputs : signal names, the rows of C, F and D
    sources : the source elements behind ``inputs`` (DC, AC and waveform data)
    title : the netlist's title
    """

    E: sp.csr_array
    A: sp.csr_array
    B: sp.csr_array
    C: sp.csr_array
    F: sp.csr_array
    D: sp.csr_array
    unknowns: tuple[str, ...]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    sources: tuple[IndependentSource, ...]
    title: str = ""

    @property
    def size(self) -> int:
        """The number of MNA unknowns N."""
        return self.A.shape[0]

    def dc_inputs(self) -> np.ndarray:
        """Each source's DC value, the vector u of the operating point."""
        return np.array([s.dc for s in self.sources], dtype=float)

    def to_json(self) -> dict:
        """Names and each matrix as sparse triplets: {"shape", "rows", "cols", "values"}."""

        def triplets(matrix):
            coo = matrix.tocoo()
            return {
                "shape": list(matrix.shape),
                "rows": coo.row.tolist(),
                "cols": coo.col.tolist(),
                "values": coo.data.tolist(),
            }

        data = {
            "title": self.title,
            "unknowns": list(self.unknowns),
            "inputs": list(self.inputs),
            "outputs": list(self.outputs),
        }
        data.update({name: triplets(getattr(self, name)) for name in "EABCFD"})
        return data

    def ac_inputs(self) -> np.ndarray:
        """Each source's AC phasor, magnitude * exp(j phase[deg])."""
        return np.array(
            [s.ac_magnitude * np.exp(1j * np.deg2rad(s.ac_phase)) for s in self.sources],
            dtype=complex,
        )
