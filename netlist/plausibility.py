"""Element values SPICE accepts but a circuit rarely means: negative R, C or L, and coupled coils no magnet has.

ngspice builds such elements, and so does netc, but each one gets a warning
at its card: a negative R supplies power, and a negative C or L usually
makes the model unstable, so a sign typed by mistake should not pass
unseen. Cards inside a subcircuit are warned once, for their first
instance.

Coupled coils are warned about as ngspice 39 warns ("The Inductive System
... is not positive definite"), set by set. The magnetic energy of coils
carrying currents i is i^T L i / 2, which real coils never make negative:
their inductance matrix, M_jk = k_jk sqrt(|L_j L_k|) off the diagonal, is
positive semi-definite. With S = diag |L_j|, L = S^1/2 N S^1/2, where N
has the signs of the L_j on its diagonal and the coupling factors off it,
so L is positive semi-definite exactly when N is: the test is free of
units and of the spread of the inductances. For two coils it is |k| <= 1;
three or more can fail with every |k| < 1 (k12 = k13 = k23 = -0.9). k = 1
exactly is perfect coupling: singular, positive semi-definite, and quiet.
Such a set stores negative energy for some currents; the circuit is
non-physical, and even a resistive load gives its model a growing mode.
"""

from __future__ import annotations

from collections.abc import Sequence
from itertools import repeat
from operator import attrgetter, call, ge

from .diagnostics import Diagnostic, warning
from .element_store import Elements, classes_of
from .elements import Element, Inductor, MutualInductance
from .kinds import KINDS

__all__ = ["negative_value_warnings", "coupling_warnings"]

#: element class -> (what its value is, unit, what a negative value does), for the kinds warned about
_PASSIVE = {kind.cls: (kind.value, kind.unit, kind.negative) for kind in KINDS if kind.negative}

#: element class -> the getter of its value, for the kinds warned about
_VALUE_OF = {cls: attrgetter(value) for cls, (value, _, _) in _PASSIVE.items()}


def _no_value(element: Element) -> float:
    """What `negative_value_warnings` reads of an element it does not judge: no negative value."""
    return 0.0


_NO_VALUE = _no_value

#: eigenvalues of N down to this times its size are rounding of a singular (perfect) coupling
_RTOL = 1e-13


def negative_value_warnings(elements: list[Element]) -> list[Diagnostic]:
    """A warning at the card of every R, C or L whose value is negative.

    Examples
    --------
    >>> from netc.netlist.elements import Resistor
    >>> [d.message for d in negative_value_warnings([Resistor("R1", "1", "0", -50.0)])]
    ['R1: negative resistance (-50 ohm); accepted, as SPICE accepts it, but it supplies power instead of dissipating it']
    """
    if type(elements) is Elements and min(elements.block_values(), default=0.0) >= 0:
        elements = elements.objects  # (the blocks' cards have nothing to warn about: leave their objects unmade)
    values = map(call, map(_VALUE_OF.get, map(type, elements), repeat(_NO_VALUE)), elements)
    if all(map(ge, values, repeat(0.0))):  # (a C-level scan first: most circuits have no negative value)
        return []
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


