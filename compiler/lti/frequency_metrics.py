"""Frequency-response metrics of a transfer function, exact: -3 dB edges, peak, resonance and Q, loop margins.

Every metric is a root of an exact function of the frequency built from H's
zeros, poles and gain, never read off a sweep: with H = g prod(s - z) / prod(s - p)
and each root r = a + jb,

    log |H(jw)|      = log|g| + sum_z log|jw - z| - sum_p log|jw - p|
    d log|H| / dw    = sum_z (w - b) / (a^2 + (w - b)^2) - sum_p (w - b) / (a^2 + (w - b)^2)
    arg H(jw)        = arg g + sum_z arg(jw - z) - sum_p arg(jw - p)   (each term continuous in w)

Their sign changes are bracketed on a logarithmic grid, refined near every
root (at b +- k|a|, where a lightly damped root's features live), and each
root is refined by Brent's method on the function itself.

What is reported (frequencies in Hz, levels in dB):

- ``band``: ``"low-pass"`` (|H(0)| > 0 falls by 3 dB: the -3 dB level is from
  |H(0)|, the edge is the first frequency where |H| = |H(0)|/sqrt 2, and
  ``bandwidth_hz`` is that edge), ``"high-pass"`` (the level is |H(inf)|, the
  edge the last frequency where |H| = |H(inf)|/sqrt 2; the band [edge, inf)
  has no finite width, so ``bandwidth_hz`` is None), ``"band-pass"`` (the
  level is the peak; the edges are the nearest -3 dB points below and above
  it, ``bandwidth_hz`` their difference), ``"band-stop"`` (both ends pass; the
  edges enclose where |H| is 3 dB below the larger end), ``"flat"`` (no -3 dB
  point), or ``"none"`` (a pole at s = 0 or an improper H: no finite level to
  measure from);
- ``peak_db``/``peak_hz``: the largest |H(jw)| over 0 <= w <= inf (``inf`` Hz
  when it is the high-frequency limit; infinite dB at an undamped pole);
- ``natural_hz``, ``damping_ratio``, ``q`` = 1 / (2 zeta) for a second-order
  H with a complex pair of poles, and ``resonance_hz`` where its peak is
  (w_r = w_n sqrt(1 - 2 zeta^2) for a low-pass, w_n for a band-pass);
- read as a loop gain L: ``gain_margin_db`` = -20 log10 |L| where arg L =
  -180 deg (``phase_crossover_hz``; None: no phase crossover, an infinite
  margin) and ``phase_margin_deg`` = 180 + arg L where |L| = 1
  (``gain_crossover_hz``), each the crossover nearest to instability when
  there are several, and ``closed_loop_stable`` for the unity negative
  feedback loop L / (1 + L).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
from scipy.optimize import brentq

from .realization import controllable_form
from .transfer import TransferFunction

__all__ = ["FrequencyMetrics", "frequency_metrics", "frequency_grid"]

_HALF_POWER = 0.5 * np.log(2.0)  # log(sqrt 2): -3.0103 dB


@dataclass(frozen=True)
class FrequencyMetrics:
    """The metrics of one transfer function's frequency response (see the module docstring).

    A metric the response does not have is None; ``note`` says why where it
    is not obvious. The loop-gain fields are None unless asked for (``loop``).
    """

    input: str
    output: str
    band: str
    dc_gain_db: float | None
    reference_db: float | None
    low_edge_hz: float | None
    high_edge_hz: float | None
    bandwidth_hz: float | None
    peak_db: float
    peak_hz: float
    natural_hz: float | None = None
    damping_ratio: float | None = None
    q: float | None = None
    resonance_hz: float | None = None
    loop: bool = False
    gain_margin_db: float | None = None
    phase_crossover_hz: float | None = None
    phase_margin_deg: float | None = None
    gain_crossover_hz: float | None = None
    closed_loop_stable: bool | None = None
    note: str = ""

    def to_json(self) -> dict:
        """``{"bandwidth_hz", "peak_db", "peak_hz", "band", ...}``: every field but the names (None and inf are null)."""
        keys = ["bandwidth_hz", "peak_db", "peak_hz", "band", "low_edge_hz", "high_edge_hz", "reference_db",
                "dc_gain_db", "natural_hz", "damping_ratio", "q", "resonance_hz"]  # fmt: skip
        if self.loop:
            keys += ["gain_margin_db", "phase_crossover_hz", "phase_margin_deg", "gain_crossover_hz",
                     "closed_loop_stable"]  # fmt: skip
        return {key: getattr(self, key) for key in keys} | {"note": self.note}


class _Response:
    """log |H(jw)|, its derivative and the continuous arg H(jw) of a transfer function, for w >= 0."""

    def __init__(self, h: TransferFunction):
        self.h = h
        self.zeros, self.poles = h.zeros, h.poles
        self.log_gain = np.log(abs(h.gain)) if h.gain else -np.inf
        self.sign_phase = 0.0 if h.gain >= 0 else np.pi

    def log_magnitude(self, w):
        w = np.asarray(w, dtype=float)
        with np.errstate(divide="ignore"):
            total = np.full(w.shape, self.log_gain)
            for z in self.zeros:
                total = total + np.log(np.abs(1j * w - z))
            for p in self.poles:
                total = total - np.log(np.abs(1j * w - p))
        return total

    def slope(self, w: float) -> float:
        """d log|H(jw)| / dw."""
        term = lambda r: (w - r.imag) / (r.real**2 + (w - r.imag) ** 2)  # noqa: E731
        return float(sum(term(z) for z in self.zeros) - sum(term(p) for p in self.poles))

    def phase(self, w):
        """arg H(jw) [rad], each root's part continuous in w (a root on the axis jumps by pi as w passes it)."""
        w = np.asarray(w, dtype=float)
        total = np.full(w.shape, self.sign_phase)
        for sign, roots in ((1.0, self.zeros), (-1.0, self.poles)):
            for r in roots:
                if r.real > 0:  # arg(jw - r) runs from pi/2 to 3 pi/2 through pi: keep it in one branch
                    part = np.pi - np.arctan((w - r.imag) / r.real)
                elif r.real < 0:
                    part = np.arctan((w - r.imag) / -r.real)
                else:
                    part = np.where(w >= r.imag, np.pi / 2, -np.pi / 2)
                total = total + sign * part
        return total


