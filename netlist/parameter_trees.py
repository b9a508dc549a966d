"""The expressions behind a circuit's numbers: top-level ``.param`` definitions and element values.

The front end evaluates every expression to a number; the circuit keeps the
expressions too, read-only, for the symbolic answers
(``netc.compiler.symbolic``), which keep a parameter a symbol and the
element values written with it expressions of it. Only the top level is
kept: inside a subcircuit a name can mean another parameter in every
instance, so the values there are numbers.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

from .expressions import Expression

__all__ = ["ParameterTrees"]

_EMPTY: Mapping = MappingProxyType({})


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

    definitions: Mapping[str, Expression | float] = field(default_factory=lambda: _EMPTY)
    values: Mapping[str, float] = field(default_factory=lambda: _EMPTY)
    elements: Mapping[str, Mapping[str, Expression]] = field(default_factory=lambda: _EMPTY)

    @classmethod
    def of(cls, definitions, values, elements) -> ParameterTrees:
        """Read-only copies of the three mappings (``definitions`` values may be ``ParamDef``s)."""
        plain = {name: getattr(d, "value", d) for name, d in definitions.items()}
        frozen = {name: MappingProxyType(dict(fields)) for name, fields in elements.items()}
        return cls(MappingProxyType(plain), MappingProxyType(dict(values)), MappingProxyType(frozen))
