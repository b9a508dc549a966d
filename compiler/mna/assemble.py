"""Assemble the sparse MNA descriptor of a circuit from the element stamps."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from operator import attrgetter

import numpy as np
import scipy.sparse as sp

from netc.netlist import elements as el
from netc.netlist.circuit import Circuit
from netc.netlist.diagnostics import CircuitError, error
from netc.netlist.signals import Signal

from .descriptor import Descriptor
from .outputs import output_matrices, resolve_outputs
from .stamps import STAMPS, Stamp, stamp_all
from .triplets import csr
from .unknowns import Unknowns

__all__ = ["build_descriptor", "assemble_mna", "assemble"]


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
            values = np.array(list(map(attrgetter(kind.value_field), index.of(kind))), dtype=float)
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


def assemble(triplets: list, shape: tuple[int, int]) -> sp.csr_array:
    """Sum COO triplets into a CSR array, dropping ground rows and columns (index < 0)."""
    if not triplets:
        return csr([], [], [], shape)
    rows = np.concatenate([t[0] for t in triplets])
    cols = np.concatenate([t[1] for t in triplets])
    vals = np.concatenate([t[2] for t in triplets])
    keep = (rows >= 0) & (cols >= 0)
    return csr(vals[keep], rows[keep], cols[keep], shape)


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
    index = Unknowns(circuit)
    _check_values(index)
    signals = resolve_outputs(circuit, outputs)
    stamp: Stamp = stamp_all(index, stamps=stamps)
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
    return descriptor, index
