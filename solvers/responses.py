"""Step and impulse responses, and the zero-input / zero-state split of a response.

As the course notes write it (seed 002, eq. 1.103), the response of
x' = A x + B u, y = C x + D u from x(0) = x0 is

    y(t) = C e^{At} x0  +  integral_0^t [C e^{A(t-s)} B + D delta(t-s)] u(s) ds,

the *zero-input* response (the initial state, inputs off) plus the
*zero-state* response (inputs on, from rest). The impulse response
G(t) = C e^{At} B + D delta(t) has a delta term when D != 0; here it is
returned as its coefficient D, next to the regular part C e^{At} B.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.sparse as sp

from netc.netlist.diagnostics import CircuitError

from .timegrid import output_grid
from .transient import shift_matrix, simulate
from .waveforms import SourceSignals

__all__ = ["step_response", "impulse_response", "decompose", "horizon"]


def _input_index(model, source: str | None) -> int:
    names = [name.lower() for name in model.inputs]
    if source is None:
        if len(names) != 1:
            listed = ", ".join(model.inputs) or "none"
            raise CircuitError.at(
                None, f"the model has {len(names)} inputs ({listed}): say which one", "give a source name"
            )
        return 0
    if source.lower() not in names:
        raise CircuitError.at(None, f"no source named {source!r} among the inputs ({', '.join(model.inputs)})")
    return names.index(source.lower())


def _state_space(model, what: str):
    if not hasattr(model, "states") or sp.issparse(model.A):
        raise CircuitError.at(
            None, f"the {what} needs a dense state-space model", "compile the circuit (netc.compile) first"
        )
    return model


def _nice(value: float) -> float:
    """The smallest of 1, 2, 5 times a power of ten that is >= value."""
    power = 10.0 ** math.floor(math.log10(value))
    return next(m * power for m in (1.0, 2.0, 5.0, 10.0) if m * power >= value * (1 - 1e-12))


def horizon(A: np.ndarray) -> tuple[float, float]:
    """A (tstep, tstop) [s] that shows a response settle: 7 of its slowest time constants, 500 steps.

    Without a decaying mode, ten periods of the slowest oscillation (or 1 s).
    """
    A = np.asarray(A, dtype=float)
    poles = np.linalg.eigvals(A) if A.size else np.empty(0)
    scale = np.abs(poles).max(initial=0.0)
    decaying = poles.real < -1e-9 * scale
    if poles.size and decaying.all():
        tstop = 7.0 / np.min(-poles.real)
    elif np.any(np.abs(poles) > 1e-9 * scale) and scale > 0:
        tstop = 20.0 * math.pi / np.min(np.abs(poles[np.abs(poles) > 1e-9 * scale]))
    else:
        tstop = 1.0
    tstop = _nice(tstop)
    return tstop / 500.0, tstop


def _grid(model, tstep, tstop) -> np.ndarray:
    if tstop is None or tstep is None:
        step, stop = horizon(model.dense()[0])
        tstop = stop if tstop is None else tstop
        tstep = tstop / 500.0 if tstep is None else tstep
    return output_grid(tstep, tstop)


def step_response(
    model, *, source: str | None = None, tstep: float | None = None, tstop: float | None = None
) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """The response to a unit step of one source from rest (every other source off).

    Parameters
    ----------
    model : compiler.StateSpace (dense)
    source : the input stepped (default: the only one)
    tstep, tstop : the output grid [s]; default from the model's slowest mode (:func:`horizon`)

    Returns
    -------
    time : ndarray [s]
    responses : dict
        Output -> ndarray; at t = 0 the value just after the step (D for the
        direct feed-through).

    Raises
    ------
    CircuitError
        For an unknown source, several inputs without ``source``, or a sparse model.

    Examples
    --------
    >>> import netc
    >>> ckt = netc.parse("rc\\nV1 1 0 1\\nR1 1 2 1k\\nC1 2 0 1u\\n")
    >>> t, y = step_response(netc.compile(ckt, outputs=["v(2)"]), tstep=1e-3, tstop=1e-3)
    >>> print(f"{y['v(2)'][-1]:.6f}")
    0.632121
    """
    model = _state_space(model, "step response")
    j = _input_index(model, source)
    grid = _grid(model, tstep, tstop)
    levels = np.zeros(model.shape[1])
    levels[j] = 1.0
    return grid, simulate(model, SourceSignals.constant(levels), np.zeros(model.shape[0]), grid)


def impulse_response(
    model, *, source: str | None = None, tstep: float | None = None, tstop: float | None = None
) -> tuple[np.ndarray, dict[str, np.ndarray], dict[str, float]]:
    """The response to a unit impulse of one source: its regular part and its delta coefficient.

    g(t) = C e^{At} b + d delta(t) for the input column b of B and d of D.

    Returns
    -------
    time : ndarray [s]
    regular : dict
        Output -> C e^{At} b over ``time`` (at t = 0 the limit from the right, C b).
    delta : dict
        Output -> d, the weight of delta(t) in the response (0 when D = 0).

    Raises
    ------
    CircuitError
        As :func:`step_response`.

    Examples
    --------
    A high-pass RC has g(t) = delta(t) - (1/RC) e^{-t/RC}:

    >>> import netc
    >>> ckt = netc.parse("rc high-pass\\nV1 1 0 1\\nC1 1 2 1u\\nR1 2 0 1k\\n")
    >>> t, g, delta = impulse_response(netc.compile(ckt, outputs=["v(2)"]), tstep=1e-3, tstop=1e-3)
    >>> print(f"{g['v(2)'][0]:.6g} {delta['v(2)']:.6g}")
    -1000 1
    """
    model = _state_space(model, "impulse response")
    j = _input_index(model, source)
    grid = _grid(model, tstep, tstop)
    A, B, C, D = model.dense()
    off = SourceSignals.constant(np.zeros(model.shape[1]))
    regular = simulate(model, off, B[:, j], grid)
    return grid, regular, {name: float(D[i, j]) for i, name in enumerate(model.outputs)}


def decompose(
    model, *, tstep: float, tstop: float, tstart: float = 0.0
) -> tuple[np.ndarray, dict[str, np.ndarray], dict[str, np.ndarray]]:
    """The zero-input and zero-state parts of the response from the model's initial state.

    The zero-input part starts from x0 (``IC=``, ``.ic``) with every source
    off; the zero-state part starts from rest with the sources as the
    netlist gives them (ngspice's waveform defaults under ``tstep, tstop``).
    Their sum is ``transient(model, ..., uic=True)``. With a voltage source
    across a capacitor loop the model's state is x~ = z - input_shift u: the
    zero-input part starts at x~ = x0 and the zero-state part at
    x~ = -input_shift u(0).

    Returns
    -------
    time : ndarray [s]
    zero_input, zero_state : dict
        Output -> ndarray over ``time``.

    Examples
    --------
    An RC charged to 1 V, driven by 2 V: 1 e^{-t/RC} + 2 (1 - e^{-t/RC}).

    >>> import netc
    >>> ckt = netc.parse("rc\\nV1 1 0 2\\nR1 1 2 1k\\nC1 2 0 1u IC=1\\n")
    >>> t, zi, zs = decompose(netc.compile(ckt, outputs=["v(2)"]), tstep=1e-3, tstop=1e-3)
    >>> print(f"{zi['v(2)'][-1]:.6f} {zs['v(2)'][-1]:.6f}")
    0.367879 1.264241
    """
    model = _state_space(model, "zero-input/zero-state decomposition")
    grid = output_grid(tstep, tstop, tstart)
    signals = SourceSignals.from_sources(model.sources, tstep=tstep, tstop=tstop)
    off = SourceSignals.constant(np.zeros(model.shape[1]))
    u0 = signals.values(np.zeros(1))[:, 0]
    zero_input = simulate(model, off, model.x0, grid)
    zero_state = simulate(model, signals, -(shift_matrix(model) @ u0), grid)
    return grid, zero_input, zero_state
