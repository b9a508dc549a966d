"""Transient waveforms of independent sources, as the card gives them.

A parameter the card omits is ``None``: ngspice's defaults depend on the
``.tran`` step and stop time, so ``netc.solvers.waveforms`` fills them in when
the waveform is evaluated.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["Pulse", "Sine", "Exponential", "PiecewiseLinear", "Waveform", "initial_value"]


@dataclass(frozen=True)
class Pulse:
    """``PULSE(v1 v2 [td [tr [tf [pw [per [np]]]]]])``; times in s."""

    v1: float
    v2: float
    td: float | None = None
    tr: float | None = None
    tf: float | None = None
    pw: float | None = None
    per: float | None = None
    np: float | None = None


@dataclass(frozen=True)
class Sine:
    """``SIN(vo va [freq [td [theta [phase]]]])``; freq in Hz, theta in 1/s, phase in degrees."""

    vo: float
    va: float
    freq: float | None = None
    td: float | None = None
    theta: float | None = None
    phase: float | None = None


@dataclass(frozen=True)
class Exponential:
    """``EXP(v1 v2 [td1 [tau1 [td2 [tau2]]]])``; times in s."""

    v1: float
    v2: float
    td1: float | None = None
    tau1: float | None = None
    td2: float | None = None
    tau2: float | None = None


@dataclass(frozen=True)
class PiecewiseLinear:
    """``PWL(t1 v1 t2 v2 ...)``: corner times [s] (non-decreasing) and values.

    ``repeat`` is ngspice's ``r=`` (the time the repetition restarts from) and
    ``delay`` its ``td=`` shift.
    """

    times: tuple[float, ...]
    values: tuple[float, ...]
    repeat: float | None = None
    delay: float = 0.0


Waveform = Pulse | Sine | Exponential | PiecewiseLinear


def initial_value(waveform: Waveform) -> float:
    """The waveform's value at t = 0, which ngspice takes as the DC value when the card gives none.

    Examples
    --------
    >>> initial_value(Sine(0.5, 1.0, 1e3, 1e-3, 0.0, 90.0)), initial_value(PiecewiseLinear((1e-3, 2e-3), (0.7, 2.0)))
    (1.5, 0.7)
    """
    if isinstance(waveform, Sine):
        return waveform.vo + waveform.va * math.sin(math.radians(waveform.phase or 0.0))
    if isinstance(waveform, PiecewiseLinear):
        return waveform.values[0]
    return waveform.v1
