"""A dense textbook MNA of generated circuits: poles and AC responses, independent of netc and ngspice.

Small and plain on purpose (Ho, Ruehli & Brennan 1975): unknowns are the node
voltages, then a branch current for every V, L, E and H in element order; the
pencil is ``(G + s C) x = b`` with ``b`` the sources' AC magnitudes. It is
what :mod:`tests.support.circuits` uses to keep only stable circuits, and a
second reference that checks the ngspice harness itself (they agree to about
1e-9 on generated circuits).

References
----------
C.-W. Ho, A. E. Ruehli and P. A. Brennan, "The modified nodal approach to
network analysis", IEEE Trans. Circuits Syst. 22(6), 1975.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import scipy.linalg

if TYPE_CHECKING:
    from ._builder import Part

__all__ = ["Pencil", "pencil", "poles", "ac_response"]

_BRANCH_KINDS = frozenset("VLEH")
_SIGNAL = re.compile(r"^\s*([vi])\s*\(\s*([^,()\s]+)\s*(?:,\s*([^,()\s]+)\s*)?\)\s*$", re.IGNORECASE)


@dataclass(frozen=True)
class Pencil:
    """``(G + s C) x = b`` over ``unknowns`` (``v(n)`` for nodes, then ``i(X)`` for branches)."""

    G: np.ndarray
    C: np.ndarray
    b: np.ndarray
    unknowns: tuple[str, ...]
    parts: tuple[Part, ...]

    def index(self, unknown: str) -> int | None:
        """Position of an unknown; None for ground."""
        return None if unknown.lower() in ("v(0)", "v(gnd)") else self.unknowns.index(unknown)


def _conductance(pencil: Pencil, matrix: np.ndarray, a: str, b: str, c: str, d: str, value: float) -> None:
    """``matrix`` gets ``value`` times v(c) - v(d) flowing out of node a and into node b."""
    for row, row_sign in ((a, 1.0), (b, -1.0)):
        for col, col_sign in ((c, 1.0), (d, -1.0)):
            i, j = pencil.index(f"v({row})"), pencil.index(f"v({col})")
            if i is not None and j is not None:
                matrix[i, j] += row_sign * col_sign * value


def _incidence(pencil: Pencil, part: Part) -> int:
    """KCL and KVL entries of a branch unknown; returns its row."""
    k = pencil.index(f"i({part.name})")
    for node, sign in zip(part.nodes, (1.0, -1.0)):
        i = pencil.index(f"v({node})")
        if i is not None:
            pencil.G[i, k] += sign
            pencil.G[k, i] += sign
    return k


def _stamp_r(pencil: Pencil, part: Part) -> None:
    _conductance(pencil, pencil.G, *part.nodes, *part.nodes, 1.0 / part.value)


def _stamp_c(pencil: Pencil, part: Part) -> None:
    _conductance(pencil, pencil.C, *part.nodes, *part.nodes, part.value)


def _stamp_l(pencil: Pencil, part: Part) -> None:
    k = _incidence(pencil, part)
    pencil.C[k, k] -= part.value


def _stamp_k(pencil: Pencil, part: Part) -> None:
    first, second = (next(p for p in pencil.parts if p.name == name) for name in part.control)
    i, j = pencil.index(f"i({first.name})"), pencil.index(f"i({second.name})")
    mutual = part.value * np.sqrt(first.value * second.value)
    pencil.C[i, j] -= mutual
    pencil.C[j, i] -= mutual


def _stamp_v(pencil: Pencil, part: Part) -> None:
    pencil.b[_incidence(pencil, part)] += part.ac


def _stamp_i(pencil: Pencil, part: Part) -> None:
    for node, sign in zip(part.nodes, (-1.0, 1.0)):  # from the first node through the source
        i = pencil.index(f"v({node})")
        if i is not None:
            pencil.b[i] += sign * part.ac


def _stamp_e(pencil: Pencil, part: Part) -> None:
    k = _incidence(pencil, part)
    for node, sign in zip(part.control, (-1.0, 1.0)):
        j = pencil.index(f"v({node})")
        if j is not None:
            pencil.G[k, j] += sign * part.value


def _stamp_g(pencil: Pencil, part: Part) -> None:
    _conductance(pencil, pencil.G, *part.nodes, *part.control, part.value)


def _stamp_f(pencil: Pencil, part: Part) -> None:
    j = pencil.index(f"i({part.control[0]})")
    for node, sign in zip(part.nodes, (1.0, -1.0)):
        i = pencil.index(f"v({node})")
        if i is not None:
            pencil.G[i, j] += sign * part.value


def _stamp_h(pencil: Pencil, part: Part) -> None:
    pencil.G[_incidence(pencil, part), pencil.index(f"i({part.control[0]})")] -= part.value


_STAMPS: dict[str, Callable[[Pencil, Part], None]] = {
    "R": _stamp_r,
    "C": _stamp_c,
    "L": _stamp_l,
    "K": _stamp_k,
    "V": _stamp_v,
    "I": _stamp_i,
    "E": _stamp_e,
    "G": _stamp_g,
    "F": _stamp_f,
    "H": _stamp_h,
}


def pencil(parts: Sequence[Part]) -> Pencil:
    """The MNA pencil of a generated circuit's parts."""
    nodes = dict.fromkeys(n for part in parts for n in part.nodes if n != "0")
    unknowns = (*(f"v({n})" for n in nodes), *(f"i({p.name})" for p in parts if p.kind in _BRANCH_KINDS))
    size = len(unknowns)
    result = Pencil(np.zeros((size, size)), np.zeros((size, size)), np.zeros(size), unknowns, tuple(parts))
    for part in parts:
        _STAMPS[part.kind](result, part)
    return result


