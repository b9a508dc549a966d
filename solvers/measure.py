"""``.meas`` results from sampled responses, with ngspice 39's semantics (``com_measure2.c``).

A measurement reads real samples y(x) over the analysis's scale x (time,
frequency or the swept value); a complex AC response is read by its real
part, and a vector form (``vdb``, ``vp`` in radians...) is taken first, as
ngspice evaluates ``vdb(out)`` as a vector before measuring. The rules:

* crossings (WHEN, TRIG, TARG): samples before TD are skipped; the side of
  the level is set at the second sample of what remains, and each later
  sample that reaches the other side (``>=`` rising, ``<=`` falling) is one
  crossing, located by linear interpolation; the first crossing, the n-th
  RISE/FALL/CROSS, or the last (``LAST``);
* FIND ... AT and DERIV ... AT: linear interpolation between the samples
  around AT; FIND and DERIV ... WHEN: at the WHEN's abscissa;
* MIN, MAX, MIN_AT, MAX_AT, PP, AVG: the samples in [FROM, TO] as they are
  (AVG: trapezoids over them, divided by their span);
* INTEG and RMS: the window's ends interpolated, then Simpson's 3/8 rule,
  Simpson's 1/3 rule or a trapezoid as consecutive widths are equal or not;
* DERIV (which ngspice 39 refuses): the slope of the samples' piecewise
  linear interpolant (the mean of the two slopes at a sample).

A measurement that finds nothing (no such crossing, AT outside the scale)
is NaN, as ngspice reports it failed.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from netc.netlist.measures import LAST, Condition, MeasureCard

__all__ = ["measure"]

_ULPS = 100


def _close(a: float, b: float) -> bool:
    """Equal to within ``_ULPS`` units in the last place (ngspice's AlmostEqualUlps)."""
    return a == b or abs(a - b) <= _ULPS * math.ulp(max(abs(a), abs(b)))


def _interpolate(x: np.ndarray, y: np.ndarray, at: float) -> float:
    """y at ``at``: linear between the first pair of samples around it; NaN outside the scale."""
    for k in range(1, x.size):
        if (x[k - 1] <= at <= x[k]) or (x[k - 1] >= at >= x[k]):
            return float(y[k - 1] + (at - x[k - 1]) * (y[k] - y[k - 1]) / (x[k] - x[k - 1]))
    return math.nan


def _crossing(x: np.ndarray, y: np.ndarray, condition: Condition, level: np.ndarray, starts) -> float:
    """The abscissa where ``y`` crosses ``level`` as ``condition`` asks (see the module docstring)."""
    if starts is None:
        keep = x >= condition.td
        x, y, level = x[keep], y[keep], level[keep]
    if x.size < 3:
        return math.nan
    above = y[1] >= level[1]
    # ngspice counts (without locating) a rise onto the level between the first two samples
    early = above and y[0] <= level[0]
    counts = {"rise": int(early), "fall": 0, "cross": int(early)}
    again = {int(k) for k in starts or () if k >= 2}
    found = math.nan
    for k in range(2, x.size):
        if k in again:  # a nested dc sweep begins again: the side is set anew, crossings are counted from zero
            above = y[k] >= level[k]
            counts["cross"] = 0
            if above and y[k - 1] <= level[k - 1]:  # and a rise onto the level from the sweep before is one
                counts["rise"] = counts["cross"] = 1
            continue
        if not above and y[k] >= level[k]:
            above, edge = True, "rise"
        elif above and y[k] <= level[k]:
            above, edge = False, "fall"
        else:
            continue
        counts[edge] += 1
        counts["cross"] += 1
        if condition.edge is not None and condition.edge not in (edge, "cross"):
            continue
        gap = (y[k] - level[k]) - (y[k - 1] - level[k - 1])
        where = x[k - 1] + (level[k - 1] - y[k - 1]) * (x[k] - x[k - 1]) / gap if gap else x[k]
        if condition.edge is None or counts[condition.edge] == condition.count:
            return float(where)
        if condition.count == LAST:
            found = float(where)
    return found


def _where(condition: Condition, x: np.ndarray, read, starts) -> float:
    """The abscissa of a TRIG, TARG or WHEN condition."""
    if condition.at is not None:
        return condition.at
    y = read(condition.signal)
    level = read(condition.signal2) if condition.signal2 is not None else np.full(x.size, condition.value)
    return _crossing(x, y, condition, level, starts)


def _integral(x: np.ndarray, y: np.ndarray) -> float:
    """ngspice's composite rule over samples: Simpson 3/8 or 1/3 where widths repeat, else trapezoids."""
    width = np.append(np.diff(x), [0.0, 0.0])
    total, k = 0.0, 0
    while k < x.size - 1:
        if _close(width[k], width[k + 1]) and _close(width[k], width[k + 2]) and k + 3 < x.size:
            total += 3 * width[k] * (y[k] + 3 * (y[k + 1] + y[k + 2]) + y[k + 3]) / 8
            k += 3
        elif _close(width[k], width[k + 1]) and k + 2 < x.size:
            total += width[k] * (y[k] + 4 * y[k + 1] + y[k + 2]) / 3
            k += 2
        else:
            total += width[k] * (y[k] + y[k + 1]) / 2
            k += 1
    return total


def _window(x: np.ndarray, y: np.ndarray, start: float, stop: float | None, *, ends: bool):
    """The samples in [start, stop]; with ``ends``, the window's ends interpolated onto it."""
    # a sample within rounding of an end counts as on it (a grid's k * tstep lands a hair past TO)
    slack = 1e-9 * (x[-1] - x[0]) if x.size > 1 else 0.0
    inside = (x >= start - slack) & (x <= stop + slack if stop is not None else True)
    xs, ys = x[inside], y[inside]
    if not ends or xs.size == 0:
        return xs, ys
    first = int(np.argmax(inside))
    if start > x[0] and xs[0] - start > slack and first > 0:
        xs, ys = (
            np.insert(xs, 0, start),
            np.insert(ys, 0, _interpolate(x[first - 1 : first + 1], y[first - 1 : first + 1], start)),
        )
    if stop is not None and stop < x[-1] and stop - xs[-1] > slack:
        xs, ys = np.append(xs, stop), np.append(ys, _interpolate(x, y, stop))
    return xs, ys


def _slope(x: np.ndarray, y: np.ndarray, at: float) -> float:
    """d y / d x at ``at`` of the piecewise linear interpolant (at a sample, the mean of its two slopes)."""
    if not x[0] <= at <= x[-1] or x.size < 2:
        return math.nan
    slopes = np.diff(y) / np.diff(x)
    k = int(np.searchsorted(x, at))
    if k < x.size and x[k] == at:
        return float((slopes[max(k - 1, 0)] + slopes[min(k, slopes.size - 1)]) / 2)
    return float(slopes[k - 1])


def measure(card: MeasureCard, x, read, *, starts: Sequence[int] | None = None) -> float:
    """The value of one ``.meas`` card over the scale ``x``; ``read(signal)`` gives a signal's real samples.

    Parameters
    ----------
    card : a ``netc.netlist.measures.MeasureCard``
    x : the scale: time [s], frequency [Hz] or the swept value (increasing, or a nested dc sweep's
        inner values once per outer value)
    read : signal (a ``Signal``) -> real ndarray over ``x``
    starts : for a dc sweep, the samples where each inner sweep begins (``[0]`` for one sweep);
        None for tran and ac. A dc sweep's crossings ignore TD (ngspice keeps the sweep's start
        there), and each inner sweep after the first sets the side of the level anew and counts
        its crossings (CROSS) from zero, while RISE and FALL go on counting, as ngspice 39's
        ``com_measure2.c`` does where the scale returns to its start

    Returns
    -------
    float
        NaN when the measurement finds nothing.
    """
    x = np.asarray(x, dtype=float)
    kind = card.kind
    if kind == "trig":
        return _where(card.target, x, read, starts) - _where(card.condition, x, read, starts)
    if kind == "when":
        return _where(card.condition, x, read, starts)
    y = read(card.signal)
    if kind in ("find", "deriv"):
        at = card.at if card.condition is None else _where(card.condition, x, read, starts)
        if math.isnan(at):
            return math.nan
        return _interpolate(x, y, at) if kind == "find" else _slope(x, y, at)
    start = max(card.start if card.start is not None else -math.inf, card.td)
    xs, ys = _window(x, y, start, card.stop, ends=kind in ("integ", "rms"))
    if xs.size == 0:
        return math.nan
    if kind in ("max", "min", "pp", "max_at", "min_at"):
        # ngspice keeps the last of equal extremes
        top = xs.size - 1 - int(np.argmax(ys[::-1]))
        bottom = xs.size - 1 - int(np.argmin(ys[::-1]))
        return float({"max": ys[top], "min": ys[bottom], "pp": ys[top] - ys[bottom], "max_at": xs[top],
                      "min_at": xs[bottom]}[kind])  # fmt: skip
    if kind == "avg":
        span = xs[-1] - xs[0]
        return float(np.sum((ys[1:] + ys[:-1]) / 2 * np.diff(xs)) / span) if span else float(ys[0])
    if kind == "integ":
        return _integral(xs, ys)
    span = xs[-1] - xs[0]
    return math.sqrt(_integral(xs, ys * ys) / span) if span else abs(float(ys[0]))
