"""Radau IIA integration of a sparse pencil E x' = A x + B u with local error control.

The method is the three-stage Radau IIA of order 5: L-stable and stiffly
accurate (modes far faster than the step are damped, not carried along
with a wrong phase as the trapezoidal rule does, and the last stage, which
is the new solution, satisfies the algebraic equations). The pencil is
linear, so the stage equations E (X_i - x) = h sum_j a_ij (A X_j + B u_j)
are solved exactly, without Newton iterations: with the Butcher matrix's
inverse diagonalized, a^-1 = T diag(lambda) T^-1 (one real eigenvalue and a
complex pair), they split into one real solve with E - (h / lambda_1) A and
one complex solve with E - (h / lambda_2) A, each factored once for every
step of that length. g = E x' = A x + B u is carried between steps, so a
step needs no product with A. After an input jump the first step is
backward Euler. It replaced ESDIRK4(3)6L[2]SA (fourth order, five real
solves a step): on a 20 000-section RLC ladder, where ringing at the line's
cutoff holds the step to nanoseconds for the first 200 us, it takes 2015
steps (4032 solves, half of them complex) over the first 100 us against
1826 (9132 solves), and 3472 (6946) over the whole millisecond against
3172 (15 862); its error against the exact hold or a tight ngspice run is
a quarter to a third of the ESDIRK's on 10- and 30-section ladders, at a
ten times looser ``rtol`` (``bench/bench_tran.py``,
``tests/solvers/test_transient.py``).

The local error is the difference from the embedded third-order solution
x + h (gamma_0 g(x) + sum_i bhat_i g_i) of Hairer and Wanner, mapped back
through (E - gamma_0 h A)^-1 (the real factor, gamma_0 = 1 / lambda_1) so
that damped stiff modes do not count. Each unknown's error must stay within
``rtol`` of the largest |x| it has had, and never below 1e-2 of the largest
of its kind (node voltages, branch currents) nor of its DC reference. Steps
are L / 2^k for each stretch L between consecutive output points and input
corners, so a handful of step lengths and factorizations serve a run.

References
----------
E. Hairer, G. Wanner, "Solving Ordinary Differential Equations II: Stiff
and Differential-Algebraic Problems", 2nd ed., Springer, 1996, section
IV.8 (the transformed stage equations and the embedded error estimate).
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

__all__ = ["radau"]

_S6 = math.sqrt(6.0)
#: Radau IIA, three stages: order 5, stage order 3, L-stable, stiffly accurate
_A = np.array(
    [
        [(88 - 7 * _S6) / 360, (296 - 169 * _S6) / 1800, (-2 + 3 * _S6) / 225],
        [(296 + 169 * _S6) / 1800, (88 + 7 * _S6) / 360, (-2 - 3 * _S6) / 225],
        [(16 - _S6) / 36, (16 + _S6) / 36, 1 / 9],
    ]
)
_NODES = _A.sum(axis=1)


def _transformation():
    """a^-1 = T diag(lambda) T^-1: lambda (real, then the complex one with a positive imaginary part), T, T^-1."""
    values, vectors = np.linalg.eig(np.linalg.inv(_A))
    real, pair = int(np.argmin(np.abs(values.imag))), int(np.argmax(values.imag))
    T = np.stack([vectors[:, real].real, vectors[:, pair], vectors[:, pair].conj()], axis=1)
    return np.array([values[real].real, values[pair]]), T, np.linalg.inv(T)


_LAMBDA, _T, _T_INVERSE = _transformation()
#: the rows of T^-1 for the real stage (real) and the first of the pair; the other's are their conjugates
_ROWS = (_T_INVERSE[0].real, _T_INVERSE[1])
#: the embedded solution x + h (gamma_0 g(x) + sum_i bhat_i g_i) is third order (Hairer and Wanner, IV.8)
_GAMMA0 = 1.0 / _LAMBDA[0].real
_EMBEDDED = np.linalg.solve(np.vander(_NODES, 3, increasing=True).T, 1.0 / np.arange(1, 4) - [_GAMMA0, 0, 0])
#: the step's results from the real stage w_1 and the real and imaginary parts of w_2 (w_3 is its conjugate):
#: rows x(t + h) - x = sum_k T_3k w_k, h x'(t + h) = sum_k T_3k lambda_k w_k and, with e = bhat - b, the part
#: E^-1 h sum_i e_i g_i of the error h (gamma_0 g(x) + sum_i e_i g_i), g_i = E sum_k T_ik lambda_k w_k / h
_RESULTS = np.array(
    [
        [(v[0] * f[0]).real, 2 * (v[1] * f[1]).real, -2 * (v[1] * f[1]).imag]
        for v, f in ((_T[-1], (1, 1)), (_T[-1], _LAMBDA), ((_EMBEDDED - _A[-1]) @ _T, _LAMBDA))
    ]
)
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
    """Radau IIA steps and backward Euler steps of one pencil."""

    def __init__(self, pencil: Ordered, B: sp.csr_array):
        self.factors = Factorizations(pencil, keep=12)  # two factorizations a step length
        rows = np.flatnonzero(np.diff(sp.csr_array(B).indptr))
        self._rows, self._B = rows, sp.csr_array(B)[rows].toarray()
        E = pencil.E.tocoo()
        self.diagonal = pencil.E.diagonal() if np.all(E.row == E.col) else None
        self._E = pencil.E

    def charge(self, x: np.ndarray) -> np.ndarray:
        return self.diagonal * x if self.diagonal is not None else self._E @ x

    def inject(self, v: np.ndarray, scale: float, u: np.ndarray) -> np.ndarray:
        """v += scale B u, in place."""
        if self._rows.size:
            v[self._rows] += scale * (self._B @ u)
        return v

    def solver(self, c: complex):
        try:
            return self.factors.solver(c)
        except ZeroDivisionError:
            raise CircuitError.at(
                None,
                "a transient step matrix E - c A is singular",
                "some node has no path for current at all; add a leak resistor to ground",
            ) from None

    def step(self, p: _Point, h: float, inputs: np.ndarray):
        """One step, its local error estimate in charge units, and the solver that maps it to x units.

        ``inputs`` holds u at t and at t + c_i h, one column each. The stage
        right-hand sides are F_i = A x + B u_i = g + B (u_i - u(t)); the
        transformed stage k solves (E - (h / lambda_k) A) w_k = (h / lambda_k) (T^-1 F)_k.
        """
        moves = inputs[:, 1:] - inputs[:, :1]
        c_real, c_pair = h / _LAMBDA[0].real, h / _LAMBDA[1]
        solve_real, solve_pair = self.solver(c_real), self.solver(c_pair)
        row_real, row_pair = _ROWS
        W = np.empty((3, p.x.size))
        W[0] = solve_real(self.inject((c_real * row_real.sum()) * p.g, c_real, moves @ row_real))
        w_pair = solve_pair(self.inject((c_pair * row_pair.sum()) * p.g, c_pair, moves @ row_pair))
        W[1], W[2] = w_pair.real, w_pair.imag
        change, rate, error = _RESULTS @ W
        x = p.x + change
        rate *= 1.0 / h
        estimate = self.charge(error)
        estimate += (h * _GAMMA0) * p.g
        return _Point(x, self.charge(x), self.charge(rate), rate), estimate, solve_real

    def error_ratio(self, estimate: np.ndarray, solve, tolerance: "_Tolerance") -> float:
        """The error over its tolerance, filtered through (E - gamma_0 h A)^-1 (Hairer and Wanner).

        With E diagonal the unfiltered estimate, weighed by E, bounds the filtered
        one (|1 / (1 - gamma_0 h lambda)| <= 1 for a stable mode), so a step it accepts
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


def radau(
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
    rules = _Rules(pencil, B)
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
                stages = [inputs_at(t + c * h, k == _NODES.size - 1 and end == total) for k, c in enumerate(_NODES)]
                new, estimate, solve = rules.step(point, h, np.stack([inputs_at(t, False), *stages], axis=1))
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
