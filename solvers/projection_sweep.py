"""A fast frequency sweep: (s E - A) x = b at many s from a few factorizations, each point's error checked.

Solving at every requested frequency by its own sparse LU costs one
factorization per point. The response x(s) of a circuit is smooth in s, so
the solutions at a few shifts s_k (and their derivatives in s, which reuse
each shift's factors: x' = -M(s_k)^-1 E x) span a space V in which every
other point is well approximated (reduced-basis or rational-Krylov
projection). At each point the small Galerkin system

    V^H (s E - A) V y = V^H b,    x ~ V y,

is solved, and the result is checked and improved with the factors of the
nearest shift s_k. V holds each shift's solution, its first derivative and,
for a few outputs, the outputs' adjoint solutions M(s_k)^-H (C + s_k F)^H, so
that an output's Galerkin error is the product of the primal and adjoint
errors. From the residual r = b - (s E - A) V y, the correction
e solves M(s) e = r, and since M(s) = M(s_k) + (s - s_k) E it is the fixed
point of the stationary iteration

    e <- M(s_k)^-1 (r - (s - s_k) E e),

which contracts by about |s - s_k| / |s_k - pole| per step. A point is
accepted only when the iteration is seen to contract (each step's change at
most ``_CONTRACTION`` of the one before) and the error left in each output
is at most ``_TOL`` of that output's own magnitude (for points more than 160 dB below the
output's peak over the band, whose value means little to that relative
precision, of ``_FLOOR`` times the peak instead; and never below the rounding
of the output map itself). That error is estimated twice and the larger
taken: by the geometric series of the output's last changes, and by the
dual-weighted residual w^H rho, the outputs' adjoint solution w times the
residual rho = -(s - s_k) E (last change) that the steps leave, with w the
adjoint at the shift (in hand there), enlarged by 1 / (1 - contraction) for
the distance to s. The second sees errors the first misses when an output is
many decades below the state it is read from. A point that fails becomes a new shift (solved
exactly, and its solutions join the basis), a few at a time, for at most
``_ROUNDS`` rounds of checks. The shifts start at the ends
and middle of the band (log scale) and grow greedily where the projection's
backward error is largest; when they would exceed a share of the points,
the sweep stops and reports the points left, for the caller's direct solve.
Everything is deterministic: the choices are arg-maxima over the points in
their given order, and no step depends on timing.

References
----------
E. Grimme, "Krylov projection methods for model reduction", PhD thesis,
University of Illinois, 1997 (multipoint rational Krylov).
Y. Maday, A. T. Patera, G. Turinici, "A priori convergence theory for
reduced-basis approximations", J. Sci. Comput. 17, 2002.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from .projection_basis import ProjectionBasis
from .threads import thread_count, threaded_map

__all__ = ["Sweep", "projected_sweep"]

#: the error left in an output, relative to its own magnitude, that a point may have
_TOL = 1e-10
#: below this fraction of an output's peak over the band, the tolerance is relative to the floor
_FLOOR = 1e-8
#: the most each correction step's change may be of the one before
_CONTRACTION = 0.5
#: correction steps per point, fewest and most (each one pair of sparse triangular solves)
_MIN_STEPS, _MAX_STEPS = 2, 12
#: basis vectors per shift: the solution and its first derivatives in s
_MOMENTS = 2
#: the projection's backward error at which the greedy growth of the basis stops
_BACKWARD = 1e-11
#: rounds of checking the points, each adding shifts where they fail worst, before the rest are left
_ROUNDS = 4
#: the largest basis grown (the projected solves cost O(k^3) a point)
_MAX_BASIS = 160
#: the most outputs whose adjoint solutions join the basis
_ADJOINTS = 8
#: complex entries of n x points blocks held at once
_BLOCK = 1_000_000


@dataclass
class Sweep:
    """The responses at the points the sweep accepted, and the points it left.

    Attributes
    ----------
    Y : ndarray
        (C + sF) x, one row per output and one column per point; NaN in
        the columns of ``pending``.
    pending : ndarray
        Indices of the points the sweep did not resolve (its budget of
        shifts ran out), to be solved directly.
    shifts : ndarray
        Indices of the points factored (solved exactly).
    """

    Y: np.ndarray
    pending: np.ndarray
    shifts: np.ndarray


def projected_sweep(
    E: sp.csr_array,
    A: sp.csr_array,
    rhs: np.ndarray,
    s: np.ndarray,
    C: sp.csr_array,
    F: sp.csr_array,
    *,
    factor: Callable[[complex], Callable[[np.ndarray], np.ndarray]],
    budget: int,
) -> Sweep:
    """(C + sF) x with (s E - A) x = rhs at every s, by projection on a few exact solves (module docstring).

    Parameters
    ----------
    E, A : the pencil (n x n sparse)
    rhs : complex right-hand side, length n
    s : complex frequencies [rad/s]
    C, F : output maps (outputs x n sparse)
    factor : s_k -> a function ``solve(R, trans="N")`` solving M(s_k) X = R (``trans="H"``:
        M(s_k)^H X = R) for a vector or an n x m block R, as SuperLU's ``solve`` does
        (``factor`` raises what the caller wants said of a singular M(s_k))
    budget : the most shifts to factor before the remaining points are left pending

    Returns
    -------
    Sweep
    """
    s = np.asarray(s, dtype=complex)
    if not np.any(rhs):  # no excitation: x = 0 wherever M(s) is regular, and the caller's LU checks that
        return Sweep(np.full((C.shape[0], s.size), np.nan, dtype=complex), np.arange(s.size), np.zeros(0, np.int64))
    E, A = sp.csr_array(E), sp.csr_array(A)
    basis = ProjectionBasis(E, A, rhs)
    solvers: dict[int, _Shift] = {}
    Y = np.full((C.shape[0], s.size), np.nan, dtype=complex)
    _add_shifts(_initial(s), s, rhs, basis, solvers, Y, C, F, factor)
    left = np.setdiff1d(np.arange(s.size), list(solvers))
    # greedy growth: the point whose projection has the largest backward error becomes a shift
    while left.size:
        worst, error = _largest_backward_errors(basis, s, left, thread_count(budget - len(solvers)))
        if error <= _BACKWARD:
            break
        if len(solvers) >= budget or basis.size >= _MAX_BASIS:  # still poor: corrections would not converge
            return Sweep(Y, left, np.array(sorted(solvers), dtype=np.int64))
        grown = _add_shifts(worst, s, rhs, basis, solvers, Y, C, F, factor)
        left = np.setdiff1d(left, worst)
        if not grown:  # the basis holds all it can: only the corrections can do more
            break
    peak = _peak(basis, s, left, Y, C, F)
    for _ in range(_ROUNDS):
        accepted, values, badness = _verified(basis, s, left, solvers, C, F, peak)
        Y[:, left[accepted]] = values[:, accepted]
        left, badness = left[~accepted], badness[~accepted]
        if not left.size or len(solvers) >= budget:
            break
        worst = [left[i] for i in _peaks(badness, thread_count(budget - len(solvers)))]
        _add_shifts(worst, s, rhs, basis, solvers, Y, C, F, factor)
        left = np.setdiff1d(left, worst)
    return Sweep(Y, left, np.array(sorted(solvers), dtype=np.int64))


def _initial(s: np.ndarray) -> list[int]:
    """The points at both ends of the band and the one nearest its middle in log scale."""
    size = np.abs(s)
    positive = size[size > 0]
    reference = positive.min() if positive.size else 1.0
    scale = np.arcsinh(size / reference)  # logarithmic above the smallest point, linear through 0
    ends = [int(np.argmin(scale)), int(np.argmax(scale))]
    middle = int(np.argmin(np.abs(scale - 0.5 * (scale.min() + scale.max()))))
    return list(dict.fromkeys([*ends, middle]))


@dataclass(frozen=True)
class _Shift:
    """A factored shift s_k: its solve, and w_k^H E for the outputs' adjoint solutions w_k there (None: too many).

    With the adjoint solution w of M(s)^H w = (C + sF)^H, the output error
    of a corrected solution whose residual is rho is w^H rho; the correction
    steps leave rho = -(s - s_k) E (their last change), so w_k^H E weighs
    that change into the outputs (``_judged``).
    """

    solve: Callable
    weights: np.ndarray | None


def _add_shifts(indices, s, rhs, basis: ProjectionBasis, solvers, Y, C, F, factor) -> bool:
    """Factor M(s_k) at each new shift, solve exactly there, and add the solution and its derivatives to V.

    Returns whether V grew.
    """
    indices = [int(k) for k in indices if int(k) not in solvers]
    solves = threaded_map(factor, s[indices])
    grown = False
    for k, solve in zip(indices, solves):
        solvers[k] = _Shift(solve, None)
        x = solve(rhs)
        Y[:, k] = C @ x + s[k] * (F @ x)
        grown |= basis.add(x)
        for _ in range(_MOMENTS - 1):
            x = -solve(basis.E @ x)
            grown |= basis.add(x)
        # the outputs' adjoint solutions: with them in V, an output's Galerkin error is
        # the product of the primal and adjoint errors (for a few outputs; many would swell V)
        if C.shape[0] > _ADJOINTS:
            continue
        adjoint = (C + s[k] * F).conj().toarray().T if sp.issparse(C) else (C + s[k] * F).conj().T
        adjoints = solve(np.asfortranarray(adjoint.astype(complex)), trans="H")
        solvers[k] = _Shift(solve, np.asarray(basis.E.T @ adjoints.conj()).T)
        for column in adjoints.T:
            grown |= basis.add(column)
    return grown


def _peak(basis: ProjectionBasis, s, left, Y, C, F) -> np.ndarray:
    """Each output's largest magnitude over the band: exact at the shifts, projected elsewhere."""
    V = basis.V
    coefficients = basis.coefficients(s[left])
    CV, FV = C @ V, F @ V
    projected = CV @ coefficients.T + (FV @ coefficients.T) * s[left]
    exact = Y[:, np.isfinite(Y).all(axis=0)]
    sizes = np.abs(np.concatenate([exact, projected], axis=1))
    sizes[~np.isfinite(sizes)] = 0.0
    return sizes.max(axis=1, initial=0.0)


