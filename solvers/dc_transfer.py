"""ngspice's ``.tf``: the small-signal DC gain from a source to an output, and the input and output resistances.

At DC (capacitors open, inductors shorted, every other source zeroed), as
ngspice 39's ``tfanal.c`` computes them:

- ``transfer_function``: the output per unit of the source;
- input resistance: for a voltage source, 1 V over the current it drives
  into the circuit (1e20 when that current is below 1e-20 A); for a
  current source, the voltage across it per ampere it pushes;
- output resistance: for a voltage output v(a,b), the voltage a unit test
  current from b to a makes; for a current output i(Vx), 1 / i(Vx) when a
  unit voltage is put in series with Vx. ngspice floors that current at
  1e-20 A, so an output whose current comes out negative in SPICE's sign
  (from Vx's + node through Vx) reports 1e20 ohm; this module does the
  same, so that the numbers are ngspice's. When the output current is the
  input source's own, its output resistance is its input resistance.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from netc.compiler.mna.descriptor import Descriptor
from netc.compiler.mna.unknowns import Unknowns
from netc.netlist.diagnostics import CircuitError
from netc.netlist.signals import Signal

__all__ = ["DcTransfer", "dc_transfer"]

#: ngspice's floor on a current it divides by, and the resistance it reports instead [ohm]
_TINY = 1e-20
_HUGE = 1e20


@dataclass(frozen=True)
class DcTransfer:
    """The ``.tf`` quantities of one (source, output) pair.

    ``dc_gain`` is V/V, A/A, V/A or A/V as the output and source are;
    ``input_resistance`` and ``output_resistance`` are in ohm. ``names``
    are ngspice's names for the three numbers, in its order
    (``transfer_function``, ``output_impedance_at_v(out)`` or
    ``vx#output_impedance``, ``vin#input_impedance``).
    """

    source: str
    output: str
    dc_gain: float
    input_resistance: float
    output_resistance: float | None

    def to_json(self) -> dict:
        """``{"dc_gain", "input_resistance", "output_resistance", "ngspice": {ngspice's three names: float}}``."""
        return {
            "dc_gain": self.dc_gain,
            "input_resistance": self.input_resistance,
            "output_resistance": self.output_resistance,
            "ngspice": self.ngspice,
        }

    @property
    def ngspice(self) -> dict[str, float | None]:
        """The three numbers under the names ngspice 39 prints them."""
        out = self.output.lower()
        at = f"{out[2:-1]}#output_impedance" if out.startswith("i(") else f"output_impedance_at_{out}"
        return {
            "transfer_function": self.dc_gain,
            at: self.output_resistance,
            f"{self.source.lower()}#input_impedance": self.input_resistance,
        }


def dc_transfer(desc: Descriptor, index: Unknowns, source: str, output: Signal) -> DcTransfer:
    """The ``.tf`` quantities of ``output`` over ``source`` in the circuit ``desc`` and ``index`` describe.

    ``output`` is ``v(a)``, ``v(a,b)`` or ``i(Vx)`` (a current that is an
    MNA unknown); ``desc`` has it among its outputs.

    Raises
    ------
    CircuitError
        When the DC equations are singular (a node with no DC path to ground).

    Examples
    --------
    >>> import netc
    >>> from netc.compiler.mna.assemble import assemble_mna
    >>> from netc.netlist.signals import parse_signal
    >>> ckt = netc.parse("t\\nV1 1 0 2\\nR1 1 2 1k\\nR2 2 0 3k\\n")
    >>> desc, index = assemble_mna(ckt, ["v(2)"])
    >>> tf = dc_transfer(desc, index, "V1", parse_signal("v(2)"))
    >>> tf.dc_gain, tf.input_resistance, tf.output_resistance
    (0.75, 4000.0, 750.0)
    """
    G = sp.csc_array(-desc.A)
    try:
        lu = spla.splu(G)
    except RuntimeError:
        raise CircuitError.at(None, "the DC equations are singular, so .tf has no answer",
                              "give every node a DC path to ground") from None  # fmt: skip
    column = index.input(source)
    element = index.circuit.element(source)
    x = lu.solve(sp.csc_array(desc.B)[:, [column]].toarray()[:, 0])
    row = sp.csr_array(desc.C)[[list(desc.outputs).index(str(output))]].toarray()[0]
    gain = float(row @ x)
    if element.kind == "isource":
        at = lambda node: 0.0 if index.node(node) < 0 else x[index.node(node)]  # noqa: E731
        r_in = float(at(element.n_neg) - at(element.n_pos))
    else:
        current = x[index.branch(element.name)]
        r_in = _HUGE if abs(current) < _TINY else float(-1.0 / current)
    if output.kind == "i" and output.a.lower() == source.lower():
        r_out = r_in
    elif output.kind == "i":
        if not index.has_branch(output.a) or index.circuit.element(output.a).kind != "vsource":
            return DcTransfer(element.name, str(output), gain, r_in, None)
        y = lu.solve(sp.csc_array(desc.B)[:, [index.input(output.a)]].toarray()[:, 0])
        r_out = float(1.0 / max(_TINY, y[index.branch(output.a)]))
    else:
        test = np.zeros(desc.size)
        pos, neg = index.node(output.a), index.node(output.b or "0")
        for node, weight in ((pos, -1.0), (neg, 1.0)):
            if node >= 0:
                test[node] += weight
        y = lu.solve(test)
        r_out = float((y[neg] if neg >= 0 else 0.0) - (y[pos] if pos >= 0 else 0.0))
    return DcTransfer(element.name, str(output), gain, r_in, r_out)
