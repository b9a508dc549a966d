"""``netc.noise``, ``netc.sensitivity`` and ``netc.pole_sensitivity``: the analyses of ``.noise``, ``.sens`` and ``tf --sensitivity``.

Each is one call into the compiler and the solvers; the defaults come from
the netlist's ``.noise`` and ``.sens`` cards.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

from netc.netlist.analysis_cards import NoiseAnalysis, PoleZeroAnalysis, SensitivityAnalysis, TransferAnalysis
from netc.netlist.circuit import Circuit
from netc.netlist.diagnostics import CircuitError
from netc.netlist.signals import Signal, parse_signal

from .located import circuit_of, located

__all__ = [
    "noise",
    "circuit_temperature",
    "TransferChoice",
    "transfer_defaults",
    "dc_transfers",
    "pole_sensitivity",
    "sensitivity",
]


def circuit_temperature(circuit: Circuit) -> float:
    """The circuit's temperature [degrees C]: the last ``.temp`` or ``.options temp=``, else 27."""
    found = [value for name, value in circuit.options if name == "temp" and isinstance(value, float)]
    return found[-1] if found else 27.0


def _signal(output) -> Signal:
    return output if isinstance(output, Signal) else parse_signal(str(output))


@located
def noise(
    subject,
    output: str | None = None,
    source: str | None = None,
    *,
    sweep: tuple[str, int, float, float] | None = None,
    freqs: Sequence[float] | None = None,
):
    """The noise of a voltage output at the ``.noise`` card's frequencies (or ``sweep``, or ``freqs`` [Hz]).

    ``output`` is ``v(out)`` or ``v(out,ref)`` and ``source`` the
    independent source the input-referred noise refers to; both default to
    the netlist's ``.noise`` card. The noise models are ngspice's (see
    `netc.compiler.mna.noise`); resistors take their ``ac=`` resistance in
    the equations, as in ngspice's AC analysis, and their DC resistance in
    the thermal noise 4 k T / R. A circuit with devices is analysed at its
    DC operating point, with each device's shot, thermal and flicker noise
    (`netc.compiler.devices.noise`), its series resistances' included, under
    its name, in the contributions.

    Returns
    -------
    netc.solvers.noise.NoiseSpectrum
        ``onoise`` [V/sqrt(Hz)], ``inoise`` [V/sqrt(Hz) or A/sqrt(Hz)],
        ``contributions`` [V^2/Hz] by element, totals [V rms].

    Raises
    ------
    CircuitError
        Without an output, a source or frequencies, for a current output, or
        a source that is not one of the circuit's independent sources.

    Examples
    --------
    >>> import netc
    >>> ckt = netc.parse("divider\\nV1 1 0 AC 1\\nR1 1 2 1k\\nR2 2 0 1k\\n.noise v(2) V1 dec 1 1 10\\n")
    >>> result = netc.noise(ckt)
    >>> print(f"{result.onoise[0]:.4e} V/rtHz, {result.inoise[0]:.4e} V/rtHz")
    2.8789e-09 V/rtHz, 5.7578e-09 V/rtHz
    """
    from netc.compiler.mna.assemble import assemble_mna
    from netc.compiler.mna.noise import noise_sources
    from netc.compiler.mna.unknowns import Unknowns
    from netc.netlist.resistors import for_ac
    from netc.solvers.noise import noise as _noise
    from netc.solvers.noise import noise_frequencies

    circuit = circuit_of(subject)
    card = circuit.analysis(NoiseAnalysis)
    if freqs is not None and sweep is not None:
        raise ValueError("give the frequencies or a sweep, not both")
    output = output if output is not None else (card.output if card else None)
    source = source if source is not None else (card.source if card else None)
    if output is None or source is None:
        raise CircuitError.at(None, "the noise analysis needs an output and an input source",
                              'add a .noise card, or give --output "v(out)" and --input SRC')  # fmt: skip
    signal = _signal(output)
    if signal.kind != "v":
        raise CircuitError.at(signal.span, f"{signal}: the noise output is a voltage, v(out) or v(out,ref)")
    if not circuit.has_element(source) or circuit.element(source).kind not in ("vsource", "isource"):
        raise CircuitError.at(None, f"{source!r} is not an independent source of the circuit",
                              "the input-referred noise refers to a V or I source")  # fmt: skip
    source = circuit.element(source).name
    if freqs is None:
        if sweep is None and card is None:
            raise CircuitError.at(
                None, "the netlist has no .noise line", 'give the frequencies, e.g. --sweep "dec 10 1 1e6"'
            )
        freqs = noise_frequencies(*(sweep or (card.variation, card.points, card.fstart, card.fstop)))
    ac_circuit = for_ac(circuit)
    desc, index = assemble_mna(ac_circuit, [signal])
    if ac_circuit is not circuit:  # numbered alike; the thermal noise is that of each DC resistance
        index = Unknowns(circuit)
    temperature = circuit_temperature(circuit)
    sources = noise_sources(index, temperature=temperature)
    linearization = getattr(subject, "linearization", None)
    if linearization is not None:  # the devices' noise at the operating point, their series resistors' theirs
        from netc.compiler.devices.noise import device_noise, series_resistors

        series = series_resistors(linearization)
        sources = [kept for group in sources if (kept := group.without(series)) is not None]
        sources += device_noise(linearization, index, temperature=temperature)
    return _noise(desc, sources, source, freqs)


