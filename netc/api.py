"""The public functions of ``import netc``: each is one call into netlist, compiler or solvers."""

from __future__ import annotations

from collections.abc import Sequence
from os import PathLike

from netc.netlist.circuit import AcSweep, Circuit
from netc.netlist.diagnostics import CircuitError, error, warning
from netc.netlist.limits import Limits

from .located import circuit_of, issued, located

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
    "read_sweep",
]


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

    return issued(_load(path, limits=limits, sandbox=sandbox))


def parse(
    text: str, filename: str = "<string>", *, limits: Limits = Limits(), sandbox: str | PathLike | None = None
) -> Circuit:
    """Read and flatten netlist ``text``; ``filename`` names it in diagnostics (its warnings issued as ``NetcWarning``)."""
    from netc.netlist.frontend import parse as _parse

    return issued(_parse(text, filename=filename, limits=limits, sandbox=sandbox))


def compilation(circuit: Circuit, outputs: Sequence[str] | None = None, *, at: str = "op"):
    """The compilation of ``circuit`` for ``outputs``, to hold and pass to the other functions instead of the circuit.

    ``compile``, ``transfer_functions``, ``ode`` and the rest accept it
    wherever they accept a circuit, and all start from its one reduction,
    computed on first use (see ``netc.compiler.Compilation``). A circuit
    with devices or behavioural sources is compiled as its small-signal
    circuit (`netc.linearize`) at the DC operating point, or with
    ``at="ic"`` at the ``.ic``/``IC=`` state (for ``compile``: the affine
    term and the Teixeira-Zak model).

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

    if circuit.nonlinear:
        from .linearize_api import linearize

        held = linearize(circuit, at=at)
        return Compilation(held.circuit, outputs, linearization=held)
    return Compilation(circuit, outputs)


@located
def descriptor(subject, outputs: Sequence[str] | None = None):
    """The sparse MNA descriptor (E, A, B, C, F, D) of a circuit; see ``compiler.Descriptor``."""
    from netc.compiler import build_descriptor

    return build_descriptor(circuit_of(subject), outputs=outputs)


@located
def compile(
    subject, outputs: Sequence[str] | None = None, *, inputs: Sequence[str] | None = None, pade: int | None = None
):
    """The state-space model of a circuit (``compiler.CircuitModel``, a ``StateSpace``).

    ``subject`` is a circuit or its ``compilation`` (reused when it answers
    ``outputs``). ``outputs`` are signals (``v(n)``, ``v(a,b)``, ``i(X)``); by
    default the netlist's ``.print``/``.probe``/``.save`` signals, else every
    node voltage (a compilation's own). ``inputs`` keeps only those sources as
    inputs, in the order given: every other independent source is zeroed (a
    voltage source shorted, a current source opened), as SPICE's small-signal
    analyses take them; the states are unchanged. ``pade=N`` replaces each
    transmission line's delay by its Pade [N/N] approximant, as states
    ``v_T1.d1.1`` ... (`netc.netlist.pade`); without it a line is refused.
    Warnings are issued as ``NetcWarning``.

    Examples
    --------
    Two sources into one RC node; with V1 alone, V2 is a short to ground.

    >>> import netc
    >>> ckt = netc.parse("two\\nV1 1 0 1\\nV2 3 0 1\\nR1 1 2 1k\\nR2 3 2 1k\\nC1 2 0 1u\\n.print tran v(2)\\n")
    >>> model = netc.compile(ckt, inputs=["V1"])
    >>> model.inputs, model.B.round(9).tolist(), model.A.round(9).tolist()
    (('V1',), [[1000.0]], [[-2000.0]])
    """
    from netc.compiler import compile_model

    model = compile_model(with_pade(subject, pade), outputs=outputs)
    if inputs is not None:
        kept = [model.inputs[model.pick("input", name)] for name in inputs]
        zeroed = [name for name in model.inputs if name not in kept]
        model = model.select(inputs=kept)
        if zeroed:
            model.notes = model.notes + (
                f"inputs chosen: {', '.join(kept)}; the other sources ({', '.join(zeroed)}) are zeroed "
                "(a voltage source shorted, a current source opened)",
            )
    return issued(model)


@located
def transfer_functions(
    subject, inputs: Sequence[str] | None = None, outputs: Sequence[str] | None = None, *, pade: int | None = None
):
    """One ``TransferFunction`` per (input, output) pair, inputs outermost (a ``TransferFunctions`` list).

    ``subject`` is a circuit, its compilation, or a state-space model
    (``netc.compiler.functions.transfer_functions``); ``pade`` as for `compile`.
    Without ``pade``, a circuit with transmission lines whose functions are
    rational functions times a pure delay gets them as
    ``DelayedTransferFunction`` (``.delay`` [s]: H(s) = G(s) e^{-s delay},
    `netc.compiler.delayed_transfer`); where a delay does not factor out it
    is refused, offering ``pade``.
    """
    from netc.compiler import transfer_functions as _transfer_functions
    from netc.compiler.mna.delays import has_lines

    circuit = circuit_of(subject)
    if pade is None and circuit is not None and has_lines(circuit):  # G(s) e^(-s T), when the delay factors out
        from netc.compiler.delayed_transfer import delayed_transfer_functions

        return issued(delayed_transfer_functions(circuit, inputs=inputs, outputs=outputs))
    return issued(_transfer_functions(with_pade(subject, pade), inputs=inputs, outputs=outputs))


@located
def impedance(
    subject, node: str | None = None, node2: str = "0", *, source: str | None = None, pade: int | None = None
):
    """The driving-point impedance Z(s) between ``node`` and ``node2`` with every source zeroed.

    Voltage sources are shorted and current sources opened; a test current
    enters at ``node`` and leaves at ``node2``. With ``source`` (and no
    ``node``), the impedance the independent source ``source`` sees at its
    terminals, the source itself removed. A zero impedance (a voltage source
    holds the node, so zeroed it shorts it) issues a ``NetcWarning`` saying
    so and naming the source to ask about instead. ``pade`` as for `compile`.

    Examples
    --------
    R = 2 in parallel with L = 1 H: Z = 2 s/(s + 2).

    >>> import netc
    >>> z = netc.impedance(netc.parse("rl\\nR1 1 0 2\\nL1 1 0 1\\n"), "1")
    >>> z.num.round(12).tolist(), z.den.round(12).tolist(), z.symbol
    ([2.0, 0.0], [1.0, 2.0], 'Z')
    """
    from netc.compiler import impedance as _impedance
    from netc.compiler.functions import source_impedance, why_zero

    from .arguments import ArgumentError

    if (node is None) == (source is None):
        raise ArgumentError(
            "node", str(node), error(None, "give a node, or a source whose impedance to find, not both")
        )
    subject = with_pade(subject, pade)
    if source is not None:
        return source_impedance(subject, source)
    z = _impedance(subject, node, node2)
    if z.gain == 0:
        from .warning import issue

        issue([warning(*why_zero(subject, node, node2))])
    return z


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


@located(linearize=False)
def operating_point(subject) -> dict[str, float]:
    """Every node voltage and branch current at the DC operating point, by signal name.

    A circuit with devices or behavioural sources is solved by Newton's
    method as ngspice solves it (`netc.solvers.newton`); its mapping adds the
    internal nodes (``v(Q1#b)``) and ngspice's device vectors (``@q1[ic]``),
    and carries a report per device (``.devices``) and the warnings about
    its models (``.diagnostics``).
    """
    from netc.solvers import operating_point as _operating_point

    held = getattr(subject, "linearization", None)
    if held is not None:  # a non-linear circuit's compilation: its operating point is found already
        return held.operating_point
    circuit = circuit_of(subject)
    if circuit.nonlinear:
        from netc.compiler.nonlinear import build_system

        return _operating_point(build_system(circuit))
    from netc.compiler import all_signals, build_descriptor
    from netc.compiler.mna.delays import assemble_delayed, has_lines

    if has_lines(circuit):  # each line's delay is 1 at DC
        return _operating_point(assemble_delayed(circuit, outputs=all_signals(circuit)).at_dc())
    return _operating_point(build_descriptor(circuit, outputs=all_signals(circuit)))


def read_sweep(text: str) -> tuple[str, int, float, float]:
    """An AC sweep written as on its ``.ac`` card: ``"dec 20 1 1meg"`` -> ``("dec", 20, 1.0, 1e6)``.

    SPICE scale factors are read as on a card.

    Raises
    ------
    ArgumentError
        When the text is not ``dec|oct|lin POINTS FSTART FSTOP`` with a whole number of points.

    Examples
    --------
    >>> import netc
    >>> netc.read_sweep("dec 2 10 1k")
    ('dec', 2, 10.0, 1000.0)
    """
    from netc.netlist.values import read_number

    from .arguments import ArgumentError

    words = str(text).split()
    if len(words) != 4 or words[0].lower() not in ("dec", "oct", "lin"):
        raise ArgumentError(
            "sweep",
            text,
            error(None, f"{text!r} is no AC sweep", 'write "dec|oct|lin POINTS FSTART FSTOP", e.g. "dec 20 1 1e6"'),
        )
    numbers = [read_number(w) for w in words[1:]]
    if any(n is None for n in numbers) or numbers[0].value != int(numbers[0].value):
        raise ArgumentError(
            "sweep", text, error(None, f"{text!r}: POINTS must be a whole number and FSTART, FSTOP numbers")
        )
    return words[0].lower(), int(numbers[0].value), numbers[1].value, numbers[2].value


@located
def ac(
    subject,
    freqs=None,
    outputs: Sequence[str] | None = None,
    *,
    sweep: tuple[str, int, float, float] | str | None = None,
):
    """Complex responses by signal at ``freqs`` [Hz] (default: the netlist's ``.ac`` sweep).

    ``sweep`` = (``"dec"``, ``"oct"`` or ``"lin"``, points, fstart, fstop), or
    that written as on a card (``"dec 20 1 1e6"``, also accepted as
    ``freqs``), gives the frequencies as a ``.ac`` line would instead. When
    no source has an AC value every response is zero: a ``NetcWarning`` says
    so, naming the sources.

    Returns ``(freqs, {signal: complex ndarray})``.

    Examples
    --------
    >>> import netc
    >>> freqs, responses = netc.ac(netc.parse("rc\\nV1 1 0 AC 1\\nR1 1 2 1k\\nC1 2 0 1u\\n"), "dec 1 10 1k")
    >>> freqs.round(9).tolist(), round(float(abs(responses["v(2)"][0])), 6)  # 1/sqrt(1 + (2 pi 10 RC)^2)
    ([10.0, 100.0, 1000.0], 0.998032)
    """
    import numpy as np

    from netc.compiler import build_descriptor
    from netc.compiler.mna.delays import assemble_delayed, has_lines
    from netc.netlist import elements as el
    from netc.netlist.circuit import stored_elements
    from netc.netlist.element_store import positions_of, selected
    from netc.netlist.resistors import for_ac
    from netc.solvers import sweep_frequencies
    from netc.solvers.ac import ac as _ac
    from netc.solvers.delayed_ac import delayed_ac

    from .arguments import ArgumentError

    circuit = circuit_of(subject)
    if isinstance(freqs, str):
        freqs, sweep = None, freqs if sweep is None else sweep
    if freqs is not None and sweep is not None:
        raise ArgumentError("sweep", str(sweep), error(None, "give the frequencies or a sweep, not both"))
    if isinstance(sweep, str):
        sweep = read_sweep(sweep)
    if freqs is None:
        card = circuit.analysis(AcSweep)
        if sweep is None and card is None:
            raise CircuitError.at(
                None, "the netlist has no .ac line", 'give the frequencies, e.g. --sweep "dec 20 1 1e6"'
            )
        freqs = sweep_frequencies(*(sweep or (card.variation, card.points, card.fstart, card.fstop)))
    stored = stored_elements(circuit)  # (a big circuit has few sources: made, not its columns of plain cards)
    found = positions_of(stored)
    sources = list(selected(stored, sorted(found.get(el.VoltageSource, []) + found.get(el.CurrentSource, []))))
    if sources and not any(e.ac_magnitude for e in sources):
        from netc.compiler.functions import no_ac_values  # (which imports the whole model compiler)

        from .warning import issue

        message, hint = no_ac_values(sources)

        issue([warning(sources[0].span, message, hint)])
    from netc.vector_forms import with_forms

    def solve(signals):
        if has_lines(circuit):  # e^{-sT} exactly, frequency by frequency
            return delayed_ac(assemble_delayed(for_ac(circuit), outputs=signals), freqs)
        return _ac(build_descriptor(for_ac(circuit), outputs=signals), freqs)  # resistors at their ac= values

    formed = with_forms(circuit, outputs, lambda signals: solve(signals)[1])
    if formed is None:
        return solve(outputs)
    return np.atleast_1d(np.asarray(freqs, dtype=float)).ravel(), formed  # vector forms (netc.vector_forms)


def with_pade(subject, pade: int | None):
    """``subject``, or its circuit with each transmission line's delay replaced by Pade [``pade``/``pade``] states.

    (`netc.netlist.pade`; ``None`` leaves it as it is.)
    """
    if pade is None:
        return subject
    from netc.netlist.pade import MAX_PADE, PADE_HINT
    from netc.netlist.pade import with_pade as _with_pade

    from .arguments import ArgumentError

    if isinstance(pade, bool) or not isinstance(pade, int) or not 1 <= pade <= MAX_PADE:
        raise ArgumentError("pade", str(pade), error(None, f"the Pade order must be an integer from 1 to {MAX_PADE}, "
                                                     f"not {pade!r}", PADE_HINT))  # fmt: skip
    return _with_pade(circuit_of(subject), pade)
