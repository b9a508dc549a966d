"""IC= on a capacitor or an inductor that a ``.tran`` without ``uic`` ignores.

ngspice 39 reads ``C1 a 0 1u IC=5`` but uses the value only when the
transient is run with ``uic``: otherwise it starts from the DC operating
point, where a capacitor is open and an inductor a short, and the IC= has
no effect at all (``.tran 0.1m 1m`` on R1 || C1 with IC=5 gives v = 0
throughout). netc's transient does the same, so a student who expects the
discharge curve sees zeros; each such element gets a warning at its card.
"""

from __future__ import annotations

from .circuit import Circuit, Transient, stored_elements
from .diagnostics import Diagnostic, warning
from .element_store import Elements
from .elements import Capacitor, Inductor

__all__ = ["ignored_ic_warnings"]


def ignored_ic_warnings(circuit: Circuit) -> list[Diagnostic]:
    """A warning at every capacitor or inductor with IC= when the first ``.tran`` lacks ``uic``.

    Cards inside a subcircuit are warned once, for their first instance.
    """
    tran = next((a for a in circuit.analyses if isinstance(a, Transient)), None)
    if tran is None or tran.uic:
        return []
    where = f" (line {tran.span.line})" if tran.span is not None else ""
    found: list[Diagnostic] = []
    seen = set()
    elements = stored_elements(circuit)
    if type(elements) is Elements:
        elements = elements.objects  # (a block's plain C and L cards have no IC=: leave their objects unmade)
    for element in elements:
        if not isinstance(element, Capacitor | Inductor) or element.ic is None:
            continue
        if element.span is not None and element.span in seen:
            continue
        seen.add(element.span)
        quantity = "voltage" if isinstance(element, Capacitor) else "current"
        found.append(
            warning(
                element.span,
                f"{element.name}: IC={element.ic:g} is ignored: the .tran{where} has no uic, and without uic "
                f"ngspice (and netc) start from the DC operating point, not from the initial {quantity}",
                "add uic at the end of the .tran card (.tran TSTEP TSTOP uic) to start from IC=",
            )
        )
    return found
