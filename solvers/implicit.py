"""TR-BDF2 integration of a sparse pencil E x' = A x + B u with local error control.

A step of length h is a trapezoidal stage to t + gamma h followed by a
BDF2 stage to t + h (gamma = 2 - sqrt 2). Both stages solve with the same
matrix E - d h A (d = gamma / 2), factored once for every step of that
length; g = E x' = A x + B u is carried between stages, so a step costs
three solves (two stages and the error estimate) and no product with A.
The method is second order and L-stable: modes far faster than the step
are damped, not carried along with a wrong phase as the plain trapezoidal
rule does, and the BDF2 stage makes the algebraic unknowns consistent at
every step. After an input jump the first step is backward Euler.

The local error is C h (g_n / gamma - g_gamma / (gamma (1 - gamma)) +
g_{n+1} / (1 - gamma)) with C = (-3 gamma^2 + 4 gamma - 2) / (12 (2 - gamma)),
mapped back through (E - d h A)^-1 so that damped stiff modes do not count
(Hosea & Shampine). Each unknown's error must stay within ``rtol`` of the
largest |x| it has had, and never below 1e-3 of the largest of its kind
(node voltages, branch currents) nor of its DC reference. Steps are
L / 2^k for each stretch L between consecutive output points and input
corners, so a handful of step lengths and factorizations serve a run.

References
----------
R. E. Bank, W. M. Coughran, W. Fichtner, E. H. Grosse, D. J. Rose,
R. K. Smith, "Transient simulation of silicon devices and circuits",
IEEE Trans. CAD 4(4), 1985. M. E. Hosea, L. F. Shampine, "Analysis and
implementation of TR-BDF2", Applied Numerical Mathematics 20, 1996.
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

__all__ = ["tr_bdf2"]

_GAMMA = 2.0 - math.sqrt(2.0)
_D = _GAMMA / 2.0
_C1 = 1.0 / (_GAMMA * (2.0 - _GAMMA))
_C0 = (1.0 - _GAMMA) ** 2 / (_GAMMA * (2.0 - _GAMMA))
_LTE = 2.0 * (-3.0 * _GAMMA**2 + 4.0 * _GAMMA - 2.0) / (12.0 * (2.0 - _GAMMA))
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
    """TR-BDF2 and backward Euler steps of one pencil."""

    def __init__(self, pencil: Ordered, B: sp.csr_array, *, derivatives: bool):
        self.factors = Factorizations(pencil)
        rows = np.flatnonzero(np.diff(sp.csr_array(B).indptr))
        self._rows, self._B = rows, sp.csr_array(B)[rows].toarray()
        E = pencil.E.tocoo()
        self._e = pencil.E.diagonal() if np.all(E.row == E.col) else None
        self._E = pencil.E
        self.derivatives = derivatives

    def charge(self, x: np.ndarray) -> np.ndarray:
        return self._e * x if self._e is not None else self._E @ x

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

    def tr_bdf2(self, p: _Point, h: float, u_mid: np.ndarray, u_new: np.ndarray):
        """One step, its local error estimate in charge units, and the solver that maps it to x units."""
        dh = _D * h
        solve = self.solver(dh)
        rhs = p.g * dh
        rhs += p.q
        x_mid = solve(self.inject(rhs, dh, u_mid))
        q_mid = self.charge(x_mid)
        g_mid = q_mid - p.q
        g_mid *= 1.0 / dh
        g_mid -= p.g
        w = q_mid * _C1
        w -= _C0 * p.q
        x = solve(self.inject(w.copy(), dh, u_new))
        q = self.charge(x)
        g = q - w
        g *= 1.0 / dh
        estimate = p.g * (_LTE * h / _GAMMA)
        estimate -= g_mid * (_LTE * h / (_GAMMA * (1.0 - _GAMMA)))
        estimate += g * (_LTE * h / (1.0 - _GAMMA))
        xdot = (x - _C1 * x_mid + _C0 * p.x) / dh if self.derivatives else p.xdot
        return _Point(x, q, g, xdot), estimate, solve

    def error_ratio(self, estimate: np.ndarray, solve, tolerance: "_Tolerance") -> float:
        """The error over its tolerance, filtered through (E - d h A)^-1 (Hosea and Shampine).

        With E diagonal the unfiltered estimate, weighed by E, bounds the filtered
        one (|1 / (1 - d h lambda)| <= 1 for a stable mode), so a step it accepts
        needs no third solve.
        """
        if self._e is not None:
            screened = tolerance.ratio(estimate, weight=np.abs(self._e))
            if screened <= 1.0:
                return screened
        return tolerance.ratio(solve(estimate))

    def euler(self, p: _Point, h: float, u_new: np.ndarray) -> _Point:
        x = self.solver(h)(self.inject(p.q.copy(), h, u_new))
        q = self.charge(x)
        return _Point(x, q, (q - p.q) / h, (x - p.x) / h)


class _Tolerance:
    """Per-unknown error tolerances: rtol times each unknown's scale (see the module docstring)."""

    def __init__(self, x0: np.ndarray, reference: np.ndarray, kinds: np.ndarray, rtol: float):
        self.rtol = rtol
        self.scale = np.maximum(np.abs(x0), 1e-3 * np.abs(reference))
        self.kinds = kinds
        self.groups = [np.flatnonzero(kinds == kind) for kind in (0, 1)]
        self.floor = np.array([_FULL_SCALE * np.abs(reference[rows]).max(initial=0.0) for rows in self.groups])
        self.update(x0)

    def update(self, x: np.ndarray) -> None:
        np.maximum(self.scale, np.abs(x), out=self.scale)
        for kind, rows in enumerate(self.groups):
            if rows.size:
                self.floor[kind] = max(self.floor[kind], _FULL_SCALE * self.scale[rows].max())

    def ratio(self, error: np.ndarray, *, weight: np.ndarray | None = None) -> float:
        """The largest |error| over its tolerance (each tolerance times ``weight``, when given)."""
        if error.size == 0:
            return 0.0
        tolerance = self.rtol * np.maximum(self.scale, self.floor[self.kinds])
        if weight is not None:
            tolerance *= weight
        return float(np.max(np.abs(error) / (tolerance + 1e-300)))


def _resize(ratio: float) -> int:
    """How many halvings (> 0) or doublings (< 0, at most one) a step of this error ratio wants."""
    if ratio > 1.0:
        return max(1, math.ceil(math.log2((ratio / _SAFETY) ** (1 / 3))))
    return -1 if _SAFETY * max(ratio, 1e-12) ** (-1 / 3) >= 2.0 else 0


def _alignment(position: int) -> int:
    """The coarsest level whose steps start at ``position`` (0 starts them all)."""
    return 0 if position == 0 else _MAX_LEVEL - (position & -position).bit_length() + 1


def tr_bdf2(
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
    tolerance = _Tolerance(x, reference, kinds, rtol)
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
                new, estimate, solve = rules.tr_bdf2(point, h, inputs_at(t + _GAMMA * h, False), u_new)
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
