"""Device and behavioural cards to elements, as the hierarchy is flattened.

A device card's words after its fixed nodes are read here, where the
models the card sees are known: for a Q card, a first word that names a
visible model is the model, otherwise it is the substrate node and the
next word is the model (ngspice 39 decides the same way); the word after
the model is the area. A behavioural expression's parameters become
numbers, its ``v(n)`` and ``i(X)`` probes `netc.netlist.behavioural.Control`
leaves named in the flattened hierarchy (``X1.out``, ``X1.V1``), which
`netc.netlist.behavioural.bind_controls` then checks against the circuit.
"""

from __future__ import annotations

from collections.abc import Callable

from .behavioural import TEMPER, TIME, Behaviour, Control, polynomial
from .diagnostics import NetlistError, Span
from .expressions import Expression
from .functions import CONSTANTS
from .hierarchy import GROUND_NAMES
from .kinds import KIND_NAMED
from .models import Model
from .params import Scope
from .records import ElementCard

__all__ = ["build_device", "build_behavioural", "DEVICE_KINDS", "BEHAVIOURAL_KINDS"]

#: the kinds whose cards name a ``.model``
DEVICE_KINDS = frozenset(kind.name for kind in KIND_NAMED.values() if kind.models)
#: the kinds of behavioural sources
BEHAVIOURAL_KINDS = frozenset({"bvoltage", "bcurrent"})

#: name -> the `Model` (named as the circuit names it), or None when the card sees no such model
FindModel = Callable[[str], "Model | None"]
#: a MOSFET's instance parameters that ngspice 39 takes from its ``.model`` card where the instance gives
#: none (``.model nm NMOS(W=20u L=2u AS=3p)``; not M), by the card's word
_MOSFET_DEFAULTS = {"w": "width", "l": "length", "ad": "area_drain", "as": "area_source", "pd": "perimeter_drain",
                    "ps": "perimeter_source", "nrd": "squares_drain", "nrs": "squares_source"}  # fmt: skip


def build_device(card: ElementCard, scope: Scope, prefix: str, node: Callable[[str], str], find_model: FindModel):
    """The element of a D, Q, M or J card in the instance with ``prefix``.

    ``node`` turns a node written on the card into the circuit's node.

    Raises
    ------
    NetlistError
        At the card or word: no such model, a model of the wrong type, a
        word that is not an area, or a value that cannot be evaluated.
    """
    kind = KIND_NAMED[card.kind]
    span = Span(*card.where)
    what = f"{prefix}{card.name}: "
    fields = dict(card.fields)
    words = list(fields.pop("positional"))
    nodes = [node(n) for n in card.nodes]
    first = words.pop(0)
    found = find_model(first[0])
    if found is None and card.kind == "bjt" and words and find_model(words[0][0]) is not None:
        nodes.append(node(first[0]))  # the substrate node
        first = words.pop(0)
        found = find_model(first[0])
    if found is None:
        raise NetlistError.at(first[2], f"{what}no model named {first[0]!r}",
                              f"define it with .model {first[0]} {' or '.join(kind.models)}(...)")  # fmt: skip
    model, model_type = found.name, found.type
    if model_type not in kind.models:
        raise NetlistError.at(first[2], f"{what}model {first[0]!r} is a {model_type} model; {kind.letter} cards take "
                              f"{' or '.join(kind.models)} models")  # fmt: skip
    values = {key: _evaluate(value, scope, what) for key, value in fields.items()}
    if card.kind == "mosfet":
        given = {name.lower(): value for name, value in found.values().items()}
        for word, attribute in _MOSFET_DEFAULTS.items():
            if attribute not in values and isinstance(given.get(word), float):
                values[attribute] = given[word]
    if words:
        text, value, where = words.pop(0)
        if value is None or "area" not in {f.attribute for f in kind.fields}:
            raise NetlistError.at(where, f"{what}unexpected {text!r} after the model",
                                  f"write {kind.card}")  # fmt: skip
        values.setdefault("area", _evaluate(value, scope, what))
    if words:
        raise NetlistError.at(words[0][2], f"{what}unexpected {words[0][0]!r} after the area", f"write {kind.card}")
    attributes = dict(zip(kind.nodes, nodes))
    return kind.cls(prefix + card.name, model=model, span=span, **attributes, **values)


