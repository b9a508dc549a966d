"""The public functions of ``import netc``: each is one call into netlist, compiler or solvers."""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Sequence
from os import PathLike

from netc.netlist.circuit import AcSweep, Circuit, Transient
from netc.netlist.diagnostics import CircuitError, NetcError, Span
from netc.netlist.limits import Limits

__all__ = [
    "load",
    "parse",
    "compile",
    "descriptor",
    "transfer_functions",
    "impedance",
    "operating_point",
    "ac",
    "transient",
]


def located(function):
    """Report every error about a circuit as a whole at the netlist's first line.

    Most errors point at the card they are about; the ones about the whole
    circuit (no unique solution, an output that needs an input derivative)
    get ``FILE:1:1``, so that every diagnostic carries a position.
    """

    @functools.wraps(function)
    def wrapper(circuit, *args, **kwargs):
        try:
            return function(circuit, *args, **kwargs)
        except NetcError as exc:
            if all(d.span is not None for d in exc.diagnostics) or not isinstance(circuit, Circuit):
                raise
            where = Span(circuit.file, 1, 1)
            diagnostics = [d if d.span is not None else dataclasses.replace(d, span=where) for d in exc.diagnostics]
            raise type(exc)(*diagnostics) from None

    return wrapper


def load(path: str | PathLike, *, limits: Limits = Limits(), sandbox: str | PathLike | None = None) -> Circuit:
    """Read and flatten the netlist at ``path``.

    Parameters
    ----------
    path : the netlist file; ``.include`` paths are relative to it
    limits : resource limits (see ``netc.Limits``)
    sandbox : when given, ``.include``/``.lib`` may read only files inside this folder

    Raises
    ------
    NetlistError
        With positioned diagnostics when the netlist is malformed or unsupported.
    """
    from netc.netlist.frontend import load as _load

    return _load(path, limits=limits, sandbox=sandbox)


def parse(
    text: str, filename: str = "<string>", *, limits: Limits = Limits(), sandbox: str | PathLike | None = None
) -> Circuit:
    """Read and flatten netlist ``text``; ``filename`` names it in diagnostics."""
    from netc.netlist.frontend import parse as _parse

    return _parse(text, filename=filename, limits=limits, sandbox=sandbox)


@located
def descriptor(circuit: Circuit, outputs: Sequence[str] | None = None):
    """The sparse MNA descriptor (E, A, B, C, F, D) of ``circuit``; see ``compiler.Descriptor``."""
    from netc.compiler import build_descriptor

    return build_descriptor(circuit, outputs=outputs)


@located
def compile(circuit: Circuit, outputs: Sequence[str] | None = None):
    """The state-space model of ``circuit`` (``compiler.StateSpace``).

    ``outputs`` are signals (``v(n)``, ``v(a,b)``, ``i(X)``); by default the
    netlist's ``.print``/``.probe``/``.save`` signals, else every node voltage.
    """
    from netc.compiler import compile_model

    return compile_model(circuit, outputs=outputs)


@located
def transfer_functions(circuit: Circuit, inputs: Sequence[str] | None = None, outputs: Sequence[str] | None = None):
    """One ``TransferFunction`` per (input, output) pair, inputs outermost."""
    from netc.compiler import transfer_functions as _transfer_functions

    return _transfer_functions(circuit, inputs=inputs, outputs=outputs)


@located
def impedance(circuit: Circuit, node: str, node2: str = "0"):
    """The driving-point impedance Z(s) between ``node`` and ``node2`` with every source zeroed."""
    from netc.compiler import impedance as _impedance

    return _impedance(circuit, node, node2)


@located
def operating_point(circuit: Circuit) -> dict[str, float]:
    """Every node voltage and branch current at the DC operating point, by signal name.

    A circuit with devices or behavioural sources is solved by Newton's
    method as ngspice solves it (`netc.solvers.newton`); its mapping adds the
    internal nodes (``v(Q1#b)``) and ngspice's device vectors (``@q1[ic]``),
    and carries a report per device (``.devices``) and the warnings about
    its models (``.diagnostics``).
    """
    from netc.compiler.nonlinear import build_system, is_nonlinear
    from netc.solvers import operating_point as _operating_point

    if is_nonlinear(circuit):
        return _operating_point(build_system(circuit))
    from netc.compiler import all_signals, build_descriptor

    return _operating_point(build_descriptor(circuit, outputs=all_signals(circuit)))


