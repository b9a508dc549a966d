"""The full model's frequency response on a grid, ``H(s) = (C + s F)(s E - A)^-1 B + D``, with checked solves."""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
import scipy.sparse.linalg as spla

from .banded import banded_pencil
from .krylov import BlockArnoldi
from .pencil import ShiftedPencil, factor
from .system import MnaSystem

__all__ = ["FullResponse", "full_response", "DENSE_UNKNOWNS", "DIRECT_UNKNOWNS", "BACKWARD"]

#: systems up to this many unknowns are solved densely, every frequency in one batch
DENSE_UNKNOWNS = 150
#: up to this many (and narrow bands of any size), by an LU at each frequency; beyond, by shifted block GMRES
DIRECT_UNKNOWNS = 1000
#: each real-shift LU of the shifted solver serves frequencies spanning this ratio (two decades)
GROUP_SPAN = 100.0
#: the normwise backward error every iterative solution must reach (within 100 eps of a direct solver's)
BACKWARD = 1e-14


@dataclass(frozen=True)
class FullResponse:
    """``H`` (points, outputs, inputs) at the grid's ``s = j omega``, how it was solved, and its backward error.

    ``backward`` is the largest normwise backward error
    ``||B - (s E - A) X|| / (||s E - A|| ||X|| + ||B||)`` of the iterative
    solutions (0 when every point was solved by LU).
    """

    H: np.ndarray
    method: str
    backward: float


def _outputs(system: MnaSystem, s: complex, X: np.ndarray) -> np.ndarray:
    Y = system.C @ X + system.D
    if system.F.nnz:
        Y = Y + s * (system.F @ X)
    return Y


def _dense(system: MnaSystem, s: np.ndarray) -> np.ndarray:
    """H at each of ``s`` by a dense LU with a step of refinement (`_refined`): without it, coupled coils'
    matrix at 5.2 GHz (condition number 4e11) read an output 1.2e-9 of its scale off its 40-digit value."""
    E, A = system.E.toarray(), system.A.toarray()
    H = np.empty((s.size, *system.D.shape), dtype=complex)
    C, F = system.C.toarray(), system.F.toarray()
    for k, point in enumerate(s):
        M = point * E - A
        with warnings.catch_warnings():
            warnings.simplefilter("error", la.LinAlgWarning)
            try:
                factors = la.lu_factor(M, check_finite=False)
            except (la.LinAlgWarning, np.linalg.LinAlgError):  # a pole on the grid
                H[k] = np.inf
                continue
        X = _refined(system, point, lambda rhs, f=factors: la.lu_solve(f, rhs, check_finite=False))
        H[k] = C @ X + point * (F @ X) + system.D
    return H


def _refined(system: MnaSystem, s: complex, solve) -> np.ndarray:
    """``(s E - A)^-1 B`` by ``solve``, then one step of iterative refinement.

    The step recovers the digits a long ladder's conditioning takes (at DC a
    10^4-section RC ladder's matrix has a condition number near 1e11, and the
    far end's voltage loses about 1e-10 of the peak without it).
    """
    B = system.B.astype(complex) if s != 0 else system.B
    X = solve(B)
    residual = B - (s * (system.E @ X) - system.A @ X) if s != 0 else B + system.A @ X
    return X + solve(residual)


def _direct(system: MnaSystem, s: complex) -> np.ndarray:
    try:
        pencil = ShiftedPencil(system.E, system.A, s)
    except RuntimeError:  # singular: a pole on the grid
        return np.full(system.D.shape, np.inf, dtype=complex)
    return _outputs(system, s, _refined(system, s, pencil.solve))


def _groups(omega: np.ndarray) -> list[np.ndarray]:
    """Indices of the positive frequencies, GROUP_SPAN wide at most per group."""
    positive = np.flatnonzero(omega > 0)
    groups, start = [], 0
    for k in range(1, positive.size + 1):
        if k == positive.size or omega[positive[k]] > GROUP_SPAN * omega[positive[start]]:
            groups.append(positive[start:k])
            start = k
    return groups


def _backward(system: MnaSystem, s: complex, X: np.ndarray, norms: tuple[float, float, float]) -> float:
    """The normwise backward error of X as a solution of (s E - A) X = B."""
    e, a, b = norms
    residual = system.B - (s * (system.E @ X) - system.A @ X)
    return float(np.linalg.norm(residual, 1) / ((abs(s) * e + a) * np.linalg.norm(X, 1) + b))


