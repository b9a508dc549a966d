"""Each transmission line's delay replaced by a Pade approximant, realised as states: a finite model of the line.

e^{-x} (x = s TD) is approximated by its Pade [N/N] approximant
R(x) = P(-x) / P(x), P(x) = sum_k (2N-k)! N! / ((2N)! k! (N-k)!) x^k, exact to
order x^{2N} and all-pass like the delay itself (|R(j w)| = 1). With r_i the
roots of P (all in the left half-plane), R = (-1)^N prod_i (x + r_i) / (x - r_i),
realised as a cascade of first-order (real root) and second-order (complex
pair) all-pass sections. Each line ``T1`` becomes, for each port k
(`netc.netlist.lines`: V_k - Z0 I_k is the wave that left the other port
TD ago):

    T1.k.Z0   Z0 from the port's first node to T1.k.m    (k = 1 or 2)
    T1 / T1.2 VCVS T1.k.m -> the port's second node, of value v(T1.k.e):
              so i(T1) and i(T1.2) are the port currents, as with the exact line
    T1.k.w    node holding the other port's outgoing wave V + Z0 I = 2 V - e
    T1.dk.1 ... T1.dk.N   capacitors of TD farads: the N states v_T1.dk.i of the
              delay into port k (a section's states in turn; T TD x' = ... in
              units of the delay)
    T1.k.e    the delayed wave, R(s TD) applied to the other port's wave

plus the 1-ohm resistors and VCCSs that hold the algebraic nodes (``T1.k.w``,
``T1.k.e``, the sections' outputs). At DC R = 1, the line's own DC model.

References: G. A. Baker and P. Graves-Morris, *Pade Approximants*, 2nd ed.,
Cambridge University Press, 1996, ch. 1 (the exponential's table).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .circuit import Circuit
from .diagnostics import CircuitError
from .elements import VCCS, VCVS, Capacitor, Element, Resistor
from .lines import TransmissionLine
from .signals import parse_signal

__all__ = ["with_pade", "pade_coefficients", "MAX_PADE", "PADE_HINT"]

#: what a wrong order is told
PADE_HINT = "the approximant of order N matches e^(-s TD) to order (s TD)^(2N); N = 4 to 8 is usual"
#: the highest order offered: the roots of P spread as N grows, and past this the cascade's gains span 1e10
MAX_PADE = 12


def pade_coefficients(order: int) -> np.ndarray:
    """The coefficients of P (ascending powers of x) of e^{-x}'s Pade [N/N] approximant P(-x)/P(x).

    Examples
    --------
    >>> pade_coefficients(2).tolist()  # 1 + x/2 + x^2/12
    [1.0, 0.5, 0.08333333333333333]
    """
    n = order
    return np.array([math.factorial(2 * n - k) * math.factorial(n)
                     / (math.factorial(2 * n) * math.factorial(k) * math.factorial(n - k)) for k in range(n + 1)])  # fmt: skip


def with_pade(circuit: Circuit, order: int) -> Circuit:
    """``circuit`` with every transmission line's delay replaced by the Pade [``order``/``order``] states.

    The same circuit when it has no line.

    Raises
    ------
    CircuitError
        When ``order`` is not an integer from 1 to `MAX_PADE`.
    """
    if not (isinstance(order, (int, np.integer)) and 1 <= order <= MAX_PADE):
        raise CircuitError.at(None, f"the Pade order must be an integer from 1 to {MAX_PADE}, not {order!r}",
                              PADE_HINT)  # fmt: skip
    if not any(type(e) is TransmissionLine for e in circuit.elements):
        return circuit
    roots = np.roots(pade_coefficients(int(order))[::-1])
    elements: list[Element] = []
    nodes = list(circuit.nodes)
    for element in circuit.elements:
        if type(element) is not TransmissionLine:
            elements.append(element)
            continue
        parts = _line(element, roots)
        elements += parts
        for part in parts:
            nodes += [n for n in (part.n_pos, part.n_neg) if n != "0" and n not in nodes]
    # the default outputs stay the circuit's own node voltages, not the approximants' internal nodes
    outputs = circuit.outputs or tuple(parse_signal(f"v({node})") for node in circuit.nodes)
    return dataclasses.replace(circuit, elements=tuple(elements), nodes=tuple(dict.fromkeys(nodes)), outputs=outputs)


def _line(line: TransmissionLine, roots: np.ndarray) -> list[Element]:
    name, span, z0 = line.name, line.span, line.z0
    ports = {1: (line.n_pos, line.n_neg), 2: (line.p2_pos, line.p2_neg)}
    parts: list[Element] = []

    for k, other in ((1, 2), (2, 1)):
        pos, neg = ports[k]
        o_pos, o_neg = ports[other]
        prefix = f"{name}.{k}"
        parts.append(Resistor(f"{prefix}.Z0", pos, f"{prefix}.m", z0, span=span))
        parts.append(VCVS(name if k == 1 else f"{name}.2", f"{prefix}.m", neg, f"{prefix}.e", "0", 1.0, span=span))
        wave = f"{prefix}.w"  # the other port's outgoing wave, 2 V - e
        parts.append(Resistor(f"{wave}.R", wave, "0", 1.0, span=span))
        parts.append(VCCS(f"{wave}.G1", "0", wave, o_pos, o_neg, 2.0, span=span))
        parts.append(VCCS(f"{wave}.G2", "0", wave, f"{name}.{other}.e", "0", -1.0, span=span))
        parts += _sections(name, k, line.td, roots, wave, f"{prefix}.e", span)
    return parts


def _sections(name: str, k: int, td: float, roots: np.ndarray, source: str, out: str, span) -> list[Element]:
    """The all-pass cascade from node ``source`` to node ``out``: (-1)^N prod (x + r)/(x - r), x = s td."""
    real = sorted(r.real for r in roots if abs(r.imag) <= 1e-9 * abs(r))
    pairs = sorted((r for r in roots if r.imag > 1e-9 * abs(r)), key=lambda r: r.real)
    sections = [(r,) for r in real] + [(r,) * 2 for r in pairs]
    sign = -1.0 if len(roots) % 2 else 1.0
    parts: list[Element] = []
    state = 0
    node_in = source
    for index, section in enumerate(sections, 1):
        last = index == len(sections)
        node_out = out if last else f"{name}.{k}.y{index}"
        gain = sign if last else 1.0

        def cap() -> str:
            nonlocal state
            state += 1
            node = f"{name}.d{k}.{state}"
            parts.append(Capacitor(node, node, "0", td, span=span))
            return node

        def g(tag: str, into: str, control: str, value: float) -> None:
            parts.append(VCCS(f"{into}.{tag}", "0", into, control, "0", float(value), span=span))

        if len(section) == 1:  # td x' = r x + u;  y = u + 2 r x
            r = float(section[0].real)
            x = cap()
            g("Gr", x, x, r)
            g("Gu", x, node_in, 1.0)
            parts.append(Resistor(f"{node_out}.R", node_out, "0", 1.0, span=span))
            g("Gu", node_out, node_in, gain)
            g("Gx", node_out, x, gain * 2 * r)
        else:  # td x1' = x2;  td x2' = -|r|^2 x1 + 2 Re r x2 + u;  y = u + 4 Re r x2
            alpha, m = float(section[0].real), float(abs(section[0]) ** 2)
            x1, x2 = cap(), cap()
            g("Gx", x1, x2, 1.0)
            g("Gm", x2, x1, -m)
            g("Ga", x2, x2, 2 * alpha)
            g("Gu", x2, node_in, 1.0)
            parts.append(Resistor(f"{node_out}.R", node_out, "0", 1.0, span=span))
            g("Gu", node_out, node_in, gain)
            g("Gx", node_out, x2, gain * 4 * alpha)
        node_in = node_out
    return parts
