"""Element values SPICE accepts but a circuit rarely means: negative resistance, capacitance or inductance.

ngspice builds such elements without a word, and so does netc, but each one
gets a warning at its card: a negative R supplies power, and a negative C or
L usually makes the model unstable, so a sign typed by mistake should not
pass unseen. Cards inside a subcircuit are warned once, for their first
instance.
"""

from __future__ import annotations

from .diagnostics import Diagnostic, warning
from .elements import Element
from .kinds import KINDS

__all__ = ["negative_value_warnings"]

#: element class -> (what its value is, unit, what a negative value does), for the kinds warned about
_PASSIVE = {kind.cls: (kind.value, kind.unit, kind.negative) for kind in KINDS if kind.negative}


def negative_value_warnings(elements: list[Element]) -> list[Diagnostic]:
    """A warning at the card of every R, C or L whose value is negative.

    Examples
    --------
    >>> from netc.netlist.elements import Resistor
    >>> [d.message for d in negative_value_warnings([Resistor("R1", "1", "0", -50.0)])]
    ['R1: negative resistance (-50 ohm); accepted, as SPICE accepts it, but it supplies power instead of dissipating it']
    """
    found: list[Diagnostic] = []
    seen = set()
    for element in elements:
        kind = _PASSIVE.get(type(element))
        if kind is None or getattr(element, kind[0]) >= 0:  # the field itself: Element.value is a slower property
            continue
        if element.span is not None and element.span in seen:
            continue
        seen.add(element.span)
        quantity, unit, effect = kind
        found.append(warning(element.span, f"{element.name}: negative {quantity} ({element.value:g} {unit}); accepted, "
                             f"as SPICE accepts it, but {effect}", "check the sign if a passive part was meant"))  # fmt: skip
    return found
