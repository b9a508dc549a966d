"""Element names after flattening: duplicates, F/H controls and K couplings.

Names compare case-insensitively. A reference to another element (the
controlling source of F and H, the inductors of K) is rewritten in the
spelling of the element it names.
"""

from __future__ import annotations

import dataclasses

from .diagnostics import Diagnostic, error
from .elements import CCCS, CCVS, Element, Inductor, MutualInductance, VoltageSource

__all__ = ["check_references"]

_REFERRING = {CCCS, CCVS, MutualInductance}
_KIND_NAMES = {
    "resistor": "a resistor", "capacitor": "a capacitor", "inductor": "an inductor", "mutual": "a coupling",
    "vsource": "a voltage source", "isource": "a current source", "vcvs": "an E source", "vccs": "a G source",
    "cccs": "an F source", "ccvs": "an H source", "opamp": "an op-amp",
}  # fmt: skip


def _report(diagnostics: list[Diagnostic], seen: set, element: Element, message: str, hint: str | None = None) -> None:
    """One error per card: the cards of a subcircuit repeat in every instance."""
    if (element.span, message.split(":", 1)[-1]) in seen:
        return
    seen.add((element.span, message.split(":", 1)[-1]))
    diagnostics.append(error(element.span, message, hint))


def check_references(elements: list[Element], diagnostics: list[Diagnostic]) -> list[Element]:
    """Check names and references; return the elements with references in their target's spelling.

    Errors go to ``diagnostics``: a name used twice (at the second card), an
    F or H whose control is not a voltage source, a K that does not couple
    two different inductors or whose coupling factor exceeds 1 in size.
    """
    names = [element.name.lower() for element in elements]
    by_name: dict[str, Element] = dict(zip(reversed(names), reversed(elements)))  # the first of a name wins
    seen: set = set()
    if len(by_name) != len(elements):
        for key, element in zip(names, elements):
            first = by_name[key]
            if first is not element:
                _report(diagnostics, seen, element, f"{element.name}: the name is already used (at {first.span})",
                        "element names must be unique, in any case")  # fmt: skip
    result = elements
    for index in [k for k, element in enumerate(elements) if type(element) in _REFERRING]:
        element = elements[index]
        if isinstance(element, (CCCS, CCVS)):
            target = by_name.get(element.control.lower())
            if not isinstance(target, VoltageSource):
                what = f"is {_KIND_NAMES.get(target.kind, target.kind)}" if target is not None else "names no element"
                _report(diagnostics, seen, element, f"{element.name}: the controlling source {element.control!r} {what}",
                        "F and H sources sense the current through a voltage source; add a 0 V source in series")  # fmt: skip
            elif target.name != element.control:
                result = _replace(result, elements, index, control=target.name)
        elif isinstance(element, MutualInductance):
            targets = [by_name.get(element.inductor1.lower()), by_name.get(element.inductor2.lower())]
            for written, target in zip((element.inductor1, element.inductor2), targets):
                if not isinstance(target, Inductor):
                    what = (
                        f"is {_KIND_NAMES.get(target.kind, target.kind)}" if target is not None else "names no element"
                    )
                    _report(diagnostics, seen, element, f"{element.name}: {written!r} {what}; K couples two inductors")
            if all(isinstance(t, Inductor) for t in targets):
                if targets[0] is targets[1]:
                    _report(diagnostics, seen, element, f"{element.name}: couples {targets[0].name} with itself")
                elif (targets[0].name, targets[1].name) != (element.inductor1, element.inductor2):
                    result = _replace(result, elements, index, inductor1=targets[0].name, inductor2=targets[1].name)
            if abs(element.coupling) > 1:
                _report(diagnostics, seen, element, f"{element.name}: the coupling factor {element.coupling:g} is larger than 1 in size",
                        "|k| <= 1 for physical coupled inductors")  # fmt: skip
    return result


def _replace(result: list[Element], elements: list[Element], index: int, **changes) -> list[Element]:
    if result is elements:
        result = list(elements)
    result[index] = dataclasses.replace(elements[index], **changes)
    return result
