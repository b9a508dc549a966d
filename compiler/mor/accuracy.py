"""How far a reduced model's response is from the full model's, per input/output pair."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

__all__ = ["PairError", "Accuracy", "accuracy"]

#: a pair whose peak is below this fraction of the model's largest is measured against the largest
_NEGLIGIBLE_PEAK = 1e-12


@dataclass(frozen=True)
class PairError:
    """One input/output pair: the largest |H - Hr| on the grid, that over ``scale`` (its peak |H|), and where [Hz].

    ``bound`` is an a-priori bound on max |H - Hr| over all frequencies, when the method gives one.
    """

    input: str
    output: str
    absolute: float
    relative: float
    peak: float
    freq: float
    scale: float
    bound: float | None = None

    def to_json(self) -> dict:
        data = {
            "input": self.input,
            "output": self.output,
            "absolute": self.absolute,
            "relative": self.relative,
            "peak": self.peak,
            "freq": self.freq,
        }
        if self.bound is not None:
            data["bound"] = self.bound
        return data


@dataclass(frozen=True)
class Accuracy:
    """The errors of every pair; ``relative`` is the largest, the number a tolerance is compared with."""

    pairs: tuple[PairError, ...]

    @property
    def relative(self) -> float:
        return max((e.relative for e in self.pairs), default=0.0)

    @property
    def absolute(self) -> float:
        return max((e.absolute for e in self.pairs), default=0.0)

    @property
    def worst(self) -> PairError | None:
        return max(self.pairs, key=lambda e: e.relative, default=None)

    def bounded(self, bounds: np.ndarray) -> Accuracy:
        """The same errors with the a-priori bound of each pair, ``bounds`` (outputs, inputs)."""
        ordered = np.asarray(bounds, dtype=float).T.ravel()  # the pairs run over outputs within each input
        return Accuracy(tuple(replace(e, bound=float(b)) for e, b in zip(self.pairs, ordered)))

    @property
    def bound(self) -> float | None:
        """The largest bound over the pairs, relative to each pair's scale (compare with ``relative``)."""
        if any(e.bound is None for e in self.pairs) or not self.pairs:
            return None
        return max(e.bound / e.scale if e.scale > 0 else (0.0 if e.bound == 0 else float("inf")) for e in self.pairs)


def accuracy(
    full: np.ndarray, reduced: np.ndarray, freq: np.ndarray, inputs: tuple[str, ...], outputs: tuple[str, ...]
) -> Accuracy:
    """The error of ``reduced`` against ``full`` (both (points, outputs, inputs)) on the grid ``freq`` [Hz].

    The relative error of a pair is its largest |H - Hr| over its own peak
    |H|; a pair the inputs do not reach (a peak below 1e-12 of the model's
    largest) is measured against the model's largest peak instead. Points
    where the full response is not finite (a pole on the grid) are skipped.
    """
    finite = np.all(np.isfinite(full), axis=(1, 2))
    full, reduced, freq = full[finite], reduced[finite], freq[finite]
    difference = np.abs(full - reduced)
    peaks = np.abs(full).max(axis=0) if full.size else np.zeros(full.shape[1:])
    top = float(peaks.max(initial=0.0))
    pairs = []
    for j, source in enumerate(inputs):
        for i, signal in enumerate(outputs):
            column = difference[:, i, j]
            k = int(np.argmax(column)) if column.size else 0
            peak = float(peaks[i, j])
            scale = peak if peak > _NEGLIGIBLE_PEAK * top else top
            absolute = float(column[k]) if column.size else 0.0
            relative = absolute / scale if scale > 0 else (0.0 if absolute == 0 else float("inf"))
            at = float(freq[k]) if freq.size else 0.0
            pairs.append(PairError(source, signal, absolute, relative, peak, at, scale))
    return Accuracy(tuple(pairs))
