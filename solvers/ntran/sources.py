"""The independent sources' values at one time in compiled code: `netc.solvers.waveforms`' ``at``, packed.

A transient's time loop asks for every source's value at each candidate
time point. `netc.solvers.waveforms.SourceSignals.at` answers in Python,
one wave at a time; the compiled time loop (`netc.solvers.ntran.run`)
cannot call it, so `SourceTable` packs the resolved waves (DC, PULSE, SIN,
EXP, PWL) into arrays once, and `values_into` evaluates them with each
wave's ``at`` arithmetic, operation for operation, so both give the same
values to the last bit.

The layout: one row of ``parameters`` per source, its wave's fields in
their declaration order (a PWL's: its delay, its restart index or -1, the
offset and the count of its points in ``times`` and ``levels``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from netc.compiler.devices.compiled import kernel
from netc.solvers.waveforms import Constant, ExpWave, PulseWave, PwlWave, SineWave

__all__ = ["SourceTable", "values_into"]

CONSTANT, PULSE, SINE, EXP, PWL = 0, 1, 2, 3, 4
_FIELDS = {
    Constant: (CONSTANT, ("value",)),
    PulseWave: (PULSE, ("v1", "v2", "td", "tr", "tf", "pw", "per", "count")),
    SineWave: (SINE, ("vo", "va", "freq", "td", "theta", "phase")),
    ExpWave: (EXP, ("v1", "v2", "td1", "tau1", "td2", "tau2")),
}
_WIDTH = 8  # the most fields of a wave (PULSE's)


@dataclass(frozen=True, eq=False)
class SourceTable:
    """The packed waves (see the module docstring): kinds (S,), parameters (S, 8), PWL times and levels."""

    kinds: np.ndarray
    parameters: np.ndarray
    times: np.ndarray
    levels: np.ndarray

    @classmethod
    def of(cls, signals) -> SourceTable | None:
        """The table of a `netc.solvers.waveforms.SourceSignals`; None when a wave is of another kind."""
        kinds, rows, times, levels = [], [], [], []
        offset = 0
        for wave in signals.waves:
            row = np.zeros(_WIDTH)
            if isinstance(wave, PwlWave):
                count = len(wave.times)
                restart = -1 if wave.restart is None else wave.restart
                row[:4] = wave.delay, restart, offset, count
                times.append(np.asarray(wave.times, dtype=float))
                levels.append(np.asarray(wave.levels, dtype=float))
                kinds.append(PWL)
                offset += count
            elif type(wave) in _FIELDS:
                kind, fields = _FIELDS[type(wave)]
                row[: len(fields)] = [getattr(wave, name) for name in fields]
                kinds.append(kind)
            else:
                return None
            rows.append(row)
        joined = (lambda parts: np.concatenate(parts) if parts else np.zeros(0))  # fmt: skip
        return cls(np.array(kinds, dtype=np.int64), np.array(rows, dtype=float).reshape(len(kinds), _WIDTH),
                   joined(times), joined(levels))  # fmt: skip

    @property
    def arrays(self) -> tuple:
        """``(kinds, parameters, times, levels)``, as `values_into` reads them."""
        return self.kinds, self.parameters, self.times, self.levels


@kernel
def _pulse(p, t):
    """`netc.solvers.waveforms.PulseWave.at`."""
    v1, v2, td, tr, tf, pw, per, count = p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7]
    time = t - td
    late = time > count * per
    if time > per:
        time = time - per * np.floor(time / per)
    if time <= 0 or time >= tr + pw + tf or late:
        return v1
    if time < tr:
        return v1 + (v2 - v1) * time / tr
    if time <= tr + pw:
        return v2
    return v2 + (v1 - v2) * (time - (tr + pw)) / tf


@kernel
def _sine(p, t):
    """`netc.solvers.waveforms.SineWave.at`."""
    vo, va, freq, td, theta, phase = p[0], p[1], p[2], p[3], p[4], p[5]
    time = t - td
    if time <= 0:
        return vo + va * math.sin(phase)
    return vo + va * math.sin(freq * time * 2.0 * math.pi + phase) * math.exp(-time * theta)


@kernel
def _exp(p, t):
    """`netc.solvers.waveforms.ExpWave.at`."""
    v1, v2, td1, tau1, td2, tau2 = p[0], p[1], p[2], p[3], p[4], p[5]
    if t <= td1:
        return v1
    rise = v1 + (v2 - v1) * (1 - math.exp(-(t - td1) / tau1))
    if t <= td2:
        return rise
    return rise + (v1 - v2) * (1 - math.exp(-(t - td2) / tau2))


@kernel
def _pwl(p, all_times, all_levels, t):
    """`netc.solvers.waveforms.PwlWave.values` at one time."""
    delay, restart, offset, count = p[0], int(p[1]), int(p[2]), int(p[3])
    times, levels = all_times[offset : offset + count], all_levels[offset : offset + count]
    time = t - delay
    end = times[count - 1]
    if restart >= 0 and time > end:
        start = times[restart]
        period = end - start
        shifted = time - start
        time = shifted - period * np.floor(shifted / period) + start
    index = min(max(np.searchsorted(times, time, side="left"), 1), count - 1)
    left, right = times[index - 1], times[index]
    width = right - left
    fraction = (time - left) / width if width > 0 else 1.0
    value = levels[index - 1] + fraction * (levels[index] - levels[index - 1])
    if time < times[0]:
        return levels[0]
    if restart < 0 and time > end:
        return levels[count - 1]
    return value


@kernel
def values_into(table, t, u):
    """Every source's value at the time ``t`` into ``u``; ``table`` is `SourceTable.arrays`."""
    kinds, parameters, times, levels = table
    for s in range(kinds.shape[0]):
        kind, p = kinds[s], parameters[s]
        if kind == CONSTANT:
            u[s] = p[0]
        elif kind == PULSE:
            u[s] = _pulse(p, t)
        elif kind == SINE:
            u[s] = _sine(p, t)
        elif kind == EXP:
            u[s] = _exp(p, t)
        else:
            u[s] = _pwl(p, times, levels, t)
