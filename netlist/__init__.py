"""Netlist front end: SPICE text to a typed, flattened ``Circuit``.

Conventions (ngspice dialect): the first line is the title; names are
case-insensitive; ``*`` starts a comment line, ``;``, ``$ `` and ``//`` end-of-line
comments, ``+`` continues a card. Values take the scale factors
T G MEG K M(milli) MIL U N P F, ignore trailing letters, and may be
expressions in ``{}`` or ``'...'``. Ground is ``0`` (``gnd`` is an alias).
"""

from .circuit import (
    GROUND,
    AcSweep,
    Analysis,
    Circuit,
    DcSweep,
    InitialCondition,
    OperatingPoint,
    Transient,
)
from .diagnostics import (
    CircuitError,
    Diagnostic,
    LimitError,
    NetcError,
    NetlistError,
    Span,
)
from .limits import Limits
from .signals import Signal, parse_signal

__all__ = [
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
