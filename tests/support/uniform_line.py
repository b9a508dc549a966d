"""The exact transient of ``bench.shapes.busy_line``: its chain matrix in s and a Fourier-series inverse Laplace.

A reference independent of every time stepper, netc's and ngspice's alike,
that costs the same at 20 000 sections as at 20. Each section (L and R in
series from n(k), C from n(k+1) to ground) maps (V, I) at n(k+1) to (V, I)
at n(k) by the chain matrix M = [[1 + Z Y, Z], [Y, 1]] (Z = sL + R, Y =
sC, det M = 1). Its eigenvalues are e^+-gamma, cosh gamma = 1 + Z Y / 2,
so along the uniform line V_k = alpha e^(-gamma k) + beta e^(-gamma (n -
k)): a forward wave of impedance Z_f = (e^gamma - 1) / Y and a backward one
of Z_b = -Z_f e^-gamma, both written so that no exponential exceeds 1. The
source's Rs and the load's Rload fix alpha and beta (two equations), so
H_k(s) = V_k / V_in costs a few operations per frequency whatever n is.

The time response is f(t) = (e^(a t) / T) [F(a) / 2 + sum_k Re F(a + i k pi
/ T) e^(i k pi t / T)] (Dubner and Abate's Fourier series; Crump), for 0 <=
t < 2T, F = H U with U the input's Laplace transform. Its aliasing error is
e^(-2 a T) of the response's largest value (a T = 12 here: 4e-11), and the
sum is truncated where H U is negligible. The high-frequency limit H(inf)
(1 at n0, whose only path onward is the first inductor; 0 past it) is taken
out and added back in time as H(inf) u(t), so that what is summed falls off
as 1/s^3 at n0. The sum over the grid t_j = j dt is one FFT of the terms
folded modulo the FFT's length. ``tests/solvers/test_uniform_line.py``
checks it against a dense matrix exponential of a short line.

References
----------
H. Dubner, J. Abate, "Numerical inversion of Laplace transforms by relating
them to the finite Fourier cosine transform", J. ACM 15 (1968) 115-123;
K. S. Crump, "Numerical inversion of Laplace transforms using a Fourier
series approximation", J. ACM 23 (1976) 89-96.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

__all__ = ["line_transfer", "pulse_source", "pwl_source", "sine_source", "line_response"]

#: a T: the Fourier series' aliasing error is e^(-2 a T) of the response's largest value
_DAMPING = 12.0
#: frequencies are summed in chunks of this many
_CHUNK = 1 << 20


def line_transfer(
    s: np.ndarray,
    sections: int,
    nodes: Sequence[int],
    *,
    r: float,
    l: float,  # noqa: E741 - the inductance per section, as busy_line names it
    c: float,
    rs: float,
    rload: float,
) -> np.ndarray:
    """H_k(s) = V(n_k) / V_in of the line at each s (rows: ``nodes``), by its chain matrix's eigenvalues."""
    s = np.asarray(s, dtype=complex)
    Z, Y = s * l + r, s * c
    ZY = Z * Y
    root = np.sqrt(ZY * (1 + ZY / 4))
    half = 1 + ZY / 2
    root = np.where(np.abs(half + root) >= np.abs(half - root), root, -root)  # e^gamma, |e^gamma| >= 1
    grow = ZY / 2 + root  # e^gamma - 1, without cancellation
    forward = grow / Y
    backward = -forward / (1 + grow)
    log_lambda = np.log1p(grow)
    decay = np.exp(-sections * log_lambda)  # e^(-gamma n)
    a0, b0 = 1 + rs / forward, 1 + rs / backward
    an, bn = 1 - rload / forward, 1 - rload / backward
    det = a0 * bn - decay * decay * b0 * an
    alpha, beta = bn / det, -decay * an / det
    return np.array([alpha * np.exp(-k * log_lambda) + beta * np.exp(-(sections - k) * log_lambda) for k in nodes])


