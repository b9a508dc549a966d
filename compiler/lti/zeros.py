"""Transmission zeros of a single-input single-output system, by orthogonal deflation.

For y = c x + d u with d = 0, a Householder reflection puts the output on
the last state; holding y at zero removes that state and makes its
derivative the new output, so the zeros are unchanged and the order drops
by one. When the feedthrough is nonzero the zeros are the eigenvalues of
A - b c / d. Each step is orthogonal, so infinite zeros are deflated
exactly instead of appearing as huge finite eigenvalues of a pencil. This
is the single-input single-output case of Emami-Naeini and Van Dooren's
reduction of the system pencil. An improper H(s) = Hp(s) + sum d_k s^k is
first divided by (s + a)^K, which moves no zero.

References
----------
A. Emami-Naeini, P. Van Dooren, "Computation of zeros of linear
multivariable systems", Automatica 18(4), 1982.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence

import numpy as np
import scipy.linalg as la

from .rounding import EPS, elimination_term

#: about this many multiply-adds for polishing one transfer function's zeros (and at least 4 zeros polished)
_POLISH_WORK = 3e7

__all__ = ["siso_zeros", "improper_zeros", "origin_zeros", "polished_zeros"]


def _householder_to_last(c: np.ndarray) -> np.ndarray | None:
    """The unit v of the reflection Q = I - 2 v v^T with c Q = [0, ..., 0, |c|] (None: Q = I)."""
    target = np.zeros(c.size)
    target[-1] = np.linalg.norm(c)
    v = c - target
    norm = np.linalg.norm(v)
    return None if norm == 0 else v / norm


def _reflect(A: np.ndarray, b: np.ndarray, v: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
    """(Q A Q, Q b) for Q = I - 2 v v^T, in O(n^2) by rank-one updates."""
    if v is None:
        return A, b
    Av, vA = A @ v, v @ A
    A = A - 2.0 * np.outer(v, vA) - 2.0 * np.outer(Av, v) + 4.0 * (v @ Av) * np.outer(v, v)
    return A, b - 2.0 * v * (v @ b)


def siso_zeros(A: np.ndarray, b: np.ndarray, c: np.ndarray, d: float, *, rtol: float = 1e-10) -> np.ndarray:
    """The finite zeros of c (sI - A)^-1 b + d (a minimal realization is expected).

    Returns an empty array when the function has no finite zeros (or is zero).
    """
    A, b, c = np.array(A, float), np.array(b, float).ravel(), np.array(c, float).ravel()
    # the size of A sets what a negligible d is; A = 0 (integrators only) has no size, and any d != 0 counts
    scale_a = (np.linalg.norm(A) or np.inf) if A.size else 1.0
    while True:
        n = A.shape[0]
        scale_b, scale_c = np.linalg.norm(b), np.linalg.norm(c)
        if abs(d) > rtol * (abs(d) + scale_b * scale_c / scale_a):
            return la.eigvals(A - np.outer(b, c) / d) if n else np.zeros(0, complex)
        if n == 0 or scale_c == 0 or scale_b == 0:
            return np.zeros(0, complex)
        A, b = _reflect(A, b, _householder_to_last(c))
        d = b[-1] if abs(b[-1]) > rtol * scale_b else 0.0
        A, b, c = A[:-1, :-1], b[:-1], A[-1, :-1]


def improper_zeros(
    A: np.ndarray, b: np.ndarray, c: np.ndarray, d: Sequence[float], *, shift: float, rtol: float = 1e-10
) -> np.ndarray:
    """The finite zeros of c (sI - A)^-1 b + d[0] + d[1] s + ... + d[K] s^K.

    H is divided by (s + shift)^K, realized with a chain of K states that
    also provides s^k/(s + shift)^K; ``shift`` must not be a zero of H.
    """
    K = len(d) - 1
    if K == 0:
        return siso_zeros(A, b, c, d[0], rtol=rtol)
    n = A.shape[0]
    alpha = np.poly(np.full(K, -shift))[1:][::-1]  # (s + a)^K = s^K + alpha[K-1] s^(K-1) + ... + alpha[0]
    chain = np.zeros((K, K))
    chain[:-1, 1:] = np.eye(K - 1)
    chain[-1] = -alpha
    AG = np.zeros((n + K, n + K))
    AG[:n, :n] = A
    AG[:n, n] = np.ravel(b)
    AG[n:, n:] = chain
    bG = np.zeros(n + K)
    bG[-1] = 1.0
    cG = np.concatenate([np.ravel(c), np.asarray(d[:K], float) - d[K] * alpha])
    return siso_zeros(AG, bG, cG, d[K], rtol=rtol)


def origin_zeros(
    A: np.ndarray, b: np.ndarray, c: np.ndarray, d: Sequence[float], zeros: np.ndarray, *, count: int | None = None
) -> np.ndarray:
    """``zeros`` of c (sI - A)^-1 b + d[0] + d[1] s + ... with those at the origin made exact.

    A zero at the origin is the one rounding moves farthest from where it is:
    an error of e (relative) in A splits a k-fold zero at 0 into a ring of
    radius e^(1/k) times A's scale, and H(0) becomes the product of the ring
    (ngspice's pz2 chain, R || L stages of 1e6: a triple zero at 0 read as
    zeros at 6 and -3 +- 5.2j, and H(0) = 218 for 0). The multiplicity k is
    read from the Taylor coefficients of H at 0 instead, which need no
    eigenvalues: H(0) = d[0] - c A^-1 b and then, while it is zero, those of
    H(s)/s = c (sI - A)^-1 A^-1 b + d[1] + d[2] s + .... A coefficient is
    zero when it is within four times the first-order bound of its rounding
    (each solve's backward error, `rounding.elimination_term`, carried
    through |A^-1|): a bound of the
    entries' own scales, which graded models need (genuine coefficients
    there can be 1e-17 of |c| |x|, and rounding 2e-7 of it after a few solves
    by an A whose poles are decades apart). The k zeros nearest
    the origin are the ring: they become 0, a conjugate pair together. A
    ``count`` known from elsewhere (the circuit's own equations,
    `netc.compiler.mna.origin`) is taken instead of the model's. The
    caller knows A has no eigenvalue at the origin (a pole there cancels nothing
    here: an inductor loop's A is singular with pivots of 3e-8, not 0).
    """
    if A.shape[0] == 0 or not zeros.size:
        return zeros
    k = min(_vanishing_coefficients(A, b, c, d, zeros.size) if count is None else count, zeros.size)
    nearest = np.argsort(np.abs(zeros), kind="stable")
    last = zeros[nearest[k - 1]] if k else 0.0
    if 0 < k < zeros.size and last.imag != 0 and abs(zeros[nearest[k]] - np.conj(last)) <= 1e-12 * abs(last):
        k += 1  # a ring's pair goes together: H stays real
    zeros = zeros.copy()
    zeros[nearest[:k]] = 0.0
    return zeros


def _vanishing_coefficients(A: np.ndarray, b: np.ndarray, c: np.ndarray, d: Sequence[float], limit: int) -> int:
    """How many of the Taylor coefficients of c (sI - A)^-1 b + d(s) at 0 vanish, from the first, at most ``limit``
    (`origin_zeros` says how each is judged); none when a pivot of A is exactly zero."""
    b, d = np.asarray(b, float).ravel(), [float(x) for x in d] or [0.0]
    factors = la.lu_factor(A, check_finite=False)
    if np.any(np.diag(factors[0]) == 0):
        return 0
    k, magnitude_c, error, inverse = 0, np.abs(c), np.zeros(A.shape[0]), None
    while k < limit:
        x = la.lu_solve(factors, b, check_finite=False)
        response, size = abs(d[0] - c @ x), abs(d[0]) + magnitude_c @ np.abs(x)
        if response > 1e-3 * (size + magnitude_c.sum() * np.abs(x).max()):
            break  # a coefficient of the size of its terms: no inverse needed to tell
        inverse = np.abs(la.inv(A)) if inverse is None else inverse
        error = inverse @ (error + EPS * elimination_term(factors, x))
        if not response <= 4.0 * (magnitude_c @ error + EPS * size):
            break
        k += 1
        scale = max([np.abs(x).max(), *(abs(v) for v in d[1:])])  # a factor moves no zero
        b, error, d = x / scale, error / scale, [v / scale for v in d[1:]] or [0.0]
    return k


def polished_zeros(A: np.ndarray, b: np.ndarray, c: np.ndarray, d: Sequence[float], zeros: np.ndarray) -> np.ndarray:
    """``zeros`` of H(s) = c (sI - A)^-1 b + d[0] + d[1] s + ... with the small simple ones refined by Newton steps
    on H itself, solved with A as it is.

    The deflation's orthogonal steps mix states of every scale, so a zero comes out with an absolute error
    of about eps |A|: beside zeros at -5e9, one at -34.67 was 1.3e-8 of itself off and H 6e-9 off next to
    it. A solve with (zI - A), each state at its own scale, holds H's digits where it crosses zero, and two
    or three steps z - H(z) / H'(z) bring the zero to them. Only zeros whose expected error, eps |A| / |z|,
    exceeds 1e-11 of themselves are refined, the smallest first, within ``_POLISH_WORK``; multiple zeros (a
    cluster, which Newton's method cannot refine) and zeros at 0 stay as they are. A step is kept only
    while it shrinks |H|, and the polished zero only where H vanishes there (1e-6 of |H| at 1e-3 of the
    zero's size on either side): a polish, not a search for a zero elsewhere. Complex zeros are refined in the
    upper half-plane and paired with their conjugates. Call it after pole-zero cancellation: a zero left
    beside its own mode is no zero of H.
    """
    zeros = np.array(zeros, dtype=complex)
    n = A.shape[0]
    if n == 0 or zeros.size == 0:
        return zeros
    scale = np.linalg.norm(A, 1)
    size = np.abs(zeros)
    close = np.abs(zeros[:, None] - zeros[None, :]) <= 1e-5 * np.maximum(size[:, None], size[None, :])
    simple = close.sum(axis=1) == 1
    candidates = np.flatnonzero(simple & (size > 0) & (zeros.imag >= 0) & (EPS * scale > 1e-11 * size))
    budget = max(4, int(_POLISH_WORK // (24 * (n + 1) ** 3)))  # (about eight complex factorizations a zero)
    for k in candidates[np.argsort(size[candidates])][:budget]:
        z = _newton_polish(A, b, c, d, zeros[k])
        if z is None:
            continue
        if zeros[k].imag == 0:
            zeros[k] = z.real
        else:
            partner = np.argmin(np.abs(zeros - np.conj(zeros[k])))
            zeros[k], zeros[partner] = z, np.conj(z)
    return zeros


def _newton_polish(A, b, c, d: Sequence[float], z: complex, *, steps: int = 3) -> complex | None:
    """The zero near ``z`` by Newton steps on H, or None where H does not vanish near ``z``."""
    n = A.shape[0]
    real = z.imag == 0

    def value_and_slope(s):
        factors = la.lu_factor(s * np.eye(n) - A, check_finite=False)
        x = la.lu_solve(factors, b.astype(complex), check_finite=False)
        value = c @ x + sum(dk * s**k for k, dk in enumerate(d))
        slope = -(c @ la.lu_solve(factors, x, check_finite=False)) + sum(
            k * dk * s ** (k - 1) for k, dk in enumerate(d) if k
        )
        return complex(value), complex(slope)

    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", la.LinAlgWarning)  # exactly on a pole: the values are not finite, see below
        try:
            start = z
            value, slope = value_and_slope(z)
            for _ in range(steps):
                if slope == 0 or not np.isfinite(value):
                    break
                step = value / slope
                candidate = z - (step.real if real else step)
                if not abs(z - candidate) < 1e-3 * abs(z):
                    break
                new_value, new_slope = value_and_slope(candidate)
                if not abs(new_value) < abs(value):
                    break
                z, value, slope = candidate, new_value, new_slope
            around = max(abs(value_and_slope(start + 1e-3 * abs(start) * w)[0]) for w in (1, -1))
        except (np.linalg.LinAlgError, ValueError):  # exactly on a pole: leave the zero as it was
            return None
    return complex(z) if np.isfinite(around) and abs(value) <= 1e-6 * around else None