def coupling_warnings(elements: Sequence[Element]) -> list[Diagnostic]:
    """A warning, at its first K card, for each set of coupled coils whose inductance matrix is not
    positive semi-definite (see the module's text); the K cards must name inductors of ``elements``.

    Examples
    --------
    >>> from netc.netlist.elements import Inductor, MutualInductance
    >>> coils = [Inductor("L1", "1", "0", 1e-6), Inductor("L2", "2", "0", 4e-6), MutualInductance("K1", "L1", "L2", 1.01)]
    >>> print(coupling_warnings(coils)[0].message.split(";")[0])
    K1: the inductance matrix of L1, L2 is not positive definite (|K1| = 1.01 > 1)
    """
    if MutualInductance not in classes_of(elements):  # (MutualInductance has no subclasses)
        return []
    coils = {e.name.lower(): e for e in elements if isinstance(e, Inductor)}
    cards = [
        e
        for e in elements
        if isinstance(e, MutualInductance) and e.inductor1.lower() in coils and e.inductor2.lower() in coils
    ]
    order = {name: i for i, name in enumerate(coils)}
    found, seen = [], set()
    for group in _groups(cards):
        members = sorted({name.lower() for k in group for name in (k.inductor1, k.inductor2)}, key=order.__getitem__)
        inductors = [coils[name] for name in members]
        smallest = _smallest_eigenvalue(group, inductors)
        if smallest >= -_RTOL * len(members):
            continue
        key = (tuple(k.span for k in group), tuple(k.coupling for k in group), tuple(e.inductance for e in inductors))
        if key in seen:  # the same cards with the same values: another instance of one subcircuit
            continue
        seen.add(key)
        found.append(_warning(group, inductors, smallest))
    return found


def _groups(cards: list[MutualInductance]) -> list[list[MutualInductance]]:
    """The K cards of each set of coils joined by couplings, each set in card order."""
    parent: dict[str, str] = {}

    def root(name: str) -> str:
        while parent.setdefault(name, name) != name:
            parent[name] = parent[parent[name]]
            name = parent[name]
        return name

    for k in cards:
        parent[root(k.inductor1.lower())] = root(k.inductor2.lower())
    groups: dict[str, list[MutualInductance]] = {}
    for k in cards:
        groups.setdefault(root(k.inductor1.lower()), []).append(k)
    return list(groups.values())


def _smallest_eigenvalue(group: list[MutualInductance], inductors: list[Inductor]) -> float:
    """The smallest eigenvalue of N: the signs of the inductances on the diagonal, the summed coupling
    factors off it (a coil of zero inductance has no energy and drops out).

    numpy is imported here, for coupled coils only: reading a netlist (``netc check``) needs it nowhere else.
    """
    import numpy as np

    place = {e.name.lower(): i for i, e in enumerate(inductors)}
    matrix = np.diag(np.sign([e.inductance for e in inductors]))
    for k in group:
        i, j = place[k.inductor1.lower()], place[k.inductor2.lower()]
        matrix[i, j] += k.coupling
        matrix[j, i] += k.coupling
    live = [i for i, e in enumerate(inductors) if e.inductance != 0]
    return float(np.linalg.eigvalsh(matrix[np.ix_(live, live)])[0]) if live else 0.0


def _warning(group: list[MutualInductance], inductors: list[Inductor], smallest: float) -> Diagnostic:
    negative = [e.name for e in inductors if e.inductance < 0]
    large = [f"|{k.name}| = {abs(k.coupling):g} > 1" for k in group if abs(k.coupling) > 1]
    reasons = [f"{name} < 0" for name in negative] + large
    why = ", ".join(reasons) if reasons else f"the smallest eigenvalue of its normalized form is {smallest:.3g}"
    others = ", ".join(f"{k.name} at {k.span}" if k.span is not None else k.name for k in group[1:])
    message = (
        f"{', '.join(k.name for k in group)}: the inductance matrix of {', '.join(e.name for e in inductors)} is "
        f"not positive definite ({why}); accepted, as ngspice accepts it, but the coils store negative energy "
        f"for some currents: the circuit is non-physical and its model has unstable (growing) modes"
        + (f" (the other cards: {others})" if others else "")
    )
    if negative:
        hint = "a negative inductance makes every coupled set it belongs to indefinite; check its sign"
    elif large or len(inductors) < 3:
        hint = "|k| <= 1 for real coupled coils"
    else:
        hint = (
            "the coupling factors of three or more coils are not free: with k12 and k23 given, k13 "
            "must lie within k12 k23 +- sqrt((1 - k12^2) (1 - k23^2)); lower the size of one of them"
        )
    return warning(group[0].span, message, hint)
