"""Responses and discretization of ``import netc``: step, impulse, zero-input/zero-state, discrete-time models.

Each function is one call into ``netc.solvers`` or ``netc.compiler.lti``
on the circuit's compiled model (whose warnings are issued as
``NetcWarning``).
"""

from __future__ import annotations

from collections.abc import Sequence

from netc.netlist.circuit import Transient
from netc.netlist.diagnostics import CircuitError

from .api import transfer_functions
from .located import circuit_of, in_time, issued, located

__all__ = ["step_response", "impulse_response", "decompose", "discretize", "discretize_transfer"]


def _response_grid(subject, tstep: float | None, tstop: float | None) -> tuple[float | None, float | None]:
    """``tstep``/``tstop`` as given, else the netlist's ``.tran`` line, else None (the model's own horizon)."""
    card = circuit_of(subject).analysis(Transient)
    if card is not None:
        tstep = card.tstep if tstep is None else tstep
        tstop = card.tstop if tstop is None else tstop
    return tstep, tstop


@located
def step_response(
    subject,
    source: str | None = None,
    *,
    tstep: float | None = None,
    tstop: float | None = None,
    outputs: Sequence[str] | None = None,
):
    """The response to a unit step of ``source`` from rest, every other source off.

    The grid is ``tstep``/``tstop``, else the ``.tran`` line, else 7 of the
    slowest time constants. Returns ``(time, {signal: ndarray})``.
    """
    from netc.compiler import compile_model
    from netc.solvers import step_response as _step_response

    tstep, tstop = _response_grid(subject, tstep, tstop)
    subject, outputs = in_time(subject, outputs)
    return _step_response(issued(compile_model(subject, outputs=outputs)), source=source, tstep=tstep, tstop=tstop)


@located
def impulse_response(
    subject,
    source: str | None = None,
    *,
    tstep: float | None = None,
    tstop: float | None = None,
    outputs: Sequence[str] | None = None,
):
    """The response to a unit impulse of ``source``: ``(time, {signal: regular part}, {signal: delta weight})``.

    The delta term D delta(t) is returned as its weight D, not as a spike.
    """
    from netc.compiler import compile_model
    from netc.solvers import impulse_response as _impulse_response

    tstep, tstop = _response_grid(subject, tstep, tstop)
    subject, outputs = in_time(subject, outputs)
    return _impulse_response(issued(compile_model(subject, outputs=outputs)), source=source, tstep=tstep, tstop=tstop)


@located
def decompose(
    subject,
    *,
    tstep: float | None = None,
    tstop: float | None = None,
    tstart: float | None = None,
    outputs: Sequence[str] | None = None,
):
    """The zero-input and zero-state parts of the response from ``IC=``/``.ic``.

    Returns ``(time, zero_input, zero_state)``, each part ``{signal: ndarray}``;
    their sum is the ``uic`` transient.
    """
    from netc.compiler import compile_model
    from netc.solvers import decompose as _decompose

    card = circuit_of(subject).analysis(Transient)
    if card is None and (tstep is None or tstop is None):
        raise CircuitError.at(None, "the netlist has no .tran line", "give tstep and tstop")
    tstep = tstep if tstep is not None else card.tstep
    tstop = tstop if tstop is not None else card.tstop
    tstart = tstart if tstart is not None else (card.tstart if card else 0.0)
    subject, outputs = in_time(subject, outputs)
    return _decompose(issued(compile_model(subject, outputs=outputs)), tstep=tstep, tstop=tstop, tstart=tstart)


@located
def discretize(subject, ts: float, method: str, *, outputs: Sequence[str] | None = None, prewarp: float | None = None):
    """The discrete-time model (``netc.compiler.lti.discretize.DiscreteStateSpace``) of a circuit, sample time ``ts`` [s]."""
    from netc.compiler import compile_model
    from netc.compiler.lti.discretize import discretize as _discretize

    return _discretize(issued(compile_model(subject, outputs=outputs)), ts, method, prewarp=prewarp)


@located
def discretize_transfer(
    subject,
    ts: float,
    method: str,
    *,
    input: str | None = None,
    output: str | None = None,
    prewarp: float | None = None,
):
    """``(transfer_function, numd, dend)``: one input-output transfer function H(s) and its discrete H(z).

    ``input``/``output`` default to the only source and the only output.
    """
    from netc.compiler.lti.discrete_tf import discretize_tf

    functions = transfer_functions(
        subject, inputs=None if input is None else [input], outputs=None if output is None else [output]
    )
    if len(functions) != 1:
        pairs = ", ".join(f"{h.input} -> {h.output}" for h in functions)
        raise CircuitError.at(
            None, f"{len(functions)} transfer functions ({pairs}): choose one", "give --input and --output"
        )
    h = functions[0]
    numd, dend = discretize_tf(h.num, h.den, ts, method, prewarp=prewarp)
    return h, numd, dend
