"""PRIMA: a congruence projection of the MNA pencil on a block Krylov space, passive for RLC circuits."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from netc.netlist.diagnostics import CircuitError

from .krylov import BlockArnoldi, KrylovBasis, merge
from .pencil import ShiftedPencil, factor
from .projection import ALGEBRAIC, DenseStateSpace, to_state_space
from .system import MnaSystem

__all__ = ["Prima", "prima", "expansion_points", "circuit_rate", "low_shift"]

#: at most this many real expansion points over a band
_BAND_POINTS = 4
#: the largest estimated condition number a low expansion point's pencil may have
LOW_SHIFT_CONDITION = 1e12


def circuit_rate(system: MnaSystem) -> float:
    """A typical rate of the circuit [rad/s]: the median over its unknowns of |A_ii| / E_ii (a node's G / C).

    Falls back to ||A||_F / ||E||_F when no unknown has both, and to 1 for a
    circuit without capacitors or inductors.
    """
    e, a = system.E.diagonal(), np.abs(system.A.diagonal())
    both = (e > 0) & (a > 0)
    if both.any():
        return float(np.median(a[both] / e[both]))
    norm_e = math.sqrt(float((system.E.data**2).sum()))
    return math.sqrt(float((system.A.data**2).sum())) / norm_e if norm_e > 0 else 1.0


def low_shift(system: MnaSystem, *, steps: int = 8, condition: float = LOW_SHIFT_CONDITION) -> ShiftedPencil | None:
    """The lowest real shift, down from the circuit's rate by factors of 100, whose pencil stays well conditioned.

    For a circuit whose DC matrix is singular (a pole at the origin: capacitors
    charged by a current source with no path to ground): the closer s0 is to
    0, the better the moments it matches describe the low-frequency response,
    until the pole at the origin makes the pencil too ill-conditioned to solve
    (an estimated condition number above ``condition``).
    """
    best = None
    rate = circuit_rate(system)
    for k in range(steps):
        pencil = factor(system.E, system.A, rate * 100.0**-k)
        if pencil is None or pencil.condition() > condition:
            break
        best = pencil
    return best


def expansion_points(
    system: MnaSystem,
    *,
    band: tuple[float, float] | None,
    dc: ShiftedPencil | None,
    low: float | None = None,
    resonant: bool = False,
) -> tuple[complex, ...]:
    """Expansion points [rad/s].

    Without a band: s0 = 0 when the DC matrix is non-singular (``dc`` is its
    factorization), which matches the moments that decide the low-frequency
    response; else ``low``, the lowest well-conditioned shift (``low_shift``),
    or the circuit's typical rate (``circuit_rate``). With ``band = (f1, f2)``
    [Hz]: up to four points spread geometrically over it (from f2 / 100 when
    f1 is 0), plus 0 when f1 is 0 and DC is non-singular; the points are
    2 pi f for a circuit without inductors (its poles are real, and so is its
    arithmetic), j 2 pi f for a ``resonant`` one, whose lightly damped poles
    real shifts approximate poorly.
    """
    if band is None:
        if dc is not None:
            return (0.0,)
        return (low,) if low is not None else (circuit_rate(system),)
    f1, f2 = band
    start = f1 if f1 > 0 else f2 / 100
    count = 1 if start >= f2 else min(_BAND_POINTS, 1 + math.ceil(math.log10(f2 / start) / 2))
    freqs = np.geomspace(start, f2, count) if count > 1 else np.array([f2])
    points = tuple((1j if resonant else 1.0) * 2 * math.pi * float(f) for f in freqs)
    return ((0.0,) if f1 == 0 and dc is not None else ()) + points


@dataclass(frozen=True, eq=False)
class Prima:
    """An orthonormal basis V of the (multipoint) Krylov space and the projected pencil.

    ``model(q)`` is the reduced model on the first q columns:
    ``V^T E V z' = V^T A V z + V^T B u``, ``y = C V z + F V z' + D u``, in
    state-space form. For an RLC circuit in passive form (``MnaSystem``) the
    congruence keeps ``V^T E V >= 0`` and ``-(V^T A V + V^T A^T V) >= 0``, so
    every such model is passive at its ports ``B^T V z`` and stable (poles in
    the closed left half-plane), whatever the outputs. The first q/m block
    moments of H at each expansion point equal the full model's (and, for a
    complex point, at its conjugate: the basis holds the real and imaginary
    parts of its Krylov vectors, so the projection stays real).

    References
    ----------
    A. Odabasioglu, M. Celik and L. T. Pileggi, "PRIMA: passive reduced-order
    interconnect macromodeling algorithm", IEEE Trans. CAD 17(8), 1998.
    """

    system: MnaSystem
    points: tuple[complex, ...]
    V: np.ndarray
    exhausted: bool
    Er: np.ndarray
    Ar: np.ndarray
    Br: np.ndarray
    Cr: np.ndarray
    Fr: np.ndarray

    @property
    def size(self) -> int:
        """Columns of the basis: the largest order available."""
        return self.V.shape[1]

    def descriptor(self, columns: int) -> tuple[np.ndarray, ...]:
        """(Er, Ar, Br, Cr, Fr, D) on the first ``columns`` basis vectors."""
        q = columns
        return self.Er[:q, :q], self.Ar[:q, :q], self.Br[:q], self.Cr[:, :q], self.Fr[:, :q], self.system.D

    def states(self, columns: int) -> int:
        """The states of the model on the first ``columns`` vectors: the directions that store energy."""
        if columns == 0:
            return 0
        e = np.linalg.eigvalsh(0.5 * (self.Er[:columns, :columns] + self.Er[:columns, :columns].T))
        top = max(float(e.max()), 0.0)
        return int(np.count_nonzero(e > ALGEBRAIC * top)) if top > 0 else 0

    def model(self, order: int) -> DenseStateSpace:
        """The reduced model with ``order`` states (fewer when the basis runs out).

        A basis direction without energy (algebraic) adds no state, and each
        column adds at most one, so the model is taken on the longest prefix
        of the basis with at most ``order`` states: the most moments for them.
        """
        columns = min(order, self.size)
        while columns < self.size and self.states(columns + 1) <= order:
            columns += 1
        return to_state_space(*self.descriptor(columns))


def _prefix(process: BlockArnoldi, vectors: int) -> KrylovBasis:
    """The first ``vectors`` columns of a process's basis (a longer one was built for fewer points)."""
    basis = process.basis()
    exhausted = basis.exhausted and vectors >= basis.size
    return KrylovBasis(basis.V[:, :vectors], basis.R[:vectors], basis.H[:vectors], exhausted, basis.sigma)