class TransferChoice(NamedTuple):
    """What `transfer_defaults` chose: the circuit, inputs and outputs, and whether a ``.tf``/``.pz`` card is there."""

    circuit: Circuit
    inputs: list[str] | None
    outputs: list[str] | None
    card: bool


def transfer_defaults(circuit: Circuit, inputs=None, outputs=None) -> TransferChoice:
    """The circuit, inputs and outputs ``netc tf`` uses: the given ones, else those of the ``.tf`` cards, or the last ``.pz``'s.

    Several ``.tf`` cards give every source and output they name (ngspice runs
    each card); a ``.pz`` card after them decides alone.

        A ``.pz in+ in- out+ out- vol|cur`` card's input is the voltage (current)
        source between in+ and in- when the circuit has one; otherwise one is
        added there, named ``pz_input`` (AC 1, DC 0), as ngspice puts its own
        excitation across the input nodes: a voltage input shorts them for the
        poles, a current input leaves them open.

        Returns
        -------
        TransferChoice
            The circuit (with the added source, if any), the input and output lists
            (None where neither the caller nor a card says), and whether the deck has
            a ``.tf`` or ``.pz`` card (whose report adds ngspice's `dc_transfers`).
    """
    import dataclasses

    from netc.netlist.elements import CurrentSource, VoltageSource

    cards = [a for a in circuit.analyses if isinstance(a, (TransferAnalysis, PoleZeroAnalysis))]
    if not cards or (inputs is not None and outputs is not None):
        return TransferChoice(circuit, inputs, outputs, bool(cards))
    card = cards[-1]
    if all(isinstance(c, TransferAnalysis) for c in cards):  # each .tf card's pair, as ngspice runs each
        sources = list(dict.fromkeys(c.source for c in cards))
        signals = list(dict.fromkeys(str(c.output) for c in cards))
        return TransferChoice(circuit, inputs or sources, outputs or signals, True)
    kind = "vsource" if card.input_kind == "vol" else "isource"
    plus, minus = card.input_nodes
    across = [
        e.name
        for e in circuit.elements
        if e.kind == kind and {n.lower() for n in e.nodes} == {plus.lower(), minus.lower()}
    ]
    if inputs is None and not across:
        cls = VoltageSource if kind == "vsource" else CurrentSource
        added = cls("pz_input", plus, minus, dc=0.0, ac_magnitude=1.0, span=card.span)
        circuit = dataclasses.replace(circuit, elements=(*circuit.elements, added))
        across = [added.name]
    return TransferChoice(circuit, inputs or across[:1], outputs or [str(card.output)], True)


