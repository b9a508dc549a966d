"""The transient output grid and the points an integration must stop at."""

from __future__ import annotations

import math

import numpy as np

from netc.netlist.diagnostics import CircuitError

__all__ = ["output_grid", "stops", "corner_stops", "MAX_POINTS"]

#: more output points than this is a request no one means
MAX_POINTS = 10_000_000


def output_grid(tstep: float, tstop: float, tstart: float = 0.0) -> np.ndarray:
    """The times a transient reports [s]: tstart, tstart + tstep, ..., then tstop.

    The rule is ngspice's printed grid (``.options interp``): k tstep past
    tstart for every k with tstart + k tstep <= tstop, and tstop itself
    appended when the last of those falls short of it by more than 1e-9
    tstep (a point within that of tstop is taken as tstop). ``.tran 0.3m 1m``
    reports 0, 0.3m, 0.6m, 0.9m, 1m.

    Raises
    ------
    CircuitError
        When tstep <= 0, tstop <= tstart, tstart < 0, or the grid would hold
        more than ``MAX_POINTS`` points.
    """
    tstep, tstop, tstart = float(tstep), float(tstop), float(tstart)
    if not (tstep > 0 and math.isfinite(tstep)):
        raise CircuitError.at(None, f"the transient step must be positive, not {tstep:g} s")
    if not (tstop > tstart >= 0 and math.isfinite(tstop)):
        raise CircuitError.at(
            None, f"the transient must run forward from t >= 0: tstart {tstart:g} s, tstop {tstop:g} s"
        )
    steps = math.floor((tstop - tstart) / tstep + 1e-9)
    if steps + 2 > MAX_POINTS:
        raise CircuitError.at(None, f"{steps} transient steps of {tstep:g} s is too many", "give a larger tstep")
    grid = tstart + tstep * np.arange(steps + 1)
    if tstop - grid[-1] > 1e-9 * tstep:
        grid = np.append(grid, tstop)
    else:
        grid[-1] = tstop
    return grid


def stops(grid: np.ndarray, corners: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Every time an integration from t = 0 must land on: 0, the grid and the input corners.

    A corner within 1e-9 of the grid spacing from a grid point is moved onto it.

    Returns
    -------
    times : ndarray
        Sorted, starting at 0.
    reported : ndarray of int
        For each grid point, its index in ``times``.
    """
    times = np.unique(np.concatenate([[0.0], grid, _snapped(grid, corners)]))
    return times, np.searchsorted(times, grid)


def corner_stops(grid: np.ndarray, corners: np.ndarray) -> np.ndarray:
    """The times an integration that reads its outputs between steps must land on: 0, the input
    corners (moved onto a grid point within 1e-9 of the grid spacing, as in `stops`) and the grid's end.

    Returns
    -------
    ndarray
        Sorted, starting at 0.
    """
    return np.unique(np.concatenate([[0.0], _snapped(grid, corners), grid[-1:]]))


def _snapped(grid: np.ndarray, corners: np.ndarray) -> np.ndarray:
    """The corners strictly inside the grid's span, each within 1e-9 of the grid spacing of a grid point moved onto it."""
    spacing = np.min(np.diff(grid)) if grid.size > 1 else max(grid[0], 1.0)
    snap = 1e-9 * spacing
    corners = np.asarray(corners, dtype=float)
    corners = corners[(corners > snap) & (corners < grid[-1] - snap)]
    if corners.size:
        nearest = np.clip(np.searchsorted(grid, corners), 1, grid.size - 1)
        before, after = grid[nearest - 1], grid[nearest]
        closer = np.where(np.abs(corners - before) <= np.abs(after - corners), before, after)
        corners = np.where(np.abs(corners - closer) <= snap, closer, corners)
    return corners
