"""Where PRIMA expands: the points of a request, and more of them where the error over a band is largest."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from .krylov import BlockArnoldi
from .measure import Measure
from .pencil import ShiftedPencil
from .prima import Prima, expansion_points, low_shift, prima
from .projection import DenseStateSpace
from .system import MnaSystem

__all__ = ["Expansion", "expansion", "refine", "BAND_POINTS"]

#: a band gets expansion points added, one at a time where the error is largest, up to this many
BAND_POINTS = 8
#: a new point closer than this (relative) to one there is adds nothing
_NEAR = 0.05


@dataclass(eq=False)
class Expansion:
    """A PRIMA basis over some expansion points, with the factorizations and Arnoldi processes to add more."""

    system: MnaSystem
    columns: int
    points: tuple[complex, ...]
    resonant: bool
    pencils: dict[complex, ShiftedPencil] = field(default_factory=dict)
    processes: dict[complex, BlockArnoldi] = field(default_factory=dict)

    def basis(self, points: tuple[complex, ...] | None = None) -> Prima:
        """The basis over ``points`` (default: this expansion's own)."""
        points = self.points if points is None else points
        return prima(self.system, self.columns, points=points, pencils=self.pencils, processes=self.processes)


def _resonant(system: MnaSystem) -> bool:
    """True when the circuit has inductances (branch unknowns with a nonzero diagonal in E)."""
    rows = [k for k, name in enumerate(system.unknowns) if name.startswith("i(")]
    return bool(system.E.diagonal()[rows].any())


def expansion(
    system: MnaSystem, *, columns: int, band: tuple[float, float] | None, dc: ShiftedPencil | None
) -> Expansion:
    """The expansion points of a request (``prima.expansion_points``), ready to build on."""
    pencils = {0.0: dc} if dc is not None else {}
    low = None
    if dc is None and band is None:
        pencil = low_shift(system)
        if pencil is not None:
            low = float(pencil.sigma)
            pencils[low] = pencil
    resonant = _resonant(system)
    points = expansion_points(system, band=band, dc=dc, low=low, resonant=resonant)
    return Expansion(system, columns, points, resonant, pencils)


def refine(start: Expansion, measure: Measure, fit, *, tol: float | None) -> tuple[Prima, DenseStateSpace]:
    """Add expansion points where the error is largest, and keep the best set (greedy multipoint PRIMA over a band).

    ``fit(basis)`` gives the reduced model of a basis (the order asked, or the
    smallest that meets ``tol``). Each new point goes at the frequency of the
    largest error on the grid (on the imaginary axis for a resonant circuit,
    where lightly damped poles need points of their own); the search stops at
    BAND_POINTS points, when ``tol`` is met, or when the new point would be
    near one there is. The set with the smallest error wins: a point often
    pays off only with the next ones, as a line's resonances fill the band.
    """
    points = start.points
    basis = start.basis()
    model = fit(basis)
    found = measure(model)
    best = (found.relative, points, basis, model)
    while len(points) < BAND_POINTS and not (tol is not None and found.relative <= tol):
        f = found.worst.freq if found.worst is not None else 0.0
        point = (1j if start.resonant else 1.0) * 2 * math.pi * f
        if f <= 0 or any(abs(point - p) <= _NEAR * abs(point) for p in points):
            break
        points = points + (point,)
        basis = start.basis(points)
        model = fit(basis)
        found = measure(model)
        if found.relative < best[0]:
            best = (found.relative, points, basis, model)
    _, start.points, basis, model = best
    return basis, model
