"""The lossless transmission line ``T``: its element and the values its card gives.

``Tname n1 n2 n3 n4 Z0=z TD=t`` (or ``F=f [NL=nl]``, the delay TD = NL / F
with NL = 0.25 by default, a quarter wave at F) ``[IC=v1,i1,v2,i2]``, as
ngspice reads it (``src/spicelib/devices/tra/``). Port 1 is (n1, n2), port 2
(n3, n4); each port's current flows into its first node. The line is the
method of characteristics' two-port: with V_k and I_k the port voltages and
currents, and D the delay e^{-s TD},

    V1 - Z0 I1 = D (V2 + Z0 I2),    V2 - Z0 I2 = D (V1 + Z0 I1):

each port is Z0 in series with the wave that left the other port TD ago.
At DC (D = 1) that is V1 = V2 and I1 = -I2, the through connection
ngspice's ``tra`` loads there. The MNA gives it two current unknowns,
``i(T1)`` (port 1) and ``i(T1.2)`` (port 2); ``netc.compiler.mna.delays``
stamps it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

from .diagnostics import Diagnostic, NetlistError, Span
from .elements import _TwoTerminal

__all__ = ["TransmissionLine", "line_values", "without_delays", "DEFAULT_NL"]

#: the normalized length NL when the card gives F= alone (ngspice's default: a quarter wave)
DEFAULT_NL = 0.25


@dataclass(frozen=True, slots=True)
class TransmissionLine(_TwoTerminal):
    """``Tname n1 n2 n3 n4 Z0=z TD=t``: a lossless line of characteristic impedance ``z0`` [ohm] and delay ``td`` [s].

    ``v1``, ``i1``, ``v2``, ``i2`` are the initial port voltages and
    currents (``IC=v1,i1,v2,i2``) a transient with ``uic`` starts from.
    """

    p2_pos: str
    p2_neg: str
    z0: float
    td: float | None = None
    v1: float = 0.0
    i1: float = 0.0
    v2: float = 0.0
    i2: float = 0.0
    kind: ClassVar[str] = "tline"
    value_field: ClassVar[str] = "z0"

    def __post_init__(self):
        """Refuse what no line is, at the card: Z0 not positive, no delay (neither TD= nor F=) or one not positive."""
        if not (self.z0 > 0 and math.isfinite(self.z0)):
            raise NetlistError.at(self.span, f"{self.name}: Z0={self.z0:g} must be positive and finite")
        if self.td is None:
            raise NetlistError.at(self.span, f"{self.name}: the line needs its delay: TD=, or F= (with NL=, 0.25 "
                                  "by default)", "e.g. TD=1n, or F=100meg NL=0.5 for a half wave at 100 MHz")  # fmt: skip
        if not (self.td > 0 and math.isfinite(self.td)):
            raise NetlistError.at(self.span, f"{self.name}: the delay {self.td:g} s must be positive and finite",
                                  "a line of no delay is a wire: connect the ports directly")  # fmt: skip

    @property
    def nodes(self) -> tuple[str, ...]:
        return (self.n_pos, self.n_neg, self.p2_pos, self.p2_neg)


def line_values(values: dict, conditions, what: str, span: Span | None) -> tuple[dict, list[Diagnostic]]:
    """The line's fields from its card's values: the delay from F= and NL= when TD= is not given.

    (`TransmissionLine` itself refuses a Z0 or a delay that is not positive.)

    Raises
    ------
    NetlistError
        At ``span`` when Z0= is missing, or F= is not positive and finite.

    Examples
    --------
    >>> line_values({"z0": 50.0, "frequency": 1e6}, None, "T1: ", None)
    ({'z0': 50.0, 'td': 2.5e-07}, [])
    """
    found = dict(values)
    if "z0" not in found:
        raise NetlistError.at(span, f"{what}the line needs its characteristic impedance Z0=", "e.g. Z0=50")
    frequency, length = found.pop("frequency", None), found.pop("nl", None)
    if "td" not in found and frequency is not None:
        if not (frequency > 0 and math.isfinite(frequency)):
            raise NetlistError.at(span, f"{what}F={frequency:g} must be positive and finite")
        found["td"] = (DEFAULT_NL if length is None else length) / frequency
    return found, []


def without_delays(circuit):
    """``circuit`` with every line replaced by its delay-free part: the ideal 1:1 two-port V1 = V2, I1 = -I2.

    A VCVS ``T1`` (so that i(T1) is still port 1's current) and a CCCS
    ``T1.F`` driven by it, the textbook ideal transformer of ratio 1: what
    the line is at DC, and the rational part of a transfer function from
    which the line's delay factors out (``netc.compiler.delayed_transfer``).
    """
    import dataclasses

    from .elements import CCCS, VCVS

    elements = []
    for e in circuit.elements:
        if type(e) is TransmissionLine:
            elements += [VCVS(e.name, e.n_pos, e.n_neg, e.p2_pos, e.p2_neg, 1.0, span=e.span),
                         CCCS(f"{e.name}.F", e.p2_neg, e.p2_pos, e.name, 1.0, span=e.span)]  # fmt: skip
        else:
            elements.append(e)
    return dataclasses.replace(circuit, elements=tuple(elements))
