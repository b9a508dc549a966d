"""Source waveforms in time with ngspice's defaults: values, slopes and breakpoints.

A parameter the netlist omits, or gives as 0, takes ngspice's default
(``vsrcload.c``): PULSE tr, tf = tstep and pw, per = tstop; SIN freq =
1/tstop; EXP td1, tau1, tau2 = tstep and td2 = td1 + tstep. Values follow
ngspice's formulas term by term. A source without a waveform holds its DC
value.

Waveforms are *piecewise linear* (DC, PULSE, PWL), which a first-order hold
integrates exactly between breakpoints, or *smooth* between breakpoints
(SIN, EXP), which the transient solvers sample more finely.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from netc.netlist.diagnostics import CircuitError
from netc.netlist.waveforms import Exponential, PiecewiseLinear, Pulse, Sine

__all__ = ["Constant", "PulseWave", "SineWave", "ExpWave", "PwlWave", "resolve", "SourceSignals"]

#: more repetitions of a PULSE or PWL before tstop than any transient run can resolve
_MAX_PERIODS = 5_000_000
#: a time t read off the waveforms' own arithmetic may be off by this fraction of |t| (a few roundings)
_TIMING = 16 * np.finfo(float).eps


def _given(value: float | None, default: float) -> float:
    """ngspice's rule: an omitted parameter or a 0 takes the default."""
    return default if value is None or value == 0 else float(value)


@dataclass(frozen=True)
class Constant:
    """A DC source: ``value`` at all times."""

    value: float
    linear = True

    def values(self, t: np.ndarray) -> np.ndarray:
        return np.full(np.shape(t), self.value)

    def at(self, t: float) -> float:
        """The value at the one time ``t`` (`values` without arrays)."""
        return self.value

    def corners(self, tstop: float) -> np.ndarray:
        return np.empty(0)


@dataclass(frozen=True)
class PulseWave:
    """PULSE with every parameter resolved; ``count`` is the number of pulses (inf: unbounded)."""

    v1: float
    v2: float
    td: float
    tr: float
    tf: float
    pw: float
    per: float
    count: float
    linear = True

    def values(self, t: np.ndarray) -> np.ndarray:
        time = np.asarray(t, dtype=float) - self.td
        late = time > self.count * self.per
        wrap = time > self.per
        time = np.where(wrap, time - self.per * np.floor(time / self.per), time)
        tr, pw, tf = self.tr, self.pw, self.tf
        rise = self.v1 + (self.v2 - self.v1) * time / tr
        fall = self.v2 + (self.v1 - self.v2) * (time - (tr + pw)) / tf
        value = np.where(time < tr, rise, np.where(time <= tr + pw, self.v2, fall))
        low = (time <= 0) | (time >= tr + pw + tf) | late
        return np.where(low, self.v1, value)

    def at(self, t: float) -> float:
        """The value at the one time ``t``: `values`' arithmetic, operation for operation, on one float."""
        time = t - self.td
        late = time > self.count * self.per
        if time > self.per:
            time = time - self.per * math.floor(time / self.per)
        tr, pw, tf = self.tr, self.pw, self.tf
        if time <= 0 or time >= tr + pw + tf or late:
            return self.v1
        if time < tr:
            return self.v1 + (self.v2 - self.v1) * time / tr
        if time <= tr + pw:
            return self.v2
        return self.v2 + (self.v1 - self.v2) * (time - (tr + pw)) / tf

    def corners(self, tstop: float) -> np.ndarray:
        shape = np.array([0.0, self.tr, self.tr + self.pw, self.tr + self.pw + self.tf])
        if shape[-1] > self.per:  # the period cuts the pulse short: a jump back to v1
            shape = np.append(shape[shape < self.per], self.per)
        periods = int(min(math.floor(max(tstop - self.td, 0.0) / self.per) + 1, self.count))
        _check_count(periods)
        times = self.td + self.per * np.arange(periods)[:, None] + shape[None, :]
        return times.ravel()