def pulse_source(v2: float, tr: float, pw: float, tf: float, per: float, count: int) -> tuple[Callable, Callable]:
    """U(s) and u(t) of PULSE(0 v2 0 tr tf pw per) repeated ``count`` times, the periods summed as a geometric series.

    One period is ramps from its corners, sum_i (slope change)_i e^(-s t_i) / s^2; where the period cuts
    the pulse short (per < tr + pw + tf, as ngspice reads it) u jumps back to 0 at per, and the value and
    slope it had there are taken away (the corners at per and past it dropped).
    """
    corners = [
        (t, d) for t, d in [(0, v2 / tr), (tr, -v2 / tr), (tr + pw, -v2 / tf), (tr + pw + tf, v2 / tf)] if t < per
    ]
    slope = sum(d for _, d in corners)
    value = sum(d * (per - t) for t, d in corners)  # u(per-), 0 unless the period cuts the pulse short

    def transform(s: np.ndarray) -> np.ndarray:
        shape = sum(d * np.exp(-s * t) for t, d in corners) / s**2 - (value / s + slope / s**2) * np.exp(-s * per)
        periods = (1 - np.exp(-s * per * count)) / (1 - np.exp(-s * per))
        return shape * periods

    def signal(t: np.ndarray) -> np.ndarray:
        within = np.mod(t, per)
        ramps = sum(d * np.maximum(within - t0, 0.0) for t0, d in corners)
        return np.where(t < per * count, ramps, 0.0)

    return transform, signal


def pwl_source(times: Sequence[float], values: Sequence[float]) -> tuple[Callable, Callable]:
    """U(s) and u(t) of PWL(t0 v0 t1 v1 ...) from t0 = 0, the last value held: sum_i (slope change)_i e^(-s t_i) / s^2
    (and v0 / s)."""
    times, values = np.asarray(times, dtype=float), np.asarray(values, dtype=float)
    slopes = np.concatenate([[0.0], np.diff(values) / np.diff(times), [0.0]])
    changes = np.diff(slopes)  # at each of times

    def transform(s: np.ndarray) -> np.ndarray:
        return values[0] / s + sum(d * np.exp(-s * t) for t, d in zip(times, changes)) / s**2

    return transform, lambda t: np.interp(t, times, values)


def sine_source(va: float, freq: float) -> tuple[Callable, Callable]:
    """U(s) and u(t) of SIN(0 va freq): va w / (s^2 + w^2) and va sin(w t)."""
    w = 2 * np.pi * freq

    def transform(s: np.ndarray) -> np.ndarray:
        return va * w / (s * s + w * w)

    return transform, lambda t: va * np.sin(w * t)


def line_response(transfer: Callable, at_infinity: np.ndarray, source: tuple[Callable, Callable],
                  dt: float, points: int, *, span: float, top: float) -> np.ndarray:  # fmt: skip
    """Each output of H U at t_j = j dt, j < points: (outputs, points).

    ``transfer(s)`` gives H at each s (outputs, len(s)), ``at_infinity`` its
    limits (outputs,), ``source`` U(s) and u(t) (``pulse_source``, ``sine_source``). The
    series has the period 2T, T = ``span`` (at least the last time: the
    error's growth e^(a t) is e^(a t_last) at the end, e^3 at T = 4 t_last);
    it is summed up to the angular frequency ``top`` [rad/s].
    """
    transform, signal = source
    half_period = dt * max(points, int(np.ceil(span / dt)))  # T, a whole number of output steps
    fold = int(round(2 * half_period / dt))  # e^(i k pi t_j / T) = e^(2 pi i k j / fold)
    a = _DAMPING / half_period
    count = int(np.ceil(top * half_period / np.pi)) + 1
    at_infinity = np.asarray(at_infinity, dtype=float)[:, None]
    folded = np.zeros((at_infinity.shape[0], fold), dtype=complex)
    for start in range(0, count, _CHUNK):
        k = np.arange(start, min(count, start + _CHUNK))
        s = a + 1j * np.pi * k / half_period
        terms = (transfer(s) - at_infinity) * transform(s)
        terms[:, k == 0] *= 0.5
        for row in range(folded.shape[0]):
            folded[row] += np.bincount(k % fold, weights=terms[row].real, minlength=fold)
            folded[row] += 1j * np.bincount(k % fold, weights=terms[row].imag, minlength=fold)
    t = dt * np.arange(points)
    sums = (np.fft.ifft(folded, axis=1) * fold)[:, :points].real
    return np.exp(a * t) / half_period * sums + at_infinity * signal(t)
