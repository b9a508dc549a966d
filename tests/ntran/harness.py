"""The differential harness of the non-linear transient: netc against a tight ngspice 39 run, point by point.

Both run the deck with ``.options reltol=1e-6 abstol=1e-12 vntol=1e-9``
and the same method; ngspice with a step bound of tstep / 100 (its accepted
points interpolated linearly onto the grid: `tests.support.ngspice.run_tran`,
within 4e-5 of full scale of a run ten times finer), netc with its default
bound (min(tstep, span / 50)), so that netc's own step control is what is
tested. The error is the largest difference over the grid, relative to the
signal's full scale (its range in the reference run). Under ``uic`` ngspice
writes no point at t = 0 (its first is its first step), so t = 0 is left
out there: netc's t = 0 is checked against closed forms instead.
"""

from __future__ import annotations

import warnings

import numpy as np

import netc
from netc.netlist.circuit import Transient
from tests.support.ngspice import run_tran

__all__ = ["TIGHT", "errors", "period"]

TIGHT = ".options reltol=1e-6 abstol=1e-12 vntol=1e-9"


def errors(text: str, signals, *, method: str) -> dict[str, float]:
    """Per signal, netc's largest deviation from ngspice's over the deck's grid, relative to full scale."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        circuit = netc.parse(f"{text}{TIGHT} method={method}\n")
    card = circuit.analysis(Transient)
    time, ours = netc.transient(circuit, outputs=signals)
    grid, theirs = run_tran(text, signals, card.tstep, card.tstop, reltol=1e-6, method=method, tmax=card.tstep / 100,
                            uic=card.uic)  # fmt: skip
    assert np.allclose(time, grid, rtol=0, atol=1e-12 * card.tstop)
    after = slice(1 if card.uic else 0, None)
    return {s: float(np.max(np.abs(ours[s][after] - theirs[s][after])) / max(np.ptp(theirs[s][after]), 1e-12))
            for s in signals}  # fmt: skip


def period(time: np.ndarray, y: np.ndarray, *, level: float) -> float:
    """The mean period of ``y`` from its upward crossings of ``level`` (interpolated linearly), after the first."""
    above = y >= level
    k = np.flatnonzero(~above[:-1] & above[1:])
    crossings = time[k] + (level - y[k]) * (time[k + 1] - time[k]) / (y[k + 1] - y[k])
    assert len(crossings) >= 3, "fewer than three upward crossings"
    return float(np.mean(np.diff(crossings[1:])))
