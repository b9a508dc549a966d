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
step needs no product with A. After an input jump (and from an
inconsistent start) the first step is backward Euler, which makes the
algebraic unknowns consistent: two steps of half its length, whose
difference from one whole step is its error, under the same tests as the
Radau steps' (an unchecked restart of 1/64 of the wanted step was 2.7e-2 of
a busy line's driven end off after each jump of a PULSE cut short by its
period). It replaced ESDIRK4(3)6L[2]SA (fourth order, five real
solves a step), which took 3172 steps (15 862 solves) where it takes 3472
(6946, half of them complex) on a 20 000-section RLC ladder over a
millisecond, with a quarter to a third of the error at a ten times looser
``rtol`` on 10- and 30-section ladders (``bench/bench_tran.py``,
``tests/solvers/test_transient.py``).

Only a prefix of the unknowns is stepped. Ordered outward from the inputs,
a circuit driven at one end, a line or a ladder, is at rest ahead of its
wave (below 1e-50 a few sections ahead of the front), and nothing there
needs computing: while the pencil is banded (so that its leading blocks
factor alone), the factorizations, solves and vector work cover the first m
unknowns only, m growing with the wave. Negligible here means below
NEGLIGIBLE (1e-50) times the run's scale, the largest |x| of the initial
state and of the DC reference, so that a response still scales with its
inputs. Every solve must leave the last _GUARD of the prefix negligible; the
solution padded with zeros then solves the whole system to a residual below
|M| 1e-50 of that scale, and a step where one does not is redone on a longer
prefix. Negligible values are flushed to zero after each step anyway
(`netc.solvers.underflow`): the tail of a wave would otherwise sink into
subnormal floats (and a forward sweep whose multipliers exceed 1/2 carries
the smallest subnormal to the end of the vector). On the
20 000-section ladder the prefix averages 29% of the unknowns, and the
millisecond's 3421 steps take 2.1 to 2.8 s instead of 15.

The local error is the difference from the embedded third-order solution
x + h (gamma_0 g(x) + sum_i bhat_i g_i) of Hairer and Wanner, mapped back
through (E - gamma_0 h A)^-1 (the real factor, gamma_0 = 1 / lambda_1) so
that damped stiff modes do not count. Each unknown's error must stay within
``rtol`` of the largest |x| it has had, and never below 1e-2 of the largest
of its kind (node voltages, branch currents) nor of its DC reference; the
floors of the two kinds are tied through a typical conductance of the
circuit, so that neither is ever zero while the other is not; the scales
are updated at every output time and stop (``netc.solvers.tolerance``).

That state test is what the accuracy needs on a short line, where every
unknown's error soon reaches the outputs; on a long lossy line it is not:
the ringing near the cutoff that a fast edge or a SIN leaves in every
section is attenuated far below the tolerance before the far end, yet
resolving it there set the step. So a step is also accepted when its error
passes the outputs' test (``netc.solvers.observed``): the filtered error's
response at each output, over a band of frequencies, within _OUTPUT_SHARE
rtol of that output's scale (the local errors of the steps a wave takes to
cross add up at the output, hence the share), with every unknown's error
still within its own scale (the safeguard: the L-stable step damps a mode
it does not resolve and never amplifies it, so an unobserved ringing that
is left unresolved stays bounded by what the circuit holds). A step passes
when either test does: the state test alone held the outputs of short lines
within the promise, the outputs' test those of long ones, and the two
compose at worst as the sum of their errors. Outputs that read x' (F) keep
the state test alone. The wanted step length is one of tmax / 2^(k/4)
(``netc.solvers.step_lengths``), and steps keep it until the next stop (an
input corner or the end) is less than two of them away, which one or two
equal steps then reach: a handful of step lengths, and factorizations,
serve a run.
The steps do not stop at the output times: the outputs there are read from
the step's collocation polynomial (``netc.solvers.collocation``), as
accurate as the error estimate the steps are chosen by, so a smooth
response takes the steps its accuracy needs, not one per output point.

With ``steady`` (``netc.solvers.steady``), the sinusoids of SIN inputs are
split off at the first output time where every unknown has reached half
its steady amplitude: from there the steps integrate z = x - x_p with the
inputs less those sinusoids, and x_p, exact, is added back to the outputs
and to the unknowns the scales follow.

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

