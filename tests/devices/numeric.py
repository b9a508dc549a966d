"""Independent references for the device tests: finite differences and comparison with a recorded worst error."""

from __future__ import annotations

import numpy as np

__all__ = ["derivative", "jacobian_column", "compare"]


def derivative(f, x: np.ndarray, step: np.ndarray | float) -> np.ndarray:
    """d f / d x by the sixth-order central difference (step chosen by the caller, per point)."""
    h = np.broadcast_to(np.asarray(step, dtype=float), np.shape(x))
    weights = ((1, 3 / 4), (2, -3 / 20), (3, 1 / 60))
    return sum(w * (f(x + k * h) - f(x - k * h)) for k, w in weights) / h


def jacobian_column(evaluate, v: np.ndarray, column: int, step: float) -> tuple[np.ndarray, np.ndarray]:
    """d current / d v[:, column] and d charge / d v[:, column] of an ``Evaluation``-returning function,
    by the sixth-order central difference: arrays of shape (N, branches)."""
    weights = ((1, 3 / 4), (2, -3 / 20), (3, 1 / 60))
    current = charge = 0.0
    for k, w in weights:
        plus, minus = v.copy(), v.copy()
        plus[:, column] += k * step
        minus[:, column] -= k * step
        up, down = evaluate(plus), evaluate(minus)
        current = current + w * (up.current - down.current)
        charge = charge + w * (up.charge - down.charge)
    return current / step, charge / step


def compare(worst: dict, key: tuple[str, str, str], got, ref, *, rtol: float, atol: float) -> None:
    """Assert ``|got - ref| <= atol + rtol |ref|`` everywhere and record the largest relative error.

    The recorded error is ``|got - ref| / max(|ref|, atol / rtol)``: relative, with the
    absolute floor expressed as the magnitude below which it stops counting.
    """
    got, ref = np.asarray(got, dtype=float), np.asarray(ref, dtype=float)
    error = np.abs(got - ref) / np.maximum(np.abs(ref), atol / rtol)
    worst[key] = max(worst.get(key, 0.0), float(error.max(initial=0.0)))
    bad = ~(np.abs(got - ref) <= atol + rtol * np.abs(ref))
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise AssertionError(
            f"{key}: {int(bad.sum())} of {bad.size} points differ; first at index {i}: "
            f"netc {got.flat[i]!r}, ngspice {ref.flat[i]!r} (relative {error.flat[i]:.3g})"
        )
