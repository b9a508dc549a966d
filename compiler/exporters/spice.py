"""The ``spice`` export: a flattened circuit written back as a netlist that ngspice and netc read.

Element values are SI numbers written exactly (``netc.compiler.exporters.numbers``);
element names follow ``netc.compiler.exporters.names.spice_element_name``
(``X1.R1`` -> ``R.X1.R1``, as ngspice spells a flattened instance), node names
are unchanged. netc's ``opamp`` card is not SPICE: an op-amp with a gain A0
becomes the VCVS ``Ename out+ out- in+ in- A0``, which is the same element, and
an ideal op-amp (a nullor) becomes three cards that are exactly a nullor::

    F.E1.out out+ out- V.E1.in 1   norator: any output current, i(E1) = i(F.E1.out)
    V.E1.in in+ in- DC 0           nullator: v(in+) = v(in-) ...
    F.E1.in in- in+ V.E1.in 1      ... with no net input current

(so a model compiled from the export has one more input, ``V.E1.in``, of value 0).
"""

from __future__ import annotations

from collections.abc import Callable

from netc.netlist.circuit import GROUND, AcSweep, Circuit, DcSweep, OperatingPoint, Transient
from netc.netlist.kinds import KIND_NAMED
from netc.netlist.waveforms import Exponential, PiecewiseLinear, Pulse, Sine

from .names import spice_element_name
from .numbers import exact

__all__ = ["circuit_spice"]


class _Names:
    """SPICE names of the circuit's elements, for cards that refer to other elements."""

    def __init__(self, circuit: Circuit):
        self.circuit = circuit

    def of(self, element) -> str:
        return spice_element_name(element.name, KIND_NAMED[element.kind].letter)

    def ref(self, name: str) -> str:
        """The SPICE name of the element called ``name``; an ideal op-amp's current is its norator's."""
        element = self.circuit.element(name)
        if element.kind == "opamp" and element.gain is None:
            return f"F.{element.name}.out"
        return self.of(element)


def _card(element, names: _Names) -> list[str]:
    """The card of ``element`` as its kind lays it out: name, nodes, references and value, then parameters."""
    kind = KIND_NAMED[element.kind]
    words = [names.of(element)]
    for field in kind.fields:
        value = getattr(element, field.attribute) if field.attribute else None
        if field.role == "node":
            words.append(value)
        elif field.role == "ref":
            words.append(names.ref(value))
        elif field.role == "value" and value is not None:
            words.append(exact(value))
    words += [f"{p.name.upper()}={exact(getattr(element, p.attribute))}" for p in kind.stored
              if getattr(element, p.attribute) is not None]  # fmt: skip
    return [" ".join(words)]


def _arguments(values) -> str:
    """Positional waveform values, the omitted trailing ones left out (ngspice fills in its defaults)."""
    values = list(values)
    while values and values[-1] is None:
        values.pop()
    if any(v is None for v in values):
        raise ValueError("a waveform value omitted before a given one cannot be written positionally")
    return " ".join(exact(v) for v in values)


def _waveform(waveform) -> str:
    if isinstance(waveform, Pulse):
        fields = (waveform.v1, waveform.v2, waveform.td, waveform.tr, waveform.tf, waveform.pw, waveform.per)
        return f"PULSE({_arguments((*fields, waveform.np))})"
    if isinstance(waveform, Sine):
        fields = (waveform.vo, waveform.va, waveform.freq, waveform.td, waveform.theta, waveform.phase)
        return f"SIN({_arguments(fields)})"
    if isinstance(waveform, Exponential):
        fields = (waveform.v1, waveform.v2, waveform.td1, waveform.tau1, waveform.td2, waveform.tau2)
        return f"EXP({_arguments(fields)})"
    if isinstance(waveform, PiecewiseLinear):
        pairs = " ".join(f"{exact(t)} {exact(v)}" for t, v in zip(waveform.times, waveform.values))
        repeat = "" if waveform.repeat is None else f" r={exact(waveform.repeat)}"
        delay = "" if waveform.delay == 0 else f" td={exact(waveform.delay)}"
        return f"PWL({pairs}{repeat}{delay})"
    raise ValueError(f"cannot write the waveform {waveform!r}")


def _source(element, names: _Names) -> list[str]:
    card = f"{names.of(element)} {element.n_pos} {element.n_neg} DC {exact(element.dc)}"
    if element.ac_magnitude or element.ac_phase:
        card += f" AC {exact(element.ac_magnitude)} {exact(element.ac_phase)}"
    if element.waveform is not None:
        card += " " + _waveform(element.waveform)
    if getattr(element, "port", None) is not None:
        card += f" portnum {element.port:g} z0 {exact(element.z0)}"
    return [card]


