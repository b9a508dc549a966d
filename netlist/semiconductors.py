"""Semiconductor device instances: diodes, bipolar transistors, MOSFETs and JFETs, as their cards give them.

Each class quotes its card (ngspice 39's syntax) and keeps the instance
parameters the card may set; ``model`` is the name of the ``.model`` card
the instance uses, in the circuit's spelling of the flattened hierarchy
(``qmod``, or ``X1.qmod`` for a model defined inside subcircuit instance
``X1``), a key of `netc.netlist.circuit.Circuit.models`. Instance
temperatures are in degrees Celsius, lengths in metres, areas in square
metres. The physics lives in ``netc.compiler.devices``; these are data.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from .elements import Element

__all__ = ["Diode", "Bjt", "Mosfet", "Jfet", "Semiconductor"]


@dataclass(frozen=True, slots=True)
class _Device(Element):
    """What every semiconductor instance carries besides its nodes."""

    model: str = ""
    m: float = 1.0
    off: bool = False
    temp: float | None = None
    dtemp: float = 0.0

    def temperature(self, circuit_temperature: float) -> float:
        """The instance's temperature [degrees C]: ``temp=``, else the circuit's plus ``dtemp=`` (as ngspice)."""
        return self.temp if self.temp is not None else circuit_temperature + self.dtemp


@dataclass(frozen=True, slots=True)
class Diode(_Device):
    """``Dname n+ n- model [area] [m=M] [off] [ic=Vd] [temp=T | dtemp=D]``.

    ``n_pos`` is the anode, ``n_neg`` the cathode; ``area`` None takes the
    model's AREA; ``ic`` is the junction voltage a transient with ``uic`` starts from [V].
    """

    n_pos: str = ""
    n_neg: str = ""
    area: float | None = None
    ic: float | None = None
    kind: ClassVar[str] = "diode"

    @property
    def nodes(self) -> tuple[str, ...]:
        return (self.n_pos, self.n_neg)


@dataclass(frozen=True, slots=True)
class Bjt(_Device):
    """``Qname c b e [s] model [area] [areab=A] [areac=A] [m=M] [off] [ic=Vbe,Vce] [temp=T | dtemp=D]``.

    Without a substrate node the substrate is ground, as in ngspice; a
    fourth word that names a visible model is the model, otherwise it is the
    substrate node (ngspice decides the same way). ``areab`` and ``areac``
    None default to ``area``.
    """

    collector: str = ""
    base: str = ""
    emitter: str = ""
    substrate: str = "0"
    area: float = 1.0
    areab: float | None = None
    areac: float | None = None
    ic: tuple[float, ...] = ()
    kind: ClassVar[str] = "bjt"

    @property
    def nodes(self) -> tuple[str, ...]:
        return (self.collector, self.base, self.emitter, self.substrate)


@dataclass(frozen=True, slots=True)
class Mosfet(_Device):
    """``Mname d g s b model [l=L] [w=W] [ad=A] [as=A] [pd=P] [ps=P] [nrd=N] [nrs=N] [m=M] [off] [ic=Vds,Vgs,Vbs] [temp=T | dtemp=D]``.

    ``length`` and ``width`` default to ngspice's DEFL and DEFW (100 um);
    ``area_source`` is the card's ``as=``. A non-zero ``ic=`` is also the
    first Newton guess of the operating point, as in ngspice's level 1.
    """

    drain: str = ""
    gate: str = ""
    source: str = ""
    bulk: str = ""
    length: float = 1e-4
    width: float = 1e-4
    area_drain: float = 0.0
    area_source: float = 0.0
    perimeter_drain: float = 0.0
    perimeter_source: float = 0.0
    squares_drain: float = 1.0
    squares_source: float = 1.0
    ic: tuple[float, ...] = ()
    kind: ClassVar[str] = "mosfet"

    @property
    def nodes(self) -> tuple[str, ...]:
        return (self.drain, self.gate, self.source, self.bulk)


@dataclass(frozen=True, slots=True)
class Jfet(_Device):
    """``Jname d g s model [area] [m=M] [off] [ic=Vds,Vgs] [temp=T | dtemp=D]``."""

    drain: str = ""
    gate: str = ""
    source: str = ""
    area: float = 1.0
    ic: tuple[float, ...] = ()
    kind: ClassVar[str] = "jfet"

    @property
    def nodes(self) -> tuple[str, ...]:
        return (self.drain, self.gate, self.source)


Semiconductor = Diode | Bjt | Mosfet | Jfet
