"""Whether a two-port is passive: exactly from its elements for RLC circuits, else by a frequency test.

A two-port is passive when it can never deliver more energy than it took:
Re(V1* I1 + V2* I2) >= 0 at every frequency, with no natural mode growing.
Two tests, in order:

``elements`` (exact): a circuit of resistors, capacitors and inductors of
    non-negative value and couplings with |k| <= 1 (its sources zeroed) stores
    or burns every joule it gets, so it is passive, whatever its topology.

``frequency`` (a test on a grid, for circuits with controlled sources or
    op-amps): an immittance matrix M (z, y, h or g) of a passive two-port is
    positive real: no entry has a pole with Re > 0, a pole on the imaginary
    axis is simple with a Hermitian positive semidefinite residue matrix, and
    the Hermitian part (M(jw) + M(jw)^H) / 2 is positive semidefinite for
    every w. A scattering matrix S is bounded real: no pole with Re >= 0 and
    I - S(jw)^H S(jw) positive semidefinite. The matrices are evaluated on
    ``frequency_grid`` of all the entries' roots (100 points a decade over
    eight decades around them, and 61 points around each root, where the
    features of a rational function lie) with a tolerance of 1e-9 of the
    entries' size. It is a sampled test: a violation narrower than the grid
    resolves could escape it, so a "passive" verdict says on what grid it
    holds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from netc.compiler.lti.frequency_metrics import frequency_grid
from netc.compiler.lti.roots import group_roots
from netc.netlist import elements as el
from netc.netlist.circuit import Circuit

__all__ = ["Passivity", "structural_passivity", "frequency_passivity"]

_TOLERANCE = 1e-9


@dataclass(frozen=True)
class Passivity:
    """A verdict on passivity: ``passive`` (None when it cannot be decided), the ``method`` and the reason."""

    passive: bool | None
    method: str
    reason: str

    def to_json(self) -> dict:
        return {"passive": self.passive, "passivity": {"method": self.method, "reason": self.reason}}


def structural_passivity(circuit: Circuit) -> Passivity | None:
    """Passive for certain when the circuit is RLC only (values >= 0, |k| <= 1); None when it is not RLC only."""
    for e in circuit.elements:
        if isinstance(e, el.Resistor):
            if e.resistance < 0 or (e.ac_resistance is not None and e.ac_resistance < 0):
                return None
        elif isinstance(e, (el.Capacitor, el.Inductor)):
            if e.value < 0:
                return None
        elif isinstance(e, el.MutualInductance):
            if abs(e.coupling) > 1:
                return None
        elif not isinstance(e, (el.VoltageSource, el.CurrentSource)):  # zeroed: a short, an open or a port's z0
            return None
    return Passivity(
        True,
        "elements",
        "only resistors, capacitors and inductors of non-negative value and couplings with |k| <= 1 "
        "(sources zeroed): such a circuit stores or dissipates all the energy it receives",
    )


def _residue(f, pole: complex) -> complex:
    """The residue of f at its simple pole ``pole``."""
    others = [p for p in f.poles if abs(p - pole) > 1e-9 * max(abs(pole), 1.0)]
    return complex(f.gain * np.prod([pole - z for z in f.zeros]) / np.prod([pole - p for p in others]))


def _hermitian_part_check(M: np.ndarray) -> float:
    """The smallest eigenvalue of (M + M^H) / 2, relative to the size of M."""
    size = max(np.abs(M).max(), 1e-300)
    return float(np.linalg.eigvalsh(0.5 * (M + M.conj().T)).min() / size)


def frequency_passivity(matrix, params: str) -> Passivity:
    """The frequency test of the module docstring on an immittance (z, y, h, g) or scattering (s) matrix."""
    entries = [f for row in matrix for f in row]
    roots = np.concatenate([np.concatenate([f.poles, f.zeros]) for f in entries])
    scale = max(np.abs(roots).max(initial=0.0), 1.0)
    axis = lambda p: abs(p.real) <= 1e-12 * max(abs(p), scale * 1e-12)  # noqa: E731
    for f in entries:
        for pole, multiplicity in group_roots(f.poles):
            name = f.symbol
            if pole.real > 0 and not axis(pole):
                return Passivity(False, "frequency", f"{name} has a pole with Re > 0 ({pole:.6g}): a growing mode")
            if axis(pole) and (params == "s" or multiplicity > 1):
                why = "S of a passive two-port has no pole on the imaginary axis" if params == "s" else "it is multiple"
                return Passivity(False, "frequency", f"{name} has a pole on the imaginary axis at {pole:.6g} ({why})")
    if params != "s":
        axis_poles = [p for f in entries for p, _ in group_roots(f.poles) if axis(p) and p.imag >= 0]
        for pole in axis_poles:
            R = np.array([[_residue(f, pole) if np.any(np.abs(f.poles - pole) <= 1e-9 * max(abs(pole), 1.0)) else 0.0
                           for f in row] for row in matrix])  # fmt: skip
            if np.abs(R - R.conj().T).max() > 1e-7 * np.abs(R).max() or _hermitian_part_check(R) < -1e-7:
                return Passivity(
                    False, "frequency", f"the residues at the pole {pole:.6g} are not positive semidefinite"
                )
    grid = frequency_grid(roots)
    for w in np.concatenate([[0.0], grid]):
        s = 1j * w
        if any(np.any(np.abs(f.poles - s) <= 1e-9 * max(abs(s), 1.0)) for f in entries):
            continue
        M = np.array([[complex(f(s)) for f in row] for row in matrix])
        if not np.all(np.isfinite(M)):
            continue
        margin = (
            float(np.linalg.eigvalsh(np.eye(2) - M.conj().T @ M).min()) if params == "s" else _hermitian_part_check(M)
        )
        if margin < -_TOLERANCE:
            what = "I - S^H S" if params == "s" else f"the Hermitian part of {params}(jw)"
            return Passivity(
                False, "frequency", f"{what} is not positive semidefinite at {w / (2 * np.pi):.6g} Hz: power flows out"
            )
    what = "I - S(jw)^H S(jw)" if params == "s" else f"the Hermitian part of {params}(jw)"
    return Passivity(
        True,
        "frequency",
        f"no pole in the right half-plane and {what} positive semidefinite on {grid.size + 1} frequencies "
        "around every pole and zero (a sampled test)",
    )