def _shifted(system: MnaSystem, omega: np.ndarray, H: np.ndarray) -> tuple[float, list[int]]:
    """Shifted block GMRES, one real-shift LU per two decades of the grid; the frequencies it could not settle."""
    N, m = system.B.shape
    most = int(min(N, 40 * m + 200, max(20, 30_000_000 // max(N, 1))))
    norms = (spla.norm(system.E, 1), spla.norm(system.A, 1), float(np.linalg.norm(system.B, 1)))
    worst, failed = 0.0, []
    for group in _groups(omega):
        centre = math.sqrt(omega[group[0]] * omega[group[-1]])
        pencil = factor(system.E, system.A, centre) or factor(system.E, system.A, 1.3 * centre)
        if pencil is None:
            failed += list(group)
            continue
        sigma = float(pencil.sigma)
        process = BlockArnoldi(pencil, system.E, system.B)
        columns, pending = 8 * m, list(group)
        while pending:
            basis = process.extend(columns).basis()
            k, a = basis.H.shape
            rhs = basis.R.astype(complex)
            last = basis.exhausted or columns >= most
            for i in list(pending):
                s = 1j * omega[i]
                # (sigma E - A)^-1 (s E - A) V[:, :a] = V (I + (s - sigma) H): least squares on the small matrix
                Y = np.linalg.lstsq(np.eye(k, a) + (s - sigma) * basis.H, rhs, rcond=None)[0]
                X = basis.V[:, :a] @ Y
                error = _backward(system, s, X, norms)
                if error <= BACKWARD or last:
                    pending.remove(i)
                    if error <= BACKWARD:
                        worst = max(worst, error)
                        H[i] = _outputs(system, s, X)
                    else:
                        failed.append(i)
            if last:
                break
            columns = min(2 * columns, most)
    return worst, failed


def full_response(system: MnaSystem, omega: np.ndarray, *, dc: ShiftedPencil | None = None) -> FullResponse:
    """The full model's response at ``s = j omega`` [rad/s].

    Small systems are solved densely, narrow bands (a ladder, once in
    Cuthill-McKee order) by LAPACK's banded LU, and mid-sized systems by a
    sparse LU, at each frequency, each with a step of iterative refinement.
    Large ones by shifted block GMRES: one real-shift LU of ``sigma E - A``
    serves every frequency within two decades, since
    ``(sigma E - A)^-1 (s E - A) = I + (s - sigma) T`` shares the Krylov space
    of T = (sigma E - A)^-1 E for every s. Each of those solutions is kept
    only when its normwise backward error in the original equations is at
    most ``BACKWARD``; the others are solved by LU.
    ``dc`` is the pencil factored at 0, when the caller has it. A frequency
    on a pole gives an infinite response.

    References
    ----------
    A. Frommer and U. Glassner, "Restarted GMRES for shifted linear systems",
    SIAM J. Sci. Comput. 19(1), 1998.
    """
    omega = np.asarray(omega, dtype=float)
    s = 1j * omega
    p, m = system.D.shape
    if system.size <= DENSE_UNKNOWNS:
        return FullResponse(_dense(system, s), "dense solves of the MNA equations", 0.0)
    H = np.zeros((omega.size, p, m), dtype=complex)
    zero = np.flatnonzero(omega == 0)
    if zero.size:
        H[zero] = _outputs(system, 0.0, _refined(system, 0.0, dc.solve)) if dc is not None else _direct(system, 0.0)
    positive = np.flatnonzero(omega > 0)
    band = banded_pencil(system.E, system.A)
    if band is not None:
        for i in positive:
            try:
                H[i] = _outputs(system, s[i], _refined(system, s[i], lambda rhs, p=s[i]: band.solve(p, rhs)))
            except np.linalg.LinAlgError:
                H[i] = np.inf
        return FullResponse(H, f"a banded LU (half-band {max(band.lower, band.upper)}) at each frequency", 0.0)
    if system.size <= DIRECT_UNKNOWNS:
        for i in positive:
            H[i] = _direct(system, s[i])
        return FullResponse(H, "a sparse LU of the MNA equations at each frequency", 0.0)
    worst, failed = _shifted(system, omega, H)
    for i in failed:
        H[i] = _direct(system, s[i])
    method = (
        "shifted block GMRES on one real-shift sparse LU per two decades, each solution kept at a backward error "
        f"of at most {worst:.1e}"
    )
    if failed:
        method += f" ({len(failed)} frequencies by sparse LU instead)"
    return FullResponse(H, method, worst)
