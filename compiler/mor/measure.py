"""The error of reduced models, measured against the full model on one grid, and the order search it drives."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from .accuracy import Accuracy, accuracy
from .grid import FrequencyGrid, frequency_grid
from .pencil import ShiftedPencil
from .projection import DenseStateSpace
from .reference import FullResponse, full_response
from .response import frequency_response, modes
from .system import MnaSystem

__all__ = ["Measure", "measure_on_grid", "smallest_order"]


@dataclass(frozen=True, eq=False)
class Measure:
    """The full model's response on a grid (solved once), and the error of any reduced model against it."""

    system: MnaSystem
    grid: FrequencyGrid
    full: FullResponse

    def __call__(self, model: DenseStateSpace) -> Accuracy:
        reduced = frequency_response(model.A, model.B, model.C, model.D, 1j * self.grid.omega)
        return accuracy(self.full.H, reduced, self.grid.freq, self.system.inputs, self.system.outputs)

    @property
    def peaks(self) -> np.ndarray:
        """(outputs, inputs): each pair's peak |H| over the grid's finite points."""
        H = self.full.H[np.all(np.isfinite(self.full.H), axis=(1, 2))]
        return np.abs(H).max(axis=0, initial=0.0)


def measure_on_grid(
    system: MnaSystem,
    model: DenseStateSpace,
    *,
    band: tuple[float, float] | None,
    dc: ShiftedPencil | None,
    reached: np.ndarray | None = None,
) -> Measure:
    """The grid sized by the poles of ``model`` (a model close to the full one), and the full response on it.

    ``reached`` (outputs, inputs), given where ``model`` is the compiled model itself, whose exact zeros are
    the circuit's: the pairs its states connect (`response.pairs_reached`). The full response is zero in the
    pairs neither they nor the feedthrough connect: there it is the solves' rounding, which no reduction
    should be measured against or scaled by. A projected model's zeros say nothing of the circuit's.
    """
    poles, residues = modes(model.A, model.B, model.C)
    grid = frequency_grid(poles, residues, band=band, dc=dc is not None)
    full = full_response(system, grid.omega, dc=dc)
    if reached is not None:
        full = replace(full, H=np.where((reached | (model.D != 0))[None], full.H, 0))
    return Measure(system, grid, full)


def smallest_order(error_of: Callable[[int], float], high: int, tol: float) -> int:
    """The smallest order in 1..high whose error is <= tol: doubling, then bisection (``high`` if none).

    The smallest when the error falls with the order, as it does in practice;
    each order's error is computed once.
    """
    cache: dict[int, float] = {}
    error = lambda q: cache[q] if q in cache else cache.setdefault(q, error_of(q))  # noqa: E731
    if high < 1:
        return high
    failed, q = 0, 1
    while q < high and error(q) > tol:
        failed, q = q, min(2 * q, high)
    if error(q) > tol:
        return q
    while q - failed > 1:
        middle = (failed + q) // 2
        failed, q = (failed, middle) if error(middle) <= tol else (middle, q)
    return q