@dataclass(frozen=True)
class SineWave:
    """SIN with every parameter resolved; ``phase`` in radians."""

    vo: float
    va: float
    freq: float
    td: float
    theta: float
    phase: float
    linear = False

    def values(self, t: np.ndarray) -> np.ndarray:
        time = np.asarray(t, dtype=float) - self.td
        on = self.vo + self.va * np.sin(self.freq * time * 2.0 * math.pi + self.phase) * np.exp(-time * self.theta)
        return np.where(time <= 0, self.vo + self.va * math.sin(self.phase), on)

    def at(self, t: float) -> float:
        """The value at the one time ``t``: `values`' arithmetic on one float."""
        time = t - self.td
        if time <= 0:
            return self.vo + self.va * math.sin(self.phase)
        return self.vo + self.va * math.sin(self.freq * time * 2.0 * math.pi + self.phase) * math.exp(
            -time * self.theta
        )

    def slopes(self, t: np.ndarray, inside: np.ndarray) -> np.ndarray:
        """d/dt of the piece that contains the times ``inside`` [1/s]."""
        time = np.asarray(t, dtype=float) - self.td
        omega = 2.0 * math.pi * self.freq
        angle = omega * time + self.phase
        slope = self.va * np.exp(-time * self.theta) * (omega * np.cos(angle) - self.theta * np.sin(angle))
        return np.where(np.asarray(inside) - self.td <= 0, 0.0, slope)

    def fourth_derivative_bound(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """An upper bound of |d^4/dt^4| on each interval [a, b]."""
        rate = (2.0 * math.pi * self.freq) ** 2 + self.theta**2
        worst = np.maximum(a - self.td, 0.0) if self.theta >= 0 else np.maximum(b - self.td, 0.0)
        return abs(self.va) * rate**2 * np.exp(-self.theta * worst)

    def corners(self, tstop: float) -> np.ndarray:
        return np.array([self.td]) if self.td > 0 else np.empty(0)


@dataclass(frozen=True)
class ExpWave:
    """EXP with every parameter resolved."""

    v1: float
    v2: float
    td1: float
    tau1: float
    td2: float
    tau2: float
    linear = False

    def values(self, t: np.ndarray) -> np.ndarray:
        t = np.asarray(t, dtype=float)
        rise = self.v1 + (self.v2 - self.v1) * (1 - np.exp(-(t - self.td1) / self.tau1))
        both = rise + (self.v1 - self.v2) * (1 - np.exp(-(t - self.td2) / self.tau2))
        return np.where(t <= self.td1, self.v1, np.where(t <= self.td2, rise, both))

    def at(self, t: float) -> float:
        """The value at the one time ``t``: `values`' arithmetic on one float."""
        if t <= self.td1:
            return self.v1
        rise = self.v1 + (self.v2 - self.v1) * (1 - math.exp(-(t - self.td1) / self.tau1))
        if t <= self.td2:
            return rise
        return rise + (self.v1 - self.v2) * (1 - math.exp(-(t - self.td2) / self.tau2))

    def slopes(self, t: np.ndarray, inside: np.ndarray) -> np.ndarray:
        t, inside = np.asarray(t, dtype=float), np.asarray(inside, dtype=float)
        rise = (self.v2 - self.v1) / self.tau1 * np.exp(-(t - self.td1) / self.tau1)
        fall = (self.v1 - self.v2) / self.tau2 * np.exp(-(t - self.td2) / self.tau2)
        return np.where(inside <= self.td1, 0.0, rise + np.where(inside <= self.td2, 0.0, fall))

    def fourth_derivative_bound(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        step = abs(self.v2 - self.v1)
        first = step / self.tau1**4 * np.exp(-np.maximum(a - self.td1, 0.0) / self.tau1)
        second = step / self.tau2**4 * np.exp(-np.maximum(a - self.td2, 0.0) / self.tau2)
        return first + np.where(b > self.td2, second, 0.0)

    def corners(self, tstop: float) -> np.ndarray:
        return np.array([self.td1, self.td2])


@dataclass(frozen=True)
class PwlWave:
    """PWL corners (times shifted by nothing yet), ``delay`` (td=) and ``restart`` index (r=) or None."""

    times: np.ndarray
    levels: np.ndarray
    delay: float
    restart: int | None
    linear = True

    def values(self, t: np.ndarray) -> np.ndarray:
        times, levels = self.times, self.levels
        time = np.asarray(t, dtype=float) - self.delay
        end = times[-1]
        if self.restart is not None:
            start = times[self.restart]
            period = end - start
            shifted = time - start
            wrapped = shifted - period * np.floor(shifted / period) + start
            time = np.where(time > end, wrapped, time)
        index = np.clip(np.searchsorted(times, time, side="left"), 1, len(times) - 1)
        left, right = times[index - 1], times[index]
        width = right - left
        fraction = np.divide(time - left, width, out=np.ones_like(time), where=width > 0)
        value = levels[index - 1] + fraction * (levels[index] - levels[index - 1])
        value = np.where(time < times[0], levels[0], value)
        if self.restart is None:
            value = np.where(time > end, levels[-1], value)
        return value

    def at(self, t: float) -> float:
        """The value at the one time ``t``."""
        return float(self.values(np.array([t]))[0])

    def corners(self, tstop: float) -> np.ndarray:
        corners = self.times + self.delay
        if self.restart is None:
            return corners
        start, end = self.times[self.restart], self.times[-1]
        period = end - start
        repeats = max(0, math.ceil((tstop - self.delay - end) / period)) + 1
        _check_count(repeats)
        cycle = self.times[self.restart :] - start
        later = self.delay + end + period * np.arange(repeats)[:, None] + cycle[None, :]
        return np.concatenate([corners, later.ravel()])


def _check_count(periods: int) -> None:
    if periods > _MAX_PERIODS:
        raise CircuitError.at(
            None,
            f"a periodic source repeats {periods} times before tstop",
            "shorten tstop or lengthen the period",
        )


Wave = Constant | PulseWave | SineWave | ExpWave | PwlWave


def resolve(source, *, tstep: float, tstop: float) -> Wave:
    """The waveform of an independent source with ngspice's defaults filled in.

    Parameters
    ----------
    source : a ``VoltageSource`` or ``CurrentSource`` (its ``waveform`` and ``dc``)
    tstep, tstop : the ``.tran`` print step and stop time [s] the defaults depend on

    Raises
    ------
    CircuitError
        For a PWL whose times decrease or whose ``r=`` is not one of its times.
    """
    wave = source.waveform
    if wave is None:
        return Constant(float(source.dc))
    if isinstance(wave, Pulse):
        count = math.inf if wave.np is None or wave.np <= 0 else float(wave.np)
        return PulseWave(
            float(wave.v1),
            float(wave.v2),
            0.0 if wave.td is None else float(wave.td),
            _given(wave.tr, tstep),
            _given(wave.tf, tstep),
            _given(wave.pw, tstop),
            _given(wave.per, tstop),
            count,
        )
    if isinstance(wave, Sine):
        return SineWave(
            float(wave.vo),
            float(wave.va),
            _given(wave.freq, 1.0 / tstop),
            0.0 if wave.td is None else float(wave.td),
            0.0 if wave.theta is None else float(wave.theta),
            math.radians(0.0 if wave.phase is None else float(wave.phase)),
        )
    if isinstance(wave, Exponential):
        td1 = _given(wave.td1, tstep)
        return ExpWave(
            float(wave.v1),
            float(wave.v2),
            td1,
            _given(wave.tau1, tstep),
            _given(wave.td2, td1 + tstep),
            _given(wave.tau2, tstep),
        )
    if isinstance(wave, PiecewiseLinear):
        return _pwl(source, wave)
    raise CircuitError.at(source.span, f"{source.name}: unsupported waveform {type(wave).__name__}")


def _pwl(source, wave: PiecewiseLinear) -> PwlWave:
    times = np.asarray(wave.times, dtype=float)
    levels = np.asarray(wave.values, dtype=float)
    if times.size == 0 or times.size != levels.size or np.any(np.diff(times) < 0):
        raise CircuitError.at(source.span, f"{source.name}: PWL times must be given in non-decreasing order")
    if times.size == 1:
        times, levels = np.append(times, times[0]), np.append(levels, levels[0])
    restart = None
    if wave.repeat is not None:
        matches = np.flatnonzero(times == float(wave.repeat))
        if matches.size == 0 or matches[0] == times.size - 1:
            raise CircuitError.at(
                source.span,
                f"{source.name}: the PWL repeat time r={wave.repeat:g} must be one of its times, before the last",
            )
        restart = int(matches[0])
    return PwlWave(times, levels, float(wave.delay or 0.0), restart)


class SourceSignals:
    """The input vector u(t) of a model during a transient run.

    Parameters
    ----------
    waves : one resolved waveform per input, in input order (see :func:`resolve`)
    """

    def __init__(self, waves):
        self.waves = tuple(waves)
        self._smooth = [k for k, w in enumerate(self.waves) if not w.linear]

    @classmethod
    def from_sources(cls, sources, *, tstep: float, tstop: float) -> SourceSignals:
        """The inputs of a model's sources under ``.tran tstep tstop``."""
        return cls(resolve(s, tstep=tstep, tstop=tstop) for s in sources)

    @classmethod
    def constant(cls, levels) -> SourceSignals:
        """Inputs held at ``levels`` for all t >= 0 (a step from zero at t = 0)."""
        return cls(Constant(float(v)) for v in levels)

    @property
    def size(self) -> int:
        return len(self.waves)

    @property
    def linear(self) -> bool:
        """True when every input is piecewise linear between its corners."""
        return all(w.linear for w in self.waves)

    def values(self, t) -> np.ndarray:
        """Point values (ngspice's formulas) at times ``t``: shape (inputs, len(t))."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        return np.array([w.values(t) for w in self.waves]).reshape(self.size, t.size)

    def peaks(self, t) -> np.ndarray:
        """The largest |u| of each input at the times ``t``, and at least |vo| + |va| for a SIN input,
        whose samples may all fall near its zeros (a grid of half its period)."""
        peaks = np.abs(self.values(t)).max(axis=1, initial=0.0)
        for k, wave in enumerate(self.waves):
            if isinstance(wave, SineWave):
                peaks[k] = max(peaks[k], abs(wave.vo) + abs(wave.va))
        return peaks

    def at(self, t: float) -> np.ndarray:
        """Every input at the one time ``t``: ``values([t])[:, 0]`` at a fraction of its cost (a transient's
        time loop asks for one time at a time)."""
        return np.array([w.at(t) for w in self.waves], dtype=float)

    def corners(self, tstop: float) -> np.ndarray:
        """Sorted times in (0, tstop) where some input has a corner or jump [s].

        Corners closer than 1e-12 tstop (the same corner reached by two
        sums of times) count once.
        """
        if not self.waves:
            return np.empty(0)
        every = np.concatenate([w.corners(tstop) for w in self.waves])
        every = np.unique(every[(every > 0) & (every < tstop)])
        if every.size > 1:
            every = every[np.concatenate([[True], np.diff(every) > 1e-12 * tstop])]
        return every

    def inside(self, t: float, a: float, b: float, p0: np.ndarray, p1: np.ndarray) -> np.ndarray:
        """u(t) for a <= t <= b, an interval free of corners whose end limits are p0, p1.

        Piecewise-linear inputs are interpolated; smooth ones evaluated.
        """
        u = p0 + (p1 - p0) * ((t - a) / (b - a))
        for k in self._smooth:
            u[k] = self.waves[k].values(np.array([t]))[0]
        return u

    def hermite(self, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """End values and slopes of each input on open intervals (a, b) free of corners.

        Returns ``(p0, p1, m0, m1)``, each (inputs, intervals): the limits of
        u at a+ and b-, and (b - a) times the slopes there. A piecewise
        linear input is linear on the interval, so its end limits come
        exactly from two interior points and m0 = m1 = p1 - p0.
        """
        a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        width = b - a
        q1, q3 = a + 0.25 * width, a + 0.75 * width
        middle = a + 0.5 * width
        p0 = np.empty((self.size, a.size))
        p1, m0, m1 = np.empty_like(p0), np.empty_like(p0), np.empty_like(p0)
        for k, wave in enumerate(self.waves):
            if wave.linear:
                u1, u3 = wave.values(q1), wave.values(q3)
                p0[k] = 1.5 * u1 - 0.5 * u3
                p1[k] = 1.5 * u3 - 0.5 * u1
                m0[k] = m1[k] = 2.0 * (u3 - u1)
            else:
                p0[k], p1[k] = wave.values(a), wave.values(b)
                m0[k] = width * wave.slopes(a, middle)
                m1[k] = width * wave.slopes(b, middle)
        return p0, p1, m0, m1

    def stretches(self, times: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The inputs' limits inside each stretch between consecutive ``times``, and where they jump.

        Returns ``(starts, ends, jumps)``: the limits of u at a+ and b- of each
        stretch, (inputs, stretches), and per stretch whether some input's
        start differs from its limit just before (from u(times[0]) for the
        first) by more than the limits' rounding. That rounding is 1e-12 of
        the input's largest limit and, since the limits are read at times
        that carry their own rounding (a PULSE's period wrapped off a late t,
        a corner summed from several times), the slopes on either side times
        _TIMING |t|: on a 2 ns edge at 49 us that alone is 2e-12 of the
        amplitude, which a test of 1e-12 took for a jump.
        """
        times = np.asarray(times, dtype=float)
        starts, ends, rises, falls = self.hermite(times[:-1], times[1:])
        before = np.concatenate([self.values(times[:1]), ends[:, :-1]], axis=1)
        slopes = np.maximum(np.abs(rises), np.abs(falls)) / np.diff(times)
        slopes = slopes + np.concatenate([np.zeros((self.size, 1)), slopes[:, :-1]], axis=1)
        noise = 1e-12 * np.abs(np.concatenate([starts, ends], axis=1)).max(axis=1, initial=0.0)
        noise = noise[:, None] + _TIMING * np.abs(times[:-1]) * slopes
        return starts, ends, np.any(np.abs(starts - before) > noise, axis=0)

    def substeps(self, a: np.ndarray, b: np.ndarray, *, rtol: float) -> np.ndarray:
        """How many equal pieces each interval [a, b] needs for a cubic Hermite
        interpolant of the smooth inputs to be within ``rtol`` of their range.

        The error of cubic Hermite interpolation over a piece of length h is
        at most h^4/384 max|u''''|; piecewise linear inputs need 1 piece.
        """
        a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        pieces = np.ones(a.size, dtype=np.int64)
        for wave in self.waves:
            if wave.linear:
                continue
            scale = max(abs(wave.va) if isinstance(wave, SineWave) else abs(wave.v2 - wave.v1), 1e-300)
            bound = wave.fourth_derivative_bound(a, b)
            longest = (384.0 * rtol * scale / np.maximum(bound, 1e-300)) ** 0.25
            pieces = np.maximum(pieces, np.ceil((b - a) / longest).astype(np.int64))
        return pieces
