"""Transient analysis of a circuit with transmission lines, by the method of characteristics.

The equations are ``E x' = A x + B u(t) + sum_k into_k w_k(t - T_k)`` with
``w_k = waves_k x`` the waves each line's ports send (V + Z0 I,
``netc.compiler.mna.delays``). No step is longer than the shortest delay,
so the delayed waves a step needs were computed already: they are read from
the waves' history, interpolated linearly at t - T. The integrator is the
trapezoidal rule on the rows with a derivative and the implicit (backward)
equation on the algebraic rows, a line's among them — second order on
index-1 systems, and without the trapezoidal rule's ringing on algebraic
unknowns; under ``uic`` the first step is backward Euler, as ngspice's is. It lands on every output time, on every corner of the sources
(PULSE, PWL) and on every corner delayed by a sum of the lines' delays,
where a wave carries it to another port (ngspice's ``tra`` breaks there
too), so a line between resistors is integrated exactly.
"""

from __future__ import annotations

import bisect

import numpy as np
import scipy.sparse as sp
from scipy.linalg import lapack

from netc.netlist.diagnostics import CircuitError

from .dc import dc_solve
from .factor import sparse_lu
from .singular import singular_error, undetermined
from .timegrid import output_grid, stops
from .waveforms import SourceSignals

__all__ = ["delayed_transient"]

#: delayed corners followed, at most (a corner and its echoes across lines)
_MAX_CORNERS = 20_000
#: systems up to this size are stepped with dense matrices (a step then costs microseconds, not sparse overheads)
_DENSE = 300
#: the most steps a run takes (each a Python-level step: a million is about half a minute)
_MAX_STEPS = 1_000_000
#: steps shorter than this fraction of the largest step are merged into their neighbour
_MERGE = 1e-6


def delayed_transient(
    delayed,
    *,
    tstep: float,
    tstop: float,
    tstart: float = 0.0,
    tmax: float | None = None,
    uic: bool = False,
    node_ic=None,
    line_ic=None,
    unknown_ic=None,
) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """The time response of every output of ``delayed`` (``netc.compiler.mna.delays.Delayed``) on the ``tstep`` grid.

    Parameters
    ----------
    tstep, tstop, tstart, tmax, uic, node_ic : as for `netc.solvers.transient.transient`;
        the step is also never longer than the shortest delay
    line_ic : for ``uic``, each delay's initial port waves (V + Z0 I from the
        lines' ``IC=``), one array per delay in ``delayed.delays`` order;
        default zero. Without ``uic`` the waves before t = 0 are those of
        the DC operating point.
    unknown_ic : for ``uic``, unknown name -> its value at t = 0 (``v(n)`` of a
        grounded capacitor's ``IC=``, ``i(L1)`` of an inductor's), over ``node_ic``

    Returns
    -------
    time, responses : as `netc.solvers.transient.transient`

    Raises
    ------
    CircuitError
        For an impossible grid or a singular operating point or step matrix.
    """
    desc, delays = delayed.descriptor, delayed.delays
    grid = output_grid(tstep, tstop, tstart)
    shortest = min(d.td for d in delays)
    longest = min(tstep, (tstop - tstart) / 50) if tmax is None else float(tmax)
    if not longest > 0:
        raise CircuitError.at(None, f"the largest transient step must be positive, not {longest:g} s")
    longest = min(longest, shortest)
    if tstop / longest > _MAX_STEPS:
        raise CircuitError.at(None, f"a transmission line's delay of {shortest:g} s bounds the step, and "
                              f"{tstop:g} s would take {tstop / longest:.3g} steps",
                              "the step is never longer than the shortest delay: shorten the transient (tstop)")  # fmt: skip
    signals = SourceSignals.from_sources(desc.sources, tstep=tstep, tstop=tstop)
    times, reported = _times(grid, signals.corners(tstop), [d.td for d in delays], longest)
    u = signals.values(times) if signals.size else np.zeros((0, times.size))
    if uic:
        x = np.zeros(desc.size)
        for i, volts in _held(desc, node_ic).items():
            x[i] = volts
        index = {name.lower(): i for i, name in enumerate(desc.unknowns)}
        for name, value in (unknown_ic or {}).items():
            if name.lower() in index:
                x[index[name.lower()]] = value
        before = [np.zeros(d.waves.shape[0]) if line_ic is None else np.asarray(w) for d, w in
                  zip(delays, line_ic or [None] * len(delays))]  # fmt: skip
    else:
        x = dc_solve(delayed.at_dc(), u[:, 0], held=_held(desc, node_ic))
        before = [d.waves @ x for d in delays]
    return grid, _integrate(desc, delays, x, before, times, u, reported, implicit_start=uic)


def _held(desc, node_ic) -> dict[int, float]:
    """Unknown index -> voltage for the nodes of ``node_ic``."""
    index = {name.lower(): i for i, name in enumerate(desc.unknowns)}
    return {index[f"v({n})".lower()]: float(v) for n, v in (node_ic or {}).items() if f"v({n})".lower() in index}


