"""The sensitivity of every pole, zero and DC gain of a circuit's transfer functions to every element value.

The poles and zeros are those `netc.compiler.functions.transfer_functions`
reports; each is paired with the eigenvalue of the circuit's MNA pencil
(poles) or of the pair's Rosenbrock pencil (zeros) it is, and moved by the
eigenvector formula of `netc.compiler.lti.sensitivity` with the exact
matrix derivatives of `netc.compiler.mna.parameters`. A pole or zero that
is repeated (or that no pencil eigenvalue matches) has no derivative and
gets None.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from netc.netlist.circuit import Circuit

from .lti.sensitivity import dc_gain_derivative, eigen_triplets, eigenvalue_derivative, matched, rosenbrock
from .mna.assemble import assemble_mna
from .mna.parameters import descriptor_derivatives

__all__ = ["RootSensitivity", "Sensitivities", "pole_zero_sensitivities"]


@dataclass(frozen=True)
class RootSensitivity:
    """One pole or zero and its derivative with respect to each element value (None where it has none).

    ``d`` holds d(root)/d(value) [rad/s per unit of the value];
    ``normalized`` holds (value / root) d(root)/d(value), dimensionless; both
    are ordered by the normalized sensitivity's magnitude, largest first.
    """

    root: complex
    d: dict[str, complex | None]
    normalized: dict[str, complex | None]

    def to_json(self, key: str) -> dict:
        pair = lambda z: None if z is None else [float(z.real) + 0.0, float(z.imag) + 0.0]  # noqa: E731
        return {
            key: pair(self.root),
            "d": {name: pair(z) for name, z in self.d.items()},
            "normalized": {name: pair(z) for name, z in self.normalized.items()},
        }


@dataclass(frozen=True)
class Sensitivities:
    """The sensitivities of one transfer function H = output/input.

    ``gain`` holds d H(0)/d(value) (None when H(0) is not finite) and
    ``gain_normalized`` (value / H(0)) dH(0)/d(value); ``values`` the element values.
    """

    input: str
    output: str
    poles: list[RootSensitivity]
    zeros: list[RootSensitivity]
    gain: dict[str, float | None]
    gain_normalized: dict[str, float | None]
    values: dict[str, float]

    def to_json(self) -> dict:
        """``{"poles": [{"pole": [re, im], "d": {ELEMENT: [re, im]}, "normalized": ...}], "zeros": [...], "gain": ...}``."""
        return {
            "poles": [p.to_json("pole") for p in self.poles],
            "zeros": [z.to_json("zero") for z in self.zeros],
            "gain": dict(self.gain),
            "gain_normalized": dict(self.gain_normalized),
        }


def _ranked(d: dict, normalized: dict) -> tuple[dict, dict]:
    order = sorted(d, key=lambda name: -abs(normalized[name]) if normalized[name] is not None else 1.0)
    return {name: d[name] for name in order}, {name: normalized[name] for name in order}


def _root(root: complex, moves: dict, values: dict) -> RootSensitivity:
    root = complex(root)
    normalized = {
        name: None if d is None or root == 0 else complex(d * values[name] / root) for name, d in moves.items()
    }  # fmt: skip
    return RootSensitivity(root, *_ranked(moves, normalized))


def pole_zero_sensitivities(circuit: Circuit, functions) -> list[Sensitivities]:
    """`Sensitivities` for each of ``functions`` (transfer functions of ``circuit``, as netc computes them).

    Examples
    --------
    The RC low-pass's pole -1/(RC) moves by 1/(R^2 C) per ohm and 1/(R C^2) per farad:

    >>> import netc
    >>> ckt = netc.parse("rc\\nV1 1 0 AC 1\\nR1 1 2 1k\\nC1 2 0 1u\\n")
    >>> [s] = pole_zero_sensitivities(ckt, netc.transfer_functions(ckt, outputs=["v(2)"]))
    >>> {name: f"{d.real:.6g}" for name, d in s.poles[0].d.items()}
    {'R1': '1', 'C1': '1e+09'}
    >>> {name: f"{d.real:.12f}" for name, d in s.poles[0].normalized.items()}
    {'R1': '-1.000000000000', 'C1': '-1.000000000000'}
    """
    outputs = list(dict.fromkeys(h.output for h in functions))
    desc, _ = assemble_mna(circuit, outputs)
    M = {name: sp.csr_array(getattr(desc, name)).toarray() for name in "EABCFD"}
    derivatives = descriptor_derivatives(circuit, outputs)
    values = {d.element: d.value for d in derivatives}
    eigen = eigen_triplets(M["A"], M["E"])
    found = []
    for h in functions:
        j, i = list(desc.inputs).index(h.input), outputs.index(h.output)
        poles = [_moved(p, eigen, M["E"], [(d.element, d.A, d.E) for d in derivatives], values) for p in h.poles]
        Az, Ez = rosenbrock(M["A"], M["B"], M["C"], M["D"], M["E"], M["F"], j, i)
        bordered = [
            (d.element, *rosenbrock(d.A, d.B, d.C, d.D, d.E, d.F, j, i)) for d in derivatives
        ]  # fmt: skip
        zeros = [_moved(z, eigen_triplets(Az, Ez), Ez, bordered, values) for z in h.zeros] if len(h.zeros) else []
        gain = {
            d.element: dc_gain_derivative(M["A"], M["B"], M["C"], M["D"], d.A, d.B, d.C, d.D, j, i) for d in derivatives
        }
        h0 = complex(h(0.0)) if np.isfinite(complex(h(0.0))) else None
        normalized = {
            name: None if g is None or not h0 else float(g * values[name] / h0.real) for name, g in gain.items()
        }  # fmt: skip
        found.append(Sensitivities(h.input, h.output, poles, zeros, *_ranked(gain, normalized), values))
    return found


def _moved(root: complex, eigen, E: np.ndarray, derivatives, values) -> RootSensitivity:
    """The sensitivity of ``root`` to each element, from the eigen-triplet of the pencil it matches."""
    eigenvalues, W, V = eigen
    [k] = matched([root], eigenvalues)
    repeated = k is not None and np.sum(np.abs(eigenvalues - eigenvalues[k]) <= 1e-8 * max(abs(root), 1.0)) > 1
    moves = {}
    for name, dA, dE in derivatives:
        if k is None or repeated:
            moves[name] = None
        else:
            moves[name] = eigenvalue_derivative(eigenvalues[k], W[:, k], V[:, k], E, dA, dE)
    return _root(root, moves, values)