def frequency_grid(roots) -> np.ndarray:
    """Frequencies w > 0 [rad/s] that bracket every feature of a rational function with these zeros and poles.

    100 a decade from 1e-4 times the smallest nonzero |root| to 1e4 times the
    largest, and 61 points at b + k|a|, |k| <= 10, around each root a + jb,
    where a lightly damped root's peak, notch and phase swing lie.
    """
    roots = np.asarray(roots, dtype=complex)
    sizes = np.abs(roots[roots != 0])
    low, high = (sizes.min() / 1e4, sizes.max() * 1e4) if sizes.size else (1e-4, 1e4)
    points = [np.geomspace(low, high, int(100 * np.log10(high / low)) + 2)]
    for r in roots:
        if r == 0:
            continue
        width = max(abs(r.real), 1e-9 * abs(r))
        points.append(
            abs(r.imag) + width * np.concatenate([-np.geomspace(10, 1e-3, 30), [0.0], np.geomspace(1e-3, 10, 30)])
        )
        points.append(np.array([abs(r)]))
    grid = np.unique(np.concatenate(points))
    return grid[grid > 0]


def _roots(f, grid: np.ndarray, *, skip=None) -> list[float]:
    """The sign changes of f on the grid, refined by Brent's method; ``skip(a, b)`` leaves a bracket out."""
    with np.errstate(divide="ignore", invalid="ignore"):  # nan at a root on the axis itself: no bracket there
        values = np.array([f(w) for w in grid])
    found = []
    for k in np.flatnonzero(np.sign(values[1:]) * np.sign(values[:-1]) < 0):
        a, b = grid[k], grid[k + 1]
        if skip is not None and skip(a, b):
            continue
        found.append(brentq(f, a, b, xtol=1e-300, rtol=1e-15, maxiter=200))
    found += [float(w) for w, v in zip(grid, values) if v == 0]
    return sorted(found)


