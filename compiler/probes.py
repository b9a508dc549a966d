"""Test sources at a port: a node by name, the circuit with its sources zeroed and a probe added, the probe's name.

What an impedance is computed from (``netc.compiler.functions``, and the
symbolic path's self-check), on the netlist alone: nothing here loads SciPy.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

from netc.netlist import elements as el
from netc.netlist.circuit import GROUND, Circuit
from netc.netlist.diagnostics import CircuitError, suggestion

__all__ = ["node_of", "probe_name", "zeroed", "voltage"]


def node_of(circuit: Circuit, name: str) -> str:
    """The circuit's spelling of the node ``name``; an error with a did-you-mean hint when there is none."""
    try:
        return circuit.node(name)
    except KeyError:
        raise CircuitError.at(None, f"there is no node {name!r}", suggestion(name, circuit.nodes)) from None


def probe_name(circuit: Circuit, base: str, taken: Sequence[str] = ()) -> str:
    """``base``, with ``_`` appended until no element of ``circuit`` (nor a name in ``taken``) has it."""
    name, used = base, {t.lower() for t in taken}
    while circuit.has_element(name) or name.lower() in used:
        name += "_"
    return name


def zeroed(circuit: Circuit, *probes: el.Element) -> Circuit:
    """``circuit`` with every independent source zeroed (V short, I open, an RF port its z0) and ``probes`` added.

    The probes are test sources (or shorts) at a port; the result has no
    ``.print`` outputs of its own, so its compilation reports what is asked.
    """
    quiet = tuple(
        dataclasses.replace(e, dc=0.0, ac_magnitude=0.0, waveform=None)
        if isinstance(e, (el.VoltageSource, el.CurrentSource))
        else e
        for e in circuit.elements
    )
    return dataclasses.replace(circuit, elements=quiet + tuple(probes), outputs=())


def voltage(a: str, b: str) -> str:
    """The signal v(a,b), written v(a) when b is ground."""
    return f"v({a})" if b == GROUND else f"v({a},{b})"
