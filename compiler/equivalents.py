"""Thévenin and Norton equivalents of a circuit seen between two nodes.

Between NODE and NODE2 the circuit is a source Voc behind Zth (Thévenin) or
Isc beside Yn = 1/Zth (Norton):

- ``zth``: Z(s) with every independent source zeroed, from a test current
  (``netc.compiler.functions.impedance``); when a test current has nowhere to
  go (the port sees only current sources, or nothing) Zth is infinite, and
  Yn = 0 comes from a test voltage instead;
- ``voc``: v(NODE) - v(NODE2) at the DC operating point, the port open;
- ``isc``: the DC current from NODE through a short to NODE2;
- ``voc_s``: Voc(s) = sum_k U_k H_k(s), the open-port voltage per the AC
  phasors U_k of the sources (``netc.compiler.functions.ac_response_functions``;
  None when no source has an AC value).

The DC values come from the operating point the caller supplies (the
solvers', SPICE's ``.op``), so they are what ``netc op`` prints for the open
and the shorted circuit. A voltage source straight across the port makes
Zth = 0 and Isc infinite; a current source alone makes Zth infinite and Voc
undefined: each is said in ``notes`` and the missing value is None.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping
from dataclasses import dataclass

from netc.compiler.lti.transfer import TransferFunction
from netc.netlist import elements as el
from netc.netlist.circuit import GROUND, Circuit
from netc.netlist.diagnostics import CircuitError

from .functions import (
    _circuit,
    _node,
    ac_response_functions,
    impedance,
    probe_name,
    transfer_functions,
    voltage,
    zeroed,
)

__all__ = ["Thevenin", "thevenin"]


@dataclass(frozen=True)
class Thevenin:
    """The Thévenin and Norton equivalents between ``node`` and ``node2`` (see the module docstring).

    ``zth`` None means an infinite impedance (no Thévenin form: the Norton
    form has Yn = 0); ``yn`` None an infinite admittance (Zth = 0: no Norton
    form). ``voc``, ``isc`` [V, A] are None where infinite or undefined;
    ``notes`` say why.
    """

    node: str
    node2: str
    voc: float | None
    zth: TransferFunction | None
    isc: float | None
    yn: TransferFunction | None
    voc_s: TransferFunction | None
    notes: tuple[str, ...] = ()

    def to_json(self) -> dict:
        """``{"voc", "zth": F, "isc", "voc_s": F, "yn": F, "from", "to", "notes"}`` (F as impedance's JSON; None is null)."""
        return {
            "voc": self.voc,
            "zth": self._function(self.zth),
            "isc": self.isc,
            "voc_s": self._function(self.voc_s),
            "yn": self._function(self.yn),
            "from": self.node,
            "to": self.node2,
            "notes": list(self.notes),
        }

    def _function(self, f: TransferFunction | None) -> dict | None:
        if f is None:
            return None
        data = f.to_json()
        return {"from": self.node, "to": self.node2, **{k: data[k] for k in ("num", "den", "zeros", "poles", "gain")}}


def _admittance(circuit: Circuit, a: str, b: str) -> TransferFunction:
    """Y(s) = I/V with a test voltage V across the port (every source zeroed); I flows into the circuit at a."""
    name = probe_name(circuit, "Vtest")
    (f,) = transfer_functions(zeroed(circuit, el.VoltageSource(name, a, b, ac_magnitude=1.0)), [name], [f"i({name})"])
    return TransferFunction(f.zeros, f.poles, -f.gain, input=f"V({a},{b})", output=f"I({a},{b})", symbol="Y")


def _impedances(circuit: Circuit, a: str, b: str) -> tuple[TransferFunction | None, TransferFunction | None, str]:
    """(Zth, Yn, a note), one of them None where infinite."""
    try:
        z = impedance(circuit, a, b)
    except CircuitError:
        y = _admittance(circuit, a, b)
        if y.gain == 0:
            return (
                None,
                y,
                (
                    f"Zth is infinite: with the sources zeroed nothing connects {a} to {b} (a current source alone, "
                    "or an open port); there is no Thévenin equivalent, only Norton's with Yn = 0"
                ),
            )
        raise
    if z.gain == 0:
        return (
            z,
            None,
            (
                f"Zth = 0: a voltage source (or a short) holds the voltage between {a} and {b}; there is no Norton "
                "equivalent, and Isc is infinite"
            ),
        )
    y = TransferFunction(z.poles, z.zeros, 1.0 / z.gain, input=z.output, output=z.input, symbol="Y")
    return z, y, ""


def _dc(operating_point, circuit: Circuit, signal: str, sign: float = 1.0) -> tuple[float | None, str]:
    """A signal at the DC operating point, or (None, why) when the circuit has none."""
    try:
        values = operating_point(circuit, [signal])
    except CircuitError as exc:
        return None, exc.errors[0].message if exc.errors else str(exc)
    return sign * next(iter(values.values())), ""


def thevenin(
    subject,
    node: str,
    node2: str = GROUND,
    *,
    operating_point: Callable[[Circuit, list[str]], Mapping[str, float]],
) -> Thevenin:
    """The Thévenin and Norton equivalents between ``node`` and ``node2``.

    Parameters
    ----------
    subject : a circuit (or its compilation)
    node, node2 : the port; Voc is v(node) - v(node2), Isc flows from node through the short to node2
    operating_point : ``(circuit, signals) -> {signal: value}``, the DC operating point of a circuit
        (``netc.operating_point``'s solver)

    Raises
    ------
    CircuitError
        For a missing node or a port that is one node.
    """
    circuit = _circuit(subject)
    a, b = _node(circuit, node), _node(circuit, node2)
    if a == b:
        raise CircuitError.at(None, f"the port {a}-{b} is one node; give two different nodes")
    notes = []
    zth, yn, note = _impedances(circuit, a, b)
    notes += [note] if note else []
    voc, why = _dc(operating_point, circuit, voltage(a, b)) if zth is not None else (None, "")
    if zth is not None and voc is None:
        notes.append(f"no DC open-circuit voltage: {why}")
    isc = None
    if yn is not None:
        short = probe_name(circuit, "Vshort")
        shorted = dataclasses.replace(circuit, elements=circuit.elements + (el.VoltageSource(short, a, b),))
        isc, why = _dc(operating_point, shorted, f"i({short})")  # SPICE's i(V): from a through the short to b
        if isc is None:
            notes.append(f"no DC short-circuit current: {why}")
    voc_s = None
    try:
        (voc_s,) = ac_response_functions(circuit, [voltage(a, b)])
        voc_s.symbol, voc_s.input, voc_s.output = "Voc", "", f"V({a},{b})"
    except CircuitError as exc:
        notes.append(f"no Voc(s): {exc.errors[0].message if exc.errors else exc}")
    return Thevenin(a, b, voc, zth, isc, yn, voc_s, tuple(notes))
