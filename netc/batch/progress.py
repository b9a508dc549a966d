"""A one-line progress bar for long work, drawn on a terminal only."""

from __future__ import annotations

import time
from collections.abc import Callable

__all__ = ["Progress"]


class Progress:
    """A one-line progress bar (count, rate, ETA) on ``stream`` when it is a terminal; nothing otherwise.

    Redrawn at most every ``interval`` seconds, and once more by `close`.
    """

    def __init__(self, stream, total: int, *, interval: float = 0.1, clock: Callable[[], float] = time.monotonic):
        self._stream = stream if total and stream is not None and stream.isatty() else None
        self._total, self._done, self._interval, self._clock = total, 0, interval, clock
        self._start = self._drawn = clock()

    def advance(self) -> None:
        self._done += 1
        if self._stream is not None and (self._clock() - self._drawn >= self._interval or self._done == self._total):
            self._draw()

    def close(self) -> None:
        if self._stream is not None:
            self._draw()
            self._stream.write("\n")
            self._stream.flush()

    def _draw(self) -> None:
        now = self._drawn = self._clock()
        rate = self._done / (now - self._start) if now > self._start else 0.0
        eta = f"{(self._total - self._done) / rate:4.0f}s" if rate > 0 else "   ?"
        filled = 24 * self._done // self._total
        bar = "#" * filled + "." * (24 - filled)
        self._stream.write(f"\r[{bar}] {self._done}/{self._total} {rate:6.1f}/s ETA {eta}")
        self._stream.flush()
