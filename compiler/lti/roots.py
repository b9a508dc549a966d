"""Roots of polynomials: multiplicities, exact conjugate pairs, and the real coefficients they give.

Rounding splits a multiple root (a double root by about 1e-8, a triple one
by about 6e-6) and leaves complex roots a few ulps off their conjugates;
these functions undo both, so that reports and polynomials see the roots a
person would write.
"""

from __future__ import annotations

import numpy as np

__all__ = ["group_roots", "tidy_roots", "polynomial_from_roots"]


def group_roots(roots, *, rtol: float = 1e-5) -> list[tuple[complex, int]]:
    """Roots with their multiplicities.

    A cluster of roots closer than ``rtol`` relative (a multiple root that
    rounding split) is replaced by its mean, which is accurate even when its
    members are not.

    Examples
    --------
    >>> group_roots([-1.0, -2.0, -1.0])
    [((-1+0j), 2), ((-2+0j), 1)]
    """
    roots = np.asarray(roots, dtype=complex).ravel()
    if roots.size == 0:
        return []
    floor = 1e-12 * np.abs(roots).max()
    size = np.abs(roots)
    close = np.abs(roots[:, None] - roots[None, :]) <= rtol * np.maximum(size[:, None], size[None, :]) + floor
    labels = np.arange(roots.size)  # each root ends labelled with the first root of its cluster
    while True:
        spread = np.where(close, labels[None, :], roots.size).min(axis=1)
        spread = spread[spread]  # a label is a root of the same cluster: jump to its label
        if np.array_equal(spread, labels):
            break
        labels = spread
    return [(complex(roots[labels == i].mean()), int(np.count_nonzero(labels == i))) for i in np.unique(labels)]


def _snap(roots: np.ndarray, tol: float) -> np.ndarray:
    """Real roots made exactly real and complex roots paired with their exact conjugates."""
    roots = np.asarray(roots, dtype=complex).ravel()
    scale = np.abs(roots)
    roots = np.where(np.abs(roots.real) <= tol * scale, 1j * roots.imag, roots)  # on the imaginary axis
    real = np.abs(roots.imag) <= tol * scale
    out = list(roots[real].real.astype(complex))
    upper = sorted(roots[~real & (roots.imag > 0)], key=lambda r: (r.real, r.imag))
    out += [r for z in upper for r in (z, np.conj(z))]
    if len(out) != roots.size:  # unpaired complex roots: keep them as they are
        return np.sort_complex(roots)
    return np.sort_complex(np.array(out, dtype=complex))


def tidy_roots(roots) -> np.ndarray:
    """Multiple roots gathered to their means (``group_roots``), real roots exactly real, pairs exactly conjugate; sorted.

    >>> tidy_roots([-1 + 2j, -1 - 2j + 1e-15j, -3 + 1e-14j]).tolist()
    [(-3+0j), (-1-2j), (-1+2j)]
    """
    expanded = [r for r, k in group_roots(roots) for _ in range(k)]
    return _snap(np.array(expanded, dtype=complex), 1e-9)


def polynomial_from_roots(roots, gain: float = 1.0, *, rtol: float = 1e-12) -> np.ndarray:
    """gain * prod(s - r) in descending powers, real, with rounding noise set to zero.

    A coefficient is noise when it is below ``rtol`` times the same
    coefficient of prod(s + |r|), which bounds it; the decision is taken on
    the monic product, so an infinite ``gain`` (a high-order function whose
    gain overflows) keeps its zero coefficients zero.

    >>> polynomial_from_roots([-1 + 2j, -1 - 2j], 3.0).tolist()
    [3.0, 6.0, 15.0]
    """
    roots = np.asarray(roots, dtype=complex).ravel()
    if roots.size == 0:
        return np.array([float(gain)]) + 0.0
    monic = np.real(np.poly(roots))
    monic[np.abs(monic) <= rtol * np.real(np.poly(-np.abs(roots)))] = 0.0
    return gain * monic + 0.0