def _evaluate(value, scope: Scope, what: str):
    if isinstance(value, tuple):
        return tuple(scope.value(v, what) for v in value)
    if isinstance(value, bool):
        return value
    return scope.value(value, what)


def build_behavioural(card: ElementCard, scope: Scope, prefix: str, node: Callable[[str], str],
                      control: Callable[[str], str]):  # fmt: skip
    """The element of a behavioural card (B, E/G VALUE=, vol=, cur=, POLY) in the instance with ``prefix``.

    ``node`` turns a node written on the card into the circuit's node;
    ``control`` turns a node an expression reads into its name in the
    flattened hierarchy, without making it a node of the circuit
    (`netc.netlist.behavioural.bind_controls` checks that it is one).
    """
    kind = KIND_NAMED[card.kind]
    span = Span(*card.where)
    what = f"{prefix}{card.name}: "
    fields = dict(card.fields)
    controls: dict[Control, int] = {}

    def leaf(kind_: str, name: str) -> tuple:
        key = Control(kind_, name)
        return ("control", controls.setdefault(key, len(controls)))

    def voltage(a: str, b: str | None, offset: int = 0) -> tuple:
        plus = ("num", 0.0) if a.lower() in GROUND_NAMES else leaf("v", control(a))
        if b is None or b.lower() in GROUND_NAMES:
            return plus
        minus = leaf("v", control(b))
        return ("sub", plus, minus, offset) if plus != ("num", 0.0) else ("neg", minus)

    if "poly" in fields:
        source, words, coefficients = fields["poly"]
        if source == "v":
            variables = [voltage(words[k], words[k + 1]) for k in range(0, len(words), 2)]
        else:
            variables = [leaf("i", prefix + word) for word in words]
        numbers = [scope.value(c, what) for c in coefficients]
        tree = polynomial(numbers, variables)
        text = f"POLY({len(variables)}) {' '.join(words)} {' '.join(f'{c:g}' for c in numbers)}"
    else:
        expression: Expression = fields["expression"]
        tree = _bind(expression, scope, what, voltage, lambda name: leaf("i", prefix + name))
        text = expression.text
    behaviour = Behaviour(text, tree, tuple(controls), span)
    names = [node(n) for n in card.nodes]
    return kind.cls(prefix + card.name, *names, behaviour=behaviour, span=span)


def _bind(expression: Expression, scope: Scope, what: str, voltage, current) -> tuple:
    """``expression``'s tree with its parameters as numbers and its probes as control leaves (an explicit stack)."""
    locate = expression.locate

    def leaf(node: tuple) -> tuple:
        if node[0] == "num":
            return node
        if node[0] == "probe":
            _, kind, a, b, offset = node
            return voltage(a, b, offset) if kind == "v" else current(a)
        name, offset = node[1], node[2]
        value = scope.lookup(name)
        if value is not None:
            return ("num", value)
        if name in CONSTANTS:
            return ("num", CONSTANTS[name])
        if name in (TIME, TEMPER):
            return (name,)
        raise NetlistError.at(locate(offset), f"{what}undefined parameter {name!r} in {{{expression.text}}}",
                              "define it with .param; a behavioural source reads v(node), i(Vsource), time and temper")  # fmt: skip

    built: list[tuple] = []
    stack: list[tuple[tuple, bool]] = [(expression.tree, False)]
    while stack:
        node, ready = stack.pop()
        kind = node[0]
        if kind in ("num", "name", "probe"):
            built.append(leaf(node))
            continue
        children = (
            node[2]
            if kind == "call"
            else node[1:2]
            if kind in ("neg", "not")
            else node[1:4]
            if kind == "ternary"
            else node[1:3]
        )
        if not ready:
            stack.append((node, True))
            stack.extend((child, False) for child in reversed(children))
            continue
        parts = built[len(built) - len(children) :]
        del built[len(built) - len(children) :]
        if kind == "call":
            built.append(("call", node[1], tuple(parts), node[3]))
        elif kind in ("neg", "not"):
            built.append((kind, parts[0]))
        else:
            built.append((kind, *parts, node[-1]))
    (tree,) = built
    return tree
