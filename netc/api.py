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
    "compilation",
    "compile",
    "descriptor",
    "transfer_functions",
    "impedance",
    "admittance",
    "transfer_impedance",
    "operating_point",
    "ac",
    "transient",
]


def _circuit_of(subject) -> Circuit | None:
    """The circuit of a circuit, a held compilation or a circuit's model; None for anything else."""
    if isinstance(subject, Circuit):
        return subject
    from netc.compiler import CircuitModel, Compilation

    return subject.circuit if isinstance(subject, (Compilation, CircuitModel)) else None


def located(function):
    """Report every error about a circuit as a whole at the netlist's first line.

    Most errors point at the card they are about; the ones about the whole
    circuit (no unique solution, an output that needs an input derivative)
    get ``FILE:1:1``, so that every diagnostic carries a position. The first
    argument is a circuit, its compilation or its model (anything else, such
    as a transfer function, has no netlist: its errors stay as they are).
    """

    @functools.wraps(function)
    def wrapper(subject, *args, **kwargs):
        try:
            return function(subject, *args, **kwargs)
        except NetcError as exc:
            circuit = None if all(d.span is not None for d in exc.diagnostics) else _circuit_of(subject)
            if circuit is None:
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


def compilation(circuit: Circuit, outputs: Sequence[str] | None = None):
    """The compilation of ``circuit`` for ``outputs``, to hold and pass to the other functions instead of the circuit.

    ``compile``, ``transfer_functions``, ``ode`` and the rest accept it
    wherever they accept a circuit, and all start from its one reduction,
    computed on first use (see ``netc.compiler.Compilation``).

    Examples
    --------
    >>> import netc
    >>> held = netc.compilation(netc.load("samples/course_series_rlc_ic_vc.cir"))
    >>> model = netc.compile(held)
    >>> (h,) = netc.transfer_functions(held)
    >>> model.compilation is held, model.states, h.poles.real.tolist()
    (True, ('v_C1', 'i_L1'), [-2.0, -1.0])
    """
    from netc.compiler import Compilation

    return Compilation(circuit, outputs)


@located
def descriptor(subject, outputs: Sequence[str] | None = None):
    """The sparse MNA descriptor (E, A, B, C, F, D) of a circuit; see ``compiler.Descriptor``."""
    from netc.compiler import build_descriptor

    return build_descriptor(_circuit_of(subject), outputs=outputs)


@located
def compile(subject, outputs: Sequence[str] | None = None):
    """The state-space model of a circuit (``compiler.CircuitModel``, a ``StateSpace``).

    ``subject`` is a circuit or its ``compilation`` (reused when it answers
    ``outputs``). ``outputs`` are signals (``v(n)``, ``v(a,b)``, ``i(X)``); by
    default the netlist's ``.print``/``.probe``/``.save`` signals, else every
    node voltage (a compilation's own).
    """
    from netc.compiler import compile_model

    return compile_model(subject, outputs=outputs)


@located
def transfer_functions(subject, inputs: Sequence[str] | None = None, outputs: Sequence[str] | None = None):
    """One ``TransferFunction`` per (input, output) pair, inputs outermost (a ``TransferFunctions`` list).

    ``subject`` is a circuit, its compilation, or a state-space model
    (``netc.compiler.functions.transfer_functions``).
    """
    from netc.compiler import transfer_functions as _transfer_functions

    return _transfer_functions(subject, inputs=inputs, outputs=outputs)


@located
def impedance(subject, node: str, node2: str = "0"):
    """The driving-point impedance Z(s) between ``node`` and ``node2`` with every source zeroed.

    Voltage sources are shorted and current sources opened; a test current
    enters at ``node`` and leaves at ``node2``.

    Examples
    --------
    R = 2 in parallel with L = 1 H: Z = 2 s/(s + 2).

    >>> import netc
    >>> z = netc.impedance(netc.parse("rl\\nR1 1 0 2\\nL1 1 0 1\\n"), "1")
    >>> z.num.round(12).tolist(), z.den.round(12).tolist(), z.symbol
    ([2.0, 0.0], [1.0, 2.0], 'Z')
    """
    from netc.compiler import impedance as _impedance

    return _impedance(subject, node, node2)


@located
def admittance(subject, node: str, node2: str = "0"):
    """The driving-point admittance Y(s) = 1/Z(s) between ``node`` and ``node2``, every source zeroed.

    Raises
    ------
    CircuitError
        When the impedance is zero (the nodes are shorted): no admittance.

    Examples
    --------
    R = 2 in parallel with L = 1 H: Y = 1/2 + 1/s = (s + 2)/(2 s).

    >>> import netc
    >>> y = netc.admittance(netc.parse("rl\\nR1 1 0 2\\nL1 1 0 1\\n"), "1")
    >>> y.num.round(12).tolist(), y.den.round(12).tolist(), y.symbol
    ([0.5, 1.0], [1.0, 0.0], 'Y')
    """
    from netc.compiler import admittance as _admittance

    return _admittance(subject, node, node2)


@located
def transfer_impedance(subject, port_in: tuple[str, str], port_out: tuple[str, str]):
    """The transfer impedance V(port_out)/I(port_in), every independent source zeroed.

    A test current enters the circuit at ``port_in[0]`` and leaves it at
    ``port_in[1]``; the voltage is v(port_out[0]) - v(port_out[1]).

    Examples
    --------
    A divider R1 = 1 from node 1 to 2, R2 = 3 from 2 to ground, C = 1 F at node 2:
    a current into node 1 flows through R1 into R2 || C, so V(2)/I(1) = 3/(3 s + 1).

    >>> import netc
    >>> ckt = netc.parse("divider\\nR1 1 2 1\\nR2 2 0 3\\nC1 2 0 1\\n")
    >>> z = netc.transfer_impedance(ckt, ("1", "0"), ("2", "0"))
    >>> z.num.round(12).tolist(), z.den.round(12).tolist(), z.input, z.output
    ([1.0], [1.0, 0.333333333333], 'I(1,0)', 'V(2,0)')
    """
    from netc.compiler import transfer_impedance as _transfer_impedance

    return _transfer_impedance(subject, tuple(port_in), tuple(port_out))