def _factor_near(system: MnaSystem, point: complex) -> ShiftedPencil:
    """The pencil factored at ``point``, or a little above it when it is singular there (a real pole)."""
    for attempt in range(4):
        shifted = point * 1.25**attempt if point else point + attempt * circuit_rate(system)
        pencil = factor(system.E, system.A, shifted)
        if pencil is not None:
            return pencil
    raise CircuitError.at(
        None,
        f"the circuit equations are singular at and near the expansion point {complex(point):.6g} rad/s",
        'give the band of interest, e.g. --band "1k 1meg"',
    )


def prima(
    system: MnaSystem,
    columns: int,
    *,
    points: Sequence[complex],
    pencils: dict[complex, ShiftedPencil],
    processes: dict[complex, BlockArnoldi] | None = None,
) -> Prima:
    """A PRIMA basis of up to ``columns`` real vectors over the expansion ``points`` [rad/s].

    ``pencils`` holds factorizations already made (by point) and ``processes``
    the Arnoldi processes (by point), which a later call with more points
    extends instead of starting again; each point's LU is made once and
    reused by every Arnoldi step.
    """
    m = system.B.shape[1]
    processes = {} if processes is None else processes
    per_point = math.ceil(columns / len(points)) + m
    bases, used = [], []
    for point in points:
        if point not in processes:
            pencil = pencils.get(point) or _factor_near(system, point)
            pencils[point] = pencil
            processes[point] = BlockArnoldi(pencil, system.E, system.B)
        process = processes[point]
        used.append(process.pencil.sigma)
        # a complex vector brings two real directions, its real and imaginary parts
        vectors = columns if len(points) == 1 else per_point
        vectors = math.ceil(vectors / 2) + m if np.iscomplexobj(process.pencil.sigma) else vectors
        bases.append(process.extend(vectors).basis() if vectors > process.size else _prefix(process, vectors))
    merged = merge(bases, m)
    # a space invariant under T holds (s E - A)^-1 B for every s: projecting on it is exact
    exhausted = any(b.exhausted for b in bases) and merged.shape[1] <= columns
    V = merged[:, :columns]
    EV, AV = system.E @ V, system.A @ V
    return Prima(
        system,
        tuple(used),
        V,
        exhausted,
        V.T @ EV,
        V.T @ AV,
        V.T @ system.B,
        np.asarray(system.C @ V),
        np.asarray(system.F @ V),
    )
