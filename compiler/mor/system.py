"""The full model a reduction starts from: the MNA descriptor, its chosen inputs, and its passive form."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from netc.compiler.mna.descriptor import Descriptor
from netc.netlist import elements as el
from netc.netlist.circuit import Circuit
from netc.netlist.diagnostics import CircuitError

__all__ = ["MnaSystem", "mna_system", "rlc_structure"]

#: the element kinds of an RLC circuit (with independent sources), whose MNA pencil is passive
_PASSIVE_KINDS = (el.Resistor, el.Capacitor, el.Inductor, el.MutualInductance, el.VoltageSource, el.CurrentSource)


@dataclass(frozen=True, eq=False)
class MnaSystem:
    """``E x' = A x + B u``, ``y = C x + F x' + D u`` over the MNA unknowns, in passive form.

    The rows of independent voltage sources are negated (``-(v+ - v-) = -u``),
    which changes no solution but makes an RLC circuit's pencil passive in the
    sense PRIMA needs: ``E = E^T >= 0`` (capacitances, inductances and mutual
    inductances) and ``-(A + A^T) >= 0`` (conductances; the incidence of
    inductors and sources is skew). Its port outputs are then ``B^T x``: for a
    voltage source the current it delivers, ``-i(V)``; for a current source
    ``I a b`` the voltage ``v(b) - v(a)`` across the terminals it drives.

    Attributes
    ----------
    E, A : (N, N) sparse CSC
    B : (N, m) dense
    C, F : (p, N) sparse CSR
    D : (p, m) dense
    inputs, outputs, unknowns : names of u, y and x
    sources : the source elements behind ``inputs``
    structure : None for an RLC circuit (R > 0, C >= 0, L > 0, coupled inductances
        positive semidefinite, independent sources); otherwise why the pencil is not passive
    title : the netlist's title
    """

    E: sp.csc_array
    A: sp.csc_array
    B: np.ndarray
    C: sp.csr_array
    F: sp.csr_array
    D: np.ndarray
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    unknowns: tuple[str, ...]
    structure: str | None
    sources: tuple[el.IndependentSource, ...] = ()
    title: str = ""

    @property
    def size(self) -> int:
        """The number of MNA unknowns N."""
        return self.A.shape[0]

    @property
    def port_signs(self) -> np.ndarray | None:
        """Signs S with ``C = S B^T`` when each output is its input's port output or its negative, else None.

        Then ``S H(s)`` is the port map: a voltage source's ``i(V)`` is minus
        its port output, a current source ``I a b``'s ``v(b,a)`` is its port output.
        """
        if self.C.shape[0] != self.B.shape[1] or self.F.nnz or np.any(self.D):
            return None
        C, ports = self.C.toarray(), self.B.T
        signs = np.ones(C.shape[0])
        for i in range(C.shape[0]):
            if np.array_equal(C[i], -ports[i]):
                signs[i] = -1.0
            elif not np.array_equal(C[i], ports[i]):
                return None
        return signs


def rlc_structure(circuit: Circuit) -> str | None:
    """None when ``circuit`` is an RLC circuit whose MNA pencil is passive, else the reason it is not."""
    for element in circuit.elements:
        if not isinstance(element, _PASSIVE_KINDS):
            return f"{element.name} is a {element.kind}, which can deliver energy"
        if isinstance(element, el.Resistor) and element.resistance <= 0:
            return f"{element.name} has a negative resistance"
        if isinstance(element, (el.Capacitor, el.Inductor)) and element.value < 0:
            return (
                f"{element.name} has a negative {'capacitance' if isinstance(element, el.Capacitor) else 'inductance'}"
            )
    return _coupling_structure(circuit)


def _coupling_structure(circuit: Circuit) -> str | None:
    """None when the inductance matrix of every group of coupled inductors is positive semidefinite."""
    couplings = [e for e in circuit.elements if isinstance(e, el.MutualInductance)]
    if not couplings:
        return None
    names = sorted({name.lower() for k in couplings for name in (k.inductor1, k.inductor2)})
    position = {name: i for i, name in enumerate(names)}
    L = np.diag([circuit.element(name).inductance for name in names])
    for k in couplings:
        i, j = position[k.inductor1.lower()], position[k.inductor2.lower()]
        L[i, j] = L[j, i] = L[i, j] + k.coupling * np.sqrt(abs(L[i, i] * L[j, j]))
    if np.linalg.eigvalsh(L).min() < -1e-12 * np.abs(L).max():
        return "the coupled inductances are not positive semidefinite (the couplings create energy)"
    return None


def _select_inputs(descriptor: Descriptor, inputs: Sequence[str] | None) -> list[int]:
    if inputs is None:
        return list(range(len(descriptor.inputs)))
    lookup = {name.lower(): j for j, name in enumerate(descriptor.inputs)}
    chosen = []
    for name in inputs:
        if name.lower() not in lookup:
            sources = ", ".join(descriptor.inputs) or "none"
            raise CircuitError.at(
                None, f"{name!r} is not an independent source of the circuit", f"its sources: {sources}"
            )
        if lookup[name.lower()] not in chosen:
            chosen.append(lookup[name.lower()])
    return chosen


def mna_system(circuit: Circuit, descriptor: Descriptor, inputs: Sequence[str] | None = None) -> MnaSystem:
    """The descriptor of ``circuit`` in passive form, driven by ``inputs`` (default: every source).

    Sources left out of ``inputs`` are zero (a voltage source a short, a current
    source open), as in a transfer function.

    Raises
    ------
    CircuitError
        When an input is not an independent source, or the circuit has no
        source (nothing drives it, so there is nothing to reduce).
    """
    if not descriptor.inputs:
        raise CircuitError.at(
            None, "the circuit has no independent source, so its model has no input", "add a source, e.g. V1 1 0 AC 1"
        )
    columns = _select_inputs(descriptor, inputs)
    signs = np.ones(descriptor.size)
    for k, name in enumerate(descriptor.unknowns):
        if name.startswith("i(") and isinstance(circuit.element(name[2:-1]), el.VoltageSource):
            signs[k] = -1.0
    flip = sp.diags_array(signs)
    return MnaSystem(
        E=sp.csc_array(flip @ descriptor.E),
        A=sp.csc_array(flip @ descriptor.A),
        B=(flip @ descriptor.B).toarray()[:, columns],
        C=sp.csr_array(descriptor.C),
        F=sp.csr_array(descriptor.F),
        D=descriptor.D.toarray()[:, columns],
        inputs=tuple(descriptor.inputs[j] for j in columns),
        outputs=descriptor.outputs,
        unknowns=descriptor.unknowns,
        structure=rlc_structure(circuit),
        sources=tuple(descriptor.sources[j] for j in columns),
        title=descriptor.title,
    )