def _axis_roots(roots: np.ndarray) -> np.ndarray:
    scale = max(np.abs(roots).max(initial=0.0), 1e-300)
    return np.array([abs(r.imag) for r in roots if abs(r.real) <= 1e-12 * scale and r != 0])


def _db(log_value: float) -> float:
    return float(20.0 * log_value / np.log(10.0))


def _hz(w: float | None) -> float | None:
    return None if w is None else float(w / (2.0 * np.pi))


def _limits(h: TransferFunction) -> tuple[float, float]:
    """log |H(0)| and log |H(inf)| (-inf for 0, inf for an infinite limit)."""
    if h.gain == 0:
        return -np.inf, -np.inf
    at_zero = -np.inf if np.any(h.zeros == 0) else np.inf if np.any(h.poles == 0) else float(np.log(abs(h(0.0))))
    degree = h.relative_degree
    at_infinity = -np.inf if degree > 0 else np.inf if degree < 0 else float(np.log(abs(h.gain)))
    return at_zero, at_infinity


def _peak(response: _Response, grid: np.ndarray, at_zero: float, at_infinity: float) -> tuple[float, float]:
    """(log |H|, w) at the largest |H(jw)|, w in [0, inf]."""
    undamped = _axis_roots(response.poles)
    if undamped.size:
        return np.inf, float(undamped.min())
    notches = _axis_roots(response.zeros)
    across_a_notch = lambda a, b: bool(np.any((notches >= a) & (notches <= b)))  # noqa: E731 - a minimum, not a peak
    candidates = [(at_zero, 0.0), (at_infinity, np.inf)]
    for w in _roots(response.slope, grid, skip=across_a_notch):
        candidates.append((float(response.log_magnitude(w)), w))
    return max(candidates, key=lambda c: (c[0], -c[1]))


def _band(response: _Response, grid, at_zero: float, at_infinity: float, peak: tuple[float, float]):
    """(band, reference log level, low edge, high edge, bandwidth), edges in rad/s, from H's two ends.

    Both ends zero: a band-pass, measured from the peak; one end 3 dB or more
    above the other: a low-pass or high-pass, measured from that end; else a
    band-stop when |H| dips 3 dB below the larger end between them, or flat.
    """
    if np.inf in (at_zero, at_infinity, peak[0]) or peak[0] == -np.inf:
        return "none", None, None, None, None
    if at_zero == -np.inf and at_infinity == -np.inf:
        band, level = "band-pass", peak[0]
    elif at_zero > at_infinity + _HALF_POWER:
        band, level = "low-pass", at_zero
    elif at_infinity > at_zero + _HALF_POWER:
        band, level = "high-pass", at_infinity
    else:
        band, level = "band-stop", max(at_zero, at_infinity)
    target = level - _HALF_POWER
    crossings = _roots(lambda w: float(response.log_magnitude(w)) - target, grid)
    if band == "low-pass":
        edge = crossings[0] if crossings else None
        return band, level, None, edge, edge
    if band == "high-pass":
        return band, level, crossings[-1] if crossings else None, None, None
    if band == "band-pass":
        below = [w for w in crossings if w < peak[1]]
        above = [w for w in crossings if w > peak[1]]
        low, high = (below[-1] if below else None), (above[0] if above else None)
        return band, level, low, high, (high - low) if low is not None and high is not None else None
    if crossings:
        return band, level, crossings[0], crossings[-1], None
    return "flat", level, None, None, None


def _second_order(h: TransferFunction) -> tuple[float, float] | None:
    """(w_n, zeta) of a second-order H with a complex pair of poles."""
    if h.poles.size != 2 or h.poles[0].imag == 0:
        return None
    wn = float(abs(h.poles[0]))
    return wn, float(-h.poles[0].real / wn)


def _wrap(angle_deg: float) -> float:
    """An angle in (-180, 180]."""
    wrapped = (angle_deg + 180.0) % 360.0 - 180.0
    return 180.0 if wrapped == -180.0 else wrapped


