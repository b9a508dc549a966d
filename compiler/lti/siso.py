"""One transfer function from one input column and one output row of a state-space model."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import scipy.linalg as la

from .hidden_modes import drops_only_hidden_modes, matches, near_on_axis
from .minimal import balance, minimal_realization
from .transfer import TransferFunction, TransferFunctions
from .zeros import improper_zeros, origin_zeros, polished_zeros

__all__ = ["siso_transfer", "evaluate", "model_transfer_functions"]


def evaluate(A, b, c, d: Sequence[float], s: complex) -> complex:
    """c (sI - A)^-1 b + d[0] + d[1] s + ... at one complex s."""
    value = complex(sum(dk * s**k for k, dk in enumerate(d)))
    if A.shape[0]:
        value += complex(c @ np.linalg.solve(s * np.eye(A.shape[0]) - A, b.astype(complex)))
    return value


def _probe_points(scale: float) -> list[complex]:
    return [scale * w for w in (0.731 + 1.137j, 1.913 + 0.419j, 0.217 + 2.71j, 3.3 + 3.1j)]


def _away(points: list[complex], roots: np.ndarray) -> complex:
    """The point farthest, relatively, from every root."""
    if roots.size == 0:
        return points[0]
    return max(points, key=lambda s: np.min(np.abs(s - roots)) / abs(s))


def _gain_point(A, b, c, d, roots: np.ndarray, probe: float) -> tuple[complex, complex]:
    """A point where H is well away from its roots and not lost to under- or overflow, and H there.

    Points are tried at the scale of the fastest root and at the geometric mean
    of the roots' scales (a high-order low-pass is 1e-300 at its fastest pole).
    """
    magnitudes = np.abs(roots[roots != 0])
    scales = [probe]
    if magnitudes.size:
        scales = [probe, float(np.exp(np.mean(np.log(magnitudes)))), float(magnitudes.min())]
    best = None
    for scale in scales:
        s = _away(_probe_points(scale), roots)
        value = evaluate(A, b, c, d, s)
        if np.isfinite(value) and value != 0:
            return s, value
        best = best or (s, value)
    return best


def _mode_weight(A, b, c, d, pole: complex, v: np.ndarray, w: np.ndarray) -> float:
    """How much of H the mode ``pole`` carries: |r / (s - p)| / |H(s)|, its worst on the jw axis near it (`near_on_axis`).

    ``r`` is its residue from its right and left eigenvectors ``v`` and ``w``;
    a defective or nearly defective mode (no reliable residue) and an undamped
    one (unbounded near s = p) weigh infinity.
    """
    overlap = abs(np.vdot(w, v))
    if overlap <= 1e-8 * np.linalg.norm(w) * np.linalg.norm(v):
        return np.inf
    residue = (c @ v) * np.vdot(w, b) / np.vdot(w, v)
    if residue == 0:
        return 0.0
    weights = []
    for s in near_on_axis(pole):
        try:
            value = abs(evaluate(A, b, c, d, s))
        except np.linalg.LinAlgError:  # s is another (undamped) mode of A
            continue
        weights.append(abs(residue / (s - pole)) / value if value > 0 else np.inf)
    return max(weights, default=np.inf)


def _whole_modes(A, modes) -> np.ndarray:
    """The eigenvalues of the whole model: ``modes`` when given for this A, else computed."""
    if modes is not None and len(modes) == A.shape[0]:
        return np.asarray(modes, dtype=complex)
    return la.eigvals(A) if A.size else np.zeros(0, complex)


def _cancel(
    A, b, c, d, zeros: np.ndarray, poles: np.ndarray, scale: float, rtol: float
) -> tuple[np.ndarray, np.ndarray]:
    """Remove each pole whose mode changes H by at most ``rtol`` (relative), with its nearest zero.

    Candidates are pole-zero pairs within 1e-6 (relative, floored at the
    circuit's scale); a zero's position is inexact exactly there, so the
    decision is taken on the mode's residue (`_mode_weight`), not on the
    distance: a pair that looks cancelled but changes H by more stays.
    """
    zeros, poles = list(zeros), list(poles)
    modes = None
    for z in list(zeros):
        if not poles:
            break
        distances = [abs(z - p) for p in poles]
        k = int(np.argmin(distances))
        if distances[k] > 1e-6 * max(abs(z), abs(poles[k])) + 1e-14 * scale:
            continue
        if modes is None:
            modes, left, right = la.eig(A, left=True, right=True)
        mode = int(np.argmin(np.abs(modes - poles[k])))
        if _mode_weight(A, b, c, d, poles[k], right[:, mode], left[:, mode]) <= rtol:
            zeros.remove(z)
            poles.pop(k)
    return np.array(zeros, complex), np.array(poles, complex)


def siso_transfer(
    A: np.ndarray,
    b: np.ndarray,
    c: np.ndarray,
    d: Sequence[float],
    *,
    input: str = "",
    output: str = "",
    modes=None,
    rtol: float = 1e-10,
    hidden_rtol: float = 1e-13,
    cancel_rtol: float = 1e-9,
    origin: int | None = None,
) -> TransferFunction:
    """H(s) = c (sI - A)^-1 b + d[0] + d[1] s + ..., exact and minimal.

    Parameters
    ----------
    A : (n, n);  b : (n,);  c : (n,);  d : feedthrough coefficients of s^0, s^1, ...
    input, output : names carried by the result
    modes : the eigenvalues of the whole model, for asymptotic stability
    rtol : rank tolerance of the zero deflation
    hidden_rtol : rank tolerance of the minimal realization: only modes the input
        reaches or the output sees at rounding level are removed there; a mode that
        is weakly but truly coupled stays, so H keeps its accuracy
    cancel_rtol : a pole and the zero next to it cancel when removing the pole's mode
        changes H by at most this much (relative, on the jw axis); exactly hidden modes
        were already removed by the minimal realization
    origin : how many zeros H has at s = 0, where the circuit's equations tell
        (`netc.compiler.mna.origin`); else the model's Taylor series at 0 tells
    """
    A, b, c = np.asarray(A, float), np.asarray(b, float).ravel(), np.asarray(c, float).ravel()
    A, b, c = balance(A, b[:, None], c[None, :])  # exact: H is unchanged, each state at its own scale
    b, c = b.ravel(), c.ravel()
    d = [float(x) for x in d] or [0.0]
    while len(d) > 1 and d[-1] == 0:
        d.pop()
    Am, bm, cm = minimal_realization(A, b[:, None], c[None, :], rtol=hidden_rtol, balanced=True)
    bm, cm = np.ravel(bm), np.ravel(cm)
    poles, whole = None, _whole_modes(A, modes)
    if Am.shape[0] < A.shape[0]:
        poles = la.eigvals(Am) if Am.size else np.zeros(0, complex)
        match = matches(poles, whole)
        removed = np.delete(whole, match[match >= 0])
        feedthrough = [np.array([[dk]]) for dk in d]
        if drops_only_hidden_modes(
            A, b[:, None], c[None, :], feedthrough, Am, bm[:, None], cm[None, :], removed, cancel_rtol
        ):
            poles = np.where(match >= 0, whole[match], poles)
        else:
            poles = None  # a removed mode was weak but real: the residues decide
    if poles is None:  # minimal already (keep the exact matrices), or kept whole
        Am, bm, cm, poles = A, b, c, whole
    # the size an eigenvalue's rounding is measured against: A's norm once LAPACK's balancing has scaled it, which
    # no choice of units moves (the balancing above can leave a state that feeds nothing at 1e20 beside poles of 1e3)
    spread = np.linalg.norm(la.matrix_balance(A, permute=False)[0]) if A.size else 0.0
    scale = max(np.abs(poles).max(initial=0.0), spread, 1e-300)
    if not poles.size and not any(d):
        return TransferFunction([], [], 0.0, input=input, output=output, modes=modes)
    probe = scale if poles.size else 1.0
    reference = abs(evaluate(Am, bm, cm, d, _probe_points(probe)[0]))
    shift = next(  # a real shift a with H(-a) clearly nonzero: dividing by (s + a)^K moves no zero
        (w for w in (1.37 * probe, 2.91 * probe, 0.53 * probe) if abs(evaluate(Am, bm, cm, d, -w)) > 1e-6 * reference),
        1.37 * probe,
    )
    zeros = improper_zeros(Am, bm, cm, d, shift=shift, rtol=rtol)
    if not np.any(np.abs(poles) <= 1e-14 * scale):  # a pole at the origin: A is singular, H(0) has no Taylor series
        zeros = origin_zeros(Am, bm, cm, d, zeros, count=origin)
    zeros, poles = _cancel(Am, bm, cm, d, zeros, poles, scale, cancel_rtol)
    zeros = polished_zeros(Am, bm, cm, d, zeros)
    zeros[np.abs(zeros) <= 1e-14 * scale] = 0.0  # a zero at the origin, up to rounding
    poles[np.abs(poles) <= 1e-14 * scale] = 0.0
    s, value = _gain_point(A, b, c, d, np.concatenate([zeros, poles]), probe)
    if value == 0:
        return TransferFunction([], [], 0.0, input=input, output=output, modes=modes)
    # in logarithms: a 500th-order product of (s - p) overflows long before the gain does
    log_gain = np.log(value) - np.sum(np.log(s - zeros)) + np.sum(np.log(s - poles))
    sign = 1.0 if np.cos(log_gain.imag) >= 0 else -1.0
    return TransferFunction(zeros, poles, sign, input=input, output=output, modes=modes, log_gain=float(log_gain.real))


def model_transfer_functions(model, inputs: Sequence[str] | None = None, outputs: Sequence[str] | None = None):
    """The ``TransferFunctions`` of a state-space model, one ``siso_transfer`` per (input, output) pair.

    ``inputs`` and ``outputs`` are names of the model's (default: all).

    Examples
    --------
    Seed 001, example 1.13: the companion form of p(p + 1)/(p + 1)^2 is p/(p + 1) in lowest terms.

    >>> from netc.compiler.lti.realization import controllable_form
    >>> (h,) = model_transfer_functions(controllable_form([1, 1, 0], [1, 2, 1]))
    >>> h.zeros.tolist(), np.round(h.poles, 12).tolist(), round(h.gain, 12)
    ([0j], [(-1+0j)], 1.0)
    """
    A, B, C, D = (np.asarray(M, dtype=float) for M in model.dense())
    columns = range(B.shape[1]) if inputs is None else [model.pick("input", name) for name in inputs]
    rows = range(C.shape[0]) if outputs is None else [model.pick("output", name) for name in outputs]
    modes = la.eigvals(A) if A.size else np.zeros(0, complex)
    functions = [
        siso_transfer(A, B[:, j], C[i], [D[i, j]], input=model.inputs[j], output=model.outputs[i], modes=modes)
        for j in columns
        for i in rows
    ]
    return TransferFunctions(
        functions, inputs=[model.inputs[j] for j in columns], outputs=[model.outputs[i] for i in rows]
    )