@located
def ac(circuit: Circuit, freqs=None, outputs: Sequence[str] | None = None):
    """Complex responses by signal at ``freqs`` [Hz] (default: the netlist's ``.ac`` sweep).

    Returns ``(freqs, {signal: complex ndarray})``.
    """
    from netc.compiler import build_descriptor
    from netc.netlist.resistors import for_ac
    from netc.solvers import ac as _ac
    from netc.solvers import sweep_frequencies

    if freqs is None:
        sweep = circuit.analysis(AcSweep)
        if sweep is None:
            raise CircuitError.at(
                None, "the netlist has no .ac line", 'give the frequencies, e.g. --sweep "dec 20 1 1e6"'
            )
        freqs = sweep_frequencies(sweep.variation, sweep.points, sweep.fstart, sweep.fstop)
    return _ac(build_descriptor(for_ac(circuit), outputs=outputs), freqs)  # resistors at their ac= values


@located
def transient(
    circuit: Circuit,
    *,
    tstep: float | None = None,
    tstop: float | None = None,
    tstart: float | None = None,
    tmax: float | None = None,
    uic: bool | None = None,
    outputs: Sequence[str] | None = None,
):
    """Time responses on the ``tstep`` grid (default: the netlist's ``.tran`` line).

    Returns ``(time, {signal: ndarray})``.
    """
    from netc.solvers import transient as _transient

    card = circuit.analysis(Transient)
    if card is None and (tstep is None or tstop is None):
        raise CircuitError.at(None, "the netlist has no .tran line", "give --tstep and --tstop")
    tstep = tstep if tstep is not None else card.tstep
    tstop = tstop if tstop is not None else card.tstop
    tstart = tstart if tstart is not None else (card.tstart if card else 0.0)
    tmax = tmax if tmax is not None else (card.tmax if card else None)
    uic = uic if uic is not None else (card.uic if card else False)
    model = _transient_model(circuit, outputs)
    return _transient(model, tstep=tstep, tstop=tstop, tstart=tstart, tmax=tmax, uic=uic)


def _transient_model(circuit: Circuit, outputs):
    """A state-space model for circuits small enough for matrix exponentials, else the descriptor."""
    from netc.compiler import build_descriptor, compile_model, is_small

    if is_small(circuit):
        return compile_model(circuit, outputs=outputs)
    return build_descriptor(circuit, outputs=outputs)


# -- responses and discretization (solvers) -----------------------------------------

__all__ += ["step_response", "impulse_response", "decompose", "discretize", "discretize_transfer"]


def _response_grid(circuit: Circuit, tstep: float | None, tstop: float | None) -> tuple[float | None, float | None]:
    """``tstep``/``tstop`` as given, else the netlist's ``.tran`` line, else None (the model's own horizon)."""
    card = circuit.analysis(Transient)
    if card is not None:
        tstep = card.tstep if tstep is None else tstep
        tstop = card.tstop if tstop is None else tstop
    return tstep, tstop


@located
def step_response(
    circuit: Circuit,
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

    tstep, tstop = _response_grid(circuit, tstep, tstop)
    return _step_response(compile_model(circuit, outputs=outputs), source=source, tstep=tstep, tstop=tstop)


@located
def impulse_response(
    circuit: Circuit,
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

    tstep, tstop = _response_grid(circuit, tstep, tstop)
    return _impulse_response(compile_model(circuit, outputs=outputs), source=source, tstep=tstep, tstop=tstop)


@located
def decompose(
    circuit: Circuit,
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

    card = circuit.analysis(Transient)
    if card is None and (tstep is None or tstop is None):
        raise CircuitError.at(None, "the netlist has no .tran line", "give tstep and tstop")
    tstep = tstep if tstep is not None else card.tstep
    tstop = tstop if tstop is not None else card.tstop
    tstart = tstart if tstart is not None else (card.tstart if card else 0.0)
    return _decompose(compile_model(circuit, outputs=outputs), tstep=tstep, tstop=tstop, tstart=tstart)


@located
def discretize(
    circuit: Circuit, ts: float, method: str, *, outputs: Sequence[str] | None = None, prewarp: float | None = None
):
    """The discrete-time model (``netc.compiler.lti.discretize.DiscreteStateSpace``) of the compiled circuit, sample time ``ts`` [s]."""
    from netc.compiler import compile_model
    from netc.compiler.lti.discretize import discretize as _discretize

    return _discretize(compile_model(circuit, outputs=outputs), ts, method, prewarp=prewarp)


def discretize_transfer(
    circuit: Circuit,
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
        circuit, inputs=None if input is None else [input], outputs=None if output is None else [output]
    )
    if len(functions) != 1:
        pairs = ", ".join(f"{h.input} -> {h.output}" for h in functions)
        raise CircuitError.at(
            None, f"{len(functions)} transfer functions ({pairs}): choose one", "give --input and --output"
        )
    h = functions[0]
    numd, dend = discretize_tf(h.num, h.den, ts, method, prewarp=prewarp)
    return h, numd, dend