def dc_transfers(circuit: Circuit, functions) -> list:
    """ngspice's ``.tf`` quantities (`netc.solvers.dc_transfer.DcTransfer`) for each transfer function's pair.

    The output resistance is None for a current output other than a voltage
    source's, which ngspice does not define. Resistors take their DC resistance, as ``.tf`` is a DC analysis.
    """
    from netc.compiler.mna.assemble import assemble_mna
    from netc.solvers.dc_transfer import dc_transfer

    if not len(functions):
        return []
    outputs = list(dict.fromkeys(h.output for h in functions))
    desc, index = assemble_mna(circuit, outputs)
    return [dc_transfer(desc, index, h.input, parse_signal(h.output)) for h in functions]


@located
def pole_sensitivity(subject, inputs: Sequence[str] | None = None, outputs: Sequence[str] | None = None):
    """The sensitivity of every pole, zero and DC gain of each transfer function to every element value.

    ``inputs`` and ``outputs`` choose the functions as for
    `netc.transfer_functions`. Each entry (`netc.compiler.pole_sensitivity.Sensitivities`)
    gives d(pole)/d(value) and (value/pole) d(pole)/d(value) per element,
    ranked by the latter's magnitude; the same for the zeros and the DC gain.

    Examples
    --------
    >>> import netc
    >>> ckt = netc.parse("rc\\nV1 1 0 AC 1\\nR1 1 2 1k\\nC1 2 0 1u\\n")
    >>> [s] = netc.pole_sensitivity(ckt, outputs=["v(2)"])
    >>> print(f"pole {s.poles[0].root.real:.6g}, d/dR1 {s.poles[0].d['R1'].real:.6g} (rad/s)/ohm")
    pole -1000, d/dR1 1 (rad/s)/ohm
    """
    from netc.compiler import transfer_functions
    from netc.compiler.pole_sensitivity import pole_zero_sensitivities

    circuit = circuit_of(subject)
    return pole_zero_sensitivities(circuit, transfer_functions(circuit, inputs=inputs, outputs=outputs))


@located
def sensitivity(
    subject,
    output: str | None = None,
    *,
    ac: tuple[str, int, float, float] | None = None,
    freqs: Sequence[float] | None = None,
):
    """``.sens``: d(output)/d(value) for every element, at DC, or over an AC sweep (``ac`` or ``freqs`` [Hz]).

    ``output`` (``v(n)``, ``v(a,b)`` or ``i(X)``) and the AC sweep default to
    the netlist's ``.sens`` card; without an ``ac`` part the card asks for
    DC sensitivities. See `netc.solvers.sensitivity` for the keys and units.

    Raises
    ------
    CircuitError
        Without an output, or when the equations are singular.

    Examples
    --------
    >>> import netc
    >>> ckt = netc.parse("div\\nV1 1 0 2\\nR1 1 2 1k\\nR2 2 0 3k\\n.sens v(2)\\n")
    >>> print(f"{netc.sensitivity(ckt).sensitivities['R1']:.6g} V/ohm")
    -0.000375 V/ohm
    """
    from netc.compiler.mna.assemble import build_descriptor
    from netc.compiler.mna.parameters import descriptor_derivatives
    from netc.netlist.resistors import for_ac
    from netc.solvers import sweep_frequencies
    from netc.solvers.sensitivity import sensitivities

    circuit = circuit_of(subject)
    card = circuit.analysis(SensitivityAnalysis)
    if ac is not None and freqs is not None:
        raise ValueError("give the frequencies or a sweep, not both")
    output = output if output is not None else (card.output if card else None)
    if output is None:
        raise CircuitError.at(
            None, "the sensitivity analysis needs an output", 'add a .sens card, or give --output "v(out)"'
        )
    signal = _signal(output)
    if freqs is None and ac is None and output is (card.output if card else None) and card.ac is not None:
        ac = card.ac
    if ac is not None:
        freqs = sweep_frequencies(*ac)
    if freqs is not None:
        circuit = for_ac(circuit)  # resistors at their ac= values, as in the AC analysis
    derivatives = descriptor_derivatives(circuit, [signal])
    return sensitivities(build_descriptor(circuit, [signal]), derivatives, freqs=freqs)
