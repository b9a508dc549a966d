"""The straight-line Bode asymptotes of a transfer function, as the course notes draw them.

H = g prod(s - z) / prod(s - p) is a product of factors (s - r). On the
magnitude plot each factor with r != 0 is taken as |r| below its corner
frequency w = |r| and as w above it, so a real root turns the slope by
20 dB/decade at its corner and a complex pair by 40 dB/decade at w_n = |r|;
a root at s = 0 is w at every frequency:

    |H(jw)| ~ |g| prod_z c(w, z) / prod_p c(w, p),   c(w, r) = max(w, |r|) (r != 0), w (r = 0).

On the phase plot each factor with r != 0 goes in a straight line (in log w)
from its low-frequency angle arg(-r) to its high-frequency angle 90 deg over
the two decades |r|/10 ... 10 |r| (a left-half-plane real zero: 0 to +90 deg;
a pole the opposite; a right-half-plane zero 180 to 90 deg, a lag of 90 deg); a
root at s = 0 is 90 deg everywhere, and a negative gain adds 180 deg.
"""

from __future__ import annotations

import numpy as np

from .transfer import TransferFunction

__all__ = ["bode_asymptotes"]


def _phase_ramp(w: np.ndarray, r: complex) -> np.ndarray:
    """The straight-line phase of one factor (s - r) [deg]: arg(-r) below |r|/10, 90 above 10 |r|, linear between."""
    if r == 0:
        return np.full(w.shape, 90.0)
    low = float(np.degrees(np.angle(-r)))
    if r.real > 0 and low < 90.0:  # a right-half-plane root turns the phase back: from 90..270 deg down to 90
        low += 360.0
    where = np.clip((np.log10(w / abs(r)) + 1.0) / 2.0, 0.0, 1.0)
    return low + (90.0 - low) * where


def bode_asymptotes(h: TransferFunction, w) -> tuple[np.ndarray, np.ndarray]:
    """The asymptotic magnitude [dB] and phase [deg] of ``h`` at angular frequencies ``w`` > 0 [rad/s].

    Examples
    --------
    A first-order lag 1000 / (s + 1000): 0 dB up to its corner, then -20 dB a decade;
    its phase 0 below 100 rad/s, -45 deg at the corner, -90 deg above 10^4 rad/s.

    >>> h = TransferFunction([], [-1000.0], 1000.0)
    >>> magnitude, phase = bode_asymptotes(h, [10.0, 1000.0, 1e5])
    >>> magnitude.round(9).tolist(), phase.round(9).tolist()
    ([0.0, 0.0, -40.0], [0.0, -45.0, -90.0])
    """
    w = np.asarray(w, dtype=float)
    if h.gain == 0:
        return np.full(w.shape, -np.inf), np.zeros(w.shape)
    log = np.full(w.shape, np.log10(abs(h.gain)))
    phase = np.full(w.shape, 0.0 if h.gain > 0 else 180.0)
    for sign, roots in ((1.0, h.zeros), (-1.0, h.poles)):
        for r in roots:
            log += sign * np.log10(np.maximum(w, abs(r)) if r != 0 else w)
            phase += sign * _phase_ramp(w, complex(r))
    return 20.0 * log, phase
