"""The MNA of a circuit with transmission lines: the delay-free equations and the delayed terms.

A lossless line (`netc.netlist.lines`) of delay T adds, besides its port
currents, terms in x(t - T): with Z0 in each port's row,

    E x' = A x + B u + sum_k P_k x(t - T_k),

where row ``i(T1)`` of A is V1 - Z0 I1 and of its P is -(V2 + Z0 I2)
(``i(T1.2)`` the same with the ports swapped), so that each port obeys
V - Z0 I = (the wave that left the other port T ago). In the frequency
domain the delay is e^{-sT}: (sE - A - sum_k e^{-s T_k} P_k) X = B U, exact;
at DC it is 1, so the operating point solves 0 = (A + sum_k P_k) x + B u.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
import scipy.sparse as sp

from netc.netlist.circuit import Circuit
from netc.netlist.lines import TransmissionLine
from netc.netlist.signals import Signal

from .assemble import _check_values, assemble
from .descriptor import Descriptor
from .outputs import output_matrices, resolve_outputs
from .stamps import STAMPS, Stamp, stamp_all
from .unknowns import Unknowns

__all__ = ["Delay", "Delayed", "assemble_delayed", "has_lines"]


@dataclass(frozen=True, eq=False)
class Delay:
    """The terms ``P x(t - td)`` of the equations (``P`` sparse, N x N)."""

    td: float
    P: sp.csr_array


@dataclass(frozen=True, eq=False)
class Delayed:
    """A descriptor and its delayed terms: ``E x' = A x + B u + sum P x(t - td)``."""

    descriptor: Descriptor
    delays: tuple[Delay, ...]

    def at_dc(self) -> Descriptor:
        """The descriptor of the operating point: every delay is 1 there, so A + sum P."""
        A = self.descriptor.A + sum((d.P for d in self.delays), sp.csr_array(self.descriptor.A.shape))
        return replace(self.descriptor, A=sp.csr_array(A))

    def delayed_part(self, s: complex) -> sp.csr_array:
        """sum_k e^{-s td_k} P_k at the complex frequency ``s``."""
        shape = self.descriptor.A.shape
        return sum((np.exp(-s * d.td) * d.P for d in self.delays), sp.csr_array(shape, dtype=complex))


def has_lines(circuit: Circuit) -> bool:
    """Whether ``circuit`` holds a transmission line."""
    return any(type(e) is TransmissionLine for e in circuit.elements)


def _line_rows(elements: Sequence[TransmissionLine], index: Unknowns):
    """Each line's port nodes, port currents and Z0, as arrays: (a1, b1, k1, a2, b2, k2, z0)."""
    k1 = index.branches(elements)
    k2 = np.fromiter((index.branch(f"{e.name}.2") for e in elements), dtype=np.int64, count=len(elements))
    z0 = np.fromiter((e.z0 for e in elements), dtype=float, count=len(elements))
    a1, b1 = index.nodes(elements, "n_pos"), index.nodes(elements, "n_neg")
    a2, b2 = index.nodes(elements, "p2_pos"), index.nodes(elements, "p2_neg")
    return a1, b1, k1, a2, b2, k2, z0


def _delay_free(elements: Sequence[TransmissionLine], index: Unknowns) -> Stamp:
    """The port currents in KCL and each port's row ``-(v+ - v-) + Z0 i`` (G form)."""
    stamp = Stamp()
    a1, b1, k1, a2, b2, k2, z0 = _line_rows(elements, index)
    for a, b, k in ((a1, b1, k1), (a2, b2, k2)):
        stamp.incidence(a, b, k)
        stamp.voltage_row(k, a, b, sign=-1.0)
        stamp.add("G", k, k, z0)
    return stamp


def _delays(elements: Sequence[TransmissionLine], index: Unknowns) -> tuple[Delay, ...]:
    """One `Delay` per distinct delay: row i(T1) gets -(V2 + Z0 I2), row i(T1.2) gets -(V1 + Z0 I1)."""
    a1, b1, k1, a2, b2, k2, z0 = _line_rows(elements, index)
    tds = np.fromiter((e.td for e in elements), dtype=float, count=len(elements))
    n = index.size
    found = []
    for td in np.unique(tds):
        at = tds == td
        stamp = Stamp()
        for row, a, b, k in ((k1, a2, b2, k2), (k2, a1, b1, k1)):
            stamp.voltage_row(row[at], a[at], b[at], sign=-1.0)
            stamp.add("G", row[at], k[at], -z0[at])
        found.append(Delay(float(td), assemble(stamp.G, (n, n))))
    return tuple(found)


def assemble_delayed(circuit: Circuit, outputs: Sequence[str | Signal] | None = None) -> Delayed:
    """The descriptor of ``circuit`` with each line's delay-free part, and the delayed terms apart.

    Raises
    ------
    CircuitError
        For an unknown output signal or a value no linear model can hold.
    """
    index = Unknowns(circuit)
    _check_values(index)
    signals = resolve_outputs(circuit, outputs)
    stamp = stamp_all(index, stamps={**STAMPS, "tline": _delay_free})
    n, m = index.size, len(index.sources)
    C, F, D = output_matrices(signals, index)
    descriptor = Descriptor(
        E=assemble(stamp.C, (n, n)),
        A=-assemble(stamp.G, (n, n)),
        B=assemble(stamp.b, (n, m)),
        C=C,
        F=F,
        D=D,
        unknowns=index.names,
        inputs=index.inputs,
        outputs=tuple(str(s) for s in signals),
        sources=index.sources,
        title=circuit.title,
    )
    return Delayed(descriptor, _delays(index.of(TransmissionLine), index))