def poles(parts: Sequence[Part], *, rtol: float = 1e-13, refuse_singular: bool = False) -> np.ndarray:
    """The finite natural frequencies [rad/s]: generalized eigenvalues of ``(G, -C)`` by QZ.

    An eigenvalue ``alpha / beta`` counts as infinite when
    ``|beta| ||G||_1 <= rtol |alpha| ||C||_1``. Poles more than about 1e13 times
    faster than the slowest are beyond double precision and may be lost (this
    happens with the extreme pF/MOhm value mixes).

    With ``refuse_singular``, raises ``numpy.linalg.LinAlgError`` for a singular
    pencil, det(G + sC) = 0 for every s (an H source whose gain equals its series
    resistor, across its own controlling source, leaves that source's current
    free): QZ then gives a pair with alpha and beta both at rounding level of the
    norms, and arbitrary "poles". The test is against the norms, so it is for
    circuits of ordinary units (the generator's), not for ones scaled by 1e12.
    """
    mna = pencil(parts)
    alpha, beta = scipy.linalg.eig(mna.G, -mna.C, right=False, homogeneous_eigvals=True)
    g_norm, c_norm = np.linalg.norm(mna.G, 1), np.linalg.norm(mna.C, 1)
    if refuse_singular and np.any((np.abs(alpha) <= rtol * g_norm) & (np.abs(beta) <= rtol * c_norm)):
        raise np.linalg.LinAlgError("singular pencil: det(G + sC) vanishes for every s")
    finite = np.abs(beta) * g_norm > rtol * np.abs(alpha) * c_norm
    return np.sort_complex(alpha[finite] / beta[finite])


def ac_response(parts: Sequence[Part], freqs: np.ndarray, signals: Sequence[str]) -> dict[str, np.ndarray]:
    """Complex responses of ``v(n)``, ``v(a,b)`` and ``i(X)`` at ``freqs`` [Hz], by direct solves."""
    mna = pencil(parts)
    solutions = np.array([np.linalg.solve(mna.G + 2j * np.pi * f * mna.C, mna.b) for f in freqs])
    return {signal: _signal(mna, solutions, 2j * np.pi * np.asarray(freqs), signal) for signal in signals}


def _signal(mna: Pencil, x: np.ndarray, s: np.ndarray, signal: str) -> np.ndarray:
    kind, a, b = _SIGNAL.match(signal).groups()
    if kind.lower() == "v":
        return _voltage(mna, x, a, b or "0")
    if f"i({a})" in mna.unknowns:
        return x[:, mna.index(f"i({a})")]
    part = next(p for p in mna.parts if p.name.lower() == a.lower())
    across = _voltage(mna, x, *part.nodes)
    currents = {
        "R": lambda: across / part.value,
        "C": lambda: s * part.value * across,
        "I": lambda: np.full(len(s), part.ac, dtype=complex),
        "G": lambda: part.value * _voltage(mna, x, *part.control),
        "F": lambda: part.value * x[:, mna.index(f"i({part.control[0]})")],
    }
    return currents[part.kind]()


def _voltage(mna: Pencil, x: np.ndarray, a: str, b: str) -> np.ndarray:
    def node(n: str) -> np.ndarray:
        i = mna.index(f"v({n})")
        return np.zeros(len(x), dtype=complex) if i is None else x[:, i]

    return node(a) - node(b)