def _blocks(n: int, points: int):
    step = max(1, _BLOCK // max(n, 1))
    for j0 in range(0, points, step):
        yield slice(j0, min(points, j0 + step))


def _largest_backward_errors(basis: ProjectionBasis, s, left, count: int) -> tuple[list[int], float]:
    """Up to ``count`` points of ``left`` where the projection's backward error peaks, worst first, and the worst error.

    The peaks are the local maxima of the error over ``left`` in its order,
    so that shifts factored together fall in different parts of the band.
    """
    errors = basis.backward_errors(s[left], basis.coefficients(s[left]))
    peaks = _peaks(errors, count)
    return [int(left[i]) for i in peaks], float(errors[peaks[0]])


def _peaks(values: np.ndarray, count: int) -> np.ndarray:
    """The indices of up to ``count`` local maxima of ``values`` (in their order), largest first."""
    padded = np.concatenate([[-np.inf], values, [-np.inf]])
    peaks = np.flatnonzero((padded[1:-1] >= padded[:-2]) & (padded[1:-1] >= padded[2:]))
    return peaks[np.argsort(-values[peaks], kind="stable")][: max(1, count)]


def _nearest(s: np.ndarray, shifts: np.ndarray) -> np.ndarray:
    """For each s, the index into ``shifts`` of the one nearest in relative distance |s - s_k| / max(|s|, |s_k|)."""
    gap = np.abs(s[:, None] - shifts[None, :])
    scale = np.maximum(np.abs(s)[:, None], np.abs(shifts)[None, :])
    return np.argmin(gap / np.where(scale > 0, scale, 1.0), axis=1)


def _verified(basis: ProjectionBasis, s, left, solvers, C, F, peak):
    """Correct and check the projected solutions at the points ``left`` (module docstring).

    Returns
    -------
    accepted : bool per point of ``left``
    values : the corrected outputs (outputs x points)
    badness : per point, how far it is from acceptance (larger is worse)
    """
    V = basis.V
    sj = s[left]
    coefficients = basis.coefficients(sj)
    keys = np.array(sorted(solvers))
    nearest = keys[_nearest(sj, s[keys])]
    values = np.full((C.shape[0], left.size), np.nan, dtype=complex)
    badness = np.full(left.size, np.inf)
    for key in np.unique(nearest):
        group = np.flatnonzero(nearest == key)
        for block in _blocks(V.shape[0], group.size):
            columns = group[block]
            values[:, columns], badness[columns] = _corrected(
                basis, V, sj[columns], coefficients[columns], solvers[int(key)], s[key], C, F, peak
            )
    return badness <= 1.0, values, badness


def _corrected(basis: ProjectionBasis, V, sj, coefficients, factored: _Shift, shift, C, F, peak):
    """The outputs of V y + e after the correction steps with the factors of ``shift``, and their badness.

    Each point takes at least ``_MIN_STEPS`` steps and at most ``_MAX_STEPS``,
    stopping once it is accepted or its iteration is seen not to contract.
    The badness is the larger of (contraction / ``_CONTRACTION``) and
    (estimated output error / tolerance); a point is accepted when it is at
    most 1.
    """
    solve = factored.solve
    X = V @ coefficients.T
    residual = basis.rhs[:, None] - (basis.E @ X) * sj + basis.A @ X
    start = solve(np.asfortranarray(residual))
    correction, change = start.copy(), start.copy()
    contraction = np.zeros(sj.size)
    badness = np.full(sj.size, np.inf)
    values = np.full((C.shape[0], sj.size), np.nan, dtype=complex)
    active = np.arange(sj.size)
    for step in range(1, _MAX_STEPS + 1):
        a = active
        following = start[:, a] - solve(np.asfortranarray((basis.E @ correction[:, a]) * (sj[a] - shift)))
        previous_change = change[:, a]
        change[:, a] = following - correction[:, a]
        ratio = np.linalg.norm(change[:, a], axis=0) / _positive(np.linalg.norm(previous_change, axis=0))
        contraction[a] = np.maximum(contraction[a], ratio)
        correction[:, a] = following
        if step < _MIN_STEPS:
            continue
        dual = None if factored.weights is None else np.abs(sj[a] - shift) * np.abs(factored.weights @ change[:, a])
        values[:, a], badness[a] = _judged(
            X[:, a] + following, change[:, a], previous_change, sj[a], contraction[a], C, F, peak, dual
        )
        active = a[(badness[a] > 1) & (contraction[a] <= _CONTRACTION)]
        if not active.size:
            break
    return values, badness


def _judged(X, change, previous_change, sj, contraction, C, F, peak, dual):
    """The outputs of the corrected solutions X and their badness (see ``_corrected``).

    Two estimates of the error left in each output, the larger taken: the
    geometric series of the output's last changes, and the dual-weighted
    residual ``dual`` (|w_k^H rho|, outputs x points; None without adjoints),
    enlarged by 1 / (1 - q) since w_k is the adjoint at the shift, not at s.
    """
    values = C @ X + (F @ X) * sj
    # the error left is the sum of the changes still to come: at most q / (1 - q) of the last one
    q = np.minimum(contraction, 0.99)
    last = np.abs(C @ change + (F @ change) * sj)
    before = np.abs(C @ previous_change + (F @ previous_change) * sj)
    error = (q / (1 - q)) * np.maximum(last, q * before)
    if dual is not None:
        error = np.maximum(error, dual / (1 - q))
    rounding = 4 * np.finfo(float).eps * (abs(C) @ np.abs(X) + (abs(F) @ np.abs(X)) * np.abs(sj))
    allowed = np.maximum(_TOL * np.maximum(np.abs(values), _FLOOR * peak[:, None]), rounding)
    relative = np.max(error / _positive(allowed), axis=0) if values.shape[0] else np.zeros(sj.size)
    badness = np.maximum(contraction / _CONTRACTION, relative)
    badness[~np.all(np.isfinite(values), axis=0) | ~np.isfinite(badness)] = np.inf
    return values, badness


def _positive(values: np.ndarray) -> np.ndarray:
    return np.where(values > 0, values, np.finfo(float).tiny)
