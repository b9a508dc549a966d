"""Parameter scopes: ``.param`` and subcircuit parameters, evaluated the way ngspice does.

ngspice's numparam, checked with ngspice 39:

* within one scope a name has one definition, the last one, used everywhere
  in the scope (even above it), and definitions may refer to ones below
  them: ``.param b={a*2}`` then ``.param a=3k`` gives b = 6000;
* scoping is dynamic: a subcircuit sees its own parameters, then those of
  the instance that placed it, up to the top level;
* a cycle (``.param a={b} b={a}``) is an error.

Each scope is evaluated completely when it is created, in dependency order,
so that every error surfaces whether or not a card uses the parameter.
"""

from __future__ import annotations

from collections.abc import Mapping

from .diagnostics import Diagnostic, LimitError, NetlistError, Span
from .expressions import Expression, evaluate
from .limits import Limits
from .records import ParamDef, Value

__all__ = ["Scope"]


class Scope:
    """The parameters visible at one level of the hierarchy.

    Parameters
    ----------
    definitions : name (lower case) -> its definition, or an already known value
    parent : the scope of the instance that placed this one (None at the top)
    limits : ``max_param_depth`` bounds chains of parameters referring to parameters
    what : names the place in messages (``"X1: "``)
    functions : the functions expressions call, at the top level (None: `netc.netlist.functions.FUNCTIONS`);
        a child scope takes its parent's

    Warnings met while evaluating (underflow) gather in ``notes``, shared
    with the parent scope and keyed by position, so a card repeated in a
    thousand instances is warned once; `take_notes` collects them.

    Raises
    ------
    NetlistError
        For a cycle, an undefined name or an expression that cannot be evaluated.
    LimitError
        For a chain of references longer than ``limits.max_param_depth``.
    """

    __slots__ = ("parent", "values", "notes", "functions")

    def __init__(self, definitions: Mapping[str, ParamDef | float], parent: Scope | None = None, *,
                 limits: Limits = Limits(), what: str = "", functions: Mapping | None = None):  # fmt: skip
        self.parent = parent
        self.values: dict[str, float] = {}
        self.notes: dict[Span, Diagnostic] = parent.notes if parent is not None else {}
        #: the functions expressions call (a Monte Carlo run's draw), shared with the parent scope
        self.functions = parent.functions if parent is not None else functions
        if definitions:
            self._evaluate_all(definitions, limits, what)

    def lookup(self, name: str) -> float | None:
        """The value of parameter ``name`` (lower case), searching outwards; None when undefined."""
        scope = self
        while scope is not None:
            value = scope.values.get(name)
            if value is not None:
                return value
            scope = scope.parent
        return None

    def value(self, value: Value, what: str = "") -> float:
        """A card value in this scope: numbers pass through, expressions are evaluated."""
        if type(value) is float:
            return value
        return evaluate(value, self.lookup, what=what, notes=self.notes, functions=self.functions)

    def take_notes(self) -> list[Diagnostic]:
        """The warnings gathered so far by this scope and its relatives, which are then forgotten."""
        found = list(self.notes.values())
        self.notes.clear()
        return found

    def _evaluate_all(self, definitions: Mapping[str, ParamDef | float], limits: Limits, what: str) -> None:
        done = self.values
        for name, definition in definitions.items():
            if not isinstance(definition, ParamDef):
                done[name] = float(definition)
        for root in definitions:
            if root in done:
                continue
            path: list[str] = [root]
            pending = [iter(sorted(_local_names(definitions[root].value, definitions)))]
            while pending:
                name = next(pending[-1], None)
                if name is None:
                    finished = path.pop()
                    pending.pop()
                    done[finished] = evaluate(definitions[finished].value, self.lookup, what=what, notes=self.notes,
                                              functions=self.functions)  # fmt: skip
                    continue
                if name in done:
                    continue
                if name in path:
                    cycle = " -> ".join(path[path.index(name) :] + [name])
                    raise NetlistError.at(definitions[name].span, f"{what}parameters refer to each other in a cycle: {cycle}",
                                          "give one of them a value that does not depend on the others")  # fmt: skip
                if len(path) >= limits.max_param_depth:
                    raise LimitError.at(
                        definitions[name].span,
                        f"{what}parameters refer to parameters more than {limits.max_param_depth} deep",
                    )
                path.append(name)
                pending.append(iter(sorted(_local_names(definitions[name].value, definitions))))


def _local_names(expression: Expression, definitions: Mapping[str, object]) -> set[str]:
    """The names ``expression`` reads that are defined in this scope (others come from outer scopes)."""
    return {name for name in expression.names() if name in definitions}
