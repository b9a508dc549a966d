"""Discretization of transfer functions, and the discrete transfer function of a discrete model.

Polynomials are in descending powers (of s, then of z); results have a
monic denominator and a numerator of the same length (leading zeros kept,
so that ``num[0]`` is the coefficient of u[k] in the difference equation).
See ``netc.compiler.lti.discretize`` for the methods and their conventions.
"""

from __future__ import annotations

import math

import numpy as np

from netc.netlist.diagnostics import CircuitError

from .sampling import discretize_matrices, resolve_method
from .siso import siso_transfer

__all__ = ["discretize_tf", "matched_state_space", "transfer_function"]


def _trim(poly) -> np.ndarray:
    poly = np.atleast_1d(np.asarray(poly, dtype=float))
    nonzero = np.flatnonzero(poly)
    return poly[nonzero[0] :] if nonzero.size else np.zeros(1)


def _normalize(num: np.ndarray, den: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Monic denominator, numerator padded to its length, real coefficients, rounding noise cleared."""
    num, den = np.real(num).astype(float), np.real(den).astype(float)
    lead = den[0]
    num = np.concatenate([np.zeros(max(den.size - num.size, 0)), num]) / lead
    den = den / lead
    for poly in (num, den[1:]):
        poly[np.abs(poly) < 1e-13 * np.abs(poly).max(initial=0.0)] = 0.0
    return num, den


def transfer_function(Ad, Bd, Cd, Dd, *, den: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(num, den) in z of a single-input single-output discrete model.

    The denominator is det(zI - Ad) (or ``den`` when the caller knows the
    poles more accurately); the numerator is recovered exactly from
    num(z) = den(z) G(z) at points on the unit circle, not through
    polynomials of matrices.
    """
    Ad, Bd, Cd, Dd = (np.atleast_2d(np.asarray(m, dtype=float)) for m in (Ad, Bd, Cd, Dd))
    n = Ad.shape[0]
    if den is None:
        den = np.real(np.poly(np.linalg.eigvals(Ad))) if n else np.ones(1)
    points = np.exp(2j * np.pi * (np.arange(n + 1) + 0.5) / (n + 1))
    values = np.empty(n + 1, dtype=complex)
    for k, z in enumerate(points):
        g = Dd[0, 0] + (Cd @ np.linalg.solve(z * np.eye(n) - Ad, Bd))[0, 0] if n else Dd[0, 0]
        values[k] = np.polyval(den, z) * g
    # values[k] = sum_j c_j z_k^j (ascending powers): an inverse DFT with a half-step twist
    ascending = np.fft.fft(values) / (n + 1) * np.exp(-1j * np.pi * np.arange(n + 1) / (n + 1))
    return _normalize(ascending[::-1].real, np.asarray(den, dtype=float))


def _substitute(num: np.ndarray, den: np.ndarray, upper, lower) -> tuple[np.ndarray, np.ndarray]:
    """G(s) with s = upper(z) / lower(z) (both polynomials in z), cleared of fractions."""
    order = max(num.size, den.size) - 1

    def mapped(poly: np.ndarray) -> np.ndarray:
        total = np.zeros(1)
        for power, coefficient in enumerate(poly[::-1]):  # coefficient of s^power
            term = coefficient * np.polymul(_power(upper, power), _power(lower, order - power))
            total = np.polyadd(total, term)
        return total

    return _normalize(mapped(num), mapped(den))


def _power(poly, k: int) -> np.ndarray:
    out = np.ones(1)
    for _ in range(k):
        out = np.polymul(out, poly)
    return out


def _matched(zeros, poles, gain: float, ts: float) -> tuple[np.ndarray, np.ndarray]:
    """The matched pole-zero map of K prod(s - z)/prod(s - p) (see ``netc.compiler.lti.discretize``)."""
    zeros, poles = np.asarray(zeros, dtype=complex), np.asarray(poles, dtype=complex)
    if zeros.size > poles.size:
        raise CircuitError.at(None, "an improper transfer function (more zeros than poles) has no discrete equivalent")
    scale = max(np.abs(np.concatenate([zeros, poles])).max(initial=0.0), 1.0 / ts)
    origin_z, origin_p = np.abs(zeros) < 1e-12 * scale, np.abs(poles) < 1e-12 * scale
    r = int(origin_z.sum() - origin_p.sum())
    low = gain * np.prod(-zeros[~origin_z]) / np.prod(-poles[~origin_p])  # s^-r G(s) at s -> 0
    zd = np.concatenate([np.exp(zeros * ts), -np.ones(poles.size - zeros.size)])
    pd = np.exp(poles * ts)
    keep_z = np.concatenate([~origin_z, np.ones(poles.size - zeros.size, dtype=bool)])
    at_one = ts**r * np.prod(1 - zd[keep_z]) / np.prod(1 - pd[~origin_p])
    gain_d = (low / at_one).real
    return _normalize(gain_d * np.real(np.poly(zd)), np.real(np.poly(pd)))


def _realize(num: np.ndarray, den: np.ndarray):
    """(A, B, C, D) of num/den (equal lengths, den monic) in controllable canonical form."""
    n = den.size - 1
    direct = num[0]
    rest = num[1:] - direct * den[1:]  # the strictly proper part's numerator, degree n - 1
    A = np.zeros((n, n))
    A[0, :] = -den[1:]
    A[1:, :-1] = np.eye(n - 1)
    B = np.zeros((n, 1))
    B[0, 0] = 1.0
    return A, B, rest.reshape(1, n), np.array([[direct]])


def matched_state_space(A, B, C, D, ts: float):
    """(Ad, Bd, Cd, Dd): a controllable canonical realization of the matched discrete transfer function.

    The poles, zeros and gain mapped are the model's H(s) in lowest terms (``siso_transfer``).
    """
    A, B, C, D = (np.atleast_2d(np.asarray(m, dtype=float)) for m in (A, B, C, D))
    h = siso_transfer(A, B[:, 0], C[0], [D[0, 0]])
    num, den = _matched(h.zeros, h.poles, h.gain, ts)
    if den.size == 1:
        return np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.array([[num[0]]])
    return _realize(num, den)


def discretize_tf(num, den, ts: float, method: str, *, prewarp: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The discrete transfer function of G(s) = num(s)/den(s).

    Parameters
    ----------
    num, den : coefficients in descending powers of s
    ts : sample time T [s]
    method : see ``netc.compiler.lti.discretize.METHODS``
    prewarp : for ``tustin``, the frequency [rad/s] made exact

    Returns
    -------
    (numd, dend)
        Coefficients in descending powers of z; ``dend`` monic, ``numd`` of the same length.

    Raises
    ------
    CircuitError
        For an improper G(s), or as ``netc.compiler.lti.discretize.discretize``.

    Examples
    --------
    The notes' phase-lead controller 10(s + 0.5)/(s + 0.1) at T = 1 s, by Tustin:

    >>> numd, dend = discretize_tf([10, 5], [1, 0.1], 1.0, "tustin")
    >>> print(numd.round(6), dend.round(6))
    [11.904762 -7.142857] [ 1.       -0.904762]
    """
    method = resolve_method(ts, method, prewarp)
    num, den = _trim(num), _trim(den)
    if not np.any(den):
        raise CircuitError.at(None, "the denominator of a transfer function cannot be zero")
    if num.size > den.size:
        raise CircuitError.at(
            None, "an improper transfer function (numerator of higher degree) has no discrete equivalent"
        )
    if method == "tustin":
        alpha = 2.0 / ts if prewarp is None else prewarp / math.tan(prewarp * ts / 2.0)
        return _substitute(num, den, np.array([alpha, -alpha]), np.array([1.0, 1.0]))
    if method == "forward_euler":
        return _substitute(num, den, np.array([1.0, -1.0]), np.array([ts]))
    if method == "backward_euler":
        return _substitute(num, den, np.array([1.0, -1.0]), np.array([ts, 0.0]))
    poles = np.roots(den)
    if method == "matched":
        zeros = np.roots(num) if num.size > 1 else np.empty(0)
        return _matched(zeros, poles, num[0] / den[0] if np.any(num) else 0.0, ts)
    if den.size == 1:  # a pure gain K: every method gives K
        return np.array([num[-1] / den[0]]), np.ones(1)
    num, den = _normalize(num, den)
    Ad, Bd, Cd, Dd = discretize_matrices(*_realize(num, den), ts, method)
    return transfer_function(Ad, Bd, Cd, Dd, den=np.real(np.poly(np.exp(poles * ts))))