@located
def operating_point(subject) -> dict[str, float]:
    """Every node voltage and branch current at the DC operating point, by signal name."""
    from netc.compiler import all_signals, build_descriptor
    from netc.solvers import operating_point as _operating_point

    circuit = _circuit_of(subject)
    return _operating_point(build_descriptor(circuit, outputs=all_signals(circuit)))


@located
def ac(
    subject,
    freqs=None,
    outputs: Sequence[str] | None = None,
    *,
    sweep: tuple[str, int, float, float] | None = None,
):
    """Complex responses by signal at ``freqs`` [Hz] (default: the netlist's ``.ac`` sweep).

    ``sweep`` = (``"dec"``, ``"oct"`` or ``"lin"``, points, fstart, fstop)
    gives the frequencies as a ``.ac`` line would instead.

    Returns ``(freqs, {signal: complex ndarray})``.
    """
    import numpy as np

    from netc.compiler import build_descriptor
    from netc.netlist.resistors import for_ac
    from netc.solvers import ac as _ac
    from netc.solvers import sweep_frequencies

    circuit = _circuit_of(subject)
    if freqs is not None and sweep is not None:
        raise ValueError("give the frequencies or a sweep, not both")
    if freqs is None:
        card = circuit.analysis(AcSweep)
        if sweep is None and card is None:
            raise CircuitError.at(
                None, "the netlist has no .ac line", 'give the frequencies, e.g. --sweep "dec 20 1 1e6"'
            )
        freqs = sweep_frequencies(*(sweep or (card.variation, card.points, card.fstart, card.fstop)))
    from netc.vector_forms import with_forms

    def solve(signals):
        return _ac(build_descriptor(for_ac(circuit), outputs=signals), freqs)  # resistors at their ac= values

    formed = with_forms(circuit, outputs, lambda signals: solve(signals)[1])
    if formed is None:
        return solve(outputs)
    return np.atleast_1d(np.asarray(freqs, dtype=float)).ravel(), formed  # vector forms (netc.vector_forms)


@located
def transient(
    subject,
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

    card = _circuit_of(subject).analysis(Transient)
    if card is None and (tstep is None or tstop is None):
        raise CircuitError.at(None, "the netlist has no .tran line", "give --tstep and --tstop")
    tstep = tstep if tstep is not None else card.tstep
    tstop = tstop if tstop is not None else card.tstop
    tstart = tstart if tstart is not None else (card.tstart if card else 0.0)
    tmax = tmax if tmax is not None else (card.tmax if card else None)
    uic = uic if uic is not None else (card.uic if card else False)
    from netc.vector_forms import with_forms

    runs = []

    def run(signals):
        runs.append(_transient(_transient_model(subject, signals), tstep=tstep, tstop=tstop, tstart=tstart,
                               tmax=tmax, uic=uic))  # fmt: skip
        return runs[-1][1]

    formed = with_forms(_circuit_of(subject), outputs, run)
    if formed is None:
        run(outputs)
        return runs[-1]
    return (runs[-1][0], formed, *runs[-1][2:])  # vector forms of the responses (netc.vector_forms)


def _transient_model(subject, outputs):
    """A state-space model for circuits small enough for matrix exponentials, else the descriptor."""
    from netc.compiler import build_descriptor, compile_model, is_small

    circuit = _circuit_of(subject)
    if is_small(circuit):
        return compile_model(subject, outputs=outputs)
    return build_descriptor(circuit, outputs=outputs)


# -- responses and discretization (solvers) -----------------------------------------

__all__ += ["step_response", "impulse_response", "decompose", "discretize", "discretize_transfer"]


def _response_grid(subject, tstep: float | None, tstop: float | None) -> tuple[float | None, float | None]:
    """``tstep``/``tstop`` as given, else the netlist's ``.tran`` line, else None (the model's own horizon)."""
    card = _circuit_of(subject).analysis(Transient)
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
    return _step_response(compile_model(subject, outputs=outputs), source=source, tstep=tstep, tstop=tstop)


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
    return _impulse_response(compile_model(subject, outputs=outputs), source=source, tstep=tstep, tstop=tstop)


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

    card = _circuit_of(subject).analysis(Transient)
    if card is None and (tstep is None or tstop is None):
        raise CircuitError.at(None, "the netlist has no .tran line", "give tstep and tstop")
    tstep = tstep if tstep is not None else card.tstep
    tstop = tstop if tstop is not None else card.tstop
    tstart = tstart if tstart is not None else (card.tstart if card else 0.0)
    return _decompose(compile_model(subject, outputs=outputs), tstep=tstep, tstop=tstop, tstart=tstart)


@located
def discretize(subject, ts: float, method: str, *, outputs: Sequence[str] | None = None, prewarp: float | None = None):
    """The discrete-time model (``netc.compiler.lti.discretize.DiscreteStateSpace``) of a circuit, sample time ``ts`` [s]."""
    from netc.compiler import compile_model
    from netc.compiler.lti.discretize import discretize as _discretize

    return _discretize(compile_model(subject, outputs=outputs), ts, method, prewarp=prewarp)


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
