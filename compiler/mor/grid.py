"""The frequency grid a reduction's error is measured on."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .response import dominant_pole

__all__ = ["FrequencyGrid", "frequency_grid", "PER_DECADE", "SPAN"]

#: log-spaced points per decade
PER_DECADE = 20
#: the grid reaches SPAN x the dominant pole's magnitude
SPAN = 100.0
#: offsets around a resonance, in units of its half-bandwidth |Re p|
_AROUND = (-2.0, -1.0, -0.5, -0.25, 0.0, 0.25, 0.5, 1.0, 2.0)
#: at most this many resonances get points of their own (the most dominant)
_RESONANCES = 40
#: a pole whose peak is below this fraction of the dominant one's does not set the grid's low end
_VISIBLE = 1e-8


@dataclass(frozen=True)
class FrequencyGrid:
    """Angular frequencies [rad/s], ascending (0 first when DC is on it), and how they were chosen.

    Attributes
    ----------
    omega : the grid [rad/s]
    dominant : the dominant pole the grid was sized by [rad/s], or None
    band : the user's band [Hz], or None
    resonances : how many resonances got points of their own
    """

    omega: np.ndarray
    dominant: complex | None
    band: tuple[float, float] | None
    resonances: int

    @property
    def freq(self) -> np.ndarray:
        """The grid in hertz."""
        return self.omega / (2 * math.pi)

    def to_json(self) -> dict:
        f = self.freq
        data = {
            "points": int(f.size),
            "dc": bool(f.size and f[0] == 0),
            "fmin": float(f[f > 0].min()) if np.any(f > 0) else 0.0,
            "fmax": float(f.max()) if f.size else 0.0,
            "per_decade": PER_DECADE,
            "resonances": self.resonances,
            "dominant_pole": None if self.dominant is None else [self.dominant.real, self.dominant.imag],
        }
        if self.band is not None:
            data["band"] = list(self.band)
        return data


def _visible(poles: np.ndarray, residues: np.ndarray) -> np.ndarray:
    """The poles whose peak |residue| / |Re p| is not negligible next to the largest (a hidden or spurious one is)."""
    damping = np.maximum(np.abs(poles.real), 1e-12 * np.abs(poles))
    peaks = np.divide(residues, damping, out=np.zeros_like(residues), where=damping > 0)
    return peaks > _VISIBLE * peaks.max(initial=0.0)


def _resonance_points(poles: np.ndarray, residues: np.ndarray, low: float, high: float) -> tuple[np.ndarray, int]:
    """Points around each lightly damped pole narrower than the log spacing, most dominant first."""
    step = 10 ** (1 / PER_DECADE) - 1
    peak = np.abs(poles.imag)
    width = np.maximum(np.abs(poles.real), 1e-4 * peak)
    narrow = (peak > np.abs(poles.real)) & (peak >= low) & (peak <= high) & (width < step * peak) & (poles.imag >= 0)
    order = np.argsort(-(residues[narrow] / width[narrow]))[:_RESONANCES]
    centres, halves = peak[narrow][order], width[narrow][order]
    points = (centres[:, None] + np.array(_AROUND)[None, :] * halves[:, None]).ravel()
    return points[(points >= low) & (points <= high)], int(centres.size)


def frequency_grid(
    poles: np.ndarray,
    residues: np.ndarray,
    *,
    band: tuple[float, float] | None = None,
    dc: bool = True,
) -> FrequencyGrid:
    """The grid: DC, then PER_DECADE log-spaced points per decade, plus points around resonances.

    Without ``band`` it runs from a tenth of the smallest visible pole (at least
    three decades below its top) to SPAN x the dominant pole (the one with the
    largest |residue| / |Re p|). With ``band = (f1, f2)`` [Hz] it covers that
    band (from f2 / 1000 when f1 is 0). Lightly damped poles narrower than the
    log spacing get points across their peak. ``poles`` and ``residues`` are
    those of a model close to the full one (a large reduced model will do);
    ``dc=False`` leaves DC out (the model has a pole there).
    """
    poles = np.asarray(poles, dtype=complex)
    residues = np.asarray(residues, dtype=float)
    dominant = dominant_pole(poles, residues)
    if band is not None:
        f1, f2 = band
        high = 2 * math.pi * f2
        low = 2 * math.pi * f1 if f1 > 0 else high / 1e3
        dc = dc and f1 == 0
    else:
        # a pole at the origin (an integrator; in a reduced model, within roundoff of it) has no tenth to start at
        away = np.abs(poles) > 1e-12 * np.abs(poles).max(initial=0.0)
        magnitudes = np.abs(poles[away][_visible(poles[away], residues[away])])
        if dominant is None or magnitudes.size == 0:  # no dynamics worth a grid: a static model
            high = 1.0 if magnitudes.size == 0 else float(magnitudes.max())
        else:
            high = SPAN * abs(dominant)
        low = min(float(magnitudes.min()) / 10 if magnitudes.size else high / 1e3, high / 1e3)
    decades = math.log10(high / low) if high > low else 0.0
    count = max(2, math.ceil(decades * PER_DECADE) + 1)
    omega = np.geomspace(low, high, count) if high > low else np.array([high])
    extra, resonances = _resonance_points(poles, residues, low, high)
    omega = np.unique(np.concatenate([[0.0] if dc else [], omega, extra]))
    return FrequencyGrid(omega, dominant, band, resonances)