def _opamp(element, names: _Names) -> list[str]:
    out, inputs = f"{element.n_pos} {element.n_neg}", f"{element.in_pos} {element.in_neg}"
    if element.gain is not None:
        return [f"{names.of(element)} {out} {inputs} {exact(element.gain)}"]
    sense = f"V.{element.name}.in"
    return [
        f"* {element.name}: ideal op-amp (a nullor), output nodes {out}, input nodes {inputs}",
        f"F.{element.name}.out {out} {sense} 1",
        f"{sense} {inputs} DC 0",
        f"F.{element.name}.in {element.in_neg} {element.in_pos} {sense} 1",
    ]


#: the kinds whose cards `_card` does not write as their kind lays them out
_SPECIAL: dict[str, Callable] = {"vsource": _source, "isource": _source, "opamp": _opamp}


def _analysis(analysis, names: _Names) -> str:
    if isinstance(analysis, Transient):
        times = [analysis.tstep, analysis.tstop]
        if analysis.tstart or analysis.tmax is not None:
            times.append(analysis.tstart)
        if analysis.tmax is not None:
            times.append(analysis.tmax)
        return ".tran " + " ".join(exact(t) for t in times) + (" uic" if analysis.uic else "")
    if isinstance(analysis, AcSweep):
        return f".ac {analysis.variation} {analysis.points} {exact(analysis.fstart)} {exact(analysis.fstop)}"
    if isinstance(analysis, DcSweep):
        source = names.ref(analysis.source)
        return f".dc {source} {exact(analysis.start)} {exact(analysis.stop)} {exact(analysis.step)}"
    if isinstance(analysis, OperatingPoint):
        return ".op"
    raise ValueError(f"cannot write the analysis {analysis!r}")


def _signal(signal, names: _Names) -> str:
    if signal.kind == "i":
        return f"i({names.ref(signal.a)})"
    return str(signal)


def _option(name: str, value) -> str:
    if value is True:
        return name
    return f"{name}={exact(value) if isinstance(value, (int, float)) else value}"


def _introduced_nodes(circuit: Circuit) -> list[str]:
    """The nodes (lower case) in the order the written cards introduce them, the order netc reads them back in."""
    seen = dict.fromkeys(node.lower() for element in circuit.elements for node in element.nodes)
    seen.pop(GROUND, None)
    return list(seen)


def circuit_spice(circuit: Circuit) -> str:
    """The flattened ``circuit`` as an ngspice netlist that netc reads back to the same circuit.

    Cards, in order: the title; every element in netlist order with its SI
    value (``IC=`` kept; sources with ``DC``, ``AC mag phase`` and their
    waveform); ``.ic``; ``.options``; the analyses; the outputs as one
    ``.probe`` line and, for each of ``.tran``, ``.ac`` and ``.dc``, a
    ``.print`` line of the same signals; ``.end``. A circuit without outputs
    whose nodes the cards would introduce in another order (the internal
    nodes of a LAPLACE source or a macromodel, which the original adds after
    its cards' nodes) gets every node voltage, in its own order, as its
    ``.probe`` line: the export's default outputs are the original's.

    Parameters
    ----------
    circuit : netlist.Circuit
        A flattened circuit (``netc.load`` or ``netc.parse``).

    Returns
    -------
    str
        The netlist text.

    Raises
    ------
    ValueError
        For a waveform whose omitted value comes before a given one (the
        front end never makes one).

    Examples
    --------
    >>> import netc
    >>> circuit = netc.parse("amp\\nV1 in 0 AC 1\\nX1 in out buf\\n.subckt buf a b\\nR1 a b 1k\\n.ends\\n")
    >>> print(circuit_spice(circuit), end="")
    amp
    * flattened by netc: SI values; hierarchical names X1.R1 written R.X1.R1
    V1 in 0 DC 0.0 AC 1.0 0.0
    R.X1.R1 in out 1000.0
    .end
    """
    names = _Names(circuit)
    lines = [circuit.title or "netc export", "* flattened by netc: SI values; hierarchical names X1.R1 written R.X1.R1"]
    for element in circuit.elements:
        lines += _SPECIAL.get(element.kind, _card)(element, names)
    if circuit.initial_conditions:
        lines.append(".ic " + " ".join(f"v({ic.node})={exact(ic.voltage)}" for ic in circuit.initial_conditions))
    if circuit.options:
        lines.append(".options " + " ".join(_option(name, value) for name, value in circuit.options))
    lines += [_analysis(analysis, names) for analysis in circuit.analyses]
    if circuit.outputs:
        signals = " ".join(_signal(signal, names) for signal in circuit.outputs)
        lines.append(f".probe {signals}")
        kinds = {Transient: "tran", AcSweep: "ac", DcSweep: "dc"}
        printed = [kind for cls, kind in kinds.items() if circuit.analysis(cls) is not None]
        lines += [f".print {kind} {signals}" for kind in printed]
    elif _introduced_nodes(circuit) != [node.lower() for node in circuit.nodes]:
        lines.append(".probe " + " ".join(f"v({node})" for node in circuit.nodes))
    lines.append(".end")
    return "\n".join(lines) + "\n"
