"""The non-linear MNA system of a circuit with devices and behavioural sources.

`build_system` turns a `netc.netlist.circuit.Circuit` into a
`NonlinearSystem` ``F(x) = 0``: the linear MNA equations of today's stamps
(capacitors open, inductors shorted), plus the currents of every diode, BJT,
MOSFET and JFET (`netc.compiler.devices`, one `DeviceGroup` per kind,
evaluated for all instances at once), plus the behavioural sources (B,
E/G VALUE=, POLY; `netc.compiler.nonlinear.behaviour` evaluates their
expressions with exact derivatives). The system keeps its structure
explicit, so that a linearization at the operating point needs nothing
re-derived: which unknown is which node or branch (``unknowns``; internal
nodes of series resistances are named ``Q1#b``, ``D1#a``...), per device
kind its instances' node indices (``DeviceGroup.nodes``), per behavioural
source its rows and control unknowns, and F's exact Jacobian and the
devices' charges at any x.

`netc.solvers.newton` finds the operating point, as ngspice does.
"""

from .build import build_system
from .groups import DeviceGroup
from .options import Options, options_of
from .system import BehaviouralSource, NonlinearSystem

__all__ = [
    "build_system",
    "DeviceGroup",
    "Options",
    "options_of",
    "BehaviouralSource",
    "NonlinearSystem",
]
