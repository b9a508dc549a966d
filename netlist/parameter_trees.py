"""The expressions behind a circuit's numbers: top-level ``.param`` definitions and element values.

The front end evaluates every expression to a number; the circuit keeps the
expressions too, read-only, for the symbolic answers
(``netc.compiler.symbolic``), which keep a parameter a symbol and the
element values written with it expressions of it. Only the top level is
kept: inside a subcircuit a name can mean another parameter in every
instance, so the values there are numbers.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field

from .expressions import Expression

__all__ = ["ParameterTrees"]


@dataclass(frozen=True)
class ParameterTrees:
    """A circuit's top-level parameters and the element values written as expressions.

    Attributes
    ----------
    definitions : parameter name (lower case) -> its ``.param`` expression (or number), the one in force
    values : parameter name (lower case) -> its value, as the front end evaluated it
    elements : element name (lower case) -> card field (``resistance``, ``gain``...) -> its expression,
        for the top-level cards whose value was written as an expression
    """

    definitions: Mapping[str, Expression | float] = field(default_factory=dict)
    values: Mapping[str, float] = field(default_factory=dict)
    elements: Mapping[str, Mapping[str, Expression]] = field(default_factory=dict)

    @classmethod
    def of(cls, definitions, values, elements) -> ParameterTrees:
        """Copies of the three mappings (``definitions`` values may be ``ParamDef``s), which no one changes.

        Plain dicts, not read-only views, and each expression's ``locate`` a
        table of its positions, so that a circuit pickles (``netc batch``
        sends circuits to workers).
        """
        plain = {name: _portable(getattr(d, "value", d)) for name, d in definitions.items()}
        kept = {name: {key: _portable(e) for key, e in fields.items()} for name, fields in elements.items()}
        return cls(plain, dict(values), kept)


class _Positions(dict):
    """Offset -> Span for the offsets a tree names: a picklable stand-in for ``Expression.locate``."""

    def __call__(self, offset: int):
        return self.get(offset, self.get(0))


def _portable(expression):
    """``expression`` with ``locate`` a `_Positions` table (a number passes through)."""
    if not isinstance(expression, Expression):
        return expression
    offsets, stack = {0}, [expression.tree]
    while stack:
        node = stack.pop()
        if node[0] != "num" and type(node[-1]) is int:
            offsets.add(node[-1])
        parts = node[2] if node[0] == "call" else node[1:]
        stack.extend(part for part in parts if isinstance(part, tuple))
    return dataclasses.replace(expression, locate=_Positions({o: expression.locate(o) for o in offsets}))