def _margins(response: _Response, grid: np.ndarray):
    """(gain margin dB, its w, phase margin deg, its w), each the crossover nearest to instability."""
    phase_deg = lambda w: float(np.degrees(response.phase(w)))  # noqa: E731
    gain_crossings = _roots(lambda w: float(response.log_magnitude(w)), grid)
    pm = min(((_wrap(phase_deg(w) + 180.0), w) for w in gain_crossings), key=lambda c: abs(c[0]), default=(None, None))
    phases = np.degrees(response.phase(grid))
    jumps = lambda a, b: abs(phase_deg(b) - phase_deg(a)) > 90.0  # noqa: E731 - across a root on the axis
    turns = range(int(np.floor((phases.min() + 180.0) / 360.0)), int(np.ceil((phases.max() + 180.0) / 360.0)) + 1)
    phase_crossings = []
    for k in turns:
        target = -180.0 + 360.0 * k
        phase_crossings += _roots(lambda w, t=target: phase_deg(w) - t, grid, skip=jumps)
    if abs(_wrap(phase_deg(0.0) + 180.0)) < 1e-9 and np.isfinite(response.log_magnitude(0.0)):
        phase_crossings.append(0.0)
    gm = min(((-_db(float(response.log_magnitude(w))), w) for w in phase_crossings), key=lambda c: abs(c[0]),
             default=(None, None))  # fmt: skip
    return gm[0], gm[1], pm[0], pm[1]


def _closed_loop_stable(h: TransferFunction) -> bool | None:
    """Whether L / (1 + L) is stable (its poles: the eigenvalues of A - b c / (1 + d) of a realization of L)."""
    if not h.is_proper:
        return None
    model = controllable_form(h.num, h.den)
    A, B, C, D = model.dense()
    if abs(1.0 + D[0, 0]) <= 1e-12:
        return None
    closed = A - B @ C / (1.0 + D[0, 0])
    poles = la.eigvals(closed) if closed.size else np.zeros(0)
    scale = max(np.abs(poles).max(initial=0.0), 1.0)
    return bool(np.all(poles.real < -1e-12 * scale))


def frequency_metrics(h: TransferFunction, *, loop: bool = False) -> FrequencyMetrics:
    """The frequency-response metrics of ``h``; with ``loop``, its margins read as a loop gain.

    Examples
    --------
    A first-order low-pass 1/(tau s + 1) has its -3 dB edge at 1/(2 pi tau):

    >>> m = frequency_metrics(TransferFunction([], [-1000.0], 1000.0))
    >>> m.band, round(m.bandwidth_hz, 9), round(1000 / (2 * np.pi), 9), m.peak_hz
    ('low-pass', 159.154943092, 159.154943092, 0.0)
    """
    response = _Response(h)
    grid = frequency_grid(np.concatenate([h.zeros, h.poles]))
    at_zero, at_infinity = _limits(h)
    peak = _peak(response, grid, at_zero, at_infinity)
    band, level, low, high, width = _band(response, grid, at_zero, at_infinity, peak)
    order = _second_order(h)
    note = ""
    if h.gain == 0:
        note = "H = 0"
    elif band == "none":
        note = "a pole at s = 0, an undamped pole or an improper H: no finite level to take -3 dB from"
    fields = {}
    if order is not None:
        wn, zeta = order
        interior = 0.0 < peak[1] < np.inf and np.isfinite(peak[0])
        fields = dict(natural_hz=_hz(wn), damping_ratio=zeta, q=1.0 / (2.0 * zeta) if zeta > 0 else np.inf,
                      resonance_hz=_hz(peak[1]) if interior else None)  # fmt: skip
    if loop:
        gm, w_gm, pm, w_pm = _margins(response, grid)
        fields |= dict(gain_margin_db=gm, phase_crossover_hz=_hz(w_gm), phase_margin_deg=pm,
                       gain_crossover_hz=_hz(w_pm), closed_loop_stable=_closed_loop_stable(h))  # fmt: skip
    return FrequencyMetrics(
        h.input,
        h.output,
        band,
        dc_gain_db=_db(at_zero) if np.isfinite(at_zero) else (None if at_zero > 0 else -np.inf),
        reference_db=_db(level) if level is not None else None,
        low_edge_hz=_hz(low),
        high_edge_hz=_hz(high),
        bandwidth_hz=_hz(width),
        peak_db=_db(peak[0]),
        peak_hz=_hz(peak[1]),
        loop=loop,
        note=note,
        **fields,
    )
