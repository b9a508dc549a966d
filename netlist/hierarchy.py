"""The card records arranged as a hierarchy: the top level and its ``.subckt`` definitions.

Definitions nest: a ``.subckt`` inside another is local to it, and an ``X``
card looks its subcircuit up in its own definition, then outwards to the top
level. ``.param`` cards belong to the level they are on. A ``.if`` ...
``.endif`` block becomes a `netc.netlist.conditionals.Conditional` among
its level's cards (and among the top-level directives), decided when the
level is instantiated; ``.param`` and ``.subckt`` inside it count whatever
the condition, as in ngspice. ``.model`` cards belong to the level they are
on, like ``.param``: a device finds its model in its own subcircuit, then
outwards to the top level (`Definition.find_model`).
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field

from .bulk import PlainBlock
from .conditionals import Conditional
from .diagnostics import Diagnostic, Span, error, warning
from .records import (
    ConditionCard,
    ElementCard,
    EndsCard,
    GlobalCard,
    ModelCard,
    ParamCard,
    ParamDef,
    Record,
    SubcktCard,
    TitleCard,
)

__all__ = ["Definition", "build_hierarchy", "GROUND_NAMES"]

GROUND_NAMES = frozenset({"0", "gnd"})
_DIRECTIVE_NAMES = {
    "TranCard": ".tran", "AcCard": ".ac", "DcCard": ".dc", "OpCard": ".op", "IcCard": ".ic",
    "OutputsCard": ".print/.probe/.save", "OptionsCard": ".options", "TempCard": ".temp",
    "NodesetCard": ".nodeset",
    "AnalysisCard": ".noise/.sens/.tf/.pz",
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
    body : element and ``X`` cards in order, and `Conditional` blocks of them (and, at the top
        level, `netc.netlist.bulk.PlainBlock` runs of plain cards)
    children : the definitions nested here, by lower-case name
    models : the ``.model`` cards of this level, by lower-case name
    """

    name: str
    pins: tuple[str, ...]
    span: Span | None
    parent: Definition | None = None
    params: dict[str, ParamDef] = field(default_factory=dict)
    defaults: frozenset[str] = frozenset()
    body: list[ElementCard] = field(default_factory=list)
    children: dict[str, Definition] = field(default_factory=dict)
    models: dict[str, ModelCard] = field(default_factory=dict)

    def find_model(self, name: str) -> tuple[Definition, ModelCard] | None:
        """The ``.model`` card ``name`` as seen from this level, and the level that holds it; None if none."""
        key = name.lower()
        level = self
        while level is not None:
            if key in level.models:
                return level, level.models[key]
            level = level.parent
        return None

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


class _Block:
    """An open ``.if`` block: its branches so far, as (condition, cards, directives)."""

    __slots__ = ("card", "branches", "has_else")

    def __init__(self, card: ConditionCard):
        self.card = card
        self.branches: list[tuple] = [(card.condition, [], [])]
        self.has_else = False


def _unconditional(record, blocks: list[_Block], diagnostics: list[Diagnostic]) -> None:
    """A warning for a definition inside an open ``.if`` block, which ngspice reads whatever the condition."""
    if blocks:
        words = {ParamCard: ".param", SubcktCard: ".subckt", ModelCard: ".model"}
        word = words.get(type(record), ".global")
        diagnostics.append(warning(record.span, f"{word} inside .if (at {blocks[-1].card.span}) counts whatever the "
                                   "condition, as ngspice 39 reads it", "move it out of the .if block"))  # fmt: skip


def _where(blocks: list[_Block], body: list, directives: list) -> tuple[list, list]:
    """Where cards and directives go now: the branch of the innermost open block, else the level's own lists."""
    return (blocks[-1].branches[-1][1], blocks[-1].branches[-1][2]) if blocks else (body, directives)


