"""Subcircuit expansion: check the hierarchy, count it, then flatten it into elements.

Names follow DESIGN.md: the element ``R1`` of instance ``X1`` is ``X1.R1``,
its local node ``mid`` is ``X1.mid``, nested instances give ``X1.Xa.R1``;
ground (``0``, ``gnd``) and ``.global`` nodes keep their names. Element
references (F/H controls, K inductors) are prefixed the same way.

Before anything is expanded, the number of elements, instances and
parameter evaluations each definition yields is computed bottom-up, so a
hierarchy that would expand past ``Limits.max_elements``,
``Limits.max_instances`` or ``Limits.max_param_evaluations`` (10 levels of 10
instances, say) is refused at once.
"""

from __future__ import annotations

from typing import NamedTuple

from .bulk import PlainBlock, block_nodes, element_counter
from .conditionals import Conditional, every_item, taken
from .devices import BEHAVIOURAL_KINDS, DEVICE_KINDS, build_behavioural, build_device
from .diagnostics import Diagnostic, LimitError, NetlistError, Span, error, warning
from .element_store import Elements
from .elements import Element, Resistor, SubcircuitCall, two_terminal_builder
from .expressions import Expression
from .hierarchy import GROUND_NAMES, Definition
from .kinds import KIND_OF_CLASS, KINDS
from .laplace import rational_of
from .limits import Limits
from .models import Model, evaluate_model
from .parameter_trees import ParameterTrees
from .params import Scope
from .records import ELEMENT_KINDS, ElementCard, OptionsCard, TempCard, WaveformCard
from .resistor_models import model_defaults
from .resistors import Conditions
from .waveforms import PiecewiseLinear

__all__ = ["check_hierarchy", "flatten"]

_MAX_ERRORS = 100
#: element kind -> its fast constructor, for the kinds with two nodes and a value
_BUILDERS = {kind.name: two_terminal_builder(kind.cls) for kind in KINDS if kind.two_terminal}
#: the kinds `netc.netlist.devices` builds: their cards name models or carry expressions
_SPECIAL = DEVICE_KINDS | BEHAVIOURAL_KINDS


def _check_call(card: ElementCard, target: Definition, diagnostics: list[Diagnostic]) -> bool:
    """Check an ``X`` card against its subcircuit: the pin count, and the parameters it sets.

    As in ngspice 39, an instance may set any parameter the subcircuit
    defines, on its ``.subckt`` line or with a ``.param`` inside it; one it
    does not define is ignored (a warning here); and a subcircuit that
    defines none refuses instance parameters ("Mismatch: 0 formal but 1
    actual params").
    """
    fields = dict(card.fields)
    if len(card.nodes) != len(target.pins):
        diagnostics.append(error(card.span, f"{card.name}: subcircuit {target.name!r} has {len(target.pins)} pins "
                                 f"({' '.join(target.pins) or 'none'}) but the card connects {len(card.nodes)}"))  # fmt: skip
        return False
    params = fields["params"]
    if params and not target.params:
        diagnostics.append(error(params[0].span, f"{card.name}: subcircuit {target.name!r} has no parameters, but the "
                                 f"card sets {', '.join(repr(p.name) for p in params)}",
                                 "define them on its .subckt line or with .param inside it (ngspice refuses "
                                 "this card too)"))  # fmt: skip
        return False
    for param in params:
        if param.name not in target.params:
            known = ", ".join(sorted(target.params))
            diagnostics.append(warning(param.span, f"{card.name}: subcircuit {target.name!r} has no parameter "
                                       f"{param.name!r}; ignored, as ngspice ignores it", f"its parameters: {known}"))  # fmt: skip
    return True


class _Size(NamedTuple):
    """What one definition expands to, every instance below it included."""

    elements: int
    instances: int
    params: int  # parameter values evaluated
    depth: int  # instance levels below the definition


