"""Step-response metrics from the exact response: rise time, overshoot, peak time, settling time, final value.

The unit step response of x' = A x + b u, y = c x + d u from rest is

    y(t) = y_f - c e^{At} x_f,   x_f = -A^{-1} b,   y_f = d + c x_f = H(0),

and its derivative is the impulse response y'(t) = c e^{At} b (for t > 0).
Every metric is a root of one of these two functions: the extrema of y are
the zeros of y', and between two extrema y is monotone, so each level it
crosses there is crossed once. The zeros of y' are bracketed on a grid that
resolves every mode (ten points per 1/|p| of the fastest mode still alive)
and refined by Brent's method on the matrix exponential itself, so the
metrics carry the accuracy of ``expm`` (about 1e-12 relative), not the
grid's. The grid ends where a Lyapunov bound certifies that |y - y_f| stays
below 1e-9 |y_f| for ever after: with A^T P + P A = -I,
|c e^{At} v| <= sqrt(c P^-1 c^T) sqrt(v^T P v) and v^T P v decreases along
the motion.

The definitions are those of MATLAB's ``stepinfo`` for a step from rest
(y = 0 before the step), relative to the final value y_f:

- ``rise_time``: from the first time y reaches 10 % of y_f to the first time it reaches 90 %;
- ``overshoot``: (y_max - y_f) / y_f, a fraction (0 when y never passes y_f);
- ``peak_time``: when y_max is reached (None when y never passes y_f: it is only approached);
- ``settling_time``: the last time |y - y_f| = 2 % of |y_f| (0 when y(0+) is already inside for good);
- ``undershoot``: how far y goes the wrong way, as a fraction of |y_f| (a non-minimum-phase zero);
- ``final_value``: y_f = H(0).

"Reaches" and "passes" are in the direction of y_f, so a negative final value
(an inverting stage) has the same metrics as its mirror image. They need a
final value: every pole of H in the open left half-plane and y_f != 0.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
from scipy.optimize import brentq

from netc.netlist.diagnostics import CircuitError

from .minimal import minimal_realization
from .model import StateSpace
from .realization import controllable_form
from .siso import siso_transfer
from .transfer import TransferFunction

__all__ = ["StepMetrics", "step_metrics"]

#: the response is taken as settled for good once |y - y_f| <= SETTLED |y_f| is certified
SETTLED = 1e-9
#: how far below an extremum the grid may see it: a step of 0.1 rad of the fastest live mode loses
#: at most 1 - cos(0.1) = 0.5 % of the swing (|y - y_f| <= |y_f| there), so 1 % of |y_f| is safe
_SLACK = 0.01
#: e^-46 is 1e-20: a mode is gone after 46 of its time constants
_GONE = 46.0


@dataclass(frozen=True)
class StepMetrics:
    """The metrics of one output's unit step response (see the module docstring); times in seconds.

    A metric the response does not have is None, and ``note`` says why (an
    unstable or integrating H, a zero final value, a response that never
    passes its final value for ``peak_time``).
    """

    input: str
    output: str
    final_value: float | None
    rise_time: float | None = None
    overshoot: float | None = None
    peak_time: float | None = None
    peak_value: float | None = None
    settling_time: float | None = None
    undershoot: float | None = None
    note: str = ""

    def to_json(self) -> dict:
        """``{"rise_time", "overshoot", "peak_time", "settling_time", "final_value", ...}`` (None is null)."""
        return {
            "rise_time": self.rise_time,
            "overshoot": self.overshoot,
            "peak_time": self.peak_time,
            "settling_time": self.settling_time,
            "final_value": self.final_value,
            "peak_value": self.peak_value,
            "undershoot": self.undershoot,
            "note": self.note,
        }


class _Response:
    """The exact step response of a stable (A, b, c, d) and its derivative at any time."""

    def __init__(self, A: np.ndarray, b: np.ndarray, c: np.ndarray, d: float):
        self.A, self.b, self.c, self.d = A, b, c, d
        self.x_final = -np.linalg.solve(A, b) if A.size else np.zeros(0)
        self.final = float(d + c @ self.x_final)

    def value(self, t: float) -> float:
        return self.final - float(self.c @ (la.expm(self.A * t) @ self.x_final)) if self.A.size else self.d

    def slope(self, t: float) -> float:
        return float(self.c @ (la.expm(self.A * t) @ self.b))


def _realization(system, input: str | None, output: str | None):
    """(A, b, c, d, input name, output name, H) of one input-output pair, A minimal."""
    if isinstance(system, TransferFunction):
        if not system.is_proper:
            raise CircuitError.at(None, f"{system.output}/{system.input} is improper: its step response has impulses")
        model = controllable_form(system.num, system.den)
        A, B, C, D = model.dense()
        A, (scale, _) = la.matrix_balance(A, permute=False, separate=True)  # A = T^-1 A T, T = diag(scale)
        b, c = B[:, 0] / scale, C[0] * scale
        return A, b, c, float(D[0, 0]), system.input, system.output, system
    if not isinstance(system, StateSpace):
        raise TypeError(f"step_metrics takes a StateSpace or a TransferFunction, not {type(system).__name__}")
    j = system.pick("input", input) if input is not None else _only(system, "input")
    i = system.pick("output", output) if output is not None else _only(system, "output")
    A, B, C, D = system.dense()
    b, c, d = B[:, j], C[i], float(D[i, j])
    h = siso_transfer(A, b, c, [d], input=system.inputs[j], output=system.outputs[i])
    Am, bm, cm = minimal_realization(A, b[:, None], c[None, :], rtol=1e-13)
    if Am.shape[0] != h.poles.size:  # a weakly hidden mode kept: realize H itself
        return _realization(h, None, None)
    return Am, bm[:, 0], cm[0], d, h.input, h.output, h


def _only(system: StateSpace, kind: str) -> int:
    names = system.inputs if kind == "input" else system.outputs
    if len(names) != 1:
        raise CircuitError.at(
            None,
            f"the model has {len(names)} {kind}s ({', '.join(names) or 'none'}): choose one",
            f"give {kind}=",
        )
    return 0


def _why_no_final_value(h: TransferFunction) -> str | None:
    scale = max(np.abs(h.poles).max(initial=0.0), 1e-300)
    if any(p.real >= -1e-12 * scale for p in h.poles):
        slowest = max(h.poles, key=lambda p: p.real)
        kind = "at s = 0 (an integrator)" if abs(slowest) <= 1e-12 * scale else "with Re >= 0"
        return f"the step response has no final value: H has a pole {kind}"
    if h.gain == 0 or h.dc_gain == 0:
        return "the final value is 0 (H(0) = 0): rise, overshoot and settling are relative to it, so undefined"
    return None


def _horizon(response: _Response, size: float) -> float:
    """The first time (to 1 %) after which the Lyapunov bound keeps |y - y_f| <= SETTLED |y_f|."""
    A = response.A
    P = la.solve_continuous_lyapunov(A.T, -np.eye(A.shape[0]))
    gain = max(float(response.c @ np.linalg.solve(P, response.c)), 0.0)

    def bound(t: float) -> float:  # non-increasing in t: v^T P v decreases along the motion
        v = la.expm(A * t) @ response.x_final
        return float(np.sqrt(gain * max(float(v @ P @ v), 0.0)))

    goal = SETTLED * size
    high = 1.0 / max(np.min(-la.eigvals(A).real), 1e-300)
    for _ in range(200):
        if bound(high) <= goal:
            break
        high *= 2.0
    else:
        raise CircuitError.at(None, "the step response did not settle within reach of a certificate")
    low = 0.0
    while high - low > 0.01 * high:
        middle = 0.5 * (low + high)
        low, high = (low, middle) if bound(middle) <= goal else (middle, high)
    return high


def _grid(A: np.ndarray, horizon: float) -> np.ndarray:
    """Times up to ``horizon`` that resolve every mode while it lives: steps of 1/(10 |p|) of the fastest mode alive."""
    poles = la.eigvals(A)
    ends = np.minimum(_GONE / np.maximum(-poles.real, 1e-300), horizon)
    times, start = [np.zeros(1)], 0.0
    for k in np.argsort(ends):
        if ends[k] <= start:
            continue
        step = 1.0 / (10.0 * np.abs(poles[ends >= ends[k]]).max())
        count = int(np.ceil((ends[k] - start) / step))
        if count > 5_000_000:
            raise CircuitError.at(
                None, "the step response is too stiff or too lightly damped to measure (over 5e6 points)"
            )
        times.append(start + (ends[k] - start) * np.arange(1, count + 1) / count)
        start = ends[k]
    if start < horizon:
        times.append(np.array([horizon]))
    return np.concatenate(times)


def _on_grid(response: _Response, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """y and y' at each time, by exact steps e^{A h} between neighbours (v = e^{At} x_f, y' = -c A v).

    A run of equal steps advances 64 points at a time with the stacked powers of its e^{A h}.
    """
    A, c = response.A, response.c
    v = np.empty((times.size, A.shape[0]))
    v[0] = response.x_final
    steps = np.diff(times)
    k = 0
    while k < steps.size:
        h, run = steps[k], k + 1
        while run < steps.size and abs(steps[run] - h) <= 1e-9 * h:
            run += 1
        powers = _powers(la.expm(A * h), min(64, run - k))
        while k < run:
            m = min(64, run - k)
            v[k + 1 : k + m + 1] = powers[:m] @ v[k]
            k += m
    return response.final - v @ c, -(v @ (A.T @ c))


def _powers(step: np.ndarray, count: int) -> np.ndarray:
    """step^1 ... step^count, stacked."""
    powers = np.empty((count, *step.shape))
    powers[0] = step
    for j in range(1, count):
        powers[j] = step @ powers[j - 1]
    return powers


class _Pieces:
    """The response cut at its extrema into monotone pieces: 0+, each zero of y', and the certified horizon.

    ``times``/``values`` are the breaks as the grid sees them (an extremum at
    the grid point after y' changes sign); ``exact(k)`` refines break k on
    the exact y' (once), so only the extrema a metric needs are refined.
    """

    def __init__(self, response: _Response, grid: np.ndarray):
        self.response = response
        y, slope = _on_grid(response, grid)
        sign = np.sign(slope)
        for k in range(1, sign.size):  # an exact zero on the grid takes the sign before it
            if sign[k] == 0:
                sign[k] = sign[k - 1]
        changes = np.flatnonzero(sign[1:] * sign[:-1] < 0)
        self.brackets = [(0.0, 0.0)] + [(float(grid[k]), float(grid[k + 1])) for k in changes]
        self.brackets.append((float(grid[-1]), float(grid[-1])))
        ends = [0] + [k + 1 for k in changes] + [grid.size - 1]
        self.times = np.array([grid[k] for k in ends], dtype=float)
        self.values = np.array([response.d if k == 0 else y[k] for k in ends], dtype=float)
        self.scale = float(grid[-1])
        self._exact: dict[int, tuple[float, float]] = {}

    def __len__(self) -> int:
        return self.times.size

    def exact(self, k: int) -> tuple[float, float]:
        """(t, y) of break k, refined on the exact y' for an extremum."""
        if k not in self._exact:
            a, b = self.brackets[k]
            t = a if a == b else brentq(self.response.slope, a, b, xtol=1e-15 * self.scale, rtol=1e-15, maxiter=200)
            self._exact[k] = (t, self.response.d if t == 0.0 and k == 0 else self.response.value(t))
        return self._exact[k]

    def crossing(self, f, k: int) -> float:
        """The one root of f between break k (exact) and break k + 1 (as the grid sees it), y monotone between."""
        a, b = self.exact(k)[0], float(self.times[min(k + 1, len(self) - 1)])
        fa, fb = f(a), f(b)
        if fa == 0 or fa * fb > 0:
            return a
        if fb == 0:
            return b
        return brentq(f, a, b, xtol=1e-15 * self.scale, rtol=1e-15, maxiter=200)

    def best(self, score, slack: float) -> int:
        """The break where ``score(y)`` is largest, refining every break within ``slack`` of it on the grid."""
        approximate = score(self.values)
        near = np.flatnonzero(approximate >= approximate.max() - slack)
        return int(max(near, key=lambda k: score(np.array([self.exact(int(k))[1]]))[0]))


def step_metrics(system, *, input: str | None = None, output: str | None = None, band: float = 0.02) -> StepMetrics:
    """The unit step metrics of one input-output pair of ``system``, from rest.

    Parameters
    ----------
    system : a ``StateSpace`` (a circuit's model: the source stepped, every other off)
        or a proper ``TransferFunction``
    input, output : names of the model's (default: its only one)
    band : the settling band, a fraction of |y_f| (2 %)

    Returns
    -------
    StepMetrics

    Raises
    ------
    CircuitError
        For an improper H (its step response has impulses), a name the model
        lacks, or a response too stiff to resolve.

    Examples
    --------
    A second-order low-pass with zeta = 0.5, wn = 1: overshoot e^(-pi zeta / sqrt(1 - zeta^2)),
    peak time pi / (wn sqrt(1 - zeta^2)).

    >>> h = TransferFunction([], np.roots([1, 1, 1]), 1.0)
    >>> m = step_metrics(h)
    >>> round(m.overshoot, 9), round(float(np.exp(-np.pi / np.sqrt(3))), 9)
    (0.163033535, 0.163033535)
    >>> round(m.peak_time, 9), round(float(2 * np.pi / np.sqrt(3)), 9)
    (3.627598728, 3.627598728)
    """
    A, b, c, d, name_in, name_out, h = _realization(system, input, output)
    why = _why_no_final_value(h)
    if why is not None:
        final = None if "no final value" in why else 0.0
        return StepMetrics(name_in, name_out, final, note=why)
    response = _Response(A, b, c, d)
    y_f = response.final
    direction = 1.0 if y_f > 0 else -1.0
    size = abs(y_f)
    if A.size == 0:
        return StepMetrics(name_in, name_out, y_f, 0.0, 0.0, 0.0, y_f, 0.0, 0.0, "no dynamics: y = H for every t > 0")
    times = _grid(A, _horizon(response, size))
    pieces = _Pieces(response, times)
    along = lambda t: direction * response.value(t)  # noqa: E731 - y in the direction of y_f

    def first_reach(level: float) -> float:
        for k in range(len(pieces)):
            if direction * pieces.exact(k)[1] >= level:
                return 0.0 if k == 0 else pieces.crossing(lambda s: along(s) - level, k - 1)
        return float("inf")

    t10, t90 = first_reach(0.1 * size), first_reach(0.9 * size)
    k_peak = pieces.best(lambda y: direction * (y - y_f), _SLACK * size)
    peak_time, peak_value = pieces.exact(k_peak)
    overshoot = max(direction * (peak_value - y_f), 0.0) / size
    if overshoot == 0:
        peak_time = peak_value = None
    k_low = pieces.best(lambda y: -direction * y, _SLACK * size)
    undershoot = max(0.0, -direction * pieces.exact(k_low)[1]) / size
    settling = 0.0
    for k in reversed(np.flatnonzero(np.abs(pieces.values - y_f) > band * size - _SLACK * size)):
        if abs(pieces.exact(int(k))[1] - y_f) > band * size:
            settling = pieces.crossing(lambda s: abs(response.value(s) - y_f) - band * size, int(k))
            break
    return StepMetrics(
        name_in,
        name_out,
        y_f,
        rise_time=t90 - t10,
        overshoot=overshoot,
        peak_time=peak_time,
        peak_value=peak_value,
        settling_time=settling,
        undershoot=undershoot,
        note="" if peak_time is not None else "y approaches its final value without passing it: no peak",
    )
