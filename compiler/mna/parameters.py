"""The derivatives of a circuit's descriptor matrices with respect to each element's value.

Every stamp is affine in one number of its element: the conductance 1/R of a
resistor, the capacitance, the inductance, the coupling k, a controlled
source's gain. So the derivative of each matrix (E, A, B, C, F, D) with
respect to that number is exactly the difference of two descriptors
assembled with two values of it, divided by their difference; the chain
rule then gives the derivative with respect to the element's value
(d/dR = -(1/R^2) d/dg). The one stamp that is not affine is a mutual
inductance M = k sqrt(L1 L2) in the inductances, whose part is added by
hand: dM/dL1 = M / (2 L1).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
import scipy.sparse as sp

from netc.netlist.circuit import Circuit
from netc.netlist.signals import Signal

from .assemble import assemble, assemble_mna
from .stamps import STAMPS
from .unknowns import Unknowns

__all__ = ["MatrixDerivatives", "PARAMETER_KINDS", "descriptor_derivatives"]

#: element kinds whose value moves the poles, zeros and gains (sources only scale the inputs)
PARAMETER_KINDS = frozenset({"resistor", "capacitor", "inductor", "mutual", "vcvs", "vccs", "cccs", "ccvs", "opamp"})
_MATRICES = "EABCFD"


class MatrixDerivatives(NamedTuple):
    """d(matrix)/d(value) of one element, dense, for each of ``E A B C F D``; ``value`` is the element's value."""

    element: str
    value: float
    E: np.ndarray
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    F: np.ndarray
    D: np.ndarray


def _with_value(circuit: Circuit, position: int, value: float, *, drop: Sequence[int] = ()) -> Circuit:
    element = circuit.elements[position]
    changed = dataclasses.replace(element, **{element.value_field: value})
    elements = [changed if k == position else e for k, e in enumerate(circuit.elements) if k not in drop]
    return dataclasses.replace(circuit, elements=tuple(elements))


def _dense(desc) -> dict[str, np.ndarray]:
    return {name: sp.csr_array(getattr(desc, name)).toarray() for name in _MATRICES}


def descriptor_derivatives(circuit: Circuit, outputs: Sequence[str | Signal]) -> list[MatrixDerivatives]:
    """d(E, A, B, C, F, D)/d(value) for every element whose value is a parameter of the model, in netlist order.

    The matrices are those of `netc.compiler.mna.assemble.build_descriptor`
    with the same ``outputs``. An ideal op-amp (no gain) has no value and is
    left out; so are the independent sources, which only scale the inputs.

    Examples
    --------
    >>> import netc
    >>> ckt = netc.parse("rc\\nV1 1 0 AC 1\\nR1 1 2 1k\\nC1 2 0 1u\\n")
    >>> [(d.element, d.E.tolist()) for d in descriptor_derivatives(ckt, ["v(2)"])][1]
    ('C1', [[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.0]])
    """
    found = []
    couplings = [(k, e) for k, e in enumerate(circuit.elements) if e.kind == "mutual"]
    for position, element in enumerate(circuit.elements):
        if element.kind not in PARAMETER_KINDS or element.value is None:
            continue
        x = float(element.value)
        coupled = [(k, m) for k, m in couplings if element.name.lower() in (m.inductor1.lower(), m.inductor2.lower())]
        drop = [k for k, _ in coupled]
        if element.kind == "resistor":  # affine in g = 1/R
            g = 1.0 / x
            high, low = _with_value(circuit, position, 1.0 / (2 * g)), _with_value(circuit, position, x)
            scale = -1.0 / (g * x * x)
        else:  # affine in the value itself
            a, b = (x, x / 2) if x != 0 else (0.5, 0.25)
            high, low = _with_value(circuit, position, a, drop=drop), _with_value(circuit, position, b, drop=drop)
            scale = 1.0 / (a - b)
        upper, lower = _dense(assemble_mna(high, outputs)[0]), _dense(assemble_mna(low, outputs)[0])
        slopes = {name: (upper[name] - lower[name]) * scale for name in _MATRICES}
        if coupled:
            index = Unknowns(circuit)
            mutual = assemble(STAMPS["mutual"]([m for _, m in coupled], index).C, (index.size, index.size)).toarray()
            slopes["E"] = slopes["E"] + mutual / (2 * x)
        found.append(MatrixDerivatives(element.name, x, **slopes))
    return found