def check_hierarchy(top: Definition, diagnostics: list[Diagnostic], *, limits: Limits = Limits()):
    """Resolve every ``X`` card and count what the hierarchy expands to, without expanding it.

    Errors (undefined subcircuits, pin-count and parameter mismatches,
    recursion) are appended to ``diagnostics`` at the offending card.

    Returns
    -------
    (targets, count) : the definition each valid ``X`` card instantiates,
        keyed by ``id(card)``, and the number of elements after expansion

    Raises
    ------
    LimitError
        When the expansion would exceed ``limits.max_elements`` elements,
        ``limits.max_instances`` instances or ``limits.max_param_evaluations``
        parameter values, or nest deeper than ``limits.max_subckt_depth``
        instances; at the instance that crosses the limit.
    """
    targets: dict[int, Definition] = {}
    sizes: dict[int, _Size] = {}  # id(definition) -> its size

    def too_deep(chain) -> LimitError:
        message = f"{chain[-1][1].name}: subcircuit instances nest deeper than {limits.max_subckt_depth} levels"
        return LimitError(
            *diagnostics, error(chain[-1][1].span, message, "raise Limits.max_subckt_depth if the nesting is meant")
        )

    def check(card: ElementCard, total: _Size, inner: _Size) -> None:
        for field, limit, what in (
            ("elements", limits.max_elements, "elements"),
            ("instances", limits.max_instances, "subcircuit instances"),
            ("params", limits.max_param_evaluations, "parameter evaluations (each instance evaluates its subcircuit's parameters)"),
        ):  # fmt: skip
            if getattr(total, field) > limit:
                raise LimitError(*diagnostics, error(card.span, f"{card.name}: the circuit would expand to more than {limit} "
                                                     f"{what}; this instance alone adds {getattr(inner, field)}",
                                                     f"raise Limits.max_{field if field != 'params' else 'param_evaluations'} "
                                                     "if the circuit is really this large"))  # fmt: skip

    def visit(level: Definition, chain: list[tuple[Definition, ElementCard]]) -> _Size:
        if id(level) in sizes:
            if len(chain) + sizes[id(level)].depth > limits.max_subckt_depth:
                raise too_deep(chain)
            return sizes[id(level)]
        if len(chain) > limits.max_subckt_depth:
            raise too_deep(chain)
        _opamps_beside_a_subcircuit(level, diagnostics)
        total = sizes[id(level)] = walk(level.body, level, chain, _Size(0, 0, len(level.params), 0))
        return total

    def walk(items: list, level: Definition, chain: list, total: _Size) -> _Size:
        """``total`` grown by ``items`` of ``level``: a `Conditional` block by its largest branch."""
        calls = [(k, item) for k, item in enumerate(items) if type(item) is Conditional or type(item) is ElementCard
                 and item.kind == "subckt"]  # fmt: skip
        count = element_counter(items)
        after = 0  # the index after the last call counted
        for k, card in calls:
            total = total._replace(elements=total.elements + count(after, k))
            after = k + 1
            if type(card) is Conditional:
                grown = [walk(branch, level, chain, total) for _, branch in card.branches]
                total = _Size(*(max(values) for values in zip(*grown)))
                continue
            name = dict(card.fields)["subckt"]
            target = level.find(name)
            if target is None:
                diagnostics.append(
                    error(
                        card.span,
                        f"{card.name}: undefined subcircuit {name!r}",
                        "define it with .subckt ... .ends or .include its file",
                    )
                )
                continue
            levels = [d for d, _ in chain] + [level]
            if target in levels:
                loop = " -> ".join(d.name for d in levels[levels.index(target) :] + [target])
                diagnostics.append(error(card.span, f"{card.name}: subcircuit {target.name!r} contains itself ({loop})",
                                         "a subcircuit cannot instantiate itself, directly or through others"))  # fmt: skip
                continue
            if not _check_call(card, target, diagnostics):
                continue
            targets[id(card)] = target
            inner = visit(target, [*chain, (level, card)])
            inner = inner._replace(instances=inner.instances + 1)
            total = _Size(total.elements + inner.elements, total.instances + inner.instances,
                          total.params + inner.params, max(total.depth, inner.depth + 1))  # fmt: skip
            check(card, total, inner)
        return total._replace(elements=total.elements + count(after, len(items)))

    total = visit(top, [])
    return targets, total.elements


def _opamps_beside_a_subcircuit(level: Definition, diagnostics: list[Diagnostic]) -> None:
    """A warning at each ``E... opamp ...`` card that sees a subcircuit named ``opamp``.

    The card stays netc's op-amp: an E card never instantiates a subcircuit
    (in ngspice an X card does), and ngspice has no ``opamp`` keyword at all;
    but a deck with such a subcircuit probably meant to use it.
    """
    target = level.find("opamp")
    if target is None:
        return
    for card in every_item(level.body):
        if card.kind == "opamp":
            diagnostics.append(warning(card.span, f"{card.name}: this E card is netc's op-amp, not an instance of "
                                       f"subcircuit {target.name!r} (at {target.span})",
                                       f"to use the subcircuit write X{card.name[1:]} <pins> {target.name}"))  # fmt: skip


