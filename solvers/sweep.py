"""The frequency points of an ``.ac`` sweep, exactly as ngspice steps them."""

from __future__ import annotations

import math

import numpy as np

from netc.netlist.diagnostics import CircuitError

__all__ = ["sweep_frequencies", "MAX_POINTS"]

#: ngspice's default ``reltol``, which also sets how far past fstop the last point may fall
_RELTOL = 1e-3
#: the most points a sweep may have
MAX_POINTS = 10_000_000


def sweep_frequencies(variation: str, points: int, fstart: float, fstop: float) -> np.ndarray:
    """The frequencies [Hz] of ``.ac dec|oct|lin points fstart fstop``.

    ngspice 39 (``acan.c``) starts at ``fstart`` and multiplies by a ratio
    r, or adds (fstop - fstart)/(points - 1) (lin), while the frequency does
    not pass ``fstop`` by more than ``reltol`` (1e-3) of a step. For dec,
    k = floor(points log10(fstop/fstart)) steps span the sweep exactly,
    r = (fstop/fstart)^(1/k), so fstop itself is the last point; for oct,
    r = 2^(1/points) and the sweep stops at the last point not past fstop.
    The points are computed by the same repeated multiplication or
    addition, so they are ngspice's to the last bit: ``dec 10 1 1e3`` gives
    31 points, both ends included. Two deliberate differences, where
    ngspice misbehaves: ``lin 2`` gives both ends (ngspice only fstart), and
    a dec sweep shorter than one step (k = 0) gives fstart and fstop
    (ngspice gives nothing or never stops).

    Parameters
    ----------
    variation : ``"dec"``, ``"oct"`` or ``"lin"`` (any case)
    points : points per decade (dec), per octave (oct) or in all (lin)
    fstart, fstop : first and last frequency [Hz]

    Returns
    -------
    ndarray
        The frequencies [Hz], increasing.

    Raises
    ------
    CircuitError
        For an unknown variation, fewer than one point, fstop < fstart, a
        logarithmic sweep that starts at or below 0 Hz, more than
        ``MAX_POINTS`` points, or a step too small to advance the frequency.

    Examples
    --------
    >>> len(sweep_frequencies("dec", 10, 1, 1e3))
    31
    >>> sweep_frequencies("lin", 3, 10, 20)
    array([10., 15., 20.])
    """
    kind = variation.lower()
    points = int(points)
    fstart, fstop = float(fstart), float(fstop)
    if kind not in ("dec", "oct", "lin"):
        raise CircuitError.at(None, f"unknown AC sweep {variation!r}", "use dec, oct or lin")
    if points < 1:
        raise CircuitError.at(None, f"an AC sweep needs at least one point, not {points}")
    if fstop < fstart:
        raise CircuitError.at(None, f"the AC sweep stops ({fstop:g} Hz) before it starts ({fstart:g} Hz)")
    if kind == "lin":
        return _linear(points, fstart, fstop)
    if fstart <= 0:
        raise CircuitError.at(
            None, f"a {kind} sweep cannot start at {fstart:g} Hz", "start a logarithmic sweep above 0 Hz"
        )
    if kind == "dec":
        steps = math.floor(abs(math.log10(fstop / fstart)) * points)
        if steps == 0:
            return np.unique([fstart, fstop])
        _check_count(steps + 1)
        delta = math.exp(math.log(fstop / fstart) / steps)
    else:
        _check_count(math.log2(fstop / fstart) * points + 1)
        delta = math.exp(math.log(2.0) / points)
    if delta == 1.0:
        raise CircuitError.at(None, f"the AC sweep's step ratio rounds to 1 ({points} points per {kind})",
                              "ask for fewer points")  # fmt: skip
    count = math.floor(math.log(fstop * (1 + _RELTOL * delta) / fstart) / math.log(delta)) + 2
    return _stepped(np.multiply.accumulate, fstart, delta, count, fstop + delta * fstop * _RELTOL)


def _check_count(count: float) -> None:
    if count > MAX_POINTS:
        raise CircuitError.at(None, f"the AC sweep has {count:.3g} points, more than {MAX_POINTS}",
                              "ask for fewer points per decade or octave, or a narrower range")  # fmt: skip


def _stepped(accumulate, fstart: float, delta: float, count: int, last: float) -> np.ndarray:
    """fstart, then ``count - 1`` repeated steps by delta (sequential, so bit for bit ngspice's), up to ``last``."""
    steps = np.full(count, delta)
    steps[0] = fstart
    freqs = accumulate(steps)
    return freqs[: np.searchsorted(freqs, last, side="right")]


def _linear(points: int, fstart: float, fstop: float) -> np.ndarray:
    if points == 1 or fstop == fstart:
        return np.array([fstart])
    _check_count(points)
    delta = (fstop - fstart) / (points - 1)
    if fstop + delta == fstop:
        raise CircuitError.at(None, f"the AC sweep's step ({delta:g} Hz) is below the resolution of {fstop:g} Hz",
                              "ask for fewer points")  # fmt: skip
    return _stepped(np.add.accumulate, fstart, delta, points + 1, fstop + delta * _RELTOL)
