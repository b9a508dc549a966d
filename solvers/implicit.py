"""ESDIRK integration of a sparse pencil E x' = A x + B u with local error control.

The method is ESDIRK4(3)6L[2]SA of Kennedy and Carpenter: six stages, the
first explicit (it reuses the last stage of the previous step), the other
five implicit, each solving with the same matrix E - gamma h A (gamma =
1/4), factored once for every step of that length. It is fourth order,
L-stable and stiffly accurate: modes far faster than the step are damped,
not carried along with a wrong phase as the trapezoidal rule does, and the
last stage, which is the new solution, satisfies the algebraic equations.
g = E x' = A x + B u is carried between stages, so a stage costs one solve
and no product with A. After an input jump the first step is backward
Euler. Against TR-BDF2 (second order, two solves a step) it takes 2.7 times
fewer steps on a 20 000-section RLC ladder (a tenth fewer solves), with a
third of the error on a 30-section one (``bench/bench_tran.py``).

The local error is h sum_i (b_i - bhat_i) g_i with the embedded third-order
weights bhat, mapped back through (E - gamma h A)^-1 so that damped stiff
modes do not count (Hosea & Shampine). Each unknown's error must stay
within ``rtol`` of the largest |x| it has had, and never below 1e-2 of the
largest of its kind (node voltages, branch currents) nor of its DC
reference. Steps are L / 2^k for each stretch L between consecutive output
points and input corners, so a handful of step lengths and factorizations
serve a run.

References
----------
C. A. Kennedy, M. H. Carpenter, "Additive Runge-Kutta schemes for
convection-diffusion-reaction equations", Applied Numerical Mathematics
44, 2003 (the implicit part of ARK4(3)6L[2]SA). M. E. Hosea, L. F.
Shampine, "Analysis and implementation of TR-BDF2", Applied Numerical
Mathematics 20, 1996 (the filtered error estimate).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from netlist.diagnostics import CircuitError

from .factor import Factorizations
from .ordering import Ordered
from .waveforms import SourceSignals

__all__ = ["esdirk"]

#: ESDIRK4(3)6L[2]SA of Kennedy and Carpenter: stiffly accurate, L-stable, order 4, embedded order 3
_A = np.array(
    [
        [0, 0, 0, 0, 0, 0],
        [1 / 4, 1 / 4, 0, 0, 0, 0],
        [8611 / 62500, -1743 / 31250, 1 / 4, 0, 0, 0],
        [5012029 / 34652500, -654441 / 2922500, 174375 / 388108, 1 / 4, 0, 0],
        [15267082809 / 155376265600, -71443401 / 120774400, 730878875 / 902184768, 2285395 / 8070912, 1 / 4, 0],
        [82889 / 524892, 0, 15625 / 83664, 69875 / 102672, -2260 / 8211, 1 / 4],
    ]
)
_EMBEDDED = np.array(
    [4586570599 / 29645900160, 0, 178811875 / 945068544, 814220225 / 1159782912, -3700637 / 11593932, 61727 / 225920]
)
_ERROR = _A[-1] - _EMBEDDED
_NODES = _A.sum(axis=1)
_GAMMA = _A[1, 1]
_STAGES = _A.shape[0]
#: the embedded error is O(h^_ORDER)
_ORDER = 4
#: levels of halving below a stretch before the step is declared too small
_MAX_LEVEL = 40
#: the error estimate may be this fraction of the tolerance after a step is resized
_SAFETY = 0.9
#: an unknown's scale is at least this fraction of the largest of its kind
_FULL_SCALE = 1e-2


@dataclass(frozen=True)
class _Point:
    """The solution at one time: unknowns x, charges q = E x, g = E x', and x'."""

    x: np.ndarray
    q: np.ndarray
    g: np.ndarray
    xdot: np.ndarray


class _Rules:
    """ESDIRK steps and backward Euler steps of one pencil."""

    def __init__(self, pencil: Ordered, B: sp.csr_array, *, derivatives: bool):
        self.factors = Factorizations(pencil)
        rows = np.flatnonzero(np.diff(sp.csr_array(B).indptr))
        self._rows, self._B = rows, sp.csr_array(B)[rows].toarray()
        E = pencil.E.tocoo()
        self.diagonal = pencil.E.diagonal() if np.all(E.row == E.col) else None
        self._E = pencil.E
        self.derivatives = derivatives

    def charge(self, x: np.ndarray) -> np.ndarray:
        return self.diagonal * x if self.diagonal is not None else self._E @ x

    def inject(self, v: np.ndarray, scale: float, u: np.ndarray) -> np.ndarray:
        """v += scale B u, in place."""
        if self._rows.size:
            v[self._rows] += scale * (self._B @ u)
        return v

    def solver(self, c: float):
        try:
            return self.factors.solver(c)
        except ZeroDivisionError:
            raise CircuitError.at(
                None,
                "a transient step matrix E - c A is singular",
                "some node has no path for current at all; add a leak resistor to ground",
            ) from None

    def step(self, p: _Point, h: float, inputs: list[np.ndarray]):
        """One step, its local error estimate in charge units, and the solver that maps it to x units.

        ``inputs`` holds u at t + c_i h for the stages i >= 1.
        """
        gh = _GAMMA * h
        solve = self.solver(gh)
        S = np.empty((_STAGES + 1, p.x.size))  # q, then g at each stage
        S[0], S[1] = p.q, p.g
        coefficients = np.concatenate([np.ones((_STAGES, 1)), h * _A], axis=1)
        X = np.empty((_STAGES, p.x.size)) if self.derivatives else None
        for i in range(1, _STAGES):
            rhs = coefficients[i, : i + 1] @ S[: i + 1]
            self.inject(rhs, gh, inputs[i - 1])
            x = solve(rhs)
            g = S[i + 1]
            np.subtract(self.charge(x), rhs, out=g)
            g *= 1.0 / gh
            self.inject(g, 1.0, inputs[i - 1])
            if X is not None:
                X[i] = x
        estimate = (h * _ERROR) @ S[1:]
        xdot = self._derivative(p, h, X) if X is not None else p.xdot
        return _Point(x, self.charge(x), S[-1], xdot), estimate, solve

    @staticmethod
    def _derivative(p: _Point, h: float, X: np.ndarray) -> np.ndarray:
        """x' at the step's end from the stage values: K_i = (X_i - x - h sum_j a_ij K_j) / (gamma h)."""
        K = np.empty_like(X)
        K[0] = p.xdot
        for i in range(1, _STAGES):
            K[i] = (X[i] - p.x - h * (_A[i, :i] @ K[:i])) / (_GAMMA * h)
        return K[-1]

    def error_ratio(self, estimate: np.ndarray, solve, tolerance: "_Tolerance") -> float:
        """The error over its tolerance, filtered through (E - gamma h A)^-1 (Hosea and Shampine).

        With E diagonal the unfiltered estimate, weighed by E, bounds the filtered
        one (|1 / (1 - gamma h lambda)| <= 1 for a stable mode), so a step it accepts
        needs no extra solve.
        """
        if self.diagonal is not None:
            screened = tolerance.ratio(estimate, weighted=True)
            if screened <= 1.0:
                return screened
        return tolerance.ratio(solve(estimate))

    def euler(self, p: _Point, h: float, u_new: np.ndarray) -> _Point:
        x = self.solver(h)(self.inject(p.q.copy(), h, u_new))
        q = self.charge(x)
        return _Point(x, q, (q - p.q) / h, (x - p.x) / h)


class _Tolerance:
    """Per-unknown error tolerances: rtol times each unknown's scale (see the module docstring).

    ``weight``, when given, is the diagonal of E: :meth:`ratio` with ``weighted``
    measures an error in charge units against the tolerances times |E|.
    """

    def __init__(self, x0: np.ndarray, reference: np.ndarray, kinds: np.ndarray, rtol: float, *, weight=None):
        self.rtol = rtol
        self.scale = np.maximum(np.abs(x0), 1e-3 * np.abs(reference))
        self.voltages = kinds == 0
        self.groups = [np.flatnonzero(self.voltages), np.flatnonzero(~self.voltages)]
        self.floor = np.array([_FULL_SCALE * np.abs(reference[rows]).max(initial=0.0) for rows in self.groups])
        self.weight = None if weight is None else np.abs(weight)
        self.update(x0)

    def update(self, x: np.ndarray) -> None:
        np.maximum(self.scale, np.abs(x), out=self.scale)
        for kind, rows in enumerate(self.groups):
            self.floor[kind] = max(self.floor[kind], _FULL_SCALE * self.scale[rows].max(initial=0.0))
        tolerance = np.maximum(self.scale, np.where(self.voltages, self.floor[0], self.floor[1]))
        tolerance *= self.rtol
        tolerance += 1e-300
        self.inverse = 1.0 / tolerance
        if self.weight is not None:  # rows without charge have no charge error
            self.weighted = np.divide(self.inverse, self.weight, out=np.zeros_like(tolerance), where=self.weight > 0)

    def ratio(self, error: np.ndarray, *, weighted: bool = False) -> float:
        """The largest |error| over its tolerance."""
        if error.size == 0:
            return 0.0
        return float(np.max(np.abs(error) * (self.weighted if weighted else self.inverse)))


def _resize(ratio: float) -> int:
    """How many halvings (> 0) or doublings (< 0, at most one) a step of this error ratio wants."""
    if ratio > 1.0:
        return max(1, math.ceil(math.log2((ratio / _SAFETY) ** (1 / _ORDER))))
    return -1 if _SAFETY * max(ratio, 1e-12) ** (-1 / _ORDER) >= 2.0 else 0


def _alignment(position: int) -> int:
    """The coarsest level whose steps start at ``position`` (0 starts them all)."""
    return 0 if position == 0 else _MAX_LEVEL - (position & -position).bit_length() + 1


def esdirk(
    pencil: Ordered,
    B: sp.csr_array,
    outputs: tuple[sp.csr_array, sp.csr_array, sp.csr_array],
    signals: SourceSignals,
    x0: np.ndarray,
    times: np.ndarray,
    reported: np.ndarray,
    *,
    kinds: np.ndarray,
    reference: np.ndarray,
    tmax: float,
    consistent: bool,
    rtol: float,
) -> np.ndarray:
    """Outputs y = C x + F x' + D u at ``times[reported]``, one column each.

    Parameters
    ----------
    pencil : E and A, ordered (rows and columns alike)
    B : (n, m) input matrix in the same row order
    outputs : (C, F, D) over the same unknowns
    signals : the inputs
    x0 : initial unknowns at times[0]
    times, reported : the stops (every output time and input corner) and the indices reported
        (see ``solvers.timegrid.stops``)
    kinds : per unknown, 0 for a node voltage and 1 for a branch current
    reference : typical |x| of each unknown (its DC value at the inputs' largest values)
    tmax : largest step [s]
    consistent : whether x0 satisfies the algebraic equations at times[0]
    rtol : local error tolerance, relative to each unknown's scale

    Raises
    ------
    CircuitError
        When the step falls below 2^-40 of a stretch, or a step matrix is singular.
    """
    C, F, D = outputs
    rules = _Rules(pencil, B, derivatives=F.nnz > 0)
    x = np.asarray(x0, dtype=float).copy()
    u_end = signals.values(times[:1])[:, 0]
    point = _Point(x, rules.charge(x), pencil.A @ x + B @ u_end, np.zeros_like(x))
    tolerance = _Tolerance(x, reference, kinds, rtol, weight=rules.diagonal)
    restart = not consistent
    Y = np.empty((C.shape[0], reported.size))
    column = 0
    if reported[0] == 0:
        Y[:, 0] = C @ x + D @ u_end
        column = 1
    h_wanted = min(tmax, times[-1] - times[0]) / 8
    total = 1 << _MAX_LEVEL  # positions along a stretch are in units of stretch / 2^MAX

    for i in range(times.size - 1):
        a, b = times[i], times[i + 1]
        p0, p1, _, _ = signals.hermite(np.array([a]), np.array([b]))
        p0, p1 = p0[:, 0], p1[:, 0]
        if signals.size and np.any(np.abs(p0 - u_end) > 1e-12 * np.maximum(np.abs(p0), 1.0)):
            point = _Point(point.x, point.q, point.g + B @ (p0 - u_end), point.xdot)  # u jumps at a
            restart = True
        stretch = b - a
        level_min = max(0, math.ceil(math.log2(stretch / tmax * (1 - 1e-12))))
        level = max(level_min, math.ceil(math.log2(stretch / h_wanted * (1 - 1e-12))))

        def inputs_at(t: float, at_end: bool) -> np.ndarray:
            return p1 if at_end else signals.inside(t, a, b, p0, p1)

        position = 0
        while position < total:
            step_level = max(level + (6 if restart else 0), _alignment(position))
            if step_level > _MAX_LEVEL:
                raise CircuitError.at(None, f"the transient step fell below {stretch / total:.3g} s at t = {a:.6g} s")
            h = stretch / (1 << step_level)
            end = position + (total >> step_level)
            t = a + stretch * position / total
            u_new = inputs_at(t + h, end == total)
            if restart:
                new, restart = rules.euler(point, h, u_new), False
            else:
                stages = [inputs_at(t + c * h, k == _STAGES - 2 and end == total) for k, c in enumerate(_NODES[1:])]
                new, estimate, solve = rules.step(point, h, stages)
                change = _resize(rules.error_ratio(estimate, solve, tolerance))
                if change > 0:
                    level = step_level + change
                    continue
                level = max(level_min, step_level + change)
                h_wanted = stretch / (1 << level)
            point, position = new, end
            tolerance.update(point.x)
        u_end = p1
        if column < reported.size and reported[column] == i + 1:
            Y[:, column] = C @ point.x + F @ point.xdot + D @ signals.values(np.array([b]))[:, 0]
            column += 1
    return Y
