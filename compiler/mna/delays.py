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

from netc.netlist.circuit import Circuit, stored_elements
from netc.netlist.element_store import classes_of
from netc.netlist.lines import TransmissionLine
from netc.netlist.signals import Signal

from .assemble import assemble, assemble_mna
from .descriptor import Descriptor
from .stamps import STAMPS, Stamp
from .unknowns import Unknowns

__all__ = ["Delay", "Delayed", "assemble_delayed", "has_lines", "line_waves"]


@dataclass(frozen=True, eq=False)
class Delay:
    """The terms ``P x(t - td)`` of the lines of delay ``td``, with P = ``into @ waves``.

    ``waves`` (2L x N) gives each port's outgoing wave V + Z0 I, the lines'
    ports in order (port 1, port 2 of each); ``into`` (N x 2L) puts the wave
    of each port, negated, into the row of the line's other port. A
    transient keeps the history of the waves alone.
    """

    td: float
    waves: sp.csr_array
    into: sp.csr_array

    @property
    def P(self) -> sp.csr_array:
        return sp.csr_array(self.into @ self.waves)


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
    return TransmissionLine in classes_of(stored_elements(circuit))  # (plain cards kept as columns are no lines)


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
        at = np.flatnonzero(tds == td)
        ports = 2 * at.size
        port1, port2 = np.arange(0, ports, 2), np.arange(1, ports, 2)
        waves = Stamp()
        for port, a, b, k in ((port1, a1[at], b1[at], k1[at]), (port2, a2[at], b2[at], k2[at])):
            waves.voltage_row(port, a, b)
            waves.add("G", port, k, z0[at])
        into = Stamp()
        into.add("G", k1[at], port2, -1.0)
        into.add("G", k2[at], port1, -1.0)
        found.append(Delay(float(td), assemble(waves.G, (ports, n)), assemble(into.G, (n, ports))))
    return tuple(found)


def assemble_delayed(circuit: Circuit, outputs: Sequence[str | Signal] | None = None) -> Delayed:
    """The descriptor of ``circuit`` with each line's delay-free part, and the delayed terms apart.

    Raises
    ------
    CircuitError
        For an unknown output signal or a value no linear model can hold.
    """
    descriptor, index = assemble_mna(circuit, outputs, stamps={**STAMPS, "tline": _delay_free})
    return Delayed(descriptor, _delays(index.of(TransmissionLine), index))


def line_waves(circuit: Circuit, delayed: Delayed) -> list[np.ndarray]:
    """The waves V + Z0 I each line's ports send before t = 0 under ``uic``, from the lines' ``IC=``,
    one array per delay of ``delayed`` (its ports in order)."""
    lines = [e for e in circuit.elements if type(e) is TransmissionLine]
    found = []
    for delay in delayed.delays:
        waves = []
        for e in (e for e in lines if e.td == delay.td):
            waves += [e.v1 + e.z0 * e.i1, e.v2 + e.z0 * e.i2]
        found.append(np.array(waves, dtype=float))
    return found
