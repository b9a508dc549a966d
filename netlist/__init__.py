r"""Netlist front end: SPICE text to a typed, flattened ``Circuit``.

Conventions (ngspice dialect): the first line is the title; names are
case-insensitive; ``*`` starts a comment line, ``;``, ``$ `` and ``//`` end-of-line
comments, ``+`` continues a card. Values take the scale factors
T G MEG K M(milli) MIL U N P F, ignore trailing letters, and may be
expressions in ``{}`` or ``'...'``. Ground is ``0`` (``gnd`` is an alias).

Read a netlist with `parse` (text) or `load` (a file); both return a flat
`Circuit` whose ``diagnostics`` hold the warnings, or raise `NetlistError`
(`LimitError` for hostile sizes) with every positioned error found.
`build_graph` gives the circuit as a networkx MultiGraph keyed by element
name and `dc_floating_nodes` the node groups with no DC path to ground.

Where ngspice 39 and the classic SPICE books differ, netc follows ngspice
(checked against ``ngspice -b``; the tests record the commands): ``1a`` is 1
(no atto), ``.param`` takes the last definition of a name everywhere in its
scope, subcircuits see their caller's parameters, ``4k7`` is 4000 and
``{4k7}`` an error; ``.if`` blocks are decided per instance, and the
``.param`` cards inside them count whatever the condition
(`netc.netlist.conditionals`); an instance may set a parameter its
subcircuit defines with ``.param``. Unknown directives are errors, as in
ngspice; directives that request analyses netc does not run (``.four``,
``.sp``...) are ignored with a
warning; ``.func`` is an error, since ignoring it would change the circuit
unseen. netc's op-amp extension (``E... opamp ...``) is read only on E
cards: an X card may instantiate a subcircuit named ``opamp``.

Examples
--------
>>> from netc import netlist
>>> ckt = netlist.parse("divider\nV1 in 0 10\nR1 in out 1k\nR2 out 0 1k\n")
>>> [(e.name, e.nodes, e.value) for e in ckt.elements]
[('V1', ('in', '0'), 10.0), ('R1', ('in', 'out'), 1000.0), ('R2', ('out', '0'), 1000.0)]
"""

from .diagnostics import (
    CircuitError,
    Diagnostic,
    LimitError,
    NetcError,
    NetlistError,
    Span,
)
from .lazy import lazy_attributes
from .limits import Limits

__all__ = [
    "parse",
    "load",
    "build_graph",
    "dc_floating_nodes",
    "GROUND",
    "AcSweep",
    "Analysis",
    "Circuit",
    "DcSweep",
    "InitialCondition",
    "OperatingPoint",
    "Transient",
    "CircuitError",
    "Diagnostic",
    "LimitError",
    "NetcError",
    "NetlistError",
    "Span",
    "Limits",
    "Signal",
    "parse_signal",
]

#: imported on first use: the circuit's classes import every element kind, and a diagnostic needs none of them
_LAZY = {
    "GROUND": ("netc.netlist.circuit", "GROUND"),
    "AcSweep": ("netc.netlist.circuit", "AcSweep"),
    "Analysis": ("netc.netlist.circuit", "Analysis"),
    "Circuit": ("netc.netlist.circuit", "Circuit"),
    "DcSweep": ("netc.netlist.circuit", "DcSweep"),
    "InitialCondition": ("netc.netlist.circuit", "InitialCondition"),
    "OperatingPoint": ("netc.netlist.circuit", "OperatingPoint"),
    "Transient": ("netc.netlist.circuit", "Transient"),
    "Signal": ("netc.netlist.signals", "Signal"),
    "parse_signal": ("netc.netlist.signals", "parse_signal"),
    "parse": ("netc.netlist.frontend", "parse"),
    "load": ("netc.netlist.frontend", "load"),
    "build_graph": ("netc.netlist.topology", "build_graph"),
    "dc_floating_nodes": ("netc.netlist.topology", "dc_floating_nodes"),
}


__getattr__ = lazy_attributes("netlist", _LAZY)