class _Flattener:
    def __init__(self, targets, global_nodes, diagnostics, limits, directives=()):
        self.directives = directives
        self.targets = targets
        self.global_nodes = global_nodes
        self.diagnostics = diagnostics
        self.limits = limits
        self.spelling: dict[str, str] = {}
        self.spelled: dict[str, str] = {}
        self.elements: list[Element] = []
        self.blocks: list[tuple[int, PlainBlock]] = []  # each block of plain cards, after how many of ``elements``
        self.instances: list[str] = []
        self.failed: set = set()
        self.warned: set = set()
        self.scope: Scope | None = None  # the top level's
        self._conditions: Conditions | None = None
        self.models: dict[str, Model] = {}  # lower-case circuit name -> the model, in order of first use
        self.resistor_models: dict[str, dict] = {}  # the same, for resistor models (parameters by canonical name)
        self.path: dict[int, tuple[str, Scope]] = {}  # id(definition) -> (prefix, scope) of its instance being expanded
        self.value_trees: dict[str, dict[str, Expression]] = {}  # top-level element (lower case) -> field -> expression

    @property
    def conditions(self) -> Conditions:
        """The circuit's temperature and nominal temperature: the last ``.temp`` or ``.options temp=``, ``tnom=``.

        Read on first use (only elements whose values depend on temperature
        ask); a value that cannot be evaluated is reported by
        `netc.netlist.assemble`, and 27 degrees C stand in for it here.
        """
        if self._conditions is None:
            temperature = nominal = Conditions().temperature
            for record in taken(self.directives, self.decider(self.scope, "")):
                settings = [("temp", v) for v in record.values[:1]] if isinstance(record, TempCard) else []
                if isinstance(record, OptionsCard):
                    settings = [(name, value) for name, value, _ in record.options if name in ("temp", "tnom")]
                for name, value in settings:
                    try:
                        value = self.scope.value(value, "") if isinstance(value, (float, Expression)) else None
                    except NetlistError:
                        value = None
                    if value is not None and name == "temp":
                        temperature = value
                    elif value is not None:
                        nominal = value
            self._conditions = Conditions(temperature, nominal)
        return self._conditions

    def warn(self, found: list[Diagnostic]) -> None:
        """Note warnings once per card and message (a subcircuit's cards repeat in every instance)."""
        for diagnostic in found:
            key = (diagnostic.span, diagnostic.message.split(": ", 1)[-1])
            if key not in self.warned:
                self.warned.add(key)
                self.diagnostics.append(diagnostic)

    def fail(self, exc: NetlistError) -> None:
        """Note the error once per card (a subcircuit's cards repeat in every instance); limits stop at once."""
        if isinstance(exc, LimitError):
            raise LimitError(*self.diagnostics, *exc.diagnostics)
        spans = {d.span for d in exc.diagnostics}
        if spans <= self.failed:
            return
        self.failed |= spans
        self.diagnostics.extend(exc.diagnostics)
        if len(self.failed) > _MAX_ERRORS:
            last = exc.diagnostics[-1].span
            raise NetlistError(
                *self.diagnostics, error(last, f"more than {_MAX_ERRORS} errors; stopping here", "fix these first")
            )

    def canon(self, name: str) -> str:
        """The circuit's spelling of node ``name``: the first one met, ``0`` for ground."""
        found = self.spelled.get(name)
        if found is None:
            key = name.lower()
            found = self.spelling.get(key)
            if found is None:
                found = "0" if key in GROUND_NAMES else name
                self.spelling[key] = found
            self.spelled[name] = found
        return found

    def waveform(self, card: WaveformCard, scope: Scope, what: str):
        args = [scope.value(a, what) for a in card.args]
        if card.cls is not PiecewiseLinear:
            return card.cls(*args)
        named = {key: scope.value(value, what) for key, value in card.named}
        times = tuple(args[0::2])
        for before, after in zip(times, times[1:]):
            if after < before:
                raise NetlistError.at(
                    card.span, f"{what}PWL times must not decrease ({after:g} s comes after {before:g} s)"
                )
        return PiecewiseLinear(times, tuple(args[1::2]), named.get("r"), named.get("td", 0.0))

    def model(self, level: Definition, name: str) -> Model | None:
        """The `Model` ``name`` as ``level`` sees it (named as the circuit names it), evaluated on first use;
        None if none."""
        found = level.find_model(name)
        if found is None:
            return None
        definition, card = found
        prefix, scope = self.path[id(definition)]
        circuit_name = prefix + card.name
        if circuit_name.lower() not in self.models:
            self.models[circuit_name.lower()] = evaluate_model(card, circuit_name, scope)
        return self.models[circuit_name.lower()]

    def special(self, card: ElementCard, scope: Scope, prefix: str, local, level: Definition) -> None:
        """A device or behavioural card (`netc.netlist.devices`)."""
        outer = (lambda n: n) if local is None else local
        try:
            if card.kind in DEVICE_KINDS:
                element = build_device(card, scope, prefix, lambda n: self.canon(outer(n)),
                                       lambda name: self.model(level, name))  # fmt: skip
            else:
                element = build_behavioural(card, scope, prefix, lambda n: self.canon(outer(n)), outer)
        except NetlistError as exc:
            self.fail(exc)
            return
        self.elements.append(element)

    def resistor_model(self, level: Definition, name: str, what: str, span: Span) -> dict | None:
        """The parameters of resistor model ``name`` as ``level`` sees it (`netc.netlist.resistor_models`),
        evaluated once per model and instance; None when ``level`` sees no model of that name."""
        found = level.find_model(name)
        if found is None:
            return None
        definition, card = found
        if card.type != "R":
            raise NetlistError.at(span, f"{what}{name!r} is a {card.type} model, not a resistor model (R)")
        prefix, scope = self.path[id(definition)]
        key = (prefix + card.name).lower()
        if key not in self.resistor_models:
            values, notes = model_defaults(evaluate_model(card, prefix + card.name, scope))
            self.warn(notes)
            self.resistor_models[key] = values
        return self.resistor_models[key]

    def _with_model(self, fields, level: Definition, what: str, span: Span) -> list:
        """A resistor card's fields with its model's parameters in ``model`` (or without a model)."""
        fields = dict(fields)
        named = fields.pop("model_or_value", None)
        if named is not None:  # a bare name: the model's when one is visible, else a parameter's
            model = self.resistor_model(level, named, what, span)
            if model is not None:
                del fields["resistance"]
                fields["model"] = model
        elif "model" in fields:
            model = self.resistor_model(level, fields["model"], what, span)
            if model is None:
                raise NetlistError.at(span, f"{what}no .model named {fields['model']!r}",
                                      f"define it with .model {fields['model']} R (...)")  # fmt: skip
            fields["model"] = model
        return list(fields.items())

    def element(self, card: ElementCard, scope: Scope, prefix: str, local, level: Definition) -> None:
        _, name, nodes, fields, refs, where = card
        cls, span = card.cls, Span(*where)
        what = f"{prefix}{name}: "
        try:
            if cls is Resistor and any(key in ("model", "model_or_value") for key, _ in fields):
                fields = self._with_model(fields, level, what, span)
            values = {}
            for key, value in fields:
                if type(value) is float or key == "model":
                    values[key] = value
                elif key == "waveform":
                    values[key] = self.waveform(value, scope, what)
                elif key == "transfer":  # a LAPLACE source's H(s), read in this scope
                    values[key] = rational_of(value, scope.lookup, what)
                else:
                    values[key] = scope.value(value, what)
                    if not prefix and isinstance(value, Expression):
                        self.value_trees.setdefault(name.lower(), {})[key] = value
            for key, ref in refs:
                values[key] = prefix + ref
            resolve = KIND_OF_CLASS[cls].resolve
            if resolve is not None:
                values, notes = resolve(values, self.conditions, what, span)
                self.warn(notes)
        except NetlistError as exc:
            self.fail(exc)
            return
        canon = self.canon
        names = [canon(n) for n in nodes] if local is None else [canon(local(n)) for n in nodes]
        self.elements.append(cls(prefix + name, *names, span=span, **values))

    def decider(self, scope: Scope, prefix: str):
        """Whether a ``.if`` condition holds in ``scope``; one that cannot be evaluated is an error, and false."""
        what = f"{prefix[:-1]}: " if prefix else ""

        def holds(condition) -> bool:
            try:
                return scope.value(condition, what) != 0
            except NetlistError as exc:
                self.fail(exc)
                return False

        return holds

    def expand(self, level: Definition, scope: Scope, prefix: str, local) -> None:
        spelled, canon, elements, classes, builders = self.spelled, self.canon, self.elements, ELEMENT_KINDS, _BUILDERS
        self.path[id(level)] = (prefix, scope)
        body = level.body
        if Conditional in map(type, body):  # (a C-level scan: big flat bodies have none)
            body = list(taken(body, self.decider(scope, prefix)))
        for card in body:
            if type(card) is PlainBlock:
                self.block(card)
                continue
            kind, name, nodes, fields, refs, where = card
            cls = classes[kind]
            if local is None and not refs and len(fields) == 1:
                key, value = fields[0]
                if type(value) is float and key == cls.value_field:
                    # the common top-level card: one number, in its class's value field, which follows the nodes
                    build = builders.get(kind)
                    if build is not None:
                        a, b = nodes
                        elements.append(
                            build(name, spelled.get(a) or canon(a), spelled.get(b) or canon(b), value, where)
                        )
                    else:
                        elements.append(
                            cls(name, *[spelled.get(n) or canon(n) for n in nodes], value, span=Span(*where))
                        )
                    continue
            if kind in _SPECIAL:
                self.special(card, scope, prefix, local, level)
                continue
            if cls is not SubcircuitCall:
                self.element(card, scope, prefix, local, level)
                continue
            target = self.targets.get(id(card))
            if target is None:
                continue
            name = prefix + card.name
            try:
                overrides = {p.name: scope.value(p.value, f"{name}: ") for p in dict(card.fields)["params"]
                             if p.name in target.params}  # fmt: skip
                inner = Scope({**target.params, **overrides}, scope, limits=self.limits, what=f"{name}: ")
            except NetlistError as exc:
                self.fail(exc)
                continue
            self.instances.append(name)
            outer = (lambda n: n) if local is None else local
            pins = {pin.lower(): outer(node) for pin, node in zip(target.pins, card.nodes)}
            self.expand(target, inner, f"{name}.", self._local(pins, f"{name}."))
            del self.path[id(target)]

    def block(self, block: PlainBlock) -> None:
        """A block of the top level's plain cards: its nodes spelled now, its elements (what the common top-level
        card above builds) kept as columns in their place (`netc.netlist.element_store.Elements`)."""
        block_nodes(block, self.spelled, self.spelling, GROUND_NAMES)
        self.blocks.append((len(self.elements), block))

    def _local(self, pins: dict[str, str], prefix: str):
        global_nodes = self.global_nodes

        def local(node: str) -> str:
            key = node.lower()
            if key in pins:
                return pins[key]
            return node if key in global_nodes else prefix + node

        return local