def _times(grid, corners, tds, longest) -> tuple[np.ndarray, np.ndarray]:
    """Every time the integration lands on, and the index of each output time among them."""
    tstop = grid[-1]
    echoes = set(np.round(np.concatenate([[0.0], corners]) / tstop, 15).tolist())
    frontier = sorted(echoes)
    while frontier and len(echoes) < _MAX_CORNERS:
        nxt = []
        for c in frontier:
            for td in tds:
                t = round(c + td / tstop, 15)
                if t < 1.0 and t not in echoes:
                    echoes.add(t)
                    nxt.append(t)
        frontier = nxt
    fill = np.arange(0.0, tstop, longest)
    times, _ = stops(grid, np.concatenate([np.array(sorted(echoes)) * tstop, fill]))
    gaps = np.diff(times)
    keep = np.concatenate([[True], gaps > _MERGE * longest])
    on_grid = np.zeros(times.size, dtype=bool)
    on_grid[np.searchsorted(times, grid)] = True
    times = times[keep | on_grid]
    # a step longer than the longest allowed (a merge next to a grid point) is split
    pieces = [times[:1]]
    for a, b in zip(times[:-1], times[1:]):
        count = int(np.ceil((b - a) / longest * (1 - 1e-12)))
        pieces.append(a + (b - a) * np.arange(1, count + 1) / count if count > 1 else np.array([b]))
    times = np.concatenate(pieces)
    return times, np.searchsorted(times, grid)


class _History:
    """The waves of one delay's ports at every time reached, interpolated linearly; constant before t = 0."""

    def __init__(self, td: float, before: np.ndarray):
        self.td = td
        self.times = [0.0]
        self.values = [np.asarray(before, dtype=float)]

    def add(self, t: float, w: np.ndarray) -> None:
        if t == self.times[-1]:
            self.values[-1] = w
        else:
            self.times.append(t)
            self.values.append(w)

    def at(self, t: float) -> np.ndarray:
        t = t - self.td
        if t <= 0.0:
            return self.values[0]
        k = bisect.bisect_right(self.times, t)
        if k >= len(self.times):
            return self.values[-1]
        t0, t1 = self.times[k - 1], self.times[k]
        r = (t - t0) / (t1 - t0)
        return (1 - r) * self.values[k - 1] + r * self.values[k]


def _integrate(desc, delays, x, before, times, u, reported, *, implicit_start: bool) -> dict[str, np.ndarray]:
    """The outputs on the reported times, stepping from ``x`` at t = 0.

    With ``implicit_start`` (``uic``: the currents at t = 0 are not the
    circuit's own) the first step is backward Euler on every row, as
    ngspice's first step is: the trapezoid would average them in.
    """
    E, A = sp.csr_array(desc.E), sp.csr_array(desc.A)
    dynamic = np.diff(E.indptr) > 0  # rows with a derivative: trapezoidal; the others implicit
    theta = np.where(dynamic, 0.5, 1.0)
    dense = desc.size <= _DENSE
    matrix = (lambda m: sp.csr_array(m).toarray()) if dense else sp.csr_array  # noqa: E731
    step_matrix = E.toarray() if dense else E
    ThetaA, RestA = matrix(sp.diags_array(theta) @ A), matrix(sp.diags_array(1.0 - theta) @ A)
    Em = matrix(E)
    forced = (matrix(desc.B) @ u) if u.shape[0] else np.zeros((desc.size, times.size))  # B u at every time
    into, waves = [matrix(d.into) for d in delays], [matrix(d.waves) for d in delays]
    histories = [_History(d.td, w) for d, w in zip(delays, before)]
    C, F = matrix(desc.C), matrix(desc.F)
    Y, Fx = np.empty((C.shape[0], times.size)), np.empty((F.shape[0], times.size))

    def forcing(k: int) -> np.ndarray:
        b = forced[:, k]
        for P, h in zip(into, histories):
            b = b + P @ h.at(times[k])
        return b

    b0 = forcing(0)
    Y[:, 0], Fx[:, 0] = C @ x, F @ x
    factors: dict[float, object] = {}
    for k in range(1, times.size):
        step = times[k] - times[k - 1]
        b1 = forcing(k)
        if k == 1 and implicit_start:
            x = _factor(step_matrix / step - matrix(A), desc.unknowns)(Em @ x / step + b1)
        else:
            key = float(f"{step:.10g}")  # steps equal to 1e-10 share their factors
            solve = factors.get(key)
            if solve is None:
                solve = factors[key] = _factor(step_matrix / step - ThetaA, desc.unknowns)
                if len(factors) > 64:
                    factors.pop(next(iter(factors)))
            x = solve(Em @ x / step + theta * b1 + RestA @ x + (1.0 - theta) * b0)
        for W, h in zip(waves, histories):
            h.add(times[k], W @ x)
        b0 = b1
        Y[:, k], Fx[:, k] = C @ x, F @ x
    if np.any(Fx):
        Y += np.gradient(Fx, times, axis=1)
    if u.shape[0]:
        Y += sp.csr_array(desc.D) @ u
    return {name: Y[i, reported].copy() for i, name in enumerate(desc.outputs)}


def _factor(M, unknowns):
    """A solver of M x = b: LAPACK's LU for a dense M, SuperLU's for a sparse one."""
    if isinstance(M, np.ndarray):
        lu, pivots, info = lapack.dgetrf(M)
        if info != 0:
            raise singular_error(unknowns, undetermined(sp.csr_array(M)))
        return lambda b: lapack.dgetrs(lu, pivots, b)[0]
    try:
        return sparse_lu(sp.csc_array(M)).solve
    except RuntimeError:
        raise singular_error(unknowns, undetermined(sp.csr_array(M))) from None
