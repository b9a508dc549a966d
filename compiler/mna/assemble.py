"""Assemble the MNA descriptor of a circuit from the element stamps: sparse, or dense for a direct solve.

``assemble_mna`` gives the sparse ``Descriptor`` the compiler reduces;
``dense_mna`` adds the same stamps into numpy arrays (``DenseMNA``), for a
caller that solves a small circuit's equations directly at a few points and
should not load SciPy for it.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from netc.netlist import elements as el
from netc.netlist.circuit import Circuit
from netc.netlist.diagnostics import CircuitError, error
from netc.netlist.element_store import column
from netc.netlist.signals import Signal

from .descriptor import Descriptor
from .outputs import output_matrices, resolve_outputs
from .stamps import STAMPS, Stamp, stamp_all
from .triplets import csr, dense
from .unknowns import Unknowns

if TYPE_CHECKING:
    import scipy.sparse as sp

__all__ = ["build_descriptor", "assemble_mna", "assemble", "DenseMNA", "dense_mna"]


def _check_values(index: Unknowns) -> None:
    """Reject the values no linear model can hold (a zero resistance, a value that is not finite).

    An infinite resistance is an open circuit, conductance 0: a semiconductor
    resistor whose effective width is 0 has one, as in ngspice
    (`netc.netlist.resistor_models`, which warns at its card).

    The values are tested as arrays, kind by kind; only when one fails is the
    netlist scanned for the errors, in netlist order.
    """
    suspect = False
    for kind in index.kinds:
        if kind.value_field is not None:
            # None (an ideal op-amp's gain) reads as nan, and the scan below lets it pass
            values = np.array(column(index.of(kind), kind.value_field), dtype=float)
            if kind is el.Resistor:
                suspect = suspect or not values.all() or not (np.isfinite(values) | (values == np.inf)).all()
            else:
                suspect = suspect or not np.isfinite(values).all()
    if not suspect:
        return
    elements = index.circuit.elements
    problems = [
        error(
            e.span,
            f"{e.name} has zero resistance",
            f"use a 0 V voltage source for a short: V{e.name} {e.n_pos} {e.n_neg} 0",
        )
        for e in elements
        if isinstance(e, el.Resistor) and e.resistance == 0
    ]
    problems += [
        error(e.span, f"{e.name} has a non-finite value")
        for e in elements
        if e.value is not None and not np.isfinite(e.value) and not (isinstance(e, el.Resistor) and e.value == np.inf)
    ]
    if problems:
        raise CircuitError(*problems)


def assemble(triplets: list, shape: tuple[int, int], *, build: Callable = csr) -> sp.csr_array:
    """Sum COO triplets into a CSR array (or what ``build`` makes, ``dense``), dropping ground rows and columns
    (index < 0)."""
    if not triplets:
        return build([], [], [], shape)
    rows = np.concatenate([t[0] for t in triplets])
    cols = np.concatenate([t[1] for t in triplets])
    vals = np.concatenate([t[2] for t in triplets])
    keep = (rows >= 0) & (cols >= 0)
    return build(vals[keep], rows[keep], cols[keep], shape)


def build_descriptor(circuit: Circuit, outputs: Sequence[str | Signal] | None = None) -> Descriptor:
    """The sparse descriptor  E x' = A x + B u,  y = C x + F x' + D u  of ``circuit``.

    Parameters
    ----------
    circuit : a flattened circuit (``netc.load`` / ``netc.parse``)
    outputs : signals ``v(n)``, ``v(a,b)``, ``i(X)``; default: the netlist's
        ``.print``/``.probe``/``.save`` signals, else every node voltage

    Raises
    ------
    CircuitError
        For an unknown output signal or a value no linear model can hold.

    References
    ----------
    C.-W. Ho, A. E. Ruehli, P. A. Brennan, "The modified nodal approach to
    network analysis", IEEE Trans. Circuits Syst. 22(6), 1975.
    """
    return assemble_mna(circuit, outputs)[0]


def assemble_mna(
    circuit: Circuit, outputs: Sequence[str | Signal] | None, *, stamps: Mapping[str, Callable] = STAMPS
) -> tuple[Descriptor, Unknowns]:
    """The descriptor of ``circuit`` and the numbering of its unknowns, each kind stamped by ``stamps``."""
    index, signals, (E, A, B, C, F, D) = _matrices(circuit, outputs, stamps=stamps, build=csr)
    descriptor = Descriptor(
        E=E,
        A=A,
        B=B,
        C=C,
        F=F,
        D=D,
        unknowns=index.names,
        inputs=index.inputs,
        outputs=tuple(str(s) for s in signals),
        sources=index.sources,
        title=circuit.title,
    )
    return descriptor, index


def _matrices(circuit: Circuit, outputs, *, stamps: Mapping[str, Callable], build: Callable):
    """(index, signals, (E, A, B, C, F, D)) of ``circuit``, each matrix made by ``build`` from the stamps."""
    index = Unknowns(circuit)
    _check_values(index)
    signals = resolve_outputs(circuit, outputs)
    stamp: Stamp = stamp_all(index, stamps=stamps)
    n, m = index.size, len(index.sources)
    C, F, D = output_matrices(signals, index, build=build)
    E, G, B = (
        assemble(t, shape, build=build) for t, shape in ((stamp.C, (n, n)), (stamp.G, (n, n)), (stamp.b, (n, m)))
    )
    return index, signals, (E, -G, B, C, F, D)


@dataclass(frozen=True, eq=False)
class DenseMNA:
    """The descriptor  E x' = A x + B u,  y = C x + F x' + D u  as dense float arrays (see ``Descriptor``).

    Attributes
    ----------
    E, A, B, C, F, D : numpy arrays, the ``Descriptor``'s matrices
    index : the numbering of the unknowns and inputs
    signals : the outputs, the rows of C, F and D
    """

    E: np.ndarray
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    F: np.ndarray
    D: np.ndarray
    index: Unknowns
    signals: tuple[Signal, ...]

    def unknowns(self, s: complex, columns: Sequence[int]) -> np.ndarray:
        """(unknowns, columns) complex: x per unit input u_j at the complex frequency ``s``, the solution of
        (s E - A) X = B[:, columns] (numpy's LU; ``numpy.linalg.LinAlgError`` when s E - A is singular)."""
        return np.linalg.solve(s * self.E - self.A, self.B[:, list(columns)].astype(complex))


def dense_mna(
    circuit: Circuit, outputs: Sequence[str | Signal] | None, *, stamps: Mapping[str, Callable] = STAMPS
) -> DenseMNA:
    """The descriptor of ``circuit`` as dense arrays, from the stamps ``assemble_mna`` adds (same checks, same errors)."""
    index, signals, matrices = _matrices(circuit, outputs, stamps=stamps, build=dense)
    return DenseMNA(*matrices, index=index, signals=signals)
