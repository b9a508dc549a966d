"""Frequency responses, poles and dominant poles of small dense state-space models."""

from __future__ import annotations

import numpy as np

__all__ = ["frequency_response", "modes", "dominant_pole", "pairs_reached"]

#: eigenvector matrices better conditioned than this give the response by modal sums
_MODAL_CONDITION = 1e4
#: complex entries of one batch of dense solves
_BATCH = 2_000_000


def _modal(A, B, C, s) -> np.ndarray | None:
    """Sum over the modes, C x_i (y_i^H B) / (s - p_i); None when the eigenvectors are ill-conditioned.

    A mode with no residue adds nothing, even at its own pole (a hidden mode
    on the grid is no peak): on a point of ``s``, a mode whose residue is at
    most 1e-14 of the largest is left out. Elsewhere a mode is judged by its
    largest term on ``s``, |residue| / |s - p|, against the largest of the
    others': its residue alone would hide a slow mode beside fast ones (a
    residue 1.5e-17 of the largest, at -171 rad/s beside -4.6e8, is 8e-13 of
    the response at DC).
    """
    poles, X = np.linalg.eig(A)
    if np.linalg.cond(X) > _MODAL_CONDITION:
        return None
    left, right = C @ X, np.linalg.solve(X, B)
    strength = np.abs(left).max(axis=0, initial=0.0) * np.abs(right).max(axis=1, initial=0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        weights = 1.0 / (s[:, None] - poles[None, :])
        term = strength * np.abs(weights).max(axis=0)  # not finite on the grid
    on_grid = ~np.all(np.isfinite(weights), axis=0)
    faint = term <= 1e-14 * term[~on_grid].max(initial=0.0)
    hidden = np.where(on_grid, strength <= 1e-14 * strength.max(initial=0.0), faint)
    weights[:, hidden] = 0.0
    return np.einsum("pn,kn,nm->kpm", left, weights, right)


def frequency_response(A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray, s: np.ndarray) -> np.ndarray:
    """``H(s) = C (s I - A)^-1 B + D`` at each of the points ``s`` [rad/s, complex], shape (len(s), p, m).

    From the eigen-decomposition when its eigenvectors are well conditioned
    (one O(n^3) step, then O(n p m) per point), else one dense solve per
    point. A point on a pole that the inputs reach and the outputs see gives
    an infinite response.
    """
    s = np.asarray(s, dtype=complex).ravel()
    n, m, p = A.shape[0], B.shape[1], C.shape[0]
    H = np.broadcast_to(np.asarray(D, dtype=complex), (s.size, p, m)).copy()
    if n == 0 or s.size == 0:
        return H
    modal = _modal(A, B, C, s)
    if modal is not None:
        return H + modal
    identity = np.eye(n)
    batch = max(1, _BATCH // (n * n))
    for k in range(0, s.size, batch):
        block = s[k : k + batch]
        try:
            X = np.linalg.solve(block[:, None, None] * identity - A, np.broadcast_to(B, (block.size, n, m)))
            H[k : k + batch] += C @ X
        except np.linalg.LinAlgError:  # a pole on the grid: point by point, infinite where it is singular
            for i, point in enumerate(block, start=k):
                try:
                    H[i] += C @ np.linalg.solve(point * identity - A, B)
                except np.linalg.LinAlgError:
                    H[i] = np.inf
    return H


def modes(A: np.ndarray, B: np.ndarray, C: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The poles of ``(A, B, C)`` and the 2-norm of each one's residue ``(C x_i)(y_i^H B)``."""
    if A.shape[0] == 0:
        return np.zeros(0, dtype=complex), np.zeros(0)
    poles, X = np.linalg.eig(A)
    try:
        Y = np.linalg.solve(X, B)
    except np.linalg.LinAlgError:
        Y = np.linalg.lstsq(X, B, rcond=None)[0]
    left = C @ X
    residues = np.array([np.linalg.norm(np.outer(left[:, i], Y[i]), 2) for i in range(poles.size)])
    return poles, residues


def dominant_pole(poles: np.ndarray, residues: np.ndarray) -> complex | None:
    """The pole with the largest ``|residue| / |Re pole|`` (the peak it gives the response), or None.

    Poles at the origin and those with no residue are skipped; a pole on the
    imaginary axis counts as infinitely dominant (ties go to the larger residue).

    References
    ----------
    J. Rommes and N. Martins, "Efficient computation of transfer function
    dominant poles using subspace acceleration", IEEE Trans. Power Syst. 21(3), 2006.
    """
    scale = np.abs(poles).max(initial=0.0)
    keep = (np.abs(poles) > 1e-12 * scale) & (residues > 1e-12 * residues.max(initial=0.0))
    if not keep.any():
        return None
    poles, residues = poles[keep], residues[keep]
    damping = np.abs(poles.real)
    undamped = damping <= 1e-12 * np.abs(poles)
    if undamped.any():
        candidates = np.flatnonzero(undamped)
        return complex(poles[candidates[np.argmax(residues[candidates])]])
    return complex(poles[np.argmax(residues / damping)])


def pairs_reached(A: np.ndarray, B: np.ndarray, C: np.ndarray) -> np.ndarray:
    """(outputs, inputs): whether the pair can respond through the states, by the model's structure: a state
    input j reaches (through B, then the nonzeros of A) is one output i sees.

    A compiled model keeps exact zeros where the circuit's equations cancel (a current source whose
    current returns into the node it leaves, through a voltage source, reaches nothing outside); the
    full response of such a pair (with no feedthrough either) is the rounding of its solves, which no
    reduction should be measured against or scaled by.
    """
    reached = B != 0
    step = (A != 0).astype(np.int64)
    while True:
        grown = reached | ((step @ reached) > 0)
        if np.array_equal(grown, reached):
            break
        reached = grown
    return (np.abs(C) > 0).astype(np.int64) @ reached.astype(np.int64) > 0
