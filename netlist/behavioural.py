"""Behavioural sources: an output voltage or current that is an expression of node voltages and branch currents.

``Bname n+ n- V={expr}`` and ``Bname n+ n- I={expr}`` (ngspice's ``v=``/``i=``
without braces too), ``Ename n+ n- VALUE={expr}`` (``vol='expr'``),
``Gname n+ n- VALUE={expr}`` (``cur='expr'``) and the ``POLY(n)`` forms of E,
F, G and H all become one of two elements: `BehaviouralVoltage` (the output
fixes v(n+) - v(n-); its current is an MNA unknown, ``i(E1)``) or
`BehaviouralCurrent` (a current from n+ through the source to n-, as a G
source pushes it). The expression is a `Behaviour`: the tree of
`netc.netlist.expressions` with its parameters replaced by their values,
each ``v(n)`` and ``i(X)`` it reads replaced by a ``("control", k)`` leaf
that indexes `Behaviour.controls`, and ``time`` and ``temper`` kept as
``("time",)`` and ``("temper",)`` leaves (the operating point takes time 0).

A ``POLY(n)`` source is the SPICE2 polynomial of its n controls x1..xn
(voltage differences for E and G, currents of voltage sources for F and H):
``p0 + p1 x1 + ... + pn xn + p(n+1) x1^2 + p(n+2) x1 x2 + ... + pn+... xn^2 + x1^3 ...``,
every degree's products in lexicographic order of the indices
(``itertools.combinations_with_replacement``). As ngspice 39 reads it, a
``POLY(1)`` with one coefficient is the constant p0 (checked with ngspice -b).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from itertools import combinations_with_replacement
from typing import ClassVar, NamedTuple

from .diagnostics import Diagnostic, Span, error
from .elements import Element, _TwoTerminal

__all__ = [
    "Control",
    "Behaviour",
    "BehaviouralVoltage",
    "BehaviouralCurrent",
    "BEHAVIOURAL_CLASSES",
    "polynomial",
    "bind_controls",
    "TIME",
    "TEMPER",
]

#: the names an expression of a behavioural source reads as the simulation time [s] and temperature [degrees C]
TIME, TEMPER = "time", "temper"


class Control(NamedTuple):
    """A quantity a behavioural expression reads: ``("v", node)`` or ``("i", element)``, in the circuit's spelling."""

    kind: str
    name: str

    def __str__(self) -> str:
        return f"{self.kind}({self.name})"


@dataclass(frozen=True)
class Behaviour:
    """An expression of node voltages and branch currents, ready to evaluate.

    Attributes
    ----------
    text : str
        The expression as the card wrote it (or the POLY it stands for), for messages.
    tree : tuple
        The expression tree of `netc.netlist.expressions.Expression` with
        ``("control", k)``, ``("time",)`` and ``("temper",)`` leaves in place
        of probes and parameters (see the module docstring).
    controls : tuple of Control
        What the ``("control", k)`` leaves read, each once, in order of first use.
    """

    text: str
    tree: tuple
    controls: tuple[Control, ...]
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class BehaviouralVoltage(_TwoTerminal):
    """``Bname n+ n- V={expr}``, ``Ename n+ n- VALUE={expr}``, E/H ``POLY(n)``: v(n+) - v(n-) = expr [V].

    Its current i(B) flows from n+ through the source to n-, as a voltage source's.
    """

    behaviour: Behaviour | None = None
    kind: ClassVar[str] = "bvoltage"


@dataclass(frozen=True, slots=True)
class BehaviouralCurrent(_TwoTerminal):
    """``Bname n+ n- I={expr}``, ``Gname n+ n- VALUE={expr}``, G/F ``POLY(n)``: expr [A] from n+ through the source to n-."""

    behaviour: Behaviour | None = None
    kind: ClassVar[str] = "bcurrent"


#: the classes whose controls `bind_controls` binds
BEHAVIOURAL_CLASSES = frozenset({BehaviouralVoltage, BehaviouralCurrent})


def polynomial(coefficients: list[float], variables: list[tuple]) -> tuple:
    """The tree of the SPICE2 polynomial with ``coefficients`` p0, p1, ... of the ``variables`` x1, x2, ... (subtrees).

    Examples
    --------
    >>> x, y = ("control", 0), ("control", 1)
    >>> polynomial([7.0], [x])
    ('num', 7.0)
    >>> polynomial([0.0, 2.0, 0.0, 3.0], [x, y])  # 2 x + 3 x^2: p2 multiplies y, p3 x^2
    ('add', ('add', ('add', ('num', 0.0), ('mul', ('num', 2.0), ('control', 0), 0), 0), ('mul', ('num', 0.0), ('control', 1), 0), 0), ('mul', ('num', 3.0), ('mul', ('control', 0), ('control', 0), 0), 0), 0)
    """
    if len(variables) == 1 and len(coefficients) == 1:
        return ("num", coefficients[0])
    terms: list[tuple] = [("num", coefficients[0])]
    degree, index = 1, 1
    while index < len(coefficients):
        for product in combinations_with_replacement(range(len(variables)), degree):
            if index >= len(coefficients):
                break
            term = variables[product[0]]
            for k in product[1:]:
                term = ("mul", term, variables[k], 0)
            terms.append(("mul", ("num", coefficients[index]), term, 0))
            index += 1
        degree += 1
    tree = terms[0]
    for term in terms[1:]:
        tree = ("add", tree, term, 0)
    return tree


def bind_controls(elements: list[Element], spelling: dict[str, str], branch_names: set[str],
                  diagnostics: list[Diagnostic]) -> list[Element]:  # fmt: skip
    """The elements with each behavioural source's controls in the circuit's spelling.

    ``spelling`` maps lower-case node names to the circuit's; ``branch_names``
    are the lower-case names of the elements whose current is an MNA unknown
    (V, L, E, H and behavioural voltage sources): the only currents an
    expression may read, as in ngspice. An unknown node or a current that is
    not a branch is an error at the card (once per card).
    """
    import dataclasses

    by_name = {e.name.lower(): e.name for e in elements}
    result, seen = elements, set()
    for index, element in enumerate(elements):
        if type(element) not in BEHAVIOURAL_CLASSES:
            continue
        behaviour = element.behaviour
        bound = []
        for control in behaviour.controls:
            key = control.name.lower()
            if control.kind == "v":
                name = spelling.get(key)
                problem = (
                    None
                    if name is not None
                    else f"{element.name}: v({control.name}): no node {control.name!r} in the circuit"
                )
                hint = "a node an expression reads must be connected to an element"
            else:
                name = by_name.get(key) if key in branch_names else None
                problem = (
                    None
                    if name is not None
                    else (
                        f"{element.name}: i({control.name}): {control.name!r} is not a voltage source"
                        if key not in by_name
                        else f"{element.name}: i({control.name}): {by_name[key]} has no branch current"
                    )
                )
                hint = "an expression reads the current of a V, L, E, H or B V= source; add a 0 V source in series"
            if problem is not None:
                if (element.span, problem) not in seen:
                    seen.add((element.span, problem))
                    diagnostics.append(error(element.span, problem, hint))
                name = control.name
            bound.append(Control(control.kind, name))
        if tuple(bound) != behaviour.controls:
            if result is elements:
                result = list(elements)
            result[index] = dataclasses.replace(
                element, behaviour=dataclasses.replace(behaviour, controls=tuple(bound))
            )
    return result
