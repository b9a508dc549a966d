"""The card records arranged as a hierarchy: the top level and its ``.subckt`` definitions.

Definitions nest: a ``.subckt`` inside another is local to it, and an ``X``
card looks its subcircuit up in its own definition, then outwards to the top
level. ``.param`` cards belong to the level they are on.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field

from .diagnostics import Diagnostic, Span, error, warning
from .records import ElementCard, EndsCard, GlobalCard, ParamCard, ParamDef, Record, SubcktCard, TitleCard

__all__ = ["Definition", "build_hierarchy", "GROUND_NAMES"]

GROUND_NAMES = frozenset({"0", "gnd"})
_DIRECTIVE_NAMES = {
    "TranCard": ".tran", "AcCard": ".ac", "DcCard": ".dc", "OpCard": ".op", "IcCard": ".ic",
    "OutputsCard": ".print/.probe/.save", "OptionsCard": ".options", "TempCard": ".temp",
}  # fmt: skip


@dataclass(eq=False)
class Definition:
    """One level of the hierarchy; the top level has the empty name and no pins.

    Attributes
    ----------
    params : this level's parameters (subcircuit defaults, then its .param cards), lower-case names;
        an instance may set any of them, as in ngspice 39 (which moves a subcircuit's ``.param``
        cards onto its ``.subckt`` line): its value wins over the ``.param``, which wins over the default
    defaults : the ``.subckt`` line's parameter names (a ``.param`` may redefine them without a warning)
    body : element and ``X`` cards in order
    children : the definitions nested here, by lower-case name
    """

    name: str
    pins: tuple[str, ...]
    span: Span | None
    parent: Definition | None = None
    params: dict[str, ParamDef] = field(default_factory=dict)
    defaults: frozenset[str] = frozenset()
    body: list[ElementCard] = field(default_factory=list)
    children: dict[str, Definition] = field(default_factory=dict)

    def find(self, name: str) -> Definition | None:
        """The subcircuit ``name`` as seen from this level: local definitions first, then outwards."""
        key = name.lower()
        level = self
        while level is not None:
            if key in level.children:
                return level.children[key]
            level = level.parent
        return None


def _add_params(level: Definition, params: tuple[ParamDef, ...], diagnostics: list[Diagnostic]) -> None:
    for param in params:
        if param.name in level.params and param.name not in level.defaults:
            diagnostics.append(warning(
                param.span, f"parameter {param.name!r} is defined again; ngspice uses the last definition "
                "everywhere in its scope, also above this line"))  # fmt: skip
        level.params[param.name] = param


def build_hierarchy(records: list[Record], diagnostics: list[Diagnostic]):
    """Arrange ``records`` into the top-level `Definition`.

    Returns
    -------
    (top, directives, global_nodes) : the top level, the top-level directive
        records in order (analyses, outputs, options...), and the lower-case
        names of the nodes that are global (ground and ``.global``)
    """
    top = Definition("", (), None)
    stack = [top]
    directives: list[Record] = []
    global_nodes = set(GROUND_NAMES)
    for record in records:
        level = stack[-1]
        if type(record) is ElementCard:
            level.body.append(record)
        elif isinstance(record, ParamCard):
            _add_params(level, record.params, diagnostics)
        elif isinstance(record, SubcktCard):
            child = Definition(
                record.name, record.pins, record.span, level, defaults=frozenset(p.name for p in record.params)
            )
            _add_params(child, record.params, diagnostics)
            previous = level.children.get(record.name.lower())
            if previous is not None:
                diagnostics.append(error(record.span, f"subcircuit {record.name!r} is defined twice (first at {previous.span})",
                                         "rename one of them, or delete the copy"))  # fmt: skip
            for pin in [p for p, count in Counter(p.lower() for p in record.pins).items() if count > 1]:
                diagnostics.append(error(record.span, f".subckt {record.name}: pin {pin!r} is listed twice"))
            level.children[record.name.lower()] = child
            stack.append(child)
        elif isinstance(record, EndsCard):
            if len(stack) == 1:
                diagnostics.append(
                    error(record.span, ".ends without .subckt", "delete it, or add the .subckt line it closes")
                )
                continue
            if record.name is not None and record.name.lower() != level.name.lower():
                diagnostics.append(error(record.span, f".ends {record.name} closes .subckt {level.name}",
                                         f"write .ends {level.name}"))  # fmt: skip
            stack.pop()
        elif isinstance(record, GlobalCard):
            if len(stack) > 1:
                diagnostics.append(error(record.span, f".global inside .subckt {level.name}: put it at the top level"))
            global_nodes.update(node.lower() for node in record.nodes)
        elif len(stack) > 1 and not isinstance(record, TitleCard):
            word = _DIRECTIVE_NAMES.get(type(record).__name__, "directive")
            diagnostics.append(error(record.span, f"{word} inside .subckt {level.name}: put it at the top level"))
        else:
            directives.append(record)
    for level in stack[1:]:
        diagnostics.append(
            error(level.span, f".subckt {level.name} has no .ends", f"add .ends {level.name} after its last card")
        )
    return top, directives, frozenset(global_nodes)