def flatten(top: Definition, targets: dict[int, Definition], global_nodes: frozenset[str],
            diagnostics: list[Diagnostic], *, limits: Limits = Limits(), directives: list = (),
            functions=None):  # fmt: skip
    """Expand the hierarchy into elements with hierarchical names.

    ``directives`` are the top level's (`build_hierarchy`): their ``.temp``
    and ``.options temp= tnom=`` set the temperature that temperature
    coefficients (``tc1=`` on R) are evaluated at. ``functions`` are what
    expressions call (a Monte Carlo run's; see `netc.netlist.params.Scope`).

    Returns
    -------
    (elements, spelling, instances, scope, models, trees) : the elements in netlist
        order (an `Elements` when the top level has blocks of plain cards, else a list); the nodes in order of first appearance, lower-case name -> the
        circuit's spelling (the first one met, ``0`` for ground); the
        hierarchical instance names; the top-level parameter scope; and the
        ``.model`` cards the devices use, evaluated (`netc.netlist.models`),
        in order of first use; and the top level's parameter definitions and
        element values written as expressions (`ParameterTrees`). Errors met on
        the way are appended to ``diagnostics``.
    """
    flattener = _Flattener(targets, global_nodes, diagnostics, limits, directives)
    try:
        scope = flattener.scope = Scope(top.params, None, limits=limits, functions=functions)
    except NetlistError as exc:
        flattener.fail(exc)
        return [], {}, [], Scope({}), [], ParameterTrees()
    flattener.expand(top, scope, "", None)
    trees = ParameterTrees.of(top.params, scope.values, flattener.value_trees)
    models = list(flattener.models.values())
    elements = flattener.elements
    if flattener.blocks:
        elements = Elements(elements, flattener.blocks, flattener.spelled)
    return elements, flattener.spelling, flattener.instances, scope, models, trees