from netc.netlist.diagnostics import CircuitError

from .collocation import Reader, lagrange_weights, straight_weights
from .factor import Factorizations
from .observed import OutputErrors
from .ordering import Ordered, driven
from .steady import SteadySines
from .step_lengths import SAFETY, SHRINK, fitted, quantized, resized
from .tolerance import Tolerance, conductance
from .underflow import NEGLIGIBLE, flushed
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
#: the stage increments X_i - x = sum_k T_ik w_k from the real stage and the real and imaginary parts of the pair
_STAGES = np.array([[v[0].real, 2 * v[1].real, -2 * v[1].imag] for v in _T])
#: the embedded error is O(h^_ORDER)
_ORDER = 4
#: a step shorter than this fraction of its stretch means the step has collapsed
_SMALLEST = 2.0**-40
#: after an input jump, the backward Euler restart first tries this fraction of the wanted step
_RESTART = 1 / 64
#: past an input corner (a jump in slope), the wanted step shrinks by this factor: the error estimate,
#: filtered through (E - gamma_0 h A)^-1, would pass a long first step that leaves the corner's modes unresolved
_CORNER = 0.1
#: with the outputs' test, each unknown's local error must stay within this fraction of its scale
_SAFEGUARD = 1.0
#: the outputs' local errors add up over the steps a wave takes to cross: each is held to this share of rtol
_OUTPUT_SHARE = 0.1
#: an output's scale is at least this fraction of its DC value at the inputs' largest magnitudes
_OUTPUT_FLOOR = 1e-2
#: the inputs' rows of B are kept as a dense array when at least this fraction of them is filled
_DENSE_INPUTS = 0.25
#: how many of the prefix's last unknowns every solve must leave negligible (else the step is redone)
_GUARD = 64


@dataclass(frozen=True)
class _Point:
    """The solution at one time: unknowns x, g = E x', and x', on the active prefix (zero beyond it)."""

    x: np.ndarray
    g: np.ndarray
    xdot: np.ndarray

    @property
    def active(self) -> int:
        return self.x.size

    def prefix(self, m: int) -> _Point:
        """The same point on a prefix of m unknowns (cut, or padded with zeros)."""
        return _Point(*(np.pad(v[:m], (0, max(0, m - v.size))) for v in (self.x, self.g, self.xdot)))