def _condition(record: ConditionCard, blocks: list[_Block], body: list, directives: list,
               diagnostics: list[Diagnostic]) -> None:  # fmt: skip
    """Open, continue or close a block with a ``.if``, ``.elseif``, ``.else`` or ``.endif`` card."""
    keyword = record.keyword
    if keyword == ".if":
        blocks.append(_Block(record))
        return
    if not blocks:
        diagnostics.append(error(record.span, f"{keyword} without .if", "a conditional block starts with .if (...)"))
        return
    block = blocks[-1]
    if keyword == ".endif":
        blocks.pop()
        for index, container in enumerate(_where(blocks, body, directives)):
            branches = tuple((condition, parts[index]) for condition, *parts in block.branches)
            if any(items for _, items in branches):
                container.append(Conditional(branches, block.card.span))
    elif block.has_else:
        diagnostics.append(error(record.span, f"{keyword} after the .else of the .if at {block.card.span}",
                                 "the .else branch comes last in its block"))  # fmt: skip
    else:
        block.branches.append((record.condition, [], []))
        block.has_else = keyword == ".else"


def build_hierarchy(records: list[Record], diagnostics: list[Diagnostic]):
    """Arrange ``records`` into the top-level `Definition`.

    Returns
    -------
    (top, directives, global_nodes) : the top level, the top-level directive
        records in order (analyses, outputs, options..., and `Conditional`
        blocks of them), and the lower-case names of the nodes that are
        global (ground and ``.global``)
    """
    top = Definition("", (), None)
    stack = [top]
    opened: list[list[_Block]] = [[]]  # the open .if blocks of each level of the stack, innermost last
    directives: list[Record] = []
    global_nodes = set(GROUND_NAMES)
    for record in records:
        level, blocks = stack[-1], opened[-1]
        if type(record) is ElementCard:  # the common case first
            (blocks[-1].branches[-1][1] if blocks else level.body).append(record)
        elif type(record) is PlainBlock:  # the top level's own cards stay one block; elsewhere, its cards
            if blocks or len(stack) > 1:
                (blocks[-1].branches[-1][1] if blocks else level.body).extend(record.records())
            else:
                level.body.append(record)
        elif isinstance(record, ConditionCard):
            _condition(record, blocks, level.body, directives, diagnostics)
        elif isinstance(record, ParamCard):
            _unconditional(record, blocks, diagnostics)
            _add_params(level, record.params, diagnostics)
        elif isinstance(record, ModelCard):
            _unconditional(record, blocks, diagnostics)
            previous = level.models.get(record.name.lower())
            if previous is not None:
                diagnostics.append(warning(record.span, f".model {record.name} is defined again (first at "
                                           f"{previous.span}); the last definition counts, as in ngspice"))  # fmt: skip
            level.models[record.name.lower()] = record
        elif isinstance(record, SubcktCard):
            _unconditional(record, blocks, diagnostics)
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
            opened.append([])
        elif isinstance(record, EndsCard):
            if len(stack) == 1:
                diagnostics.append(
                    error(record.span, ".ends without .subckt", "delete it, or add the .subckt line it closes")
                )
                continue
            if record.name is not None and record.name.lower() != level.name.lower():
                diagnostics.append(error(record.span, f".ends {record.name} closes .subckt {level.name}",
                                         f"write .ends {level.name}"))  # fmt: skip
            for block in blocks:
                diagnostics.append(error(block.card.span, f".if has no .endif before .ends {level.name}",
                                         "close the block with .endif inside the subcircuit"))  # fmt: skip
            stack.pop()
            opened.pop()
        elif isinstance(record, GlobalCard):
            if len(stack) > 1:
                diagnostics.append(error(record.span, f".global inside .subckt {level.name}: put it at the top level"))
            _unconditional(record, blocks, diagnostics)
            global_nodes.update(node.lower() for node in record.nodes)
        elif len(stack) > 1 and not isinstance(record, TitleCard):
            word = _DIRECTIVE_NAMES.get(type(record).__name__, "directive")
            diagnostics.append(error(record.span, f"{word} inside .subckt {level.name}: put it at the top level"))
        else:
            _where(blocks, level.body, directives)[1].append(record)
    for level in stack[1:]:
        diagnostics.append(
            error(level.span, f".subckt {level.name} has no .ends", f"add .ends {level.name} after its last card")
        )
    for block in (block for blocks in opened for block in blocks):
        diagnostics.append(error(block.card.span, ".if has no .endif", "close the block with .endif"))
    return top, directives, frozenset(global_nodes)
