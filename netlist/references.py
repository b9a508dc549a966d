"""Element names after flattening: duplicates, F/H controls and K couplings.

Names compare case-insensitively. A reference to another element (the
controlling source of F and H, the inductors of K) is rewritten in the
spelling of the element it names.
"""

from __future__ import annotations

import dataclasses
from operator import attrgetter

from .diagnostics import Diagnostic, error
from .element_store import Elements, classes_of
from .elements import Element, MutualInductance
from .kinds import KIND_NAMED, KINDS

__all__ = ["check_references"]

#: the classes whose cards name other elements
_REFERRING = frozenset(kind.cls for kind in KINDS if kind.refs and not kind.instance)


def _is(target: Element) -> str:
    """``is a resistor``: what ``target`` is, for a message."""
    return f"is {KIND_NAMED[target.kind].article}"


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
    two different inductors. Coupling factors are judged with the coils they
    couple (`netc.netlist.plausibility.coupling_warnings`).
    """
    if type(elements) is Elements:
        names = elements.names()
        if len(set(map(str.lower, names))) == len(names) and _REFERRING.isdisjoint(elements.classes()):
            return elements  # (the common big circuit: nothing to report or rewrite, its blocks' objects unmade)
    names = list(map(str.lower, map(attrgetter("name"), elements)))
    by_name: dict[str, Element] = dict(zip(reversed(names), reversed(elements)))  # the first of a name wins
    seen: set = set()
    if len(by_name) != len(elements):
        for key, element in zip(names, elements):
            first = by_name[key]
            if first is not element:
                _report(diagnostics, seen, element, f"{element.name}: the name is already used (at {first.span})",
                        "element names must be unique, in any case")  # fmt: skip
    result = elements
    referring = [] if _REFERRING.isdisjoint(classes_of(elements)) else elements  # (a C-level scan first)
    for index in [k for k, element in enumerate(referring) if type(element) in _REFERRING]:
        element = elements[index]
        refs = KIND_NAMED[element.kind].refs
        written = [getattr(element, field.attribute) for field in refs]
        targets = [by_name.get(name.lower()) for name in written]
        for field, name, target in zip(refs, written, targets):
            if target is None or target.kind != field.target:
                what = _is(target) if target is not None else "names no element"
                if isinstance(element, MutualInductance):
                    _report(diagnostics, seen, element, f"{element.name}: {name!r} {what}; K couples two inductors")
                else:
                    _report(diagnostics, seen, element, f"{element.name}: the controlling source {name!r} {what}",
                            "F and H sources sense the current through a voltage source; add a 0 V source in series")  # fmt: skip
        if all(t is not None and t.kind == f.target for f, t in zip(refs, targets)):
            if len(targets) == 2 and targets[0] is targets[1]:
                _report(diagnostics, seen, element, f"{element.name}: couples {targets[0].name} with itself")
            elif [t.name for t in targets] != written:
                spelled = {field.attribute: target.name for field, target in zip(refs, targets)}
                result = _replace(result, elements, index, **spelled)
    return result


def _replace(result: list[Element], elements: list[Element], index: int, **changes) -> list[Element]:
    if result is elements:
        result = list(elements)
    result[index] = dataclasses.replace(elements[index], **changes)
    return result