class _Rules:
    """Radau IIA steps and backward Euler steps of one pencil, on a prefix of its unknowns.

    ``spilled`` is set when a solve on a prefix shorter than the pencil leaves a
    solution that is not negligible among the prefix's last _GUARD unknowns;
    ``negligible`` is the level below which values count as zero.
    """

    def __init__(self, pencil: Ordered, B: sp.csr_array, negligible: float):
        self.negligible = negligible
        self.factors = Factorizations(pencil, keep=24)  # two factorizations a step length
        self.size = pencil.size
        rows = driven(B)
        driving = sp.csr_array(B)[rows]
        # dense while small or full; a circuit with many sources (zero-volt ammeters among them) keeps it sparse
        dense = driving.nnz >= _DENSE_INPUTS * driving.shape[0] * driving.shape[1] or driving.shape[1] <= 4
        self._rows, self._B = rows, driving.toarray() if dense else driving
        E = pencil.E.tocoo()
        self.diagonal = pencil.E.diagonal() if np.all(E.row == E.col) else None
        self._E = pencil.E
        self._leading_E: dict[int, sp.csr_array] = {}
        self.spilled = False

    def charge(self, x: np.ndarray) -> np.ndarray:
        """E x for x on a prefix (zero beyond it)."""
        m = x.size
        if self.diagonal is not None:
            return self.diagonal[:m] * x
        if m not in self._leading_E:
            self._leading_E[m] = sp.csr_array(self._E[:m, :m])
        return self._leading_E[m] @ x

    def first_prefix(self, p: _Point) -> int:
        """How many unknowns to step at first: past the inputs' rows and the last nonzero x and g, and a margin.

        All of them unless the pencil's leading blocks factor alone.
        """
        if not self.factors.leading:
            return self.size
        end = max(self._rows.max(initial=-1), *(np.flatnonzero(v).max(initial=-1) for v in (p.x, p.g))) + 1
        return min(self.size, int(end) + 4 * _GUARD)

    def inject(self, v: np.ndarray, scale: float, u: np.ndarray) -> np.ndarray:
        """v += scale B u, in place."""
        if self._rows.size:
            v[self._rows] += scale * (self._B @ u)
        return v

    def solve(self, c: complex, rhs: np.ndarray) -> np.ndarray:
        """(E - c A)^-1 rhs on the prefix that rhs covers."""
        try:
            x = self.factors.solver(c, rhs.size)(rhs)
        except ZeroDivisionError:
            raise CircuitError.at(
                None,
                "a transient step matrix E - c A is singular",
                "some node has no path for current at all; add a leak resistor to ground",
            ) from None
        if rhs.size < self.size and np.abs(x[-_GUARD:]).max() >= self.negligible:
            self.spilled = True
        return x

    def step(self, p: _Point, h: float, inputs: np.ndarray):
        """One step, its local error estimate in charge units and its stage increments X_i - x (rows).

        ``inputs`` holds u at t and at t + c_i h, one column each. The stage
        right-hand sides are F_i = A x + B u_i = g + B (u_i - u(t)); the
        transformed stage k solves (E - (h / lambda_k) A) w_k = (h / lambda_k) (T^-1 F)_k.
        """
        moves = inputs[:, 1:] - inputs[:, :1]
        c_real, c_pair = h / _LAMBDA[0].real, h / _LAMBDA[1]
        row_real, row_pair = _ROWS
        W = np.empty((3, p.active))
        W[0] = self.solve(c_real, self.inject((c_real * row_real.sum()) * p.g, c_real, moves @ row_real))
        w_pair = self.solve(c_pair, self.inject((c_pair * row_pair.sum()) * p.g, c_pair, moves @ row_pair))
        W[1], W[2] = w_pair.real, w_pair.imag
        change, rate, error = (_RESULTS * [[1.0], [1.0 / h], [1.0]]) @ W
        change += p.x
        estimate = self.charge(error)
        estimate += (h * _GAMMA0) * p.g
        return _Point(self.flushed(change), self.flushed(self.charge(rate)), rate), estimate, _STAGES @ W

    def error_ratio(self, estimate: np.ndarray, h: float, tolerance: Tolerance, observed=None) -> float:
        """The error over its tolerance, filtered through (E - gamma_0 h A)^-1 (Hairer and Wanner).

        With ``observed`` (an ``OutputErrors``), the larger of the filtered error's
        response at the outputs over theirs, and its state ratio times rtol over _SAFEGUARD, where
        that is smaller than the state ratio.
        Without, the state ratio; with E diagonal the unfiltered estimate, weighed
        by E, bounds the filtered one (|1 / (1 - gamma_0 h lambda)| <= 1 for a stable
        mode), so a step it accepts needs no extra solve.
        """
        if observed is None and self.diagonal is not None:
            screened = tolerance.ratio(estimate, weighted=True)
            if screened <= 1.0:
                return screened
        return self.judged(self.solve(_GAMMA0 * h, estimate), tolerance, observed)

    def judged(self, error: np.ndarray, tolerance: Tolerance, observed=None) -> float:
        """An error in the unknowns over its tolerance: the state test, or with ``observed`` either test."""
        state = tolerance.ratio(error)
        if observed is None:
            return state
        return min(state, max(observed.ratio(self.charge(error)), state * tolerance.rtol / _SAFEGUARD))

    def euler(self, p: _Point, h: float, u_half: np.ndarray, u_new: np.ndarray) -> tuple[_Point, np.ndarray]:
        """The restart after an input jump: backward Euler as two steps of h / 2, and their error, the
        difference from one step of h (first order: the halves' error is that difference) filtered through
        (E - h A)^-1 E as the Radau steps' is, so that the stiff modes the step damps do not count."""
        halves = self._euler(self._euler(p, h / 2, u_half), h / 2, u_new)
        error = halves.x - self._euler(p, h, u_new).x
        return halves, self.solve(h, self.charge(error))

    def _euler(self, p: _Point, h: float, u_new: np.ndarray) -> _Point:
        x = self.solve(h, self.inject(self.charge(p.x), h, u_new))
        xdot = (x - p.x) / h
        return _Point(self.flushed(x), self.flushed(self.charge(xdot)), xdot)

    def flushed(self, v: np.ndarray) -> np.ndarray:
        return flushed(v, self.negligible)


def radau(
    pencil: Ordered,
    B: sp.csr_array,
    outputs: tuple[sp.csr_array, sp.csr_array, sp.csr_array],
    signals: SourceSignals,
    x0: np.ndarray,
    times: np.ndarray,
    grid: np.ndarray,
    *,
    kinds: np.ndarray,
    reference: np.ndarray,
    tmax: float,
    consistent: bool,
    rtol: float,
    steady: SteadySines | None = None,
) -> np.ndarray:
    """Outputs y = C x + F x' + D u at the times of ``grid``, one column each.

    The steps land on every one of ``times`` and are read at the grid's
    times through their collocation polynomials (``netc.solvers.collocation``).

    Parameters
    ----------
    pencil : E and A, ordered (rows and columns alike)
    B : (n, m) input matrix in the same row order
    outputs : (C, F, D) over the same unknowns
    signals : the inputs
    x0 : initial unknowns at times[0]
    times : the stops, from times[0] = 0 to the last output time: the input corners
        (see ``netc.solvers.timegrid.corner_stops``)
    grid : the output times, sorted, within [times[0], times[-1]]
    kinds : per unknown, 0 for a node voltage and 1 for a branch current
    reference : typical |x| of each unknown (its DC value at the inputs' largest values)
    tmax : largest step [s]
    consistent : whether x0 satisfies the algebraic equations at times[0]
    rtol : local error tolerance, relative to each unknown's scale
    steady : the steady states of SIN inputs' sinusoids (``netc.solvers.steady``), each split off at the
        first output time where every unknown has reached half its steady amplitude: the steps then
        follow z = x - x_p, and the outputs and the scales add x_p back

    Raises
    ------
    CircuitError
        When the step falls below 2^-40 of a stretch, or a step matrix is singular.
    """
    n = pencil.size
    read = Reader(*outputs)
    x = np.asarray(x0, dtype=float).copy()
    scale = max(np.abs(x).max(initial=0.0), np.abs(reference).max(initial=0.0))
    rules = _Rules(pencil, B, NEGLIGIBLE * scale if scale > 0 else NEGLIGIBLE)
    u_end = signals.values(times[:1])[:, 0]
    point = _Point(rules.flushed(x), rules.flushed(pencil.A @ x + B @ u_end), np.zeros_like(x))
    tolerance = Tolerance(x, reference, kinds, rtol, conductance=conductance(pencil, kinds), weight=rules.diagonal)
    point = point.prefix(rules.first_prefix(point))
    longest = min(tmax, times[-1] - times[0])
    observed = _observed(pencil, outputs, times[-1] - times[0], longest, rtol, tolerance, reference)
    restart = 0.0 if consistent else _RESTART  # the restart's length, a share of h_wanted (0: none)
    Y = np.empty((read.size, grid.size))
    u_grid = signals.values(grid)
    column = int(np.searchsorted(grid, times[0], side="right"))  # the output times at the start read x0
    for k in range(column):
        Y[:, k] = read.at(point.x, point.xdot, u_grid[:, k])
    h_wanted = quantized(longest / 8, longest)
    on = np.zeros(0 if steady is None else steady.starts.size, dtype=bool)  # the sinusoids split off so far
    peak = np.zeros(n)  # the largest |x| of each unknown at the output times

    def whole(x: np.ndarray, t: float) -> np.ndarray:  # x = z + x_p, which the scales follow
        return x + steady.state(on, t, x.size) if on.any() else x

    starts, ends, jumps = signals.stretches(times)  # the inputs' limits inside each stretch, and its jumps
    for i in range(times.size - 1):
        a, b = times[i], times[i + 1]
        p0, p1 = starts[:, i], ends[:, i]
        if jumps[i]:
            point = _Point(point.x, point.g + (B @ (p0 - u_end))[: point.active], point.xdot)  # u jumps at a
            restart = _RESTART
        elif i:  # a corner: the first step past it is short, and the steps grow from there
            h_wanted = quantized(_CORNER * h_wanted, longest)

        def inputs_at(t: float, at_end: bool, *, a=a, b=b, p0=p0, p1=p1, on=on) -> np.ndarray:
            u = p1 if at_end else signals.inside(t, a, b, p0, p1)
            return u - steady.inputs(on, t, u.size) if on.any() else u  # less the sinusoids split off

        t = a
        while True:
            h, last = fitted(b - t, h_wanted * (restart or 1.0))
            if h < _SMALLEST * (b - a):
                raise CircuitError.at(None, f"the transient step fell below {h:.3g} s at t = {t:.6g} s")
            rules.spilled = False
            if restart:
                new, error = rules.euler(point, h, inputs_at(t + h / 2, False), inputs_at(t + h, last))
                ratio = rules.judged(error, tolerance, observed)
                increments = (new.x - point.x)[None, :]
            else:
                stages = [inputs_at(t + c * h, last and k == _NODES.size - 1) for k, c in enumerate(_NODES)]
                new, estimate, increments = rules.step(point, h, np.stack([inputs_at(t, False), *stages], axis=1))
                ratio = rules.error_ratio(estimate, h, tolerance, observed)
            if rules.spilled:  # the same step again, on a longer prefix
                point = point.prefix(min(n, point.active + max(4 * _GUARD, point.active // 4)))
                tolerance.cover(point.active)
                continue
            if restart and ratio > 1.0:  # a shorter restart; the Radau steps' length stays
                restart *= max(SHRINK, SAFETY * ratio**-0.5)
                continue
            if not restart:
                h_wanted = resized(h, h_wanted, ratio, longest, _ORDER)
                if ratio > 1.0:
                    continue
            end = b if last else t + h
            passed = int(np.searchsorted(grid, end, side="right"))
            reached = passed > column
            if reached:  # output times inside the step, or at its end
                theta = np.clip((grid[column:passed] - t) / h, 0.0, 1.0)
                weights = straight_weights(theta) if restart else lagrange_weights(_NODES, theta)
                Y[:, column:passed] = read.along(point.x, increments, h, weights, u_grid[:, column:passed])
                if on.any():
                    Y[:, column:passed] += steady.outputs(on, grid[column:passed])
                if observed is not None:
                    observed.update(Y[:, column:passed])
                column = passed
            point, restart = new, 0.0
            if last:
                break
            if reached:  # the scales follow the solution at the output times and the stops
                x = whole(point.x, end)
                _follow(tolerance, observed, x, outputs[0])
                if steady is not None and not on.all():  # the peaks decide when a sinusoid is split off
                    np.maximum(peak[: x.size], np.abs(x), out=peak[: x.size])
                    if np.any(starting := steady.ready(on, peak, end, rules.negligible)):
                        point = point.prefix(n)  # split them off: z = x - x_p, g = A z + B u less what they were
                        tolerance.cover(n)
                        on |= starting
                        shift = steady.state(starting, end, n)
                        share = pencil.A @ shift + B @ steady.inputs(starting, end, signals.size)
                        point = _Point(rules.flushed(point.x - shift), rules.flushed(point.g - share), point.xdot)
            t = end
        _follow(tolerance, observed, whole(point.x, b), outputs[0])
        u_end = p1
    return Y


def _observed(pencil: Ordered, outputs, span: float, longest: float, rtol: float, tolerance: Tolerance, reference):
    """The outputs' measure of local errors (``netc.solvers.observed``), or None where it does not apply.

    It does not apply to outputs that read x' (F), nor where the band cannot be sampled.
    """
    C, F, _ = outputs
    if F.nnz or not C.nnz:
        return None
    try:
        observed = OutputErrors.build(
            pencil,
            C,
            F,
            span=span,
            longest=longest,
            rtol=_OUTPUT_SHARE * rtol,
            floor=_OUTPUT_FLOOR * (abs(C) @ np.abs(reference)),
        )
    except ValueError:
        return None
    _follow(tolerance, observed, np.zeros(0), C)
    return observed


def _follow(tolerance: Tolerance, observed, x: np.ndarray, C: sp.csr_array) -> None:
    """Update the unknowns' scales from x, and the outputs' floors: their unknowns at the kinds' floors."""
    tolerance.update(x)
    if observed is not None:
        observed.raise_floor(abs(C) @ (tolerance.floor @ tolerance.kinds))
